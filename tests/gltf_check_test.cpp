// The bounds-checked glTF reading layer (gltf_check.cpp, gltf_read.cpp): each hostile file from the
// issue 10 campaign, built here as a tiny glTF, is an Input error naming the JSON pointer; valid
// variants of the same files still read. Every case also runs readAccessor over all accessors, as
// the fuzzer does.
#include "fixtures.hpp"
#include "gltf/gltf_model.hpp"
#include "compress/compress.hpp"

#include <catch2/catch.hpp>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace morphkit;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

using fixtures::base64;

template <class T>
void put(std::vector<uint8_t>& b, T v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof v);
}

// One triangle (3 float VEC3 positions, bytes 0..35), a sparse morph target without a bufferView
// (count 3, one index at byte 36 as UNSIGNED_BYTE padded to 40, one VEC3 value at 40..51), and a
// weights animation (input: 2 floats at 52, output: 2 floats at 60).
json triangle() {
    std::vector<uint8_t> b;
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(b, f);
    b.insert(b.end(), {2, 0, 0, 0});
    for (float f : {0.f, 0.f, 1.f}) put(b, f);
    for (float f : {0.f, 1.f, 0.f, 1.f}) put(b, f);
    json doc = {
        {"asset", {{"version", "2.0"}}},
        {"buffers", {{{"byteLength", b.size()}, {"uri", "data:application/octet-stream;base64," + base64(b)}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
          {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 1}},
          {{"buffer", 0}, {"byteOffset", 40}, {"byteLength", 12}},
          {{"buffer", 0}, {"byteOffset", 52}, {"byteLength", 16}}}},
        {"accessors",
         {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
           {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
          {{"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
           {"sparse", {{"count", 1}, {"indices", {{"bufferView", 1}, {"componentType", 5121}}},
                       {"values", {{"bufferView", 2}}}}}},
          {{"bufferView", 3}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}, {"min", {0}}, {"max", {1}}},
          {{"bufferView", 3}, {"byteOffset", 8}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}}}},
        {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"targets", {{{"POSITION", 1}}}}}}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"animations",
         {{{"samplers", {{{"input", 2}, {"output", 3}}}},
           {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}}}};
    return doc;
}

