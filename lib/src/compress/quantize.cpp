// Quantisation for KHR_mesh_quantization: positions and deltas as integers on one grid per mesh (the
// dequantisation lives in the node transform: scale = one step), normals as snorm8, texcoords as unorm16.
#include "compress/compress.hpp"
#include "morphkit/morphkit.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include "mesh/mesh.hpp"

namespace morphkit {
namespace {

constexpr double kSnorm16 = 32767.0;

double clampUnit(double v) { return std::min(1.0, std::max(-1.0, v)); }

}  // namespace

namespace {

// The grid's centre and reach: node.translation is the centre of the base bounds; h is half the
// largest extent measured from that (float) centre, or the largest |delta component| when larger,
// so that every base position and every delta fits in h / step steps.
struct GridReach {
    glm::vec3 offset{0.0f};
    double half = 0;
    bool empty = true;
};

GridReach gridReach(const Asset& asset) {
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const auto& prim : asset.mesh.primitives)
        for (const auto& p : prim.positions) {
            lo = glm::min(lo, glm::dvec3(p));
            hi = glm::max(hi, glm::dvec3(p));
        }
    GridReach r;
    if (!(lo.x <= hi.x)) return r;  // no vertices
    r.empty = false;
    r.offset = glm::vec3((lo + hi) * 0.5);
    for (int k = 0; k < 3; ++k)
        r.half = std::max({r.half, hi[k] - double(r.offset[k]), double(r.offset[k]) - lo[k]});
    for (const auto& t : asset.targets)
        for (const auto& prim : t.positionDeltas)
            for (const auto& d : prim.values)  // the zeros a compact form leaves out change nothing
                for (int k = 0; k < 3; ++k) r.half = std::max(r.half, double(std::fabs(d[k])));
    return r;
}

// One step as a float (it is written to node.scale), never below `wanted`: rounding the step down
// could push a value past the levels the grid promises.
float stepAtLeast(double wanted) {
    float s = float(wanted);
    if (double(s) < wanted) s = std::nextafter(s, std::numeric_limits<float>::infinity());
    return s;
}

}  // namespace

PositionGrid positionGrid(const Asset& asset, int positionBits) {
    const GridReach r = gridReach(asset);
    PositionGrid g;
    if (r.empty) return g;
    g.offset = r.offset;
    // `levels` steps either side of the offset, stored as non-normalized integers: |q| <= levels.
    const int bits = std::min(16, std::max(2, positionBits));
    const double levels = double((1 << (bits - 1)) - 1);
    g.scale = stepAtLeast(r.half > 0 ? r.half / levels : 1.0);
    return g;
}

Result<PositionGrid> positionGridForError(const Asset& asset, double maxError, MorphRounding rounding) {
    if (!(maxError > 0) || !std::isfinite(maxError))
        return Error{ErrorKind::Usage, "", 0, "the position error must be a positive number", ""};
    const GridReach r = gridReach(asset);
    PositionGrid g;
    if (r.empty) return g;
    g.offset = r.offset;
    // Position rounding: base and morphed positions round once each, so one step = 2 * the error.
    // Delta rounding: a morphed position rounds twice (base, delta), so one step = the error.
    // float() may round up by a hair: step down until the bound holds.
    const double wanted = rounding == MorphRounding::Position ? 2.0 * maxError : maxError;
    float s = float(wanted);
    while (double(s) > wanted) s = std::nextafter(s, 0.0f);
    // int16 storage: positions reach h / step; a delta may need one step more (two roundings apart).
    if (r.half / double(s) > kSnorm16 - 1) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "{positionError} %.3g is finer than 16-bit storage reaches on this mesh "
                      "(largest reach %.4g, output units)", maxError, r.half);
        const double smallestStep = r.half / (kSnorm16 - 1);
        char hint[160];
        std::snprintf(hint, sizeof hint, "use {positionError} %.3g or more, or {positionBits}",
                      smallestStep * (maxError / wanted) * 1.0001);
        return Error{ErrorKind::Usage, "", 0, buf, hint};
    }
    g.scale = s;
    return g;
}

Result<PositionGrid> positionGrid(const Asset& asset, const BuildOptions& options) {
    if (options.positionError > 0) return positionGridForError(asset, options.positionError, options.morphRounding);
    return positionGrid(asset, options.positionBits);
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

std::vector<std::array<int16_t, 4>> quantizeDeltas(const std::vector<glm::vec3>& base, const std::vector<glm::vec3>& d,
                                                 const PositionGrid& g, MorphRounding rounding) {
    std::vector<std::array<int16_t, 4>> out(d.size(), {0, 0, 0, 0});
    for (size_t i = 0; i < d.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            if (d[i][k] == 0.0f) continue;  // an unmoved component stays exactly 0
            if (rounding == MorphRounding::Delta) {
                out[i][size_t(k)] = gridSteps(double(d[i][k]), g.scale);
                continue;
            }
            // Unclamped: a target position may lie outside the base bounds (a jaw below the chin),
            // up to 2h from the centre; only the difference has to fit (|delta| <= h, so it does).
            const double b = double(base[i][k]) - double(g.offset[k]);
            const long q = std::lround((b + double(d[i][k])) / double(g.scale)) - std::lround(b / double(g.scale));
            out[i][size_t(k)] = int16_t(std::min(32767L, std::max(-32767L, q)));
        }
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

QuantizationError quantizationError(const Asset& asset, const PositionGrid& g, MorphRounding rounding) {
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
        std::vector<glm::vec3> d;
        for (const auto& t : asset.targets) {
            expandDeltas(t.positionDeltas[p], d);
            const auto qd = quantizeDeltas(pos, d, g, rounding);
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
