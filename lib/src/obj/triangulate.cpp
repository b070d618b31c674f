// Polygon triangulation, done once on the neutral so every target shares its triangles.
// Ear clipping in the polygon's best-fit plane (Newell normal); handles concave polygons.
#include "morphkit/morphkit.hpp"

#include <glm/geometric.hpp>

#include <array>
#include <algorithm>
#include <cmath>
#include "obj/obj.hpp"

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

// Today's exact ear clipping (every other corner tested per ear: O(n^2) and worse), kept for the
// polygons real meshes have so their triangles stay byte-identical.
std::vector<std::array<uint32_t, 3>> clipSmall(const std::vector<glm::vec3>& poly, const std::vector<P2>& p) {
    const uint32_t n = uint32_t(poly.size());
    std::vector<std::array<uint32_t, 3>> tris;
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

// Ear clipping over a linked ring for large polygons, near-linear in practice. Only corners that
// are not strictly convex can lie inside an ear of a simple polygon (if any corner does, a reflex one
// does), so those alone are tested: from a uniform grid (about one cell per corner) when the ear's box
// covers fewer cells than there are such corners, else from their list. After each ear the walk steps
// past the new edge (as mapbox earcut does), so ears stay small and local instead of fanning out from
// one corner; after a whole round of misses (a degenerate remainder) the rest is fanned.
class LargeClipper {
public:
    explicit LargeClipper(const std::vector<P2>& p) : p_(p), n_(uint32_t(p.size())) {
        prev_.resize(n_);
        next_.resize(n_);
        for (uint32_t i = 0; i < n_; ++i) {
            prev_[i] = (i + n_ - 1) % n_;
            next_[i] = (i + 1) % n_;
        }
        alive_.assign(n_, 1);
        concave_.assign(n_, 0);
        inGrid_.assign(n_, 0);
        makeGrid();
        for (uint32_t i = 0; i < n_; ++i) update(i);
    }

    std::vector<std::array<uint32_t, 3>> run() {
        std::vector<std::array<uint32_t, 3>> tris;
        tris.reserve(n_ - 2);
        uint32_t cur = 0;
        size_t ring = n_, misses = 0;
        while (ring > 3 && misses < ring) {
            if (isEar(cur)) {
                const uint32_t a = prev_[cur], c = next_[cur];
                tris.push_back({a, cur, c});
                next_[a] = c;
                prev_[c] = a;
                alive_[cur] = 0;
                --ring;
                misses = 0;
                update(a);
                update(c);
                cur = next_[c];  // step past the new edge, as earcut does: no growing fan
            } else {
                cur = next_[cur];
                ++misses;
            }
        }
        // Fan the rest from its lowest corner, as clipSmall does (its ring keeps the input order).
        uint32_t first = cur;
        for (uint32_t k = next_[cur]; k != cur; k = next_[k]) first = std::min(first, k);
        for (uint32_t k = next_[first]; next_[k] != first; k = next_[k]) tris.push_back({first, k, next_[k]});
        return tris;
    }

private:
    double cross(uint32_t v) const { return cross2(p_[prev_[v]], p_[v], p_[next_[v]]); }

    void makeGrid() {
        lo_ = hi_ = p_[0];
        for (const P2& q : p_)
            for (int k = 0; k < 2; ++k) {
                lo_[k] = std::min(lo_[k], q[k]);
                hi_[k] = std::max(hi_[k], q[k]);
            }
        side_ = std::max(1, int(std::ceil(std::sqrt(double(n_)))));
        for (int k = 0; k < 2; ++k) scale_[k] = hi_[k] > lo_[k] ? side_ / (hi_[k] - lo_[k]) : 0.0;
        cells_.resize(size_t(side_) * size_t(side_));
    }

    int cellOf(double x, int k) const { return std::min(side_ - 1, std::max(0, int((x - lo_[k]) * scale_[k]))); }

    // Re-evaluates corner v after its neighbours changed; a newly concave corner joins the grid.
    void update(uint32_t v) {
        concave_[v] = cross(v) <= 0;
        if (!concave_[v] || inGrid_[v]) return;
        inGrid_[v] = 1;
        concaveList_.push_back(v);
        cells_[size_t(cellOf(p_[v][1], 1)) * size_t(side_) + size_t(cellOf(p_[v][0], 0))].push_back(v);
    }

    // Whether corner q (still in the ring and concave) blocks the ear a-b-c, as clipSmall's isEar decides.
    bool blocks(uint32_t q, uint32_t a, uint32_t b, uint32_t c) const {
        if (!alive_[q] || !concave_[q] || q == a || q == b || q == c) return false;
        const P2& pq = p_[q];
        if (pq == p_[a] || pq == p_[b] || pq == p_[c]) return false;  // coincident corners are no obstacle
        return inTriangle(pq, p_[a], p_[b], p_[c]);
    }

    bool isEar(uint32_t b) const {
        const uint32_t a = prev_[b], c = next_[b];
        if (cross2(p_[a], p_[b], p_[c]) <= 0) return false;
        int c0[2], c1[2];
        for (int k = 0; k < 2; ++k) {
            c0[k] = cellOf(std::min({p_[a][k], p_[b][k], p_[c][k]}), k);
            c1[k] = cellOf(std::max({p_[a][k], p_[b][k], p_[c][k]}), k);
        }
        const size_t boxCells = size_t(c1[0] - c0[0] + 1) * size_t(c1[1] - c0[1] + 1);
        if (boxCells > concaveList_.size()) {
            for (uint32_t q : concaveList_)
                if (blocks(q, a, b, c)) return false;
            return true;
        }
        for (int y = c0[1]; y <= c1[1]; ++y)
            for (int x = c0[0]; x <= c1[0]; ++x)
                for (uint32_t q : cells_[size_t(y) * size_t(side_) + size_t(x)])
                    if (blocks(q, a, b, c)) return false;
        return true;
    }

    const std::vector<P2>& p_;
    uint32_t n_;
    std::vector<uint32_t> prev_, next_;
    std::vector<char> alive_, concave_, inGrid_;
    std::vector<uint32_t> concaveList_;  // every corner that was ever concave (stale ones skipped)
    P2 lo_{}, hi_{};
    double scale_[2] = {0, 0};  // cells per unit, per axis
    int side_ = 1;              // the grid is side_ x side_ cells over the polygon's box
    std::vector<std::vector<uint32_t>> cells_;
};

}  // namespace

std::vector<std::array<uint32_t, 3>> triangulateLarge(const std::vector<glm::vec3>& poly) {
    if (poly.size() < 3) return {};
    return LargeClipper(project(poly)).run();
}

std::vector<std::array<uint32_t, 3>> triangulatePolygon(const std::vector<glm::vec3>& poly) {
    const size_t n = poly.size();
    if (n < 3) return {};
    if (n == 3) return {{0, 1, 2}};
    if (n > kLargePolygon) return triangulateLarge(poly);
    return clipSmall(poly, project(poly));
}

}  // namespace morphkit
