// The KHR_meshopt_compression vertex codec decoder (versions 0 and 1) and the COLOR filter,
// written from the extension's Appendix A and B. Files come from other tools, so every read is
// bounds-checked against the stream's end: a corrupt stream is an error, never an out-of-bounds
// read. Sizes are in bytes.
#include "compress/meshopt_v1.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace morphkit {
namespace {

Error invalid(const std::string& message) {
    return Error{ErrorKind::Input, "", 0, message, "the file is damaged or was not written to the extension's specification"};
}

std::string hex(unsigned v) {
    char s[8];
    std::snprintf(s, sizeof s, "0x%02x", v & 0xffu);
    return s;
}

uint8_t unzigzag8(uint8_t v) { return uint8_t((v & 1) ? ~(v >> 1) : (v >> 1)); }
uint16_t unzigzag16(uint16_t v) { return uint16_t((v & 1) ? ~(v >> 1) : (v >> 1)); }
uint32_t rotateRight(uint32_t v, unsigned r) { return r == 0 ? v : (v >> r) | (v << (32 - r)); }

// Bit lengths per header value: version 0, version 1 control 0, version 1 control 1.
constexpr int kBits[3][4] = {{0, 2, 4, 8}, {0, 1, 2, 4}, {1, 2, 4, 8}};

// One group of 16 deltas at `bits` per delta from [p, end) into d; false when the stream ends first.
bool readGroup(int bits, const uint8_t*& p, const uint8_t* end, uint8_t* d) {
    if (bits == 0) {
        std::memset(d, 0, 16);
        return true;
    }
    const size_t packed = size_t(2 * bits);  // 16 x bits / 8
    if (size_t(end - p) < packed) return false;
    if (bits == 8) {
        std::memcpy(d, p, 16);
        p += 16;
        return true;
    }
    const uint8_t* bitsAt = p;
    p += packed;
    const unsigned sentinel = (1u << bits) - 1;
    for (unsigned m = 0; m < 16; ++m) {
        const unsigned shift = bits == 1 ? (m & 7) : bits == 2 ? 6 - 2 * (m & 3) : 4 - 4 * (m & 1);
        const unsigned v = (bitsAt[m * unsigned(bits) / 8] >> shift) & sentinel;
        if (v == sentinel) {
            if (p == end) return false;
            d[m] = *p++;
        } else {
            d[m] = uint8_t(v);
        }
    }
    return true;
}

// Adds the block's deltas (deltas[k * span + i]) onto `last` element by element, writing `out`.
void applyDeltas(const uint8_t* deltas, size_t span, size_t n, size_t stride, const uint8_t* channel, uint8_t* last,
                 uint8_t* out) {
    for (size_t i = 0; i < n; ++i) {
        for (size_t c = 0; c < stride / 4; ++c) {
            uint8_t* l = last + 4 * c;
            const uint8_t* d = deltas + 4 * c * span + i;  // byte j of the delta: d[j * span]
            const unsigned mode = channel[c] & 15;
            if (mode == 0) {
                for (size_t j = 0; j < 4; ++j) l[j] = uint8_t(l[j] + unzigzag8(d[j * span]));
            } else if (mode == 1) {
                for (size_t h = 0; h < 4; h += 2) {
                    const uint16_t delta = unzigzag16(uint16_t(d[h * span] | d[(h + 1) * span] << 8));
                    const uint16_t v = uint16_t((l[h] | l[h + 1] << 8) + delta);
                    l[h] = uint8_t(v & 0xff);
                    l[h + 1] = uint8_t(v >> 8);
                }
            } else {
                uint32_t x = 0, v = 0;
                for (size_t j = 0; j < 4; ++j) {
                    x |= uint32_t(d[j * span]) << (8 * j);
                    v |= uint32_t(l[j]) << (8 * j);
                }
                v ^= rotateRight(x, channel[c] >> 4);
                for (size_t j = 0; j < 4; ++j) l[j] = uint8_t(v >> (8 * j));
            }
        }
        std::memcpy(out + i * stride, last, stride);
    }
}

}  // namespace

