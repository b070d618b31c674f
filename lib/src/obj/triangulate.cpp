// Polygon triangulation, done once on the neutral so every target shares its triangles.
// Ear clipping in the polygon's best-fit plane (Newell normal); handles concave polygons.
#include "morphkit/morphkit.hpp"

#include <glm/geometric.hpp>

#include <array>
#include <cmath>

namespace morphkit {
namespace {

using P2 = std::array<double, 2>;

double cross2(const P2& a, const P2& b, const P2& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

bool inTriangle(const P2& p, const P2& a, const P2& b, const P2& c) {
    return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

// The polygon projected onto the plane most facing its Newell normal, turned counter-clockwise.
std::vector<P2> project(const std::vector<glm::vec3>& poly) {
    glm::dvec3 n(0.0);
    for (size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec3 a(poly[i]), b(poly[(i + 1) % poly.size()]);
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    const glm::dvec3 an = glm::abs(n);
    const int drop = (an.x >= an.y && an.x >= an.z) ? 0 : (an.y >= an.z ? 1 : 2);
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    const bool flip = n[drop] < 0;
    std::vector<P2> out(poly.size());
    for (size_t i = 0; i < poly.size(); ++i)
        out[i] = {double(poly[i][u]), flip ? -double(poly[i][v]) : double(poly[i][v])};
    return out;
}

bool isEar(const std::vector<P2>& p, const std::vector<uint32_t>& ring, size_t i) {
    const size_t n = ring.size();
    const P2& a = p[ring[(i + n - 1) % n]];
    const P2& b = p[ring[i]];
    const P2& c = p[ring[(i + 1) % n]];
    if (cross2(a, b, c) <= 0) return false;  // reflex or degenerate corner
    for (size_t k = 0; k < n; ++k) {
        if (k == i || k == (i + 1) % n || k == (i + n - 1) % n) continue;
        const P2& q = p[ring[k]];
        if (q == a || q == b || q == c) continue;  // coincident corners (welded seams) are no obstacle
        if (inTriangle(q, a, b, c)) return false;
    }
    return true;
}

double dist2(const glm::vec3& a, const glm::vec3& b) {
    const glm::vec3 d = a - b;
    return double(glm::dot(d, d));
}

}  // namespace

std::vector<std::array<uint32_t, 3>> triangulatePolygon(const std::vector<glm::vec3>& poly) {
    const uint32_t n = uint32_t(poly.size());
    std::vector<std::array<uint32_t, 3>> tris;
    if (n < 3) return tris;
    if (n == 3) return {{0, 1, 2}};
    const std::vector<P2> p = project(poly);
    std::vector<uint32_t> ring(n);
    for (uint32_t i = 0; i < n; ++i) ring[i] = i;
    if (n == 4) {
        // Both splits valid (convex quad): take the shorter diagonal, it gives better-shaped triangles.
        const bool split02 = isEar(p, ring, 1) && isEar(p, ring, 3);
        const bool split13 = isEar(p, ring, 0) && isEar(p, ring, 2);
        if (split02 && (!split13 || dist2(poly[0], poly[2]) <= dist2(poly[1], poly[3])))
            return {{0, 1, 2}, {0, 2, 3}};
        if (split13) return {{0, 1, 3}, {1, 2, 3}};
    }
    tris.reserve(n - 2);
    size_t i = 0, misses = 0;
    while (ring.size() > 3 && misses < ring.size()) {
        i %= ring.size();
        if (isEar(p, ring, i)) {
            const size_t m = ring.size();
            tris.push_back({ring[(i + m - 1) % m], ring[i], ring[(i + 1) % m]});
            ring.erase(ring.begin() + long(i));
            misses = 0;
        } else {
            ++i;
            ++misses;
        }
    }
    // What is left is a triangle, or a degenerate remainder that no ear exists for: fan it.
    for (size_t k = 1; k + 1 < ring.size(); ++k) tris.push_back({ring[0], ring[k], ring[k + 1]});
    return tris;
}

}  // namespace morphkit
