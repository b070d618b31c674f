// Correspondence checks, position and normal deltas.
#include "fixtures.hpp"

#include <glm/geometric.hpp>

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
    const auto& d = t.value().positionDeltas[0];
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
    CHECK(t.value().positionDeltas[0][0].z == 0.0f);
    CHECK(t.value().positionDeltas[0][2].z == Approx(0.5f));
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
    for (size_t v = 0; v < m.primitives[0].normals.size(); ++v) {
        const glm::vec3 after = m.primitives[0].normals[v] + t.value().normalDeltas[0][v];
        CHECK(glm::length(after) == Approx(1.0f).margin(1e-5));
        moved = moved || glm::length(t.value().normalDeltas[0][v]) > 0.1f;
    }
    CHECK(moved);  // the lifted corner tilts the second quad's normals
}

TEST_CASE("file normals are used when both files have them, --normals none drops them") {
    const std::string n = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nf 1//1 2//1 3//1\n";
    const std::string t = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 1 0\nf 1//1 2//1 3//1\n";
    auto r = target(parse(n), parse(t));
    REQUIRE(r.ok());
    CHECK(r.value().normalDeltas[0][0].y == Approx(1.0f));
    CHECK(r.value().normalDeltas[0][0].z == Approx(-1.0f));  // file normal (0,0,2) was made unit
    BuildOptions none;
    none.normals = NormalsMode::None;
    auto r2 = target(parse(n), parse(t), none);
    REQUIRE(r2.ok());
    CHECK(r2.value().normalDeltas.empty());
}
