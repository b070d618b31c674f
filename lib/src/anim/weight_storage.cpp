// Normalized weights outputs: the storage chosen from the data, and the rounding (weight_storage.hpp).
#include "anim/weight_storage.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace morphkit {
namespace {

constexpr int kFloat = 5126, kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123;

// The largest code of a normalized type (unsigned: 2^n - 1; signed: 2^(n-1) - 1).
double scaleOf(int type) {
    switch (type) {
        case kByte: return 127.0;
        case kUnsignedByte: return 255.0;
        case kShort: return 32767.0;
        case kUnsignedShort: return 65535.0;
    }
    return 1.0;
}

long codeOf(float v, int type) { return std::lround(double(v) * scaleOf(type)); }

double decoded(long code, int type) {
    const double d = double(code) / scaleOf(type);
    return type == kByte || type == kShort ? std::max(d, -1.0) : d;
}

}  // namespace

WeightStorage chooseWeightStorage(const std::vector<float>& values) {
    WeightStorage s;
    if (values.empty()) return s;
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    if (!(*lo >= -1.0f && *hi <= 1.0f)) return s;  // NaN never gets here (checked before), nor beyond [-1, 1]
    const bool unsignedRange = *lo >= 0.0f;
    const int wide = unsignedRange ? kUnsignedShort : kShort, narrow = unsignedRange ? kUnsignedByte : kByte;
    const double half = unsignedRange ? kUnorm16Rounding : kSnorm16Rounding;
    bool eight = true;
    for (float v : values)
        if (!(std::abs(decoded(codeOf(v, narrow), narrow) - double(v)) <= half)) {
            eight = false;
            break;
        }
    s.componentType = eight ? narrow : wide;
    return s;
}

float storedWeight(float v, WeightStorage s) {
    if (!s.normalized()) return v;
    return float(decoded(codeOf(v, s.componentType), s.componentType));
}

void appendWeights(std::vector<uint8_t>& out, const std::vector<float>& values, WeightStorage s) {
    const size_t at = out.size(), size = s.bytes();
    out.resize(at + values.size() * size);
    uint8_t* p = out.data() + at;
    for (size_t i = 0; i < values.size(); ++i, p += size) {
        if (s.componentType == kFloat) {
            std::memcpy(p, &values[i], 4);
        } else if (size == 2) {
            const long c = codeOf(values[i], s.componentType);
            const uint16_t u = s.componentType == kShort ? uint16_t(int16_t(c)) : uint16_t(c);
            std::memcpy(p, &u, 2);
        } else {
            const long c = codeOf(values[i], s.componentType);
            *p = s.componentType == kByte ? uint8_t(int8_t(c)) : uint8_t(c);
        }
    }
}

}  // namespace morphkit
