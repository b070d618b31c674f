// Internal: the KHR_meshopt_compression vertex codec (ATTRIBUTES mode, versions 0 and 1) and the
// COLOR filter, written from the extension's Appendix A and B; Debian's meshoptimizer 0.18 knows
// version 0 only. Encoder: meshopt_v1_encode.cpp; decoder and filter: meshopt_v1_decode.cpp.
#pragma once

#include "morphkit/types.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace morphkit {

// `count` elements of `stride` bytes (a multiple of 4 in 4..256) as a version 1 stream: header
// 0xa1, attribute blocks, tail. Channel modes (byte deltas, 2-byte deltas, rotated 4-byte XOR) are
// chosen per 4-byte channel for the whole stream and control modes per byte and block, each the
// one that stores fewest bytes. Deterministic: same input, same bytes.
std::vector<uint8_t> encodeVertexStreamV1(const uint8_t* data, size_t count, size_t stride);

// Decodes a version 0 (0xa0) or 1 (0xa1) stream of exactly `srcBytes` into `out` (count x stride
// bytes). Never reads outside [src, src + srcBytes) nor writes outside `out`; a stream that is
// short, has bytes left over before its tail, a bad header or an undefined channel mode is an
// Input error saying which.
Result<Unit> decodeVertexStream(uint8_t* out, size_t count, size_t stride, const uint8_t* src, size_t srcBytes);

// Undoes the COLOR filter (YCoCg, Appendix B filter 4) in place; stride 4 (8-bit) or 8 (16-bit).
void decodeFilterColor(uint8_t* data, size_t count, size_t stride);

}  // namespace morphkit
