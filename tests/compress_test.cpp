// Compact-output stages on tiny fixtures built in code: quantisation bounds and the vertex reorder.
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include "mesh/mesh.hpp"
#include "compress/compress.hpp"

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
