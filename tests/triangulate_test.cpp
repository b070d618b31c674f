// Triangulation of large polygons: near-linear, n - 2 triangles, winding kept, the outline covered.
#include "fixtures.hpp"

#include <glm/geometric.hpp>

#include <cmath>
#include <random>
#include "obj/obj.hpp"

using namespace morphkit;

namespace {

// A star-shaped (simple, often concave) polygon of n corners around the origin in the z = 0 plane,
// counter-clockwise; radii drawn from [0.3, 1].
std::vector<glm::vec3> star(size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> radius(0.3f, 1.0f);
    std::vector<glm::vec3> poly;
    for (size_t i = 0; i < n; ++i) {
        const double a = 2 * 3.14159265358979 * double(i) / double(n);
        const float r = radius(rng);
        poly.emplace_back(r * float(std::cos(a)), r * float(std::sin(a)), 0.0f);
    }
    return poly;
}

double signedArea(const std::vector<glm::vec3>& poly) {
    double a = 0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const glm::vec3& p = poly[i];
        const glm::vec3& q = poly[(i + 1) % poly.size()];
        a += double(p.x) * double(q.y) - double(q.x) * double(p.y);
    }
    return a / 2;
}

// Every triangle counter-clockwise (as the polygon), their areas summing to the polygon's.
void checkCovers(const std::vector<glm::vec3>& poly, const std::vector<std::array<uint32_t, 3>>& tris) {
    REQUIRE(tris.size() == poly.size() - 2);
    double area = 0;
    size_t flipped = 0;
    for (const auto& t : tris) {
        const glm::dvec3 a(poly[t[0]]), b(poly[t[1]]), c(poly[t[2]]);
        const double z = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        flipped += z < 0;
        area += z / 2;
    }
    CHECK(flipped == 0);
    CHECK(area == Approx(signedArea(poly)).epsilon(1e-6));
}

}  // namespace

TEST_CASE("both clippers cover concave polygons of any size with n - 2 counter-clockwise triangles", "[triangulate]") {
    for (size_t n : {5u, 6u, 17u, 64u, 200u, 256u}) {
        for (unsigned seed = 1; seed <= 5; ++seed) {
            INFO("n " << n << " seed " << seed);
            const auto poly = star(n, seed);
            checkCovers(poly, triangulatePolygon(poly));  // n <= kLargePolygon: the exhaustive one
            checkCovers(poly, triangulateLarge(poly));
        }
    }
}

TEST_CASE("polygons above the threshold triangulate fully, concave or convex", "[triangulate]") {
    for (size_t n : {kLargePolygon + 1, size_t(1000), size_t(5000)}) {
        INFO("n " << n);
        const auto poly = star(n, unsigned(n));
        checkCovers(poly, triangulatePolygon(poly));
    }
}

TEST_CASE("a 100,000-corner face gives 99,998 triangles, winding kept", "[triangulate]") {
    const size_t n = 100000;
    std::vector<glm::vec3> circle;
    for (size_t i = 0; i < n; ++i) {
        const double a = 2 * 3.14159265358979 * double(i) / double(n);
        circle.emplace_back(float(std::cos(a)), 0.0f, float(-std::sin(a)));  // in the x-z plane
    }
    const auto tris = triangulatePolygon(circle);
    REQUIRE(tris.size() == n - 2);
    // Winding: the triangles' summed normal points where the polygon's (Newell) normal does (+y).
    glm::dvec3 sum(0.0);
    for (const auto& t : tris) {
        const glm::dvec3 a(circle[t[0]]), b(circle[t[1]]), c(circle[t[2]]);
        sum += glm::cross(b - a, c - a);
    }
    CHECK(sum.y > 0);
    CHECK(sum.y / 2 == Approx(3.14159265358979).epsilon(1e-3));
}
