// The editing stage (lib/src/edit, docs/editing.md): extract, animate and targets on small files
// written here, read back through the library's own reader.
#include "morphkit/edit.hpp"
#include "morphkit/import.hpp"

#include <catch2/catch.hpp>
#include "fixtures.hpp"
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

// A quad with three targets (one corner each, so sparse) and a LINEAR clip of two keys.
Asset quadRig() {
    Asset a = fixtures::quadAsset();
    for (int i = 0; i < 3; ++i) {
        Target t;
        t.name = std::string("t") + char('a' + i);
        std::vector<glm::vec3> d(4, glm::vec3(0));
        d[size_t(i)] = glm::vec3(0.125f * float(i + 1), 0, 0.1f);
        t.positionDeltas = {compactDeltas(d)};
        a.targets.push_back(t);
    }
    Clip c;
    c.name = "move";
    c.times = {0.0f, 1.0f};
    c.values = {0, 0, 0, 1.0f, 0.5f, 0.25f};
    a.clips.push_back(c);
    return a;
}

struct TempDir {
    fs::path path = fs::temp_directory_path() / ("morphkit_edit_test_" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
};

std::string writeRig(const TempDir& dir) {
    const std::string file = (dir.path / "rig.glb").string();
    auto files = encodeAsset(quadRig(), BuildOptions{}, file);
    REQUIRE(files.ok());
    REQUIRE(writeFilesAtomically(files.value()).ok());
    return file;
}

const EncodedFile& named(const std::vector<EncodedFile>& files, const std::string& name) {
    for (const auto& f : files)
        if (fs::path(f.path).filename() == name) return f;
    FAIL("no file " << name);
    return files[0];
}

ObjFile parseText(const EncodedFile& f) {
    Diagnostics diag;
    auto obj = parseObjText(std::string(f.bytes.begin(), f.bytes.end()), "", f.path, ".", diag);
    REQUIRE(obj.ok());
    return obj.value();
}

// The weights sampler output of animation `a` of a file's bytes, as stored.
std::vector<float> samplerOutput(const std::string& file, size_t a) {
    Diagnostics diag;
    auto report = sampleFile(file, SampleOptions{"", 1.0}, diag);
    REQUIRE(report.ok());
    REQUIRE(report.value().clips.size() > a);
    std::vector<float> out;
    for (const auto& row : report.value().clips[a].rows) out.insert(out.end(), row.begin(), row.end());
    return out;
}

}  // namespace

TEST_CASE("extract: one v per glTF vertex, target OBJs that correspond and hold base + delta exactly", "[edit]") {
    TempDir dir;
    const std::string file = writeRig(dir);
    Diagnostics diag;
    auto r = extractGltf(file, (dir.path / "x").string(), ExtractOptions{}, diag);
    REQUIRE(r.ok());
    CHECK(r.value().targets == std::vector<std::string>{"ta", "tb", "tc"});
    CHECK(r.value().vertices == 4);
    const ObjFile neutral = parseText(named(r.value().files, "neutral.obj"));
    CHECK(neutral.positions.size() == 4);
    CHECK(neutral.faceStart.size() == 3);  // two triangles
    const Asset rig = quadRig();
    for (int t = 0; t < 3; ++t) {
        const ObjFile target = parseText(named(r.value().files, rig.targets[size_t(t)].name + ".obj"));
        REQUIRE(checkCorrespondence(neutral, target).ok());
        const auto d = expandDeltas(rig.targets[size_t(t)].positionDeltas[0]);
        for (size_t v = 0; v < 4; ++v) CHECK(target.positions[v] - neutral.positions[v] == d[v]);
    }
    const auto& clips = named(r.value().files, "clips.json");
    CHECK(std::string(clips.bytes.begin(), clips.bytes.end()).find("\"linear\"") != std::string::npos);
}

