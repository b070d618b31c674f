// Limits on untrusted input (docs/limits.md): regular files only, JSON depth and number range in
// timelines, frame and key counts, --scale overflow, the texture policy, outputs that are inputs, and
// the temporary file that a kill cannot leave behind.
#include "io/file_io.hpp"
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"
#include "io/input.hpp"
#include "gltf/gltf_model.hpp"

#include <algorithm>

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kTargets{"smile"};

fs::path freshDir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("morphkit-limits-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void writeFile(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

size_t entries(const fs::path& dir) {
    return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

const std::string kPng = std::string("\x89PNG\r\n\x1a\n", 8) + "rest-of-a-png";
const std::string kJpeg = std::string("\xFF\xD8\xFF\xE0", 4) + "rest-of-a-jpeg";

}  // namespace

TEST_CASE("inputs must be regular files: a folder, a FIFO and a device are refused before any read", "[limits]") {
    const fs::path dir = freshDir("regular");
    const fs::path fifo = dir / "pipe.obj";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    for (const auto& [path, kind] : std::vector<std::pair<std::string, std::string>>{
             {dir.string(), "a folder"}, {fifo.string(), "a FIFO"}, {"/dev/zero", "a device"}}) {
        auto r = readInputFile(path, Limits{}.maxInputBytes);  // returns at once: no blocking open, no read
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().kind == ErrorKind::Input);
        CHECK(r.error().file == path);
        CHECK_THAT(r.error().message, Catch::Contains(kind));
    }
    writeFile(dir / "big.json", std::string(100, ' '));
    auto big = readInputText((dir / "big.json").string(), 99);
    REQUIRE_FALSE(big.ok());
    CHECK_THAT(big.error().message, Catch::Contains("more than the limit of 99"));
    CHECK(readInputText((dir / "big.json").string(), 100).value().size() == 100);
    fs::remove_all(dir);
}

TEST_CASE("a timeline is read as a regular file: a FIFO or /dev/zero is an input error, not a hang", "[limits]") {
    const fs::path dir = freshDir("timeline-fifo");
    const fs::path fifo = dir / "t.json";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    for (const std::string& path : {fifo.string(), std::string("/dev/zero")}) {
        auto t = loadTimeline(path, kTargets);
        REQUIRE_FALSE(t.ok());
        CHECK(t.error().file == path);
        CHECK_THAT(t.error().message, Catch::Contains("not a regular file"));
    }
    fs::remove_all(dir);
}

TEST_CASE("a timeline nested 10^5 deep is refused before parsing, with its line", "[limits]") {
    const std::string deep = "{\"clips\":\n" + std::string(100000, '[') + std::string(100000, ']') + "}";
    auto t = parseTimeline(deep, "deep.json", kTargets);
    REQUIRE_FALSE(t.ok());
    CHECK(t.error().kind == ErrorKind::Input);
    CHECK(t.error().file == "deep.json");
    CHECK(t.error().line == 2);
    CHECK_THAT(t.error().message, Catch::Contains("deeper than 64"));
    Limits raised;
    raised.maxJsonDepth = 100;
    const std::string ok = "{\"clips\": " + std::string(70, '[') + std::string(70, ']') + "}";
    auto schema = parseTimeline(ok, "ok.json", kTargets, raised);  // past the depth check: the schema refuses it
    REQUIRE_FALSE(schema.ok());
    CHECK_THAT(schema.error().message, Catch::Contains("schema"));
}

TEST_CASE("1e400 in a timeline is an input error naming its line and column", "[limits]") {
    const std::string text = "{\"clips\": [{\"name\": \"a\", \"interpolation\": \"linear\", \"keys\": [\n"
                             "  {\"frame\": 0, \"weights\": {}},\n"
                             "  {\"frame\": 1e400, \"weights\": {\"smile\": 1}}]}]}";
    auto t = parseTimeline(text, "huge.json", kTargets);
    REQUIRE_FALSE(t.ok());
    CHECK(t.error().kind == ErrorKind::Input);
    CHECK(t.error().line == 3);
    CHECK_THAT(t.error().message, Catch::Contains("column 13") && Catch::Contains("1e400"));
    // Strings holding such text are not numbers.
    auto s = parseTimeline("{\"clips\": [{\"name\": \"1e400\", \"interpolation\": \"x\"}], \"fps\": 1e999}", "s.json",
                           kTargets);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().line == 1);
    CHECK_THAT(s.error().message, Catch::Contains("column 61") && Catch::Contains("1e999"));
}

