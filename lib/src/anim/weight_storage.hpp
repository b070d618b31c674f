// How a weights sampler output is stored (BuildOptions::weightOutputs, docs/compression.md
// "Compact animation"): the choice from the data, the bytes, and the values a reader decodes, so
// that the build (gltf_build.cpp) and the fits that leave room for the rounding (capture_fit.cpp)
// round the same way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace morphkit {

struct WeightStorage {
    int componentType = 5126;  // FLOAT, or normalized BYTE 5120, UNSIGNED_BYTE 5121, SHORT 5122, UNSIGNED_SHORT 5123
    bool normalized() const { return componentType != 5126; }
    size_t bytes() const { return componentType == 5126 ? 4 : componentType >= 5122 ? 2 : 1; }
};

// Half a step of 16-bit normalized storage: unsigned 0.5 / 65535, signed 0.5 / 32767. A fit that
// will be stored normalized leaves the larger one free within its tolerance.
constexpr double kUnorm16Rounding = 0.5 / 65535.0;
constexpr double kSnorm16Rounding = 0.5 / 32767.0;

// Normalized where every value allows: all in [0, 1] -> UNSIGNED_SHORT, all in [-1, 1] -> SHORT,
// else FLOAT; then the 8-bit type of the same sign where every value's 8-bit rounding is within the
// 16-bit half step (values such as 0, 1, 0.2 that 8 bits hold exactly).
WeightStorage chooseWeightStorage(const std::vector<float>& values);

// v as stored and read back (the glTF 2.0 spec's decoding: c / 255, max(c / 127, -1), ...).
float storedWeight(float v, WeightStorage s);

// The bytes of `values` in storage `s` (little-endian, tightly packed).
void appendWeights(std::vector<uint8_t>& out, const std::vector<float>& values, WeightStorage s);

}  // namespace morphkit
