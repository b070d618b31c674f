// Quantisation for KHR_mesh_quantization: positions and deltas as integers on one grid per mesh (the
// dequantisation lives in the node transform: scale = one step), normals as snorm8, texcoords as unorm16.
#include "compress/compress.hpp"
#include "morphkit/morphkit.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <meshoptimizer.h>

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
    // Bounded: the error is 3D; a base position rounded per axis is within sqrt(3) / 2 steps, so one
    // step = 2 / sqrt(3) * the error, and the deltas are chosen to stay within it (quantizeDeltas).
    // float() may round up by a hair: step down until the bound holds.
    const double wanted = rounding == MorphRounding::Position ? 2.0 * maxError
                          : rounding == MorphRounding::Bounded ? 2.0 / std::sqrt(3.0) * maxError
                                                               : maxError;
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
    if (rounding == MorphRounding::Bounded) g.bound = maxError;
    return g;
}

Result<PositionGrid> positionGrid(const Asset& asset, const BuildOptions& options) {
    if (options.positionError > 0) return positionGridForError(asset, options.positionError, options.morphRounding);
    PositionGrid g = positionGrid(asset, options.positionBits);
    // Bounded rounding on a grid of whole bits: the base's own worst case is the bound.
    if (options.morphRounding == MorphRounding::Bounded) g.bound = std::sqrt(3.0) / 2.0 * double(g.scale);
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

namespace {

long positionRounded(double b, double d, float step) {
    return std::lround((b + d) / double(step)) - std::lround(b / double(step));
}

// Bounded rounding of one vertex (quantizeDeltas): b = base - offset, d = delta, both output units.
std::array<long, 3> boundedDelta(const glm::dvec3& b, const glm::dvec3& d, const PositionGrid& g) {
    const double s = double(g.scale);
    glm::dvec3 err(0.0);  // error of the morphed position, output units, per axis
    std::array<long, 3> q{0, 0, 0};
    for (int k = 0; k < 3; ++k) {
        if (d[k] != 0.0) q[size_t(k)] = std::lround(d[k] / s);
        err[k] = s * double(std::lround(b[k] / s) + q[size_t(k)]) - (b[k] + d[k]);
    }
    const double bound2 = g.bound * g.bound;
    for (int move = 0; move < 6 && glm::dot(err, err) > bound2; ++move) {
        int bestAxis = -1;
        double bestStep = 0, best = glm::dot(err, err);
        for (int k = 0; k < 3; ++k) {
            if (d[k] == 0.0) continue;  // an unmoved component stays 0
            for (double step : {-1.0, 1.0}) {
                glm::dvec3 e = err;
                e[k] += step * s;
                if (glm::dot(e, e) < best) { best = glm::dot(e, e); bestAxis = k; bestStep = step; }
            }
        }
        if (bestAxis < 0) break;
        q[size_t(bestAxis)] += long(bestStep);
        err[bestAxis] += bestStep * s;
    }
    if (glm::dot(err, err) > bound2)  // within sqrt(3) / 2 steps, which the grid keeps <= bound
        for (int k = 0; k < 3; ++k) q[size_t(k)] = d[k] == 0.0 ? 0 : positionRounded(b[k], d[k], g.scale);
    return q;
}

}  // namespace

std::vector<std::array<int16_t, 4>> quantizeDeltas(const std::vector<glm::vec3>& base, const std::vector<glm::vec3>& d,
                                                 const PositionGrid& g, MorphRounding rounding) {
    std::vector<std::array<int16_t, 4>> out(d.size(), {0, 0, 0, 0});
    if (rounding == MorphRounding::Bounded) {
        for (size_t i = 0; i < d.size(); ++i) {
            if (d[i] == glm::vec3(0.0f)) continue;  // an unmoved vertex stays exactly 0
            const auto q = boundedDelta(glm::dvec3(base[i]) - glm::dvec3(g.offset), glm::dvec3(d[i]), g);
            for (int k = 0; k < 3; ++k) out[i][size_t(k)] = int16_t(std::min(32767L, std::max(-32767L, q[size_t(k)])));
        }
        return out;
    }
    for (size_t i = 0; i < d.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            if (d[i][k] == 0.0f) continue;  // an unmoved component stays exactly 0
            if (rounding == MorphRounding::Delta) {
                out[i][size_t(k)] = gridSteps(double(d[i][k]), g.scale);
                continue;
            }
            // Unclamped: a target position may lie outside the base bounds (a jaw below the chin),
            // up to 2h from the centre; only the difference has to fit (|delta| <= h, so it does).
            const long q = positionRounded(double(base[i][k]) - double(g.offset[k]), double(d[i][k]), g.scale);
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

std::vector<std::array<int8_t, 4>> quantizeNormalsOct(const std::vector<glm::vec3>& n) {
    std::vector<float> unit(n.size() * 4, 0.0f);
    for (size_t i = 0; i < n.size(); ++i)
        for (int k = 0; k < 3; ++k) unit[4 * i + size_t(k)] = float(clampUnit(double(n[i][k])));
    std::vector<std::array<int8_t, 4>> out(n.size(), {0, 0, 0, 0});
    if (n.empty()) return out;
    meshopt_encodeFilterOct(out.data(), n.size(), 4, 8, unit.data());
    meshopt_decodeFilterOct(out.data(), n.size(), 4);
    for (auto& v : out) v[3] = 0;  // the filter's 4th byte: padding here
    return out;
}

namespace {

// Cosine of the angle between a and b; 1 when either is zero.
double cosAngle(const glm::dvec3& a, const glm::dvec3& b) {
    const double la = glm::length(a), lb = glm::length(b);
    if (la == 0.0 || lb == 0.0) return 1.0;
    return std::min(1.0, std::max(-1.0, glm::dot(a, b) / (la * lb)));
}

// Bits of a byte delta once zigzag-encoded (the codec stores small ones in fewer bits), for
// deltas in [-255, 255]: a table, as the shortest path below looks them up ~80 times per vertex.
struct ZigzagBits {
    std::array<uint8_t, 511> bits{};
    ZigzagBits() {
        for (int x = -255; x <= 255; ++x) {
            unsigned z = x >= 0 ? unsigned(2 * x) : unsigned(-2 * x - 1);
            uint8_t n = 0;
            for (; z; z >>= 1) ++n;
            bits[size_t(x + 255)] = n;
        }
    }
    int operator()(int x) const { return bits[size_t(x + 255)]; }
};

}  // namespace

std::vector<std::array<int8_t, 4>> quantizeNormalDeltas(const std::vector<std::array<int8_t, 4>>& base8,
                                                        const std::vector<glm::vec3>& base,
                                                        const std::vector<glm::vec3>& d, double maxAngle) {
    std::vector<std::array<int8_t, 4>> out = quantizeNormals(d);
    if (!(maxAngle > 0) || base8.size() != d.size() || base.size() != d.size() || d.empty()) return out;
    // The candidates of each vertex (snorm8 units): its rounding first, then the deltas within one
    // step of it whose morphed normal stays within the bound; an unmoved vertex has only 0.
    using Delta = std::array<int, 3>;
    const double cosLimit = std::cos(maxAngle * (3.14159265358979323846 / 180.0));
    constexpr double kBitsPerDegree = 2.0;  // measured on the ICT rig (docs/compression.md)
    static const ZigzagBits zigzagBits;
    std::vector<uint32_t> first(d.size() + 1, 0);
    std::vector<Delta> cand;
    std::vector<double> penalty;  // per candidate: its angle error, degrees, x kBitsPerDegree
    for (size_t i = 0; i < d.size(); ++i) {
        first[i] = uint32_t(cand.size());
        const Delta q0{out[i][0], out[i][1], out[i][2]};
        cand.push_back(q0);
        penalty.push_back(0.0);
        if (d[i] == glm::vec3(0.0f)) continue;
        const glm::dvec3 shown(base8[i][0], base8[i][1], base8[i][2]);  // x 127
        const glm::dvec3 want = (glm::dvec3(base[i]) + glm::dvec3(d[i])) * 127.0;
        // Within max(maxAngle, the rounding's error): a cosine at least the smaller of theirs.
        auto cosine = [&](const Delta& q) { return cosAngle(shown + glm::dvec3(q[0], q[1], q[2]), want); };
        const double least = std::min(cosLimit, cosine(q0));
        auto cost = [&](const Delta& q) { return kBitsPerDegree * std::acos(cosine(q)) * (180.0 / 3.14159265358979323846); };
        penalty.back() = cost(q0);
        for (int a = -1; a <= 1; ++a)
            for (int b = -1; b <= 1; ++b)
                for (int c = -1; c <= 1; ++c) {
                    const Delta q{q0[0] + a, q0[1] + b, q0[2] + c};
                    if ((a == 0 && b == 0 && c == 0) || std::abs(q[0]) > 127 || std::abs(q[1]) > 127 ||
                        std::abs(q[2]) > 127 || cosine(q) < least)
                        continue;
                    cand.push_back(q);
                    penalty.push_back(cost(q));
                }
    }
    first[d.size()] = uint32_t(cand.size());
    // Shortest path through the candidates: the cost of a step from one vertex's delta to the next
    // is the zigzag bits of the three byte differences (what the attribute codec stores), plus
    // kBitsPerDegree per degree of the candidate's own error, so that of two near-equal paths the
    // more accurate one wins (ICT rig, 1 degree: mean morphed error 0.43 -> ~0.40 degrees for ~1%
    // more normal bytes). Ties keep the earlier candidate (the rounding first): deterministic.
    std::vector<double> cost(cand.size());
    std::vector<uint32_t> from(cand.size(), 0);
    for (uint32_t u = first[0]; u < first[1]; ++u)
        cost[u] = zigzagBits(cand[u][0]) + zigzagBits(cand[u][1]) + zigzagBits(cand[u][2]) + penalty[u];
    for (size_t i = 1; i < d.size(); ++i)
        for (uint32_t u = first[i]; u < first[i + 1]; ++u) {
            double best = std::numeric_limits<double>::max();
            for (uint32_t v = first[i - 1]; v < first[i]; ++v) {
                const double c = cost[v] + zigzagBits(cand[u][0] - cand[v][0]) + zigzagBits(cand[u][1] - cand[v][1]) +
                                 zigzagBits(cand[u][2] - cand[v][2]);
                if (c < best) {
                    best = c;
                    from[u] = v;
                }
            }
            cost[u] = best + penalty[u];
        }
    uint32_t u = first[d.size() - 1];
    for (uint32_t v = u + 1; v < first[d.size()]; ++v)
        if (cost[v] < cost[u]) u = v;
    for (size_t i = d.size(); i-- > 0;) {
        for (int k = 0; k < 3; ++k) out[i][size_t(k)] = int8_t(cand[u][size_t(k)]);
        u = from[u];
    }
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