TEST_CASE("a weight beyond float range is refused with its pointer", "[limits]") {
    auto t = parseTimeline("{\"clips\": [{\"name\": \"a\", \"interpolation\": \"linear\", \"keys\": ["
                           "{\"frame\": 0, \"weights\": {}}, {\"frame\": 1, \"weights\": {\"smile\": 1e300}}]}]}",
                           "w.json", kTargets);
    REQUIRE_FALSE(t.ok());
    CHECK_THAT(t.error().message, Catch::Contains("/clips/0/keys/1/weights/smile"));
}

TEST_CASE("keys per clip are bounded by limits.maxKeys, for keys and sequences", "[limits]") {
    Limits few;
    few.maxKeys = 2;
    const std::string keys = "{\"clips\": [{\"name\": \"many\", \"interpolation\": \"linear\", \"keys\": ["
                             "{\"frame\": 0, \"weights\": {}}, {\"frame\": 1, \"weights\": {}}, "
                             "{\"frame\": 2, \"weights\": {}}]}]}";
    REQUIRE(parseTimeline(keys, "k.json", kTargets).ok());
    auto t = parseTimeline(keys, "k.json", kTargets, few);
    REQUIRE_FALSE(t.ok());
    CHECK_THAT(t.error().message, Catch::Contains("'many' has 3 keys") && Catch::Contains("/clips/0/keys"));
    CHECK_THAT(t.error().advice, Catch::Contains("{maxKeys}"));
    const std::string seq = "{\"clips\": [{\"name\": \"seq\", \"interpolation\": \"linear\", \"sequence\": ["
                            "{\"to\": \"smile\", \"frames\": 2, \"hold\": 3}]}]}";
    auto s = parseTimeline(seq, "s.json", kTargets, few);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.error().message, Catch::Contains("'seq' has 3 keys"));
}

TEST_CASE("baking at 1e9 fps or a clip lasting 10^12 s is refused before sampling, naming the clip", "[limits]") {
    Timeline timeline;
    TimelineClip clip{"long", Curve::Hermite, 24, {}, {}};
    clip.keys.push_back({0, 0, {0.0}, {}, {}});
    clip.keys.push_back({1, 24, {1.0}, {}, {}});
    timeline.clips.push_back(clip);
    AnimationOptions options;
    options.bakeFps = 1e9;
    auto r = exportClips(timeline, options);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().kind == ErrorKind::Usage);
    CHECK_THAT(r.error().message, Catch::Contains("'long'") && Catch::Contains("100000"));
    CHECK_THAT(r.error().advice, Catch::Contains("{maxFrames}"));
    options.bakeFps = 30;
    REQUIRE(exportClips(timeline, options).ok());
    timeline.clips[0].keys[1].time = 1e12;
    REQUIRE_FALSE(exportClips(timeline, options).ok());
    CHECK(bakeSampleCount(timeline.clips[0], 30) == Approx(3e13));
}

TEST_CASE("a scale that overflows a float is a usage error naming the vertex", "[limits]") {
    Diagnostics diag;
    auto obj = parseObjText("v 0 0 0\nv 1e9 0 0\nv 0 1 0\nf 1 2 3\n", "", "big.obj", ".", diag);
    REQUIRE(obj.ok());
    BuildOptions options;
    options.scale = 1e30f;
    auto m = buildMesh(obj.value(), options, diag);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().kind == ErrorKind::Usage);
    CHECK(m.error().file == "big.obj");
    CHECK_THAT(m.error().message, Catch::Contains("vertex 2"));
    options.scale = 0.01f;
    CHECK(buildMesh(obj.value(), options, diag).ok());
}

