// The embedding API (morphkit/build.hpp): buildFile and buildFromArrays give the CLI's bytes, and
// every malformed array or timeline is an Error value naming the element.
#include "fixtures.hpp"
#include "morphkit/build.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

// The seam strip of fixtures.hpp as arrays: 6 positions, 8 texcoords (per corner), two quads.
MeshArrays seamStrip() {
    MeshArrays m;
    m.positions = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0};
    m.texcoords = {0, 0, 1, 0, 0, 1, 1, 1, 0, 0, 1, 0, 0, 1, 1, 1};
    m.faceSizes = {4, 4};
    m.indices = {0, 1, 4, 3, 1, 2, 5, 4};
    m.texcoordIndices = {0, 1, 3, 2, 4, 5, 7, 6};
    return m;
}

fs::path tempDir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("morphkit-build-api-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

std::vector<uint8_t> readBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Error errorOf(const BuildArraysOptions& options) {
    auto r = buildFromArrays(options);
    REQUIRE_FALSE(r.ok());
    return r.error();
}

}  // namespace

TEST_CASE("arrays give the bytes the same mesh gives as OBJ files, dense or sparse targets") {
    const fs::path dir = tempDir("same");
    writeText(dir / "neutral.obj", fixtures::seamStrip());
    writeText(dir / "lift.obj", fixtures::seamStrip(0.5f));
    BuildFileOptions files;
    files.neutral = (dir / "neutral.obj").string();
    files.targets = {{"lift", (dir / "lift.obj").string()}};
    files.build.quantize = true;
    files.clips.animation.frames = 12;
    auto fromFiles = buildFile(files);
    REQUIRE(fromFiles.ok());
    REQUIRE(fromFiles.value().files.empty());  // no output: the bytes come back

    BuildArraysOptions arrays;
    arrays.neutral = seamStrip();
    arrays.build.quantize = true;
    arrays.clips.animation.frames = 12;
    TargetArrays dense{"lift", arrays.neutral.positions, {}, {}, {}};
    dense.positions[17] = 0.5f;  // position 6's z, as "v 2 1 0.500000"
    arrays.targets = {dense};
    auto fromArrays = buildFromArrays(arrays);
    REQUIRE(fromArrays.ok());
    CHECK(fromArrays.value().glb == fromFiles.value().glb);
    CHECK(fromArrays.value().vertices == 8);  // the seam splits positions 2 and 5
    CHECK(fromArrays.value().triangles == 4);
    REQUIRE(fromArrays.value().quantization);

    arrays.targets = {TargetArrays{"lift", {}, {5}, {0, 0, 0.5f}, {}}};
    auto sparse = buildFromArrays(arrays);
    REQUIRE(sparse.ok());
    CHECK(sparse.value().glb == fromFiles.value().glb);

    // Written to a file: the same bytes, and the report says where.
    arrays.output = (dir / "out.glb").string();
    auto written = buildFromArrays(arrays);
    REQUIRE(written.ok());
    CHECK(written.value().files == std::vector<std::string>{arrays.output});
    CHECK(written.value().glb.empty());
    // The mesh is named after the output's stem ("out"), as the CLI names it; else "mesh".
    CHECK(readBytes(dir / "out.glb").size() == written.value().outputBytes);
    fs::remove_all(dir);
}

TEST_CASE("a wrong array length or index is an input error naming the element, not a crash") {
    BuildArraysOptions base;
    base.neutral = seamStrip();
    base.targets = {TargetArrays{"lift", {}, {5}, {0, 0, 0.5f}, {}}};
    struct Case {
        const char* what;
        std::function<void(BuildArraysOptions&)> spoil;
        const char* file;
        int line;
        const char* words;
    };
    const std::vector<Case> cases{
        {"positions not xyz", [](auto& o) { o.neutral.positions.pop_back(); }, "<neutral>", 0, "not a multiple of 3"},
        {"texcoords not uv", [](auto& o) { o.neutral.texcoords.pop_back(); }, "<neutral>", 0, "not a multiple of 2"},
        {"a face of 2", [](auto& o) { o.neutral.faceSizes = {4, 2, 2}; }, "<neutral>", 2, "face 2 has 2 corners"},
        {"corner sum", [](auto& o) { o.neutral.faceSizes = {4, 3}; }, "<neutral>", 0, "7 corners but there are 8"},
        {"index too big", [](auto& o) { o.neutral.indices[3] = 6; }, "<neutral>", 0, "names position 7 of 6"},
        {"texcoord index", [](auto& o) { o.neutral.texcoordIndices[0] = 8; }, "<neutral>", 0, "names texcoords 9 of 8"},
        {"texcoord indices count", [](auto& o) { o.neutral.texcoordIndices.pop_back(); }, "<neutral>", 0,
         "7 texcoords indices for 8"},
        {"texcoords per position", [](auto& o) { o.neutral.texcoordIndices.clear(); }, "<neutral>", 0,
         "8 elements but no texcoords indices, and 6 positions"},
        {"face materials", [](auto& o) { o.neutral.faceMaterials = {0}; }, "<neutral>", 0, "1 face materials for 2"},
        {"material index", [](auto& o) { o.neutral.faceMaterials = {-1, 0}; }, "<neutral>", 2, "names material 0 of 0"},
        {"NaN", [](auto& o) { o.neutral.positions[4] = std::nanf(""); }, "<neutral>", 2, "not a finite number"},
        {"huge", [](auto& o) { o.neutral.positions[4] = 1e35f; }, "<neutral>", 2, "coordinate limit"},
        {"no faces", [](auto& o) { o.neutral.faceSizes.clear(); }, "<neutral>", 0, "no faces"},
        {"dense count", [](auto& o) { o.targets[0] = {"lift", {0, 0, 0}, {}, {}, {}}; }, "<target lift>", 0,
         "3 position numbers; the neutral 6 positions"},
        {"both forms", [](auto& o) { o.targets[0].positions = o.neutral.positions; }, "<target lift>", 0,
         "both positions and sparse deltas"},
        {"sparse count", [](auto& o) { o.targets[0].deltas.pop_back(); }, "<target lift>", 0,
         "1 sparse indices but 2 delta numbers"},
        {"sparse range", [](auto& o) { o.targets[0].indices = {6}; }, "<target lift>", 1, "names position 7 of 6"},
        {"sparse twice", [](auto& o) { o.targets[0] = {"lift", {}, {1, 1}, {0, 0, 1, 0, 0, 1}, {}}; }, "<target lift>",
         2, "listed twice"},
        {"normals without neutral ones", [](auto& o) { o.targets[0].normals = {0, 0, 1}; }, "<target lift>", 0,
         "the neutral has none"},
    };
    for (const auto& c : cases) {
        INFO(c.what);
        BuildArraysOptions o = base;
        c.spoil(o);
        const Error e = errorOf(o);
        CHECK(e.kind == ErrorKind::Input);
        CHECK(e.file == c.file);
        CHECK(e.line == c.line);
        CHECK_THAT(e.message, Catch::Contains(c.words));
    }
}

