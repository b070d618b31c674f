// Compact-output stages on tiny fixtures built in code: quantisation bounds and the vertex reorder.
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <cmath>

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
    t.positionDeltas = {{{0, 0, 0}, {0.1f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0.3f}, {0, 0, 0}}};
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
        CHECK(a.targets[0].positionDeltas[0][i] == before.targets[0].positionDeltas[0][o]);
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