namespace {

// A one-triangle OBJ in `dir` whose material `m` has `map_Kd ref`, built into a Mesh.
Mesh texturedMesh(const fs::path& dir, const std::string& ref, Diagnostics& diag, bool allowOutside = false) {
    const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n";
    auto parsed = parseObjText(obj, "newmtl m\nKd 1 0 0\nmap_Kd " + ref + "\n", (dir / "t.obj").string(),
                               dir.string(), diag);
    REQUIRE(parsed.ok());
    BuildOptions options;
    options.limits.allowOutsidePaths = allowOutside;
    auto m = buildMesh(parsed.value(), options, diag);
    REQUIRE(m.ok());
    return m.value();
}

}  // namespace

TEST_CASE("textures: only PNG or JPEG bytes are embedded, typed by their signature", "[limits]") {
    const fs::path dir = freshDir("texture");
    writeFile(dir / "skin.png", kPng);
    writeFile(dir / "photo.jpg", kJpeg);
    writeFile(dir / "notes.png", "SECRET-MARKER not an image");
    writeFile(dir / "really-png.jpg", kPng);
    fs::create_directory(dir / "folder.png");
    REQUIRE(::mkfifo((dir / "pipe.png").c_str(), 0600) == 0);
    {
        Diagnostics diag;
        const Mesh m = texturedMesh(dir, "skin.png", diag);
        CHECK(m.materials[0].textureMime == "image/png");
        CHECK(std::string(m.materials[0].textureBytes.begin(), m.materials[0].textureBytes.end()) == kPng);
        CHECK(diag.warnings.empty());
        CHECK(m.sourceFiles == std::vector<std::string>{fs::canonical(dir / "skin.png").string()});
    }
    {
        Diagnostics diag;
        CHECK(texturedMesh(dir, "photo.jpg", diag).materials[0].textureMime == "image/jpeg");
        CHECK(diag.warnings.empty());
    }
    {
        Diagnostics diag;
        const Mesh m = texturedMesh(dir, "really-png.jpg", diag);
        CHECK(m.materials[0].textureMime == "image/png");  // the bytes decide
        REQUIRE(diag.warnings.size() == 1);
        CHECK_THAT(diag.warnings[0].message, Catch::Contains("a PNG image whatever its name says"));
    }
    for (const char* bad : {"notes.png", "folder.png", "pipe.png", "missing.png"}) {
        Diagnostics diag;
        const Mesh m = texturedMesh(dir, bad, diag);
        INFO(bad);
        CHECK(m.materials[0].textureBytes.empty());
        CHECK(m.materials[0].textureMime.empty());
        CHECK(m.sourceFiles.empty());
        REQUIRE(diag.warnings.size() == 1);
        CHECK_THAT(diag.warnings[0].message, Catch::Contains(bad) && Catch::Contains("not embedded"));
    }
    fs::remove_all(dir);
}

TEST_CASE("textures outside the input's folder tree are refused unless allowed, symlinks resolved first",
          "[limits]") {
    const fs::path outside = freshDir("texture-outside");
    const fs::path dir = outside / "rig";
    fs::create_directory(dir);
    writeFile(outside / "shared.png", kPng);
    fs::create_symlink(outside / "shared.png", dir / "link.png");
    for (const std::string& ref : {std::string("../shared.png"), (outside / "shared.png").string(), std::string("link.png")}) {
        Diagnostics diag;
        INFO(ref);
        const Mesh m = texturedMesh(dir, ref, diag);
        CHECK(m.materials[0].textureBytes.empty());
        REQUIRE(diag.warnings.size() == 1);
        CHECK_THAT(diag.warnings[0].message, Catch::Contains("outside the input's folder") &&
                                                 Catch::Contains("{allowOutsidePaths}"));
        Diagnostics allowed;
        CHECK(texturedMesh(dir, ref, allowed, true).materials[0].textureMime == "image/png");
        CHECK(allowed.warnings.empty());
    }
    fs::remove_all(outside);
}