TEST_CASE("duplicate or empty target names and bad options are usage errors, as on the command line") {
    BuildArraysOptions o;
    o.neutral = seamStrip();
    o.targets = {TargetArrays{"a", {}, {}, {}, {}}, TargetArrays{"a", {}, {}, {}, {}}};
    Error e = errorOf(o);
    CHECK(e.kind == ErrorKind::Usage);
    CHECK_THAT(e.message, Catch::Contains("duplicate target name 'a'"));
    o.targets = {TargetArrays{"", {}, {}, {}, {}}};
    CHECK(errorOf(o).kind == ErrorKind::Usage);
    o.targets = {TargetArrays{"a", {}, {}, {}, {}}};
    o.build.scale = -1;
    e = errorOf(o);
    CHECK(e.kind == ErrorKind::Usage);
    CHECK(e.option == "scale");  // the front end spells it: --scale, scale
    o.build.scale = 1;
    o.output = "x.obj";
    CHECK(errorOf(o).kind == ErrorKind::Usage);
    o.output = "/nonexistent-folder-of-morphkit/x.glb";
    CHECK(errorOf(o).kind == ErrorKind::Output);
}

TEST_CASE("a Timeline struct is checked as a timeline file is, then exported") {
    BuildArraysOptions o;
    o.neutral = seamStrip();
    o.targets = {TargetArrays{"lift", {}, {5}, {0, 0, 0.5f}, {}}};
    Timeline t;
    TimelineClip clip;
    clip.name = "up";
    clip.curve = Curve::Hermite;
    clip.keys = {TimelineKey{0, 0, {0.0}, {}, {}}, TimelineKey{0.5, 12, {1.0}, {}, {}}};
    t.clips = {clip};
    o.clips.timeline = t;
    auto ok = buildFromArrays(o);
    REQUIRE(ok.ok());
    CHECK(ok.value().clips == 1);

    auto spoiled = [&](auto spoil) {
        BuildArraysOptions bad = o;
        spoil(bad.clips.timeline->clips[0]);
        return errorOf(bad);
    };
    CHECK_THAT(spoiled([](TimelineClip& c) { c.keys[1].weights = {1, 0}; }).message,
               Catch::Contains("has 2 weights, the rig 1 targets"));
    CHECK_THAT(spoiled([](TimelineClip& c) { c.keys[1].time = 0; }).message,
               Catch::Contains("is not after the previous key"));
    CHECK_THAT(spoiled([](TimelineClip& c) { c.keys.clear(); }).message, Catch::Contains("has no keys"));
    CHECK_THAT(spoiled([](TimelineClip& c) { c.curve = Curve::Cubic; }).message,
               Catch::Contains("needs one in and one out slope per target"));
    CHECK_THAT(spoiled([](TimelineClip& c) { c.keys[0].weights = {std::nan("")}; }).message,
               Catch::Contains("finite"));
    const Error e = spoiled([](TimelineClip& c) { c.name = ""; });
    CHECK(e.file == "<timeline>");
    CHECK(e.kind == ErrorKind::Input);

    BuildArraysOptions both = o;
    both.clips.timelineFile = "t.json";
    CHECK(errorOf(both).kind == ErrorKind::Usage);
}

TEST_CASE("warnings reach both the caller's Diagnostics and the report") {
    BuildArraysOptions o;
    o.neutral = seamStrip();
    o.neutral.normals = {0, 0, 1};
    o.neutral.normalIndices.assign(8, 0);
    o.targets = {TargetArrays{"lift", {}, {5}, {0, 0, 0.5f}, {}}};
    Diagnostics diag;
    diag.warnings.push_back({"earlier", 0, "not this build's"});
    auto r = buildFromArrays(o, diag);
    REQUIRE(r.ok());
    REQUIRE(r.value().warnings.size() == 1);
    CHECK(r.value().warnings[0].file == "<target lift>");
    CHECK_THAT(r.value().warnings[0].message, Catch::Contains("no normals of its own"));
    CHECK(diag.warnings.size() == 2);
}
