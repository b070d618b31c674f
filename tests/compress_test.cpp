// Compact-output stages on tiny fixtures built in code: quantisation bounds and the vertex reorder.
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include "mesh/mesh.hpp"
#include "compress/compress.hpp"

#include <glm/geometric.hpp>
#include <meshoptimizer.h>

using namespace morphkit;

namespace {

Asset quad() {
    Asset a;
    Primitive p;
    p.material = 0;
    p.positions = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {5, 5, 5}};  // the last one is unused
    p.objPosition = {0, 1, 2, 3, 4};
    p.objCorner = {0, 1, 2, 3, 4};
    p.indices = {0, 1, 2, 0, 2, 3};
    a.mesh.primitives.push_back(p);
    Target t;
    t.name = "t";
    t.positionDeltas = {compactDeltas({{0, 0, 0}, {0.1f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0.3f}, {0, 0, 0}})};
    a.targets.push_back(t);
    return a;
}

}  // namespace

TEST_CASE("quantized positions and morphs stay within half a step and one step") {
    const Asset a = quad();
    const PositionGrid g = positionGrid(a, 16);
    CHECK(double(g.scale) * 32767 >= 2.5);  // one step; 32767 steps reach the largest extent
    const QuantizationError e = quantizationError(a, g, MorphRounding::Delta);
    CHECK(e.maxBase <= e.step / 2 + 1e-9);
    CHECK(e.maxMorphed <= e.step + 1e-9);
}

TEST_CASE("reorder keeps every target aligned with its base vertex and keeps unused vertices") {
    Asset a = quad();
    const Asset before = a;
    reorderForCompression(a);
    const Primitive& p = a.mesh.primitives[0];
    REQUIRE(p.positions.size() == 5);
    for (size_t i = 0; i < 5; ++i) {
        const uint32_t o = p.objPosition[i];
        CHECK(p.positions[i] == before.mesh.primitives[0].positions[o]);
        CHECK(expandDeltas(a.targets[0].positionDeltas[0])[i] == expandDeltas(before.targets[0].positionDeltas[0])[o]);
    }
    for (size_t k = 0; k < p.indices.size(); ++k) CHECK(p.indices[k] < 4);  // the unused vertex goes last
}

TEST_CASE("position bits: a coarser grid in int16 storage, step h / (2^(bits-1) - 1)") {
    const Asset a = quad();
    for (int bits : {8, 12, 14, 16}) {
        const PositionGrid g = positionGrid(a, bits);
        const double levels = double((1 << (bits - 1)) - 1);
        const QuantizationError e = quantizationError(a, g, MorphRounding::Delta);
        CHECK(e.step == Approx(2.5 / levels).epsilon(1e-6));  // h = 2.5: half the 5-unit extent
        CHECK(e.maxBase <= e.step / 2 + 1e-9);
        CHECK(e.maxMorphed <= e.step + 1e-9);
        for (const auto& q : quantizePositions(a.mesh.primitives[0].positions, g))
            for (int k = 0; k < 3; ++k) CHECK(std::abs(int(q[size_t(k)])) <= int(levels));
    }
}