TEST_CASE("an output that is an input is refused: same path, another spelling, symlink, hard link", "[limits]") {
    const fs::path dir = freshDir("same");
    writeFile(dir / "in.obj", "v 0 0 0\n");
    fs::create_symlink(dir / "in.obj", dir / "link.glb");
    fs::create_hard_link(dir / "in.obj", dir / "hard.glb");
    const std::vector<std::string> inputs{"", (dir / "in.obj").string()};
    for (const fs::path& out : {dir / "in.obj", dir / "." / "in.obj", dir / "link.glb", dir / "hard.glb"}) {
        auto r = checkOutputsNotInputs({out.string()}, inputs);
        INFO(out);
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().kind == ErrorKind::Usage);
        CHECK(r.error().file == out.string());
        CHECK_THAT(r.error().message, Catch::Contains((dir / "in.obj").string()));
    }
    writeFile(dir / "other.glb", "x");
    CHECK(checkOutputsNotInputs({(dir / "other.glb").string(), (dir / "new.glb").string()}, inputs).ok());
    fs::remove_all(dir);
}

TEST_CASE("the temporary output file has no name while it is written (O_TMPFILE)", "[limits]") {
    const fs::path dir = freshDir("tmpfile");
    const std::string target = (dir / "out.glb").string();
    auto t = io::createTemp(target, io::TempMode::Auto);
    REQUIRE(t.ok());
    io::TempFile temp = t.value();
    // The unnamed path is taken wherever the file system has O_TMPFILE (ext4, tmpfs, xfs, btrfs).
    const int probe = ::open(dir.c_str(), O_TMPFILE | O_WRONLY, 0600);
    if (probe < 0) {
        WARN("no O_TMPFILE on " << dir << ": only the named fallback is tested");
        io::discardTemp(temp);
        return;
    }
    ::close(probe);
    CHECK(temp.name.empty());
    REQUIRE(io::fillTemp(temp, std::vector<uint8_t>(1 << 20, 7)).ok());
    CHECK(entries(dir) == 0);  // a kill now would leave nothing: there is no name to leave
    REQUIRE(io::commitTemp(temp).ok());
    CHECK(entries(dir) == 1);
    CHECK(fs::file_size(target) == size_t(1) << 20);
    CHECK((fs::status(target).permissions() & fs::perms::all) == (fs::perms(0644)));

    // Discarded before commit: nothing appears and the old output is untouched.
    auto again = io::createTemp(target, io::TempMode::Auto);
    REQUIRE(again.ok());
    io::TempFile second = again.value();
    REQUIRE(io::fillTemp(second, std::vector<uint8_t>(10, 1)).ok());
    io::discardTemp(second);
    CHECK(entries(dir) == 1);
    CHECK(fs::file_size(target) == size_t(1) << 20);

    // The whole writer: a .gltf's two files, nothing else left in the folder.
    REQUIRE(writeFilesAtomically({{(dir / "a.bin").string(), {1, 2, 3}}, {(dir / "a.gltf").string(), {4}}}).ok());
    CHECK(entries(dir) == 3);
    CHECK(readFile(dir / "a.bin") == "\x01\x02\x03");
    fs::remove_all(dir);
}

