// "mirror": a target made from another across a plane. Mirror vertices are found by position (a
// hash grid of cell `tolerance`); among several at the same place (UV seams, hard edges) the one
// whose normal mirrors this vertex's best is taken, so normal deltas follow the right side.
#include "rig/rig_ops.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace morphkit::rig {
namespace {

// Unsigned arithmetic: the products wrap (defined) instead of overflowing (undefined).
struct CellHash {
    size_t operator()(const glm::i64vec3& c) const {
        return size_t(uint64_t(c.x) * 73856093u ^ uint64_t(c.y) * 19349663u ^ uint64_t(c.z) * 83492791u);
    }
};

// Cells are at most 2^40 from the origin, so that their int64 coordinates (and the +-1 of the
// neighbour search) cannot overflow: 2^40 cells of 2^-40 of the largest coordinate are finer than a
// float can tell apart (2^-24), so a cell larger than `tolerance` only puts more vertices in a cell.
constexpr double kMaxCells = 1099511627776.0;  // 2^40

// Every coordinate hashed or looked up is at most |2 center| + the largest |p|: finite for finite
// positions and a center within the float range (rig_plan.cpp checks it).
double cellSize(const std::vector<glm::vec3>& positions, double center, double tolerance) {
    double largest = 0;
    for (const auto& p : positions)
        for (int c = 0; c < 3; ++c) largest = std::max(largest, double(std::fabs(p[c])));
    return std::max(tolerance, (std::fabs(2 * center) + largest) / kMaxCells);
}

glm::i64vec3 cellOf(const glm::dvec3& p, double size) {
    return {int64_t(std::floor(p.x / size)), int64_t(std::floor(p.y / size)), int64_t(std::floor(p.z / size))};
}

glm::dvec3 reflect(const glm::vec3& p, int axis, double center) {
    glm::dvec3 q(p);
    q[axis] = 2 * center - q[axis];
    return q;
}

}  // namespace

MirrorMap mirrorPartners(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals, int axis,
                         double center, double tolerance) {
    // The distance test below uses `tolerance` itself: the cell only has to be at least as large.
    const double cell = cellSize(positions, center, tolerance);
    std::unordered_map<glm::i64vec3, std::vector<uint32_t>, CellHash> grid;
    for (uint32_t v = 0; v < positions.size(); ++v) grid[cellOf(glm::dvec3(positions[v]), cell)].push_back(v);
    MirrorMap map;
    map.partner.assign(positions.size(), kNoPartner);
    for (uint32_t v = 0; v < positions.size(); ++v) {
        const glm::dvec3 q = reflect(positions[v], axis, center);
        const glm::i64vec3 c = cellOf(q, cell);
        glm::dvec3 wanted(0);
        if (!normals.empty()) wanted = glm::dvec3(normals[v]), wanted[axis] = -wanted[axis];
        double bestNormal = INFINITY, bestDistance = INFINITY;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = grid.find(c + glm::i64vec3(dx, dy, dz));
                    if (it == grid.end()) continue;
                    for (uint32_t u : it->second) {
                        const glm::dvec3 d = glm::dvec3(positions[u]) - q;
                        const double distance = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
                        if (!(distance <= tolerance)) continue;
                        double normal = 0;
                        if (!normals.empty()) {
                            const glm::dvec3 e = glm::dvec3(normals[u]) - wanted;
                            normal = e.x * e.x + e.y * e.y + e.z * e.z;
                        }
                        // Ties (equal normal and distance) keep the lowest index: the grid lists are in order.
                        if (normal < bestNormal || (normal == bestNormal && distance < bestDistance) ||
                            (normal == bestNormal && distance == bestDistance && u < map.partner[v]))
                            bestNormal = normal, bestDistance = distance, map.partner[v] = u;
                    }
                }
        if (map.partner[v] == kNoPartner) map.unmatched.push_back(v);
    }
    return map;
}

Dense mirrorDense(const Dense& from, const MirrorMap& map, int axis) {
    Dense out;
    out.positions.assign(from.positions.size(), glm::vec3(0));
    out.normals.assign(from.normals.size(), glm::vec3(0));
    for (size_t v = 0; v < from.positions.size(); ++v) {
        const uint32_t u = map.partner[v];
        if (u == kNoPartner) continue;  // "unmatched": "zero" (otherwise the build stopped before)
        out.positions[v] = from.positions[u], out.positions[v][axis] = -out.positions[v][axis];
        if (!from.normals.empty()) out.normals[v] = from.normals[u], out.normals[v][axis] = -out.normals[v][axis];
    }
    return out;
}

}  // namespace morphkit::rig