Result<Unit> decodeVertexStream(uint8_t* out, size_t count, size_t stride, const uint8_t* src, size_t srcBytes) {
    if (stride == 0 || stride % 4 != 0 || stride > 256)
        return invalid("byteStride " + std::to_string(stride) + " is not a multiple of 4 in 4..256");
    if (srcBytes == 0) return invalid("the compressed stream is empty");
    if (src[0] != 0xa0 && src[0] != 0xa1)
        return invalid("the stream's header byte is " + hex(src[0]) + ", not 0xa1 or 0xa0 (vertex codec version 1 or 0)");
    const int version = src[0] & 15;
    const size_t channels = stride / 4;
    const size_t tail = stride + (version == 1 ? channels : 0);
    const size_t tailPadded = std::max(tail, size_t(version == 1 ? 24 : 32));
    if (srcBytes < 1 + tailPadded)
        return invalid("the stream has " + std::to_string(srcBytes) + " bytes, fewer than its header and its " +
                       std::to_string(tailPadded) + "-byte tail");
    const uint8_t* end = src + srcBytes - tailPadded;  // the attribute blocks end here
    const uint8_t* tailAt = src + srcBytes - tail;
    uint8_t channel[64] = {0};
    for (size_t c = 0; version == 1 && c < channels; ++c) {
        channel[c] = tailAt[stride + c];
        const unsigned mode = channel[c] & 15;
        if (mode > 2 || (mode < 2 && (channel[c] >> 4) != 0))
            return invalid("channel " + std::to_string(c) + " has mode byte " + hex(channel[c]) +
                           ", not a defined channel mode (0, 1, or 2 with a rotation)");
    }
    uint8_t last[256];
    std::memcpy(last, tailAt, stride);

    const size_t block = std::min((size_t(8192) / stride) & ~size_t(15), size_t(256));
    std::vector<uint8_t> deltas(stride * block);
    const uint8_t* p = src + 1;
    for (size_t start = 0; start < count; start += block) {
        const size_t n = std::min(block, count - start), groups = (n + 15) / 16, span = groups * 16;
        auto truncated = [&]() {
            return invalid("the stream ends inside the attribute block of elements " + std::to_string(start) + ".." +
                           std::to_string(start + n - 1) + ": it is truncated, or count (" + std::to_string(count) +
                           ") is more than it holds");
        };
        const uint8_t* control = p;
        if (version == 1) {
            if (size_t(end - p) < channels) return truncated();
            p += channels;
        }
        for (size_t k = 0; k < stride; ++k) {
            uint8_t* d = deltas.data() + k * span;
            const int mode = version == 1 ? (control[k / 4] >> (2 * (k % 4))) & 3 : 0;
            if (mode == 2) {  // all deltas zero
                std::memset(d, 0, span);
                continue;
            }
            if (mode == 3) {  // literal: n delta bytes, no header
                if (size_t(end - p) < n) return truncated();
                std::memcpy(d, p, n);
                p += n;
                continue;
            }
            const size_t header = (groups + 3) / 4;
            if (size_t(end - p) < header) return truncated();
            const uint8_t* headerAt = p;
            p += header;
            for (size_t g = 0; g < groups; ++g) {
                const int bits = kBits[version == 1 ? mode + 1 : 0][(headerAt[g / 4] >> (2 * (g % 4))) & 3];
                if (!readGroup(bits, p, end, d + g * 16)) return truncated();
            }
        }
        applyDeltas(deltas.data(), span, n, stride, channel, last, out + start * stride);
    }
    if (p != end)
        return invalid(std::to_string(end - p) + " bytes are left between the attribute data and the tail: the "
                       "stream is damaged, or count (" + std::to_string(count) + ") is less than it holds");
    return Unit{};
}

void decodeFilterColor(uint8_t* data, size_t count, size_t stride) {
    const bool wide = stride == 8;  // 16-bit components, else 8-bit
    const float maxOut = wide ? 65535.0f : 255.0f;
    auto get = [&](size_t i, int c) -> int {
        if (!wide) return data[4 * i + size_t(c)];
        return data[8 * i + 2 * size_t(c)] | data[8 * i + 2 * size_t(c) + 1] << 8;
    };
    auto put = [&](size_t i, int c, float v) {
        // Valid input stays in range; damaged input is clamped rather than undefined.
        const long r = std::lround(std::min(std::max(v, 0.0f), maxOut));
        if (!wide) {
            data[4 * i + size_t(c)] = uint8_t(r);
        } else {
            data[8 * i + 2 * size_t(c)] = uint8_t(r & 0xff);
            data[8 * i + 2 * size_t(c) + 1] = uint8_t(r >> 8);
        }
    };
    const int signBit = wide ? 0x8000 : 0x80;
    for (size_t i = 0; i < count; ++i) {
        const int y = get(i, 0), alpha = get(i, 3);
        const int co = (get(i, 1) ^ signBit) - signBit, cg = (get(i, 2) ^ signBit) - signBit;  // sign-extend
        int msb = -1;
        for (int b = wide ? 15 : 7; b >= 0 && msb < 0; --b)
            if (alpha & (1 << b)) msb = b;
        const int as = (1 << (msb + 1)) - 1;  // K bits of 1s; 0 for alpha 0 (invalid input)
        if (as == 0) {
            for (int c = 0; c < 4; ++c) put(i, c, 0.0f);
            continue;
        }
        const int r = y + co - cg, g = y + cg, b = y - co - cg;
        int a = alpha & (as >> 1);
        a = (a << 1) | (a & 1);
        const float ss = maxOut / float(as);
        put(i, 0, float(r) * ss);
        put(i, 1, float(g) * ss);
        put(i, 2, float(b) * ss);
        put(i, 3, float(a) * ss);
    }
}

}  // namespace morphkit