TEST_CASE("the named fallback: a killed run's temporary is removed by the next write to the folder", "[limits]") {
    CHECK(io::isOurTempName(".head.glb.a1B2c3"));
    CHECK(io::isOurTempName(".x.gltf.ZZZZZZ"));
    CHECK(io::isOurTempName(".x.bin.000000"));
    CHECK_FALSE(io::isOurTempName(".x.obj.a1B2c3"));
    CHECK_FALSE(io::isOurTempName("head.glb.a1B2c3"));
    CHECK_FALSE(io::isOurTempName(".head.glb.a1B2c"));
    CHECK_FALSE(io::isOurTempName(".head.glb.a1-2c3"));

    const fs::path dir = freshDir("stale");
    const std::string target = (dir / "out.glb").string();
    auto t = io::createTemp(target, io::TempMode::Named);
    REQUIRE(t.ok());
    io::TempFile killed = t.value();
    CHECK_FALSE(killed.name.empty());
    CHECK(fs::exists(killed.name));
    REQUIRE(io::fillTemp(killed, {1, 2, 3}).ok());
    ::close(killed.fd);  // as if the process died here: the named file stays
    // Age it past the stale threshold; a young temporary (a live write) and other files stay.
    const struct timespec old[2] = {{std::time(nullptr) - 3600, 0}, {std::time(nullptr) - 3600, 0}};
    REQUIRE(::utimensat(AT_FDCWD, killed.name.c_str(), old, 0) == 0);
    writeFile(dir / ".other.gltf.Young1", "live");
    writeFile(dir / ".notes.txt.OLD123", "not ours");
    REQUIRE(::utimensat(AT_FDCWD, (dir / ".notes.txt.OLD123").c_str(), old, 0) == 0);

    REQUIRE(writeFilesAtomically({{target, {9}}}).ok());
    CHECK_FALSE(fs::exists(killed.name));
    CHECK(fs::exists(dir / ".other.gltf.Young1"));
    CHECK(fs::exists(dir / ".notes.txt.OLD123"));
    CHECK(readFile(target) == "\x09");
    CHECK(entries(dir) == 3);

    // A named temporary that is discarded leaves nothing.
    auto n = io::createTemp((dir / "b.glb").string(), io::TempMode::Named);
    REQUIRE(n.ok());
    io::TempFile named = n.value();
    const std::string name = named.name;
    io::discardTemp(named);
    CHECK_FALSE(fs::exists(name));
    fs::remove_all(dir);
}

TEST_CASE("a glTF input's kind is decided from its first bytes, before it is read whole", "[limits]") {
    const fs::path dir = freshDir("gltfkind");
    Diagnostics diag;
    auto read = [&](const std::string& name, const std::string& bytes) {
        writeFile(dir / name, bytes);
        return readGltfInput((dir / name).string(), Limits{}.maxInputBytes, diag);
    };
    // A 1.5 GB sparse file of zeros: refused from its first byte (no 1.5 GB allocation, no read).
    const fs::path zeros = dir / "zeros.glb";
    { std::ofstream(zeros, std::ios::binary); }
    fs::resize_file(zeros, 1500ull << 20);
    auto z = readGltfInput(zeros.string(), Limits{}.maxInputBytes, diag);
    REQUIRE_FALSE(z);
    CHECK_THAT(z.error().message, Catch::StartsWith("not a glTF file: byte 0 is 0x00"));
    CHECK(z.error().file == zeros.string());
    fs::remove(zeros);
    // JSON: a BOM and white space before '{' are fine; anything else is not a glTF file.
    CHECK(read("bom.gltf", "\xEF\xBB\xBF \n\t{\"asset\":{}}").value().size() == 18);
    CHECK_THAT(read("text.gltf", "  hello").error().message, Catch::Contains("byte 2 is 0x68"));
    CHECK_THAT(read("empty.gltf", "").error().message, Catch::Contains("empty"));
    CHECK_THAT(read("blank.gltf", std::string(10000, ' ')).error().message, Catch::Contains("only white space"));
    // GLB: version 2, a declared length within the file; only that length is read, the rest a warning.
    auto glb = [](uint32_t version, uint32_t length, size_t size) {
        std::string b(size, '\0');
        std::memcpy(&b[0], "glTF", 4);
        std::memcpy(&b[4], &version, 4);
        std::memcpy(&b[8], &length, 4);
        return b;
    };
    CHECK_THAT(read("v1.glb", glb(1, 40, 40)).error().message, Catch::Contains("version 1, not 2"));
    CHECK_THAT(read("short.glb", glb(2, 4000, 40)).error().message, Catch::Contains("4000 bytes, the file has 40"));
    CHECK_THAT(read("tiny.glb", glb(2, 12, 40)).error().message, Catch::Contains("less than a header"));
    CHECK_THAT(read("head.glb", std::string("glTF\x02", 5)).error().message, Catch::Contains("12-byte GLB header"));
    diag.warnings.clear();
    auto tail = read("tail.glb", glb(2, 40, 100));
    REQUIRE(tail);
    CHECK(tail.value().size() == 40);
    REQUIRE(diag.warnings.size() == 1);
    CHECK_THAT(diag.warnings[0].message, Catch::Contains("the 60 bytes after them are ignored"));
}