std::vector<uint8_t> bytesOf(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

// parseModel, then readAccessor on every accessor (what a caller may do with any model).
Result<Unit> readAll(const std::vector<uint8_t>& bytes, const std::string& path = "hostile.gltf",
                     const Limits& limits = Limits{}) {
    Diagnostics diag;
    auto model = parseModel(bytes, path, diag, limits);
    if (!model) return model.error();
    for (size_t a = 0; a < model.value().accessors.size(); ++a) {
        int components = 0;
        auto values = readAccessor(model.value(), int(a), components);
        if (!values) return values.error();
    }
    return Unit{};
}

Result<Unit> readAll(const json& doc) { return readAll(bytesOf(doc.dump())); }

// The file is refused as an Input error whose message starts with `pointer` and contains `what`.
void requireRefused(const Result<Unit>& r, const std::string& pointer, const std::string& what = "") {
    REQUIRE_FALSE(r);
    INFO(r.error().message);
    CHECK(r.error().kind == ErrorKind::Input);
    CHECK(r.error().message.rfind(pointer + ":", 0) == 0);
    if (!what.empty()) CHECK(r.error().message.find(what) != std::string::npos);
}

// A meshopt view in place of view 0: 3 elements of 12 bytes, compressed for real.
json withMeshopt(json doc) {
    std::vector<uint8_t> plain;
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(plain, f);
    std::vector<uint8_t> packed(meshopt_encodeVertexBufferBound(3, 12));
    packed.resize(meshopt_encodeVertexBuffer(packed.data(), packed.size(), plain.data(), 3, 12));
    doc["buffers"].push_back({{"byteLength", packed.size()},
                              {"uri", "data:application/octet-stream;base64," + base64(packed)}});
    doc["buffers"].push_back({{"byteLength", 36}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    doc["bufferViews"][0] = {{"buffer", 2}, {"byteLength", 36}, {"byteStride", 12},
                             {"extensions", {{"EXT_meshopt_compression",
                                              {{"buffer", 1}, {"byteLength", packed.size()}, {"byteStride", 12},
                                               {"count", 3}, {"mode", "ATTRIBUTES"}}}}}};
    doc["extensionsUsed"] = {"EXT_meshopt_compression"};
    doc["extensionsRequired"] = {"EXT_meshopt_compression"};
    return doc;
}

// POSITION (and indices 0 1 2) of the triangle as a real Draco bitstream in a second buffer.
json withDraco(json doc) {
    Primitive p;
    p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    p.indices = {0, 1, 2};
    auto draco = dracoEncodePrimitive(p);
    REQUIRE(draco);
    const auto& bits = draco.value().bytes;
    doc["buffers"].push_back({{"byteLength", bits.size()}, {"uri", "data:application/octet-stream;base64," + base64(bits)}});
    doc["bufferViews"].push_back({{"buffer", 1}, {"byteLength", bits.size()}});
    doc["accessors"][0].erase("bufferView");
    doc["accessors"].push_back({{"componentType", 5125}, {"count", 3}, {"type", "SCALAR"}});
    auto& prim = doc["meshes"][0]["primitives"][0];
    prim["indices"] = 4;
    prim["extensions"]["KHR_draco_mesh_compression"] = {
        {"bufferView", 4}, {"attributes", {{"POSITION", draco.value().attributes.at("POSITION")}}}};
    doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    return doc;
}

struct TempDir {
    fs::path dir = fs::temp_directory_path() / ("morphkit-gltfcheck-" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(dir / "sub"); }
    ~TempDir() { fs::remove_all(dir); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(dir / name, std::ios::binary) << text;
        return (dir / name).string();
    }
};

}  // namespace

TEST_CASE("valid files read: plain, sparse without bufferView, meshopt, Draco", "[gltfcheck]") {
    CHECK(readAll(triangle()));
    CHECK(readAll(withMeshopt(triangle())));
    CHECK(readAll(withDraco(triangle())));
    Diagnostics diag;
    auto model = parseModel(bytesOf(withDraco(triangle()).dump()), "x.gltf", diag);
    REQUIRE(model);
    int components = 0;
    auto pos = readAccessor(model.value(), 0, components);
    REQUIRE(pos);
    CHECK(pos.value().size() == 9);
    CHECK(pos.value()[3] == Approx(1.0).margin(1e-3));
    auto target = readAccessor(model.value(), 1, components);
    REQUIRE(target);
    CHECK(target.value()[8] == 1.0f);  // the sparse value lands on element 2
}

TEST_CASE("accessor counts that wrap or exceed the bytes present", "[gltfcheck]") {
    for (uint64_t count : {uint64_t(1) << 32, uint64_t(1) << 40, (uint64_t(1) << 53) - 1}) {
        json doc = triangle();
        doc["accessors"][0]["count"] = count;
        requireRefused(readAll(doc), "/accessors/0", "reach past");
        doc = triangle();  // no bufferView: nothing backs the elements, the count must still fit
        doc["accessors"][1]["count"] = count;
        requireRefused(readAll(doc), "/accessors/1/count", "without a bufferView");
    }
    json doc = triangle();
    doc["accessors"][0]["count"] = uint64_t(1) << 62;  // beyond JSON's exact integers
    requireRefused(readAll(doc), "/accessors/0/count", "out of range");
    doc["accessors"][0]["count"] = -1;
    requireRefused(readAll(doc), "/accessors/0/count", "not a non-negative integer");
    doc["accessors"][0]["count"] = 0;
    requireRefused(readAll(doc), "/accessors/0/count");
}

TEST_CASE("sparse parts: wrapping counts, indices out of range, bad types", "[gltfcheck]") {
    json doc = triangle();
    doc["accessors"][1]["sparse"]["count"] = (uint64_t(1) << 32) + 1;  // tinygltf keeps it as int: 1
    requireRefused(readAll(doc), "/accessors/1/sparse/count", "out of range");
    doc = triangle();
    doc["accessors"][1]["sparse"]["count"] = 4;  // more than the accessor's 3
    requireRefused(readAll(doc), "/accessors/1/sparse/count");
    doc = triangle();
    doc["accessors"][1]["sparse"]["count"] = 2;  // index view has 1 byte
    requireRefused(readAll(doc), "/accessors/1/sparse/indices", "reach past");
    doc = triangle();
    doc["accessors"][1]["count"] = 2;  // the stored index 2 is now out of range
    requireRefused(readAll(doc), "/accessors/1/sparse/indices", "not below the count");
    doc = triangle();
    doc["accessors"][1]["sparse"]["indices"]["componentType"] = 5126;
    requireRefused(readAll(doc), "/accessors/1/sparse/indices/componentType");
    doc = triangle();
    doc["accessors"][1]["sparse"]["values"].erase("bufferView");
    requireRefused(readAll(doc), "/accessors/1/sparse/values", "bufferView");
    doc = triangle();
    doc["accessors"][1]["sparse"]["indices"]["byteOffset"] = uint64_t(0xffffffffffffffffull);
    requireRefused(readAll(doc), "/accessors/1/sparse/indices/byteOffset");
}

TEST_CASE("accessor and bufferView members: types, strides, ranges", "[gltfcheck]") {
    json doc = triangle();
    doc["accessors"][0]["componentType"] = 5130;  // DOUBLE is not glTF 2.0
    requireRefused(readAll(doc), "/accessors/0/componentType");
    doc = triangle();
    doc["accessors"][0]["normalized"] = true;  // on FLOAT
    requireRefused(readAll(doc), "/accessors/0/normalized");
    doc = triangle();
    doc["accessors"][0]["type"] = "VEC7";
    requireRefused(readAll(doc), "/accessors/0/type");
    doc = triangle();
    doc["accessors"][0]["byteOffset"] = uint64_t(0xfffffffffffffff0ull);
    requireRefused(readAll(doc), "/accessors/0/byteOffset");
    doc = triangle();
    doc["accessors"][0]["byteOffset"] = 4;  // 4 + 36 > 36
    requireRefused(readAll(doc), "/accessors/0", "reach past");
    for (int stride : {0, 3, 256}) {
        doc = triangle();
        doc["bufferViews"][0]["byteStride"] = stride;
        requireRefused(readAll(doc), "/bufferViews/0/byteStride");
    }
    doc = triangle();
    doc["bufferViews"][0]["byteStride"] = 8;  // smaller than a 12-byte VEC3
    requireRefused(readAll(doc), "/bufferViews/0/byteStride", "smaller than");
    doc = triangle();
    doc["bufferViews"][0]["byteLength"] = 1000;
    requireRefused(readAll(doc), "/bufferViews/0", "reach past");
    doc = triangle();
    doc["bufferViews"][0]["buffer"] = 7;
    requireRefused(readAll(doc), "/bufferViews/0/buffer");
    doc = triangle();
    doc["accessors"][0]["min"] = {0, "x", 0};
    requireRefused(readAll(doc), "/accessors/0/min/1");
    doc = triangle();
    doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 99;
    requireRefused(readAll(doc), "/meshes/0/primitives/0/attributes/POSITION");
    doc = triangle();
    doc["animations"][0]["samplers"][0]["output"] = "3";
    requireRefused(readAll(doc), "/animations/0/samplers/0/output");
    doc = triangle();
    doc["accessors"] = json::object();
    requireRefused(readAll(doc), "/accessors", "not an array");
}

TEST_CASE("meshopt views: strides, modes, filters and offsets checked before decoding", "[gltfcheck]") {
    const std::string ext = "/bufferViews/0/extensions/EXT_meshopt_compression";
    auto with = [](const char* key, json value) {
        json doc = withMeshopt(triangle());
        doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"][key] = value;
        return readAll(doc);
    };
    requireRefused(with("byteStride", 0), ext + "/byteStride");  // meshoptimizer 0.18 aborts on these
    requireRefused(with("byteStride", 3), ext + "/byteStride");
    requireRefused(with("byteStride", 260), ext + "/byteStride");
    requireRefused(with("byteOffset", uint64_t(0xfffffffffffffff0ull)), ext + "/byteOffset");
    requireRefused(with("byteOffset", 8), ext, "reach past");
    requireRefused(with("byteLength", 100000), ext, "reach past");
    requireRefused(with("count", 4), ext, "differs from the bufferView's byteLength");
    requireRefused(with("mode", "STRIPS"), ext + "/mode");
    requireRefused(with("filter", "QUATERNION"), ext + "/byteStride", "QUATERNION");
    requireRefused(with("buffer", 2), ext + "/buffer", "fallback");
    // Wrong JSON types: nlohmann type errors (exit 1) before; input errors now.
    requireRefused(with("byteStride", "12"), ext + "/byteStride", "not a non-negative integer");
    requireRefused(with("count", json::array({3})), ext + "/count");
    requireRefused(with("mode", 3), ext + "/mode", "not a string");
    json doc = withMeshopt(triangle());
    doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = "yes";
    requireRefused(readAll(doc), "/bufferViews/0/extensions/EXT_meshopt_compression", "not an object");
    doc = withMeshopt(triangle());
    doc["bufferViews"][0]["extensions"] = 5;
    requireRefused(readAll(doc), "/bufferViews/0/extensions", "not an object");
    doc = withMeshopt(triangle());
    doc["buffers"][2]["extensions"]["EXT_meshopt_compression"]["fallback"] = "yes";
    requireRefused(readAll(doc), "/buffers/2/extensions/EXT_meshopt_compression/fallback");
    doc = withMeshopt(triangle());  // garbage compressed bytes: the decoder's error, not a crash
    doc["buffers"][1]["uri"] = "data:application/octet-stream;base64," + base64(std::vector<uint8_t>(
                                                                             doc["buffers"][1]["byteLength"].get<size_t>(), 0xa0));
    requireRefused(readAll(doc), ext, "does not decode");
}

TEST_CASE("Draco primitives: views, attribute ids and counts checked", "[gltfcheck]") {
    const std::string ext = "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression";
    auto with = [](const char* key, json value) {
        json doc = withDraco(triangle());
        doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"][key] = value;
        return readAll(doc);
    };
    requireRefused(with("bufferView", 99), ext + "/bufferView");  // SIGSEGV in release before
    requireRefused(with("bufferView", "4"), ext + "/bufferView", "not an index");
    requireRefused(with("attributes", {{"POSITION", 77}}), ext, "no attribute with id 77");
    requireRefused(with("attributes", {{"NORMAL", 0}}), ext + "/attributes/NORMAL", "no attribute NORMAL");
    requireRefused(with("attributes", json::array()), ext + "/attributes", "not an object");
    requireRefused(with("attributes", {{"POSITION", "0"}}), ext + "/attributes/POSITION");
    json doc = withDraco(triangle());
    doc["accessors"][0]["count"] = 4;
    requireRefused(readAll(doc), ext, "decodes to 3 points");
    doc = withDraco(triangle());
    doc["accessors"][0]["type"] = "VEC2";
    doc["accessors"][0].erase("min");
    doc["accessors"][0].erase("max");
    requireRefused(readAll(doc), ext, "components");
    doc = withDraco(triangle());
    doc["bufferViews"][4]["buffer"] = 0;  // the triangle's own bytes are no Draco bitstream
    doc["bufferViews"][4]["byteLength"] = 36;
    requireRefused(readAll(doc), ext, "does not decode");
}

TEST_CASE("containers, JSON depth, buffer lengths", "[gltfcheck]") {
    requireRefused(readAll(bytesOf("[1,2]")), "/", "not an object");
    json old = triangle();
    old["asset"]["version"] = "1.0";
    requireRefused(readAll(old), "/asset/version", "only glTF 2.0");
    old["asset"] = "2.0";
    requireRefused(readAll(old), "/asset", "not an object");
    auto deep = readAll(bytesOf(std::string(100000, '[') + std::string(100000, ']')));
    REQUIRE_FALSE(deep);
    CHECK(deep.error().message.find("nested deeper") != std::string::npos);
    json doc = triangle();
    doc["buffers"][0]["byteLength"] = 1000;  // more than the data: URI holds
    requireRefused(readAll(doc), "/buffers/0", "holds 68 bytes");
    doc = triangle();
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@";
    requireRefused(readAll(doc), "/buffers/0/uri", "base64");
    doc["buffers"][0]["uri"] = "data:,abc";  // too short to hold ";base64" before the comma
    requireRefused(readAll(doc), "/buffers/0/uri", "base64");
    doc = triangle();
    doc["buffers"][0].erase("uri");
    requireRefused(readAll(doc), "/buffers/0", "no uri");
    // A GLB whose chunk length reaches past the end.
    std::vector<uint8_t> glb;
    for (uint32_t v : {0x46546C67u, 2u, 40u, 0xfffffff0u, 0x4E4F534Au}) put(glb, v);
    glb.resize(40, ' ');
    auto r = readAll(glb, "x.glb");
    REQUIRE_FALSE(r);
    CHECK(r.error().kind == ErrorKind::Input);
    CHECK(r.error().message.find("claims") != std::string::npos);
}

TEST_CASE("buffer and image URIs: folder policy, percent-decoding, regular files", "[gltfcheck]") {
    TempDir t;
    std::vector<uint8_t> b;
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(b, f);
    t.write("sub/tri angle.bin", std::string(b.begin(), b.end()));
    json doc = {{"asset", {{"version", "2.0"}}},
                {"buffers", {{{"byteLength", 36}, {"uri", "tri%20angle.bin"}}}},
                {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
                {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}}};
    const std::string path = t.write("sub/a.gltf", doc.dump());
    Diagnostics diag;
    CHECK(loadModel(path, diag));
    doc["buffers"][0]["uri"] = "../../../../../../../../etc/passwd";
    auto outside = loadModel(t.write("sub/b.gltf", doc.dump()), diag);
    REQUIRE_FALSE(outside);
    CHECK(outside.error().kind == ErrorKind::Input);
    CHECK(outside.error().message.rfind("/buffers/0/uri: ", 0) == 0);
    CHECK(outside.error().message.find("outside") != std::string::npos);
    Limits open;
    open.allowOutsidePaths = true;  // then it is read, and the length check applies
    auto allowed = loadModel(t.write("sub/b.gltf", doc.dump()), diag, open);
    if (!allowed) CHECK(allowed.error().message.find("outside") == std::string::npos);
    fs::create_symlink("/etc/hostname", t.dir / "sub" / "link.bin");  // a link inside pointing out
    doc["buffers"][0]["uri"] = "link.bin";
    auto link = loadModel(t.write("sub/c.gltf", doc.dump()), diag);
    REQUIRE_FALSE(link);
    CHECK(link.error().message.find("outside") != std::string::npos);
    doc["buffers"][0]["uri"] = ".";  // a folder
    auto folder = loadModel(t.write("sub/d.gltf", doc.dump()), diag);
    REQUIRE_FALSE(folder);
    CHECK(folder.error().message.find("not a regular file") != std::string::npos);
    doc["buffers"][0]["uri"] = "http://example.com/x.bin";
    auto remote = loadModel(t.write("sub/e.gltf", doc.dump()), diag);
    REQUIRE_FALSE(remote);
    CHECK(remote.error().message.find("only data: URIs") != std::string::npos);
    doc["buffers"][0]["uri"] = "tri%20angle.bin";
    doc["images"] = {{{"uri", "../../../../../../../../etc/passwd"}}};
    auto image = loadModel(t.write("sub/f.gltf", doc.dump()), diag);
    REQUIRE_FALSE(image);
    CHECK(image.error().message.rfind("/images/0/uri: ", 0) == 0);
    // The file itself must be a regular file.
    auto dir = loadModel(t.dir.string(), diag);
    REQUIRE_FALSE(dir);
    CHECK(dir.error().kind == ErrorKind::Input);
    Diagnostics d2;
    auto inspectDir = inspectFile(t.dir.string(), d2);
    REQUIRE_FALSE(inspectDir);
    CHECK(inspectDir.error().kind == ErrorKind::Input);
}