TEST_CASE("animate: the input's binary data is the output's first bytes; the new clip samples to its keys", "[edit]") {
    TempDir dir;
    const std::string file = writeRig(dir);
    Clip c;
    c.name = "pulse";
    c.interpolation = Interpolation::Step;
    c.times = {0.0f, 0.5f};
    c.values = {1, 0, 0, 0, 0, 1};
    Diagnostics diag;
    const std::string out = (dir.path / "out.glb").string();
    auto r = animateGltf(file, out, MeshSelector{}, {c}, ClipMerge::Keep, diag);
    REQUIRE(r.ok());
    REQUIRE(writeFilesAtomically(r.value().files).ok());
    CHECK(samplerOutput(out, 0) == samplerOutput(file, 0));
    CHECK(samplerOutput(out, 1) == std::vector<float>{1, 0, 0, 0, 0, 1});
    std::ifstream a(file, std::ios::binary), b(out, std::ios::binary);
    const std::string in((std::istreambuf_iterator<char>(a)), {}), edited((std::istreambuf_iterator<char>(b)), {});
    const size_t binIn = in.find("BIN"), binOut = edited.find("BIN");  // the BIN chunk's type: its data follows
    REQUIRE(binIn != std::string::npos);
    REQUIRE(binOut != std::string::npos);
    CHECK(edited.compare(binOut + 4, in.size() - binIn - 4, in, binIn + 4) == 0);
    // The same name again is a usage error unless the weights clips are replaced.
    c.name = "move";
    auto clash = animateGltf(file, out, MeshSelector{}, {c}, ClipMerge::Keep, diag);
    REQUIRE_FALSE(clash.ok());
    CHECK(clash.error().kind == ErrorKind::Usage);
    auto replaced = animateGltf(file, out, MeshSelector{}, {c}, ClipMerge::Replace, diag);
    REQUIRE(replaced.ok());
    CHECK(replaced.value().removed == std::vector<std::string>{"move"});
    // A clip with the wrong number of weights is refused.
    c.values.pop_back();
    CHECK_FALSE(animateGltf(file, out, MeshSelector{}, {c}, ClipMerge::Replace, diag).ok());
}

TEST_CASE("targets: remove, rename and reorder remap every clip column by name", "[edit]") {
    TempDir dir;
    const std::string file = writeRig(dir);
    TargetEdits e;
    e.remove = {"tb"};
    e.rename = {{"tc", "jawOpen"}};
    e.reorder = {"jawOpen", "ta"};
    Diagnostics diag;
    const std::string out = (dir.path / "out.glb").string();
    auto r = editTargets(file, out, MeshSelector{}, e, diag);
    REQUIRE(r.ok());
    CHECK(r.value().after == std::vector<std::string>{"jawOpen", "ta"});
    CHECK(r.value().clipsRemapped == 1);
    REQUIRE(writeFilesAtomically(r.value().files).ok());
    // move: key 1 was (ta 1, tb 0.5, tc 0.25) -> (jawOpen 0.25, ta 1).
    CHECK(samplerOutput(out, 0) == std::vector<float>{0, 0, 0.25f, 1.0f});
    auto names = targetNamesOf(out, MeshSelector{}, diag);
    REQUIRE(names.ok());
    CHECK(names.value() == std::vector<std::string>{"jawOpen", "ta"});

    SECTION("unknown names and incomplete orders are usage errors listing the targets") {
        TargetEdits bad;
        bad.remove = {"nose"};
        auto u = editTargets(file, out, MeshSelector{}, bad, diag);
        REQUIRE_FALSE(u.ok());
        CHECK(u.error().kind == ErrorKind::Usage);
        CHECK(u.error().advice.find("ta, tb, tc") != std::string::npos);
        TargetEdits partial;
        partial.reorder = {"ta"};
        CHECK_FALSE(editTargets(file, out, MeshSelector{}, partial, diag).ok());
    }
    SECTION("a shape OBJ with other faces is an input error naming it and the line") {
        const std::string shape = (dir.path / "shape.obj").string();
        std::ofstream(shape) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4\nf 1 3 4\n";
        TargetEdits add;
        add.add = {{"new", shape}};
        auto a = editTargets(file, out, MeshSelector{}, add, diag);
        REQUIRE_FALSE(a.ok());
        CHECK(a.error().kind == ErrorKind::Input);
        CHECK(a.error().file == shape);
        CHECK(a.error().line == 6);
    }
}

TEST_CASE("selecting a mesh: by name or index; an unknown one is a usage error", "[edit]") {
    TempDir dir;
    const std::string file = writeRig(dir);
    Diagnostics diag;
    CHECK(targetNamesOf(file, MeshSelector{"quad"}, diag).ok());
    CHECK(targetNamesOf(file, MeshSelector{"0"}, diag).ok());
    auto none = targetNamesOf(file, MeshSelector{"nose"}, diag);
    REQUIRE_FALSE(none.ok());
    CHECK(none.error().kind == ErrorKind::Usage);
    CHECK(none.error().advice.find("0 'quad' (3 targets)") != std::string::npos);
    auto rename = loadRenameMap(file, Limits{});  // a .glb is no JSON object
    CHECK_FALSE(rename.ok());
}