TEST_CASE("validate's bundle: a glTF's external files read under the path policy, refusals named", "[limits]") {
    const fs::path dir = freshDir("bundle");
    fs::create_directories(dir / "model");
    writeFile(dir / "secret.bin", "SECRET");
    writeFile(dir / "model" / "ok.bin", std::string(16, '\1'));
    fs::create_symlink("../secret.bin", dir / "model" / "link.bin");
    REQUIRE(::mkfifo((dir / "model" / "pipe.png").c_str(), 0600) == 0);
    const std::string gltf = (dir / "model" / "a.gltf").string();
    writeFile(gltf, R"({"asset": {"version": "2.0"},
        "buffers": [{"uri": "ok.bin", "byteLength": 16}, {"uri": "../secret.bin", "byteLength": 6},
                    {"uri": "%2e%2e/secret.bin", "byteLength": 6}, {"uri": "link.bin", "byteLength": 6},
                    {"uri": "data:application/octet-stream;base64,AAAA", "byteLength": 3}, {"uri": "ok.bin", "byteLength": 16}],
        "images": [{"uri": "pipe.png"}, {"uri": "/dev/zero"}, {"uri": "http://example.com/x.png"}]})");
    Diagnostics diag;
    auto b = readGltfBundle(gltf, Limits{}, diag);
    REQUIRE(b);
    const auto& r = b.value().resources;
    REQUIRE(r.size() == 7);  // ok.bin once, no data: URI
    CHECK(r[0].uri == "ok.bin");
    CHECK(r[0].bytes.size() == 16);
    CHECK_FALSE(r[0].refused);
    for (size_t i = 1; i < r.size(); ++i) {
        INFO(r[i].uri);
        CHECK(r[i].bytes.empty());
        REQUIRE(r[i].refused);
        CHECK(r[i].refused->file == gltf);
        CHECK_THAT(r[i].refused->message, Catch::Contains(r[i].pointer));
    }
    CHECK(r[1].pointer == "/buffers/1/uri");
    CHECK_THAT(r[1].refused->message, Catch::Contains("outside the input's folder"));
    CHECK_THAT(r[3].refused->message, Catch::Contains("outside"));         // the symlink leaves the folder
    CHECK_THAT(r[4].refused->message, Catch::Contains("FIFO"));            // images/0: a FIFO is not read
    CHECK(r[5].pointer == "/images/1/uri");                                // /dev/zero: absolute, outside
    CHECK(b.value().refusedCount == 6);
    Limits trustedLimits;
    trustedLimits.allowOutsidePaths = true;
    auto trusted = readGltfBundle(gltf, trustedLimits, diag);
    REQUIRE(trusted);
    CHECK(std::string(trusted.value().resources[1].bytes.begin(), trusted.value().resources[1].bytes.end()) == "SECRET");
    CHECK_THAT(trusted.value().resources[5].refused->message, Catch::Contains("device"));  // regular files only
}

TEST_CASE("writing outputs: a target that is a folder is refused before any file is renamed into place", "[limits]") {
    const fs::path dir = freshDir("folderout");
    fs::create_directory(dir / "out.gltf");
    const std::vector<EncodedFile> files{{(dir / "out.bin").string(), {1, 2, 3, 4}},
                                         {(dir / "out.gltf").string(), {'{', '}'}}};
    auto r = writeFilesAtomically(files);
    REQUIRE_FALSE(r);
    CHECK(r.error().kind == ErrorKind::Output);
    CHECK(r.error().file == (dir / "out.gltf").string());
    CHECK_FALSE(fs::exists(dir / "out.bin"));  // the .bin (renamed first) was never written
    CHECK(entries(dir) == 1);
}