TEST_CASE("position rounding: base + delta is the grid point nearest the target, within half a step") {
    Asset a = quad();
    const PositionGrid g = positionGrid(a, 8);  // coarse, so the roundings are visible
    // A delta of 0.49 steps on a vertex whose base lies off the grid, rounding away in the same
    // direction: delta rounding drops it (two roundings add up), position rounding does not.
    std::vector<glm::vec3> moved = expandDeltas(a.targets[0].positionDeltas[0]);
    for (size_t i = 0; i < 4; ++i) {
        const double steps = (double(a.mesh.primitives[0].positions[i].x) - double(g.offset.x)) / double(g.scale);
        const double r = steps - std::round(steps);
        if (std::fabs(r) > 0.05) {
            moved[i].x = float((r > 0 ? 0.49 : -0.49) * double(g.scale));
            break;
        }
    }
    a.targets[0].positionDeltas[0] = compactDeltas(moved);
    const QuantizationError delta = quantizationError(a, g, MorphRounding::Delta);
    const QuantizationError pos = quantizationError(a, g, MorphRounding::Position);
    CHECK(pos.maxBase == delta.maxBase);
    CHECK(pos.maxMorphed <= pos.step / 2 + 1e-9);
    CHECK(delta.maxMorphed <= delta.step + 1e-9);
    CHECK(delta.maxMorphed > delta.step / 2);  // this fixture has a case where two roundings add up
    const auto& base = a.mesh.primitives[0].positions;
    const auto d = expandDeltas(a.targets[0].positionDeltas[0]);
    const auto qb = quantizePositions(base, g);
    const auto qd = quantizeDeltas(base, d, g, MorphRounding::Position);
    for (size_t i = 0; i < base.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            const double target = double(base[i][k]) + double(d[i][k]) - double(g.offset[k]);
            CHECK(qb[i][size_t(k)] + qd[i][size_t(k)] == std::lround(target / double(g.scale)));
            if (d[i][k] == 0.0f) CHECK(qd[i][size_t(k)] == 0);  // unmoved stays exactly zero
        }
}

TEST_CASE("position error: the coarsest grid that keeps base and morphed positions within it") {
    const Asset a = quad();
    for (double e : {1e-3, 4e-3, 2e-2}) {
        for (MorphRounding r : {MorphRounding::Delta, MorphRounding::Position}) {
            auto g = positionGridForError(a, e, r);
            REQUIRE(g.ok());
            const double step = double(g.value().scale);
            CHECK(step == Approx(r == MorphRounding::Position ? 2 * e : e).epsilon(1e-6));
            CHECK(step <= (r == MorphRounding::Position ? 2 * e : e));
            const QuantizationError q = quantizationError(a, g.value(), r);
            CHECK(q.maxBase <= e);
            CHECK(q.maxMorphed <= e);
        }
    }
    // int16 reaches 32766 steps: the 2.5-unit half extent needs an error of at least ~3.8e-5.
    auto fine = positionGridForError(a, 1e-5, MorphRounding::Position);
    REQUIRE_FALSE(fine.ok());
    CHECK(fine.error().message.find("finer than 16-bit storage") != std::string::npos);
    CHECK(fine.error().advice.find("{positionError}") != std::string::npos);
    CHECK_FALSE(positionGridForError(a, 0, MorphRounding::Delta).ok());
    BuildOptions options;
    options.positionError = 4e-3;
    auto chosen = positionGrid(a, options);
    REQUIRE(chosen.ok());
    CHECK(double(chosen.value().scale) == Approx(4e-3).epsilon(1e-6));  // delta rounding is the default
}

TEST_CASE("position rounding: a target far outside the base bounds at the finest grid still lands on it") {
    Asset a = quad();
    // Vertex 4 sits at the +x extreme (x = 5); this target moves it 2.4 further out, so the target
    // position is ~2h from the centre, past what int16 holds at the finest step.
    std::vector<glm::vec3> out = expandDeltas(a.targets[0].positionDeltas[0]);
    out[4] = {2.4f, 0, 0};
    a.targets[0].positionDeltas[0] = compactDeltas(out);
    auto g = positionGridForError(a, 2.5 / 32766 / 2 * 1.001, MorphRounding::Position);
    REQUIRE(g.ok());
    const QuantizationError e = quantizationError(a, g.value(), MorphRounding::Position);
    CHECK(e.maxMorphed <= e.step / 2 + 1e-9);
}

namespace {

// A grid of vertices with smooth and noisy deltas (some components exactly 0), reproducible.
Asset field(uint32_t seed) {
    Asset a;
    Primitive p;
    p.material = 0;
    uint32_t s = seed;
    auto rnd = [&]() { s = s * 1664525u + 1013904223u; return double(s >> 8) / double(1u << 24); };
    std::vector<glm::vec3> d;
    for (int i = 0; i < 400; ++i) {
        p.positions.push_back({float(rnd()), float(rnd()), float(rnd() * 0.5)});
        p.objPosition.push_back(uint32_t(i));
        p.objCorner.push_back(uint32_t(i));
        const float amp = i % 5 == 0 ? 0.0f : 0.01f;  // every 5th vertex unmoved
        d.push_back({amp * float(rnd() - 0.5), i % 3 == 0 ? 0.0f : amp * float(rnd() - 0.5), amp * float(rnd())});
    }
    for (uint32_t i = 0; i + 2 < 400; i += 3) p.indices.insert(p.indices.end(), {i, i + 1, i + 2});
    a.mesh.primitives.push_back(p);
    Target t;
    t.name = "t";
    t.positionDeltas = {compactDeltas(d)};
    a.targets.push_back(t);
    return a;
}

}  // namespace

