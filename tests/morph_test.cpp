// Correspondence checks, position and normal deltas.
#include "fixtures.hpp"

#include <glm/geometric.hpp>
#include "mesh/mesh.hpp"

using namespace morphkit;
using fixtures::parse;

namespace {

Result<Target> target(const ObjFile& neutral, const ObjFile& moved, BuildOptions options = {}) {
    Diagnostics diag;
    const Mesh m = fixtures::mesh(neutral, options);
    return computeTarget("t", neutral, moved, m, makeMorphBasis(neutral, m), options, diag);
}

}  // namespace

TEST_CASE("a target with fewer vertices is refused with both counts") {
    auto neutral = parse(fixtures::quad(), "", "neutral.obj");
    auto fewer = parse("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n", "", "smile.obj");
    auto r = checkCorrespondence(neutral, fewer);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().file == "smile.obj");
    CHECK_THAT(r.error().message, Catch::Contains("3 vertices") && Catch::Contains("has 4"));
}

TEST_CASE("a different face names the target line and the first differing corner") {
    auto neutral = parse(fixtures::seamStrip(), "", "neutral.obj");
    std::string text = fixtures::seamStrip();
    text.replace(text.find("f 2/5 3/6 6/8 5/7"), 17, "f 2/5 3/6 5/8 6/7");
    auto other = parse(text, "", "smile.obj");
    auto r = checkCorrespondence(neutral, other);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().line == 16);
    CHECK_THAT(r.error().message, Catch::Contains("face 2") && Catch::Contains("corner 3"));
    CHECK(r.error().file == "smile.obj");
    CHECK_THAT(r.error().message, Catch::Contains("uses vertex 5, the neutral's uses vertex 6") &&
                                      Catch::Contains("neutral.obj:16"));
}

TEST_CASE("a face with a different corner count is named, and faces before it are not") {
    auto neutral = parse(fixtures::seamStrip(), "", "neutral.obj");
    std::string text = fixtures::seamStrip();
    text.replace(text.find("f 2/5 3/6 6/8 5/7"), 17, "f 2/5 3/6 6/8");
    auto other = parse(text, "", "smile.obj");
    auto r = checkCorrespondence(neutral, other);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().file == "smile.obj");
    CHECK(r.error().line == 16);
    CHECK_THAT(r.error().message, Catch::Contains("face 2 differs") && Catch::Contains("it has 3 corners, the neutral's has 4"));
    CHECK(checkCorrespondence(neutral, neutral).ok());
}

TEST_CASE("a delta that is not finite after --scale is a usage error naming the file and vertex") {
    BuildOptions options;
    options.scale = 1e20f;  // the neutral (|x| <= 1) stays within the coordinate limit; the target delta 1e40 does not fit a float
    auto neutral = parse(fixtures::quad());
    auto far = parse("v 0 0 0\nv 1 0 0\nv 1 1 1e20\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n", "",
                     "far.obj");
    auto t = target(neutral, far, options);
    REQUIRE_FALSE(t.ok());
    CHECK(t.error().kind == ErrorKind::Usage);
    CHECK(t.error().file == "far.obj");
    CHECK_THAT(t.error().message, Catch::Contains("vertex 3") && Catch::Contains("not a finite number"));
}

TEST_CASE("compact deltas: zero, sparse or dense, and back to the same dense values") {
    std::vector<glm::vec3> d(10, glm::vec3(0.0f));
    CHECK(compactDeltas(d).allZero());
    d[3] = {-0.0f, 0.0f, -0.0f};  // -0 counts as zero
    CHECK(compactDeltas(d).allZero());
    d[7] = {0.5f, 0, 0};
    const DeltaArray sparse = compactDeltas(d);
    CHECK_FALSE(sparse.dense);
    CHECK(sparse.indices == std::vector<uint32_t>{7});
    CHECK(expandDeltas(sparse)[7] == d[7]);
    for (auto& v : d) v = {1, 2, 3};
    const DeltaArray dense = compactDeltas(d);
    CHECK(dense.dense);
    CHECK(dense.indices.empty());
    CHECK(expandDeltas(dense) == d);
}