namespace {

// Base64 of `bytes` (standard alphabet, padded).
std::string base64(const std::string& bytes) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
        out += k[(v >> 18) & 63], out += k[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? k[v & 63] : '=';
    }
    return out;
}

// A one-triangle .gltf whose buffer (the triangle, then `pad` bytes of 0x5A) is a data: URI.
std::string triangleGltf(size_t pad, const std::string& uriOverride = "") {
    std::string tri(36, '\0');
    const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::memcpy(&tri[0], p, 36);
    const std::string bytes = tri + std::string(pad, 'Z');
    const std::string uri = uriOverride.empty() ? "data:application/octet-stream;base64," + base64(bytes) : uriOverride;
    return "{\"asset\":{\"version\":\"2.0\"},\"extras\":{\"note\":\"a \\\"buffers\\\" key in a string\"},"
           "\"buffers\":[{\"byteLength\":" + std::to_string(bytes.size()) + ",\"name\":\"b\",\"uri\":\"" + uri + "\"}],"
           "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
           "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]}],"
           "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}]}";
}

}  // namespace

TEST_CASE("a .gltf's base64 buffers are decoded from the text where it lies: the same model at any size", "[limits]") {
    const fs::path dir = freshDir("base64");
    Diagnostics diag;
    // Under and over the size from which the URI is decoded while the JSON is read (64 KiB of text).
    for (size_t pad : {size_t(0), size_t(1) << 17, (size_t(1) << 17) + 1, (size_t(1) << 17) + 2}) {
        writeFile(dir / "t.gltf", triangleGltf(pad));
        auto model = loadModel((dir / "t.gltf").string(), diag);
        REQUIRE(model.ok());
        REQUIRE(model.value().buffers.size() == 1);
        const auto& data = model.value().buffers[0].data;
        REQUIRE(data.size() >= 36 + pad);
        float x = 0;
        std::memcpy(&x, data.data() + 12, 4);
        CHECK(x == 1.0f);
        CHECK(std::count(data.begin() + 36, data.begin() + long(36 + pad), 'Z') == long(pad));
        int comps = 0;
        CHECK(readAccessor(model.value(), 0, comps).value().size() == 9);
    }
    // A large URI that is not base64 is left for the usual check, which names it.
    writeFile(dir / "bad.gltf", triangleGltf(0, "data:application/octet-stream;base64," + std::string(1 << 17, '!')));
    auto bad = loadModel((dir / "bad.gltf").string(), diag);
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.error().message, Catch::Contains("/buffers/0/uri") && Catch::Contains("not valid base64"));
    // The marker that stands for a decoded buffer cannot come from the file.
    writeFile(dir / "forged.gltf", triangleGltf(0, "morphkit-decoded-buffer:0"));
    auto forged = loadModel((dir / "forged.gltf").string(), diag);
    REQUIRE_FALSE(forged);
    CHECK_THAT(forged.error().message, Catch::Contains("reserves"));
}

TEST_CASE("a .gltf's JSON syntax error names its line and column", "[limits]") {
    const fs::path dir = freshDir("syntax");
    Diagnostics diag;
    writeFile(dir / "broken.gltf", "{\n  \"asset\": {\"version\": \"2.0\"},\n  \"nodes\": [ {\"mesh\": 0,, } ]\n}\n");
    auto r = loadModel((dir / "broken.gltf").string(), diag);
    REQUIRE_FALSE(r);
    CHECK(r.error().kind == ErrorKind::Input);
    CHECK(r.error().line == 3);
    CHECK_THAT(r.error().message, Catch::StartsWith("column 25: not valid JSON: "));
    INFO(r.error().message);
}
