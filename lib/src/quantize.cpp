// Quantisation for KHR_mesh_quantization: positions and deltas as integers on one grid per mesh (the
// dequantisation lives in the node transform: scale = one step), normals as snorm8, texcoords as unorm16.
#include "morphkit/compress.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace morphkit {
namespace {

constexpr double kSnorm16 = 32767.0;

double clampUnit(double v) { return std::min(1.0, std::max(-1.0, v)); }

}  // namespace

PositionGrid positionGrid(const Asset& asset, int positionBits) {
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const auto& prim : asset.mesh.primitives)
        for (const auto& p : prim.positions) {
            lo = glm::min(lo, glm::dvec3(p));
            hi = glm::max(hi, glm::dvec3(p));
        }
    PositionGrid g;
    if (!(lo.x <= hi.x)) return g;  // no vertices
    const glm::dvec3 centre = (lo + hi) * 0.5;
    g.offset = glm::vec3(centre);
    // Half the largest extent, measured from the float offset actually written to the node.
    double half = 0;
    for (int k = 0; k < 3; ++k) half = std::max({half, hi[k] - double(g.offset[k]), double(g.offset[k]) - lo[k]});
    // A delta is stored on the same grid with no offset: it must fit in [-scale, scale] too.
    for (const auto& t : asset.targets)
        for (const auto& prim : t.positionDeltas)
            for (const auto& d : prim)
                for (int k = 0; k < 3; ++k) half = std::max(half, double(std::fabs(d[k])));
    // A grid of `levels` steps either side of the offset, stored as non-normalized integers: the node
    // scale is one step, half / levels, so |q| <= levels.
    const int bits = std::min(16, std::max(2, positionBits));
    const double levels = double((1 << (bits - 1)) - 1);
    const double wanted = half > 0 ? half / levels : 1.0;
    g.scale = float(wanted);
    // float() may round down: make sure every value still maps into [-levels, levels].
    if (double(g.scale) < wanted) g.scale = std::nextafter(g.scale, std::numeric_limits<float>::infinity());
    return g;
}

int16_t quantizeSnorm16(float v) { return int16_t(std::lround(clampUnit(double(v)) * kSnorm16)); }
int8_t quantizeSnorm8(float v) { return int8_t(std::lround(clampUnit(double(v)) * 127.0)); }
uint16_t quantizeUnorm16(float v) { return uint16_t(std::lround(std::min(1.0, std::max(0.0, double(v))) * 65535.0)); }

static int16_t gridSteps(double v, float step) {
    return int16_t(std::lround(std::min(kSnorm16, std::max(-kSnorm16, v / double(step)))));
}

std::vector<std::array<int16_t, 4>> quantizePositions(const std::vector<glm::vec3>& p, const PositionGrid& g) {
    std::vector<std::array<int16_t, 4>> out(p.size(), {0, 0, 0, 0});
    for (size_t i = 0; i < p.size(); ++i)
        for (int k = 0; k < 3; ++k) out[i][size_t(k)] = gridSteps(double(p[i][k]) - double(g.offset[k]), g.scale);
    return out;
}

std::vector<std::array<int16_t, 4>> quantizeDeltas(const std::vector<glm::vec3>& d, const PositionGrid& g) {
    std::vector<std::array<int16_t, 4>> out(d.size(), {0, 0, 0, 0});
    for (size_t i = 0; i < d.size(); ++i)
        for (int k = 0; k < 3; ++k) out[i][size_t(k)] = gridSteps(double(d[i][k]), g.scale);
    return out;
}

bool fitsInt8(const std::vector<std::array<int16_t, 4>>& q) {
    return std::all_of(q.begin(), q.end(), [](const std::array<int16_t, 4>& v) {
        return std::abs(int(v[0])) <= 127 && std::abs(int(v[1])) <= 127 && std::abs(int(v[2])) <= 127;
    });
}

std::vector<std::array<int8_t, 4>> quantizeNormals(const std::vector<glm::vec3>& n) {
    std::vector<std::array<int8_t, 4>> out(n.size(), {0, 0, 0, 0});
    for (size_t i = 0; i < n.size(); ++i)
        for (int k = 0; k < 3; ++k) out[i][size_t(k)] = quantizeSnorm8(n[i][k]);
    return out;
}

QuantizationError quantizationError(const Asset& asset, const PositionGrid& g) {
    QuantizationError e;
    const double s = double(g.scale);
    e.step = s;
    for (size_t p = 0; p < asset.mesh.primitives.size(); ++p) {
        const auto& pos = asset.mesh.primitives[p].positions;
        const auto qb = quantizePositions(pos, g);
        std::vector<glm::dvec3> decoded(pos.size());
        for (size_t i = 0; i < pos.size(); ++i)
            for (int k = 0; k < 3; ++k) {
                decoded[i][k] = double(g.offset[k]) + s * qb[i][size_t(k)];
                e.maxBase = std::max(e.maxBase, std::fabs(decoded[i][k] - double(pos[i][k])));
            }
        for (const auto& t : asset.targets) {
            const auto& d = t.positionDeltas[p];
            const auto qd = quantizeDeltas(d, g);
            for (size_t i = 0; i < d.size(); ++i)
                for (int k = 0; k < 3; ++k) {
                    const double moved = decoded[i][k] + s * qd[i][size_t(k)];
                    e.maxMorphed = std::max(e.maxMorphed, std::fabs(moved - (double(pos[i][k]) + double(d[i][k]))));
                }
        }
    }
    return e;
}

}  // namespace morphkit
