// glTF assembly, serialisation and the atomic file write.
#include "fixtures.hpp"
#include "gltf/gltf_model.hpp"

#include <filesystem>
#include <fstream>
#include "mesh/mesh.hpp"

using namespace morphkit;
using fixtures::parse;

namespace {

Asset asset(SparseMode sparse = SparseMode::Auto, float lift = 1.0f) {
    Diagnostics diag;
    auto neutral = parse(fixtures::seamStrip());
    Asset a;
    a.mesh = fixtures::mesh(neutral);
    const MorphBasis basis = makeMorphBasis(neutral, a.mesh);
    BuildOptions options;
    options.sparse = sparse;
    for (const char* name : {"up", "same"}) {
        auto t = computeTarget(name, neutral, parse(fixtures::seamStrip(std::string(name) == "up" ? lift : 0.0f)),
                               a.mesh, basis, options, diag);
        REQUIRE(t.ok());
        a.targets.push_back(t.value());
    }
    return a;
}

tinygltf::Model model(const Asset& a, SparseMode sparse = SparseMode::Auto) {
    BuildOptions options;
    options.sparse = sparse;
    auto m = assembleModel(a, options);
    REQUIRE(m.ok());
    return m.value();
}

}  // namespace

TEST_CASE("every primitive carries every target with the same attributes, names in extras") {
    const auto m = model(asset());
    REQUIRE(m.meshes.size() == 1);
    for (const auto& p : m.meshes[0].primitives) {
        REQUIRE(p.targets.size() == 2);
        for (const auto& t : p.targets) CHECK(t.size() == 2);  // POSITION and NORMAL
    }
    CHECK(m.meshes[0].weights == std::vector<double>{0.0, 0.0});
    const auto& names = m.meshes[0].extras.Get("targetNames");
    REQUIRE(names.ArrayLen() == 2);
    CHECK(names.Get(0).Get<std::string>() == "up");
}

TEST_CASE("an all-zero target is a dense accessor with a bufferView, never a bare one") {
    const auto m = model(asset(SparseMode::Always));
    const auto& same = m.accessors[size_t(m.meshes[0].primitives[0].targets[1].at("POSITION"))];
    CHECK(same.bufferView >= 0);
    CHECK_FALSE(same.sparse.isSparse);
}

TEST_CASE("targets that leave a primitive alone share one zero accessor per attribute") {
    Asset a = asset(SparseMode::Never);
    Target second = a.targets[1];  // "same": all zero
    second.name = "same2";
    a.targets.push_back(second);
    for (bool quantize : {false, true}) {
        BuildOptions options;
        options.sparse = SparseMode::Never;
        options.quantize = quantize;
        auto built = assembleModel(a, options);
        REQUIRE(built.ok());
        const auto& prim = built.value().meshes[0].primitives[0];
        REQUIRE(prim.targets.size() == 3);
        CHECK(prim.targets[1].at("POSITION") == prim.targets[2].at("POSITION"));
        CHECK(prim.targets[1].at("NORMAL") == prim.targets[2].at("NORMAL"));
        CHECK(prim.targets[1].at("POSITION") != prim.targets[1].at("NORMAL"));  // one per attribute
        CHECK(prim.targets[0].at("POSITION") != prim.targets[1].at("POSITION"));  // "up" moves
        const auto& zero = built.value().accessors[size_t(prim.targets[1].at("POSITION"))];
        CHECK(zero.bufferView >= 0);
        CHECK(zero.minValues == std::vector<double>{0, 0, 0});
        CHECK(zero.maxValues == std::vector<double>{0, 0, 0});
    }
}

TEST_CASE("sparse auto picks sparse only when smaller, bounds include the untouched zeros") {
    const auto m = model(asset(SparseMode::Auto));
    const auto& up = m.accessors[size_t(m.meshes[0].primitives[0].targets[0].at("POSITION"))];
    REQUIRE(up.sparse.isSparse);  // 1 of 8 vertices moves
    CHECK(up.bufferView == -1);
    CHECK(up.minValues[2] == 0.0);
    CHECK(up.maxValues[2] == Approx(1.0));
    int comps = 0;
    auto values = readAccessor(m, m.meshes[0].primitives[0].targets[0].at("POSITION"), comps);
    REQUIRE(values.ok());
    const auto dense = model(asset(SparseMode::Never));
    auto denseValues = readAccessor(dense, dense.meshes[0].primitives[0].targets[0].at("POSITION"), comps);
    REQUIRE(denseValues.ok());
    CHECK(values.value() == denseValues.value());
}

TEST_CASE("serialisation is deterministic: same asset, same bytes") {
    const Asset a = asset();
    auto one = encodeAsset(a, BuildOptions{}, "x.glb");
    auto two = encodeAsset(a, BuildOptions{}, "x.glb");
    REQUIRE(one.ok());
    REQUIRE(two.ok());
    CHECK(one.value()[0].bytes == two.value()[0].bytes);
    CHECK(std::string(one.value()[0].bytes.begin(), one.value()[0].bytes.begin() + 4) == "glTF");
}

TEST_CASE(".gltf output is JSON plus a .bin beside it, holding the same buffer") {
    auto files = encodeAsset(asset(), BuildOptions{}, "dir/x.gltf");
    REQUIRE(files.ok());
    REQUIRE(files.value().size() == 2);
    CHECK(files.value()[0].path == "dir/x.bin");
    const std::string json(files.value()[1].bytes.begin(), files.value()[1].bytes.end());
    CHECK_THAT(json, Catch::Contains("\"uri\": \"x.bin\""));
}

TEST_CASE("the atomic write replaces the output and leaves no temporary files") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / "morphkit-writer-test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string out = (dir / "a.glb").string();
    { std::ofstream(out) << "old"; }
    REQUIRE(writeFilesAtomically({{out, {1, 2, 3}}}).ok());
    CHECK(fs::file_size(out) == 3);
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
    auto bad = writeFilesAtomically({{(dir / "missing" / "b.glb").string(), {1}}});
    CHECK_FALSE(bad.ok());
    CHECK(bad.error().kind == ErrorKind::Output);
    fs::remove_all(dir);
}