namespace {

// Rewrites a GLB's JSON (and BIN chunk) in place through `edit`.
template <class Edit>
void rewriteGlb(const std::string& file, Edit edit) {
    std::ifstream in(file, std::ios::binary);
    std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    uint32_t jsonLen = 0, binLen = 0;
    std::memcpy(&jsonLen, &b[12], 4);
    std::memcpy(&binLen, &b[20 + jsonLen], 4);
    nlohmann::json doc = nlohmann::json::parse(b.substr(20, jsonLen));
    std::string bin = b.substr(28 + jsonLen, binLen);
    edit(doc, bin);
    std::string text = doc.dump();
    text.resize((text.size() + 3) & ~size_t(3), ' ');
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const std::string out = "glTF" + u32(2) + u32(uint32_t(28 + text.size() + bin.size())) + u32(uint32_t(text.size())) +
                            "JSON" + text + u32(uint32_t(bin.size())) + std::string("BIN\0", 4) + bin;
    std::ofstream(file, std::ios::binary | std::ios::trunc) << out;
}

nlohmann::json glbJson(const EncodedFile& f) {
    uint32_t jsonLen = 0;
    std::memcpy(&jsonLen, &f.bytes[12], 4);
    return nlohmann::json::parse(std::string(f.bytes.begin() + 20, f.bytes.begin() + 20 + jsonLen));
}

}  // namespace

TEST_CASE("edits keep buffer 0's name, extras and extensions, and a mesh.extras that is not an object", "[edit]") {
    TempDir dir;
    const std::string file = writeRig(dir);
    rewriteGlb(file, [](nlohmann::json& doc, std::string&) {
        doc["buffers"][0]["name"] = "data";
        doc["buffers"][0]["extras"] = {{"owner", "studio"}};
        doc["buffers"][0]["extensions"] = {{"EXT_test", {{"x", 1}}}};
        doc["meshes"][0]["extras"] = "made by hand";
    });
    Diagnostics diag;
    TargetEdits e;
    e.rename = {{"target0", "jawOpen"}};  // a string extras has no targetNames: the targets are target<i>
    auto r = editTargets(file, (dir.path / "out.glb").string(), MeshSelector{}, e, diag);
    INFO((r.ok() ? std::string() : r.error().message));
    REQUIRE(r.ok());
    const auto doc = glbJson(r.value().files[0]);
    CHECK(doc["buffers"][0]["name"] == "data");
    CHECK(doc["buffers"][0]["extras"]["owner"] == "studio");
    CHECK(doc["buffers"][0]["extensions"]["EXT_test"]["x"] == 1);
    CHECK_FALSE(doc["buffers"][0].contains("uri"));
    CHECK(doc["meshes"][0]["extras"] == "made by hand");  // kept, not replaced by an object
    bool warned = false;
    for (const auto& w : diag.warnings) warned |= w.message.find("/meshes/0/extras is a string") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("extract refuses a weight sampler holding NaN or infinity, naming the accessor", "[edit]") {
    TempDir dir;
    const std::string file = writeRig(dir);
    int outputAccessor = -1;
    rewriteGlb(file, [&](nlohmann::json& doc, std::string& bin) {
        outputAccessor = doc["animations"][0]["samplers"][0]["output"].get<int>();
        const auto& acc = doc["accessors"][size_t(outputAccessor)];
        const auto& view = doc["bufferViews"][acc["bufferView"].get<size_t>()];
        const size_t at = view.value("byteOffset", size_t(0)) + acc.value("byteOffset", size_t(0));
        const float inf = INFINITY;
        std::memcpy(&bin[at], &inf, 4);
    });
    Diagnostics diag;
    auto r = extractGltf(file, (dir.path / "x").string(), ExtractOptions{}, diag);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().kind == ErrorKind::Input);
    CHECK_THAT(r.error().message, Catch::Contains("/accessors/" + std::to_string(outputAccessor)) &&
                                      Catch::Contains("not finite"));
}

TEST_CASE("sample takes a clip's length from its key times, not from the accessor's max", "[edit]") {
    TempDir dir;
    const std::string file = writeRig(dir);
    const std::vector<float> honest = samplerOutput(file, 0);  // 1 fps over 1 s: 2 rows of 3 weights
    REQUIRE(honest.size() == 6);
    for (const bool drop : {false, true}) {
        rewriteGlb(file, [&](nlohmann::json& doc, std::string&) {
            auto& input = doc["accessors"][doc["animations"][0]["samplers"][0]["input"].get<size_t>()];
            if (drop) input.erase("max");  // a missing max (the validator's error, a reader's business)
            else input["max"] = {0.0};     // a lying one cut the output to one frame
        });
        CHECK(samplerOutput(file, 0) == honest);
    }
}