TEST_CASE("bounded rounding: every base and morphed position within the 3D bound, on a 2/sqrt(3) coarser grid", "[quantize]") {
    for (uint32_t seed : {1u, 2u, 3u}) {
        const Asset a = field(seed);
        const auto& base = a.mesh.primitives[0].positions;
        const auto d = expandDeltas(a.targets[0].positionDeltas[0]);
        for (double e : {2e-4, 1e-3}) {
            auto g = positionGridForError(a, e, MorphRounding::Bounded);
            REQUIRE(g.ok());
            const double s = double(g.value().scale);
            CHECK(s == Approx(2 * e / std::sqrt(3.0)).epsilon(1e-6));
            CHECK(g.value().bound == e);
            const auto qb = quantizePositions(base, g.value());
            const auto qd = quantizeDeltas(base, d, g.value(), MorphRounding::Bounded);
            const auto plain = quantizeDeltas(base, d, g.value(), MorphRounding::Delta);
            size_t moved = 0, kept = 0;
            for (size_t i = 0; i < base.size(); ++i) {
                double eb = 0, em = 0;
                for (int k = 0; k < 3; ++k) {
                    const double o = double(g.value().offset[k]);
                    const double b = o + s * qb[i][size_t(k)] - double(base[i][k]);
                    const double m = o + s * (qb[i][size_t(k)] + qd[i][size_t(k)]) - (double(base[i][k]) + double(d[i][k]));
                    eb += b * b;
                    em += m * m;
                    if (d[i][k] == 0.0f) CHECK(qd[i][size_t(k)] == 0);  // an unmoved component stays 0
                    CHECK(std::abs(qd[i][size_t(k)] - plain[i][size_t(k)]) <= 2);
                }
                CHECK(std::sqrt(eb) <= e * (1 + 1e-9));
                CHECK(std::sqrt(em) <= e * (1 + 1e-9));
                (qd[i] == plain[i] ? kept : moved) += 1;
            }
            // Delta rounding alone would leave the bound here, and most deltas stay as it rounds them.
            CHECK(moved > 0);
            CHECK(kept > moved);
        }
    }
    // With {positionBits}, the bound is the base's own worst case.
    BuildOptions options;
    options.morphRounding = MorphRounding::Bounded;
    auto g = positionGrid(field(1), options);
    REQUIRE(g.ok());
    CHECK(g.value().bound == Approx(std::sqrt(3.0) / 2 * double(g.value().scale)));
}

namespace {

double angleOf(const glm::dvec3& a, const glm::dvec3& b) {
    return std::acos(std::min(1.0, glm::dot(a, b) / (glm::length(a) * glm::length(b)))) * 180.0 / 3.141592653589793;
}

}  // namespace