TEST_CASE("a target with an extra face is refused at that face's line") {
    auto neutral = parse(fixtures::quad(), "", "neutral.obj");
    auto more = parse(fixtures::quad() + "f 1 2 3\n", "", "more.obj");
    auto r = checkCorrespondence(neutral, more);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().line == 10);
}

TEST_CASE("position deltas are target minus neutral, scaled, per glTF vertex") {
    BuildOptions options;
    options.scale = 0.01f;
    auto neutral = parse(fixtures::seamStrip());
    auto moved = parse(fixtures::seamStrip(50.0f));
    auto t = target(neutral, moved, options);
    REQUIRE(t.ok());
    const Mesh m = fixtures::mesh(neutral, options);
    const auto d = expandDeltas(t.value().positionDeltas[0]);
    for (size_t v = 0; v < d.size(); ++v) {
        const float expected = m.primitives[0].objPosition[v] == 5 ? 0.5f : 0.0f;
        CHECK(d[v].z == Approx(expected));
        CHECK(d[v].x == 0.0f);
    }
}

TEST_CASE("delta epsilon zeroes components below it and keeps the rest") {
    BuildOptions options;
    options.deltaEpsilon = 0.1f;
    auto t = target(parse(fixtures::quad()), parse("v 0 0 0.05\nv 1 0 0\nv 1 1 0.5\nv 0 1 0\n"
                                                   "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n"),
                    options);
    REQUIRE(t.ok());
    CHECK(expandDeltas(t.value().positionDeltas[0])[0].z == 0.0f);
    CHECK(expandDeltas(t.value().positionDeltas[0])[2].z == Approx(0.5f));
}

TEST_CASE("smooth normals are area weighted, unit length, and shared across a UV seam") {
    auto m = fixtures::mesh(parse(fixtures::seamStrip()));
    REQUIRE(m.normalSource == NormalSource::Smooth);
    for (const auto& n : m.primitives[0].normals) {
        CHECK(glm::length(n) == Approx(1.0f));
        CHECK(n.z == Approx(1.0f));
    }
}

TEST_CASE("normal deltas follow the expression when the mesh has no normals") {
    auto neutral = parse(fixtures::seamStrip());
    auto t = target(neutral, parse(fixtures::seamStrip(1.0f)));
    REQUIRE(t.ok());
    REQUIRE(t.value().normalDeltas.size() == 1);
    const Mesh m = fixtures::mesh(neutral);
    bool moved = false;
    const auto nd = expandDeltas(t.value().normalDeltas[0]);
    for (size_t v = 0; v < m.primitives[0].normals.size(); ++v) {
        const glm::vec3 after = m.primitives[0].normals[v] + nd[v];
        CHECK(glm::length(after) == Approx(1.0f).margin(1e-5));
        moved = moved || glm::length(nd[v]) > 0.1f;
    }
    CHECK(moved);  // the lifted corner tilts the second quad's normals
}

TEST_CASE("file normals are used when both files have them, --normals none drops them") {
    const std::string n = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nf 1//1 2//1 3//1\n";
    const std::string t = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 1 0\nf 1//1 2//1 3//1\n";
    auto r = target(parse(n), parse(t));
    REQUIRE(r.ok());
    CHECK(expandDeltas(r.value().normalDeltas[0])[0].y == Approx(1.0f));
    CHECK(expandDeltas(r.value().normalDeltas[0])[0].z == Approx(-1.0f));  // file normal (0,0,2) was made unit
    BuildOptions none;
    none.normals = NormalsMode::None;
    auto r2 = target(parse(n), parse(t), none);
    REQUIRE(r2.ok());
    CHECK(r2.value().normalDeltas.empty());
}