TEST_CASE("normal deltas: within the angle bound, a step at most from their rounding, fewer bits between vertices", "[quantize]") {
    uint32_t s = 7;
    auto rnd = [&]() { s = s * 1664525u + 1013904223u; return double(s >> 8) / double(1u << 24) - 0.5; };
    std::vector<glm::vec3> n, d;
    for (int i = 0; i < 2000; ++i) {
        const glm::vec3 a = glm::normalize(glm::vec3(float(rnd()), float(rnd()), float(rnd()) + 0.7f));
        // A slowly turning normal plus noise; every 7th vertex unmoved.
        const glm::vec3 b = glm::normalize(a + glm::vec3(0.2f * std::sin(i * 0.01f), 0.05f * float(rnd()), 0.0f));
        n.push_back(a);
        d.push_back(i % 7 == 0 ? glm::vec3(0.0f) : b - a);
    }
    const auto base8 = quantizeNormalsOct(n);
    for (size_t i = 0; i < n.size(); ++i)  // an 8-bit octahedral code: within ~1.5 degrees
        CHECK(angleOf(glm::dvec3(base8[i][0], base8[i][1], base8[i][2]), glm::dvec3(n[i])) < 1.5);
    const auto plain = quantizeNormals(d);
    CHECK(quantizeNormalDeltas(base8, n, d, 0) == plain);
    // Bits of the zigzag-coded steps between consecutive vertices: what the choice minimises.
    auto roughness = [](const std::vector<std::array<int8_t, 4>>& q) {
        long r = 0;
        for (size_t i = 1; i < q.size(); ++i)
            for (int k = 0; k < 3; ++k) {
                const int x = q[i][size_t(k)] - q[i - 1][size_t(k)];
                for (unsigned z = x >= 0 ? unsigned(2 * x) : unsigned(-2 * x - 1); z; z >>= 1) ++r;
            }
        return r;
    };
    for (double bound : {1.0, 2.0}) {
        const auto q = quantizeNormalDeltas(base8, n, d, bound);
        size_t changed = 0;
        for (size_t i = 0; i < n.size(); ++i) {
            const glm::dvec3 shown(base8[i][0], base8[i][1], base8[i][2]);
            const glm::dvec3 want = glm::dvec3(n[i]) + glm::dvec3(d[i]);
            const double own = angleOf(shown + glm::dvec3(plain[i][0], plain[i][1], plain[i][2]), want);
            const double got = angleOf(shown + glm::dvec3(q[i][0], q[i][1], q[i][2]), want);
            if (d[i] == glm::vec3(0.0f)) CHECK(q[i] == plain[i]);  // unmoved: 0
            CHECK(got <= std::max(bound, own) + 1e-9);
            for (int k = 0; k < 3; ++k) CHECK(std::abs(q[i][size_t(k)] - plain[i][size_t(k)]) <= 1);
            changed += q[i] != plain[i];
        }
        CHECK(changed > 0);
        CHECK(roughness(q) < roughness(plain));
    }
}

TEST_CASE("the octahedral filter gives back the code an octahedral base normal came from", "[quantize]") {
    uint32_t s = 11;
    auto rnd = [&]() { s = s * 1664525u + 1013904223u; return double(s >> 8) / double(1u << 24) - 0.5; };
    std::vector<glm::vec3> n;
    for (int i = 0; i < 5000; ++i) n.push_back(glm::normalize(glm::vec3(float(rnd()), float(rnd()), float(rnd()))));
    const auto stored = quantizeNormalsOct(n);  // what the build writes with meshopt
    // What the meshopt pass does with it: unit vectors -> 8-bit octahedral -> round trip kept.
    std::vector<float> unit(4 * n.size());
    for (size_t i = 0; i < n.size(); ++i)
        for (int k = 0; k < 3; ++k) unit[4 * i + size_t(k)] = std::max(-1.0f, float(stored[i][size_t(k)]) / 127.0f);
    std::vector<uint8_t> code(4 * n.size()), plain;
    meshopt_encodeFilterOct(code.data(), n.size(), 4, 8, unit.data());
    plain = code;
    keepOctahedralRoundTrip(code.data(), reinterpret_cast<const uint8_t*>(stored.data()), n.size());
    meshopt_decodeFilterOct(code.data(), n.size(), 4);
    meshopt_decodeFilterOct(plain.data(), n.size(), 4);
    size_t same = 0, samePlain = 0;
    for (size_t i = 0; i < n.size(); ++i) {
        bool a = true, b = true;
        for (int k = 0; k < 3; ++k) {
            a = a && int8_t(code[4 * i + size_t(k)]) == stored[i][size_t(k)];
            b = b && int8_t(plain[4 * i + size_t(k)]) == stored[i][size_t(k)];
        }
        same += a;
        samePlain += b;
    }
    INFO("round trips kept " << same << ", without the search " << samePlain << " of " << n.size());
    CHECK(same == n.size());
    CHECK(samePlain <= same);
}
