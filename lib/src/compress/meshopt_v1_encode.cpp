// The KHR_meshopt_compression vertex codec, version 1, encoder: written from the extension's
// Appendix A ("Mode 0: attributes"). A stream is the header byte 0xa1, attribute blocks of up to
// 256 elements (each: 2-bit control mode per byte position, then one data block per byte
// position), zero padding and the tail (baseline element, one channel mode byte per 4 bytes).
// Sizes are in bytes throughout.
#include "compress/meshopt_v1.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>

namespace morphkit {
namespace {

constexpr size_t kNever = std::numeric_limits<size_t>::max() / 4;  // cost of an encoding that cannot hold the data
constexpr size_t kTailMinV1 = 24;  // the tail is padded to this many bytes (version 1)

// Elements per attribute block: min((8192 / stride) & ~15, 256) (Appendix A).
size_t blockElements(size_t stride) { return std::min((size_t(8192) / stride) & ~size_t(15), size_t(256)); }

uint8_t zigzag8(uint8_t v) { return uint8_t((v & 0x80) ? ~(v << 1) : (v << 1)); }
uint16_t zigzag16(uint16_t v) { return uint16_t((v & 0x8000) ? ~(v << 1) : (v << 1)); }
uint32_t rotateLeft(uint32_t v, unsigned r) { return r == 0 ? v : (v << r) | (v >> (32 - r)); }

uint32_t load32(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }

// The delta bytes of one 4-byte channel (byte offset `at` in the element) for every element, the
// first against `baseline`: out[j * count + i] is byte j of element i's delta. `mode` is the
// channel mode byte: 0 byte deltas, 1 two-byte deltas, 2 | r << 4 XOR rotated left by r (the
// decoder XORs the delta rotated right by r onto the previous value).
void channelDeltas(const uint8_t* data, size_t count, size_t stride, size_t at, uint8_t mode, const uint8_t* baseline,
                   uint8_t* out) {
    const uint8_t* prev = baseline + at;
    for (size_t i = 0; i < count; ++i) {
        const uint8_t* cur = data + i * stride + at;
        uint8_t d[4];
        if ((mode & 15) == 0) {
            for (int j = 0; j < 4; ++j) d[j] = zigzag8(uint8_t(cur[j] - prev[j]));
        } else if ((mode & 15) == 1) {
            for (int h = 0; h < 4; h += 2) {
                const uint16_t v = uint16_t(cur[h] | cur[h + 1] << 8), p = uint16_t(prev[h] | prev[h + 1] << 8);
                const uint16_t z = zigzag16(uint16_t(v - p));
                d[h] = uint8_t(z & 0xff);
                d[h + 1] = uint8_t(z >> 8);
            }
        } else {
            const uint32_t x = rotateLeft(load32(cur) ^ load32(prev), unsigned(mode >> 4));
            for (int j = 0; j < 4; ++j) d[j] = uint8_t(x >> (8 * j));
        }
        for (int j = 0; j < 4; ++j) out[size_t(j) * count + i] = d[j];
        prev = cur;
    }
}

// Bytes of one group of 16 deltas at each bit length: sentinel encodings store 16 x bits / 8
// bytes plus one byte per delta >= the sentinel (2^bits - 1); 0 bits only holds all-zero groups.
struct GroupCost {
    size_t bits0, bits1, bits2, bits4;  // bits8 is always 16
};

GroupCost groupCost(const uint8_t* d, size_t n) {  // n <= 16 real deltas, the rest count as 0
    size_t ge1 = 0, ge3 = 0, ge15 = 0;
    for (size_t m = 0; m < n; ++m) {
        ge1 += d[m] >= 1;
        ge3 += d[m] >= 3;
        ge15 += d[m] >= 15;
    }
    return {ge1 == 0 ? 0 : kNever, 2 + ge1, 4 + ge3, 8 + ge15};
}

// Header bit value of a group for a control mode (0: bit lengths {0,1,2,4}; 1: {1,2,4,8}) and the
// bits it means; the cheapest, the shorter bit length on a tie.
std::pair<int, int> groupChoice(const GroupCost& c, int control) {
    const std::array<size_t, 4> cost = control == 0 ? std::array<size_t, 4>{c.bits0, c.bits1, c.bits2, c.bits4}
                                                    : std::array<size_t, 4>{c.bits1, c.bits2, c.bits4, 16};
    static const int kBits[2][4] = {{0, 1, 2, 4}, {1, 2, 4, 8}};
    int best = 0;
    for (int m = 1; m < 4; ++m)
        if (cost[size_t(m)] < cost[size_t(best)]) best = m;
    return {best, kBits[control][best]};
}

size_t groupBytes(const GroupCost& c, int bits) {
    return bits == 0 ? c.bits0 : bits == 1 ? c.bits1 : bits == 2 ? c.bits2 : bits == 4 ? c.bits4 : 16;
}

// The control mode storing the `n` deltas of one byte position in one block in fewest bytes
// (0, 1: sentinel groups; 2: all zero; 3: literal), and that size.
std::pair<int, size_t> bestControl(const uint8_t* d, size_t n) {
    const size_t groups = (n + 15) / 16, header = (groups + 3) / 4;
    size_t c0 = header, c1 = header;
    bool zero = true;
    for (size_t g = 0; g < groups; ++g) {
        const GroupCost c = groupCost(d + g * 16, std::min<size_t>(16, n - g * 16));
        zero = zero && c.bits0 == 0;
        c0 += groupBytes(c, groupChoice(c, 0).second);
        c1 += groupBytes(c, groupChoice(c, 1).second);
    }
    std::pair<int, size_t> best{2, zero ? 0 : kNever};
    if (c0 < best.second) best = {0, c0};
    if (c1 < best.second) best = {1, c1};
    if (n < best.second) best = {3, n};
    return best;
}

// One data block: `n` deltas of one byte position in one block, in control mode 0 or 1.
void writeSentinelBlock(const uint8_t* d, size_t n, int control, std::vector<uint8_t>& out) {
    const size_t groups = (n + 15) / 16;
    const size_t headerAt = out.size();
    out.resize(out.size() + (groups + 3) / 4, 0);
    for (size_t g = 0; g < groups; ++g) {
        uint8_t group[16] = {0};
        std::memcpy(group, d + g * 16, std::min<size_t>(16, n - g * 16));
        const auto [mode, bits] = groupChoice(groupCost(group, 16), control);
        out[headerAt + g / 4] |= uint8_t(mode << (2 * (g % 4)));
        if (bits == 0) continue;
        if (bits == 8) {
            out.insert(out.end(), group, group + 16);
            continue;
        }
        const unsigned sentinel = (1u << bits) - 1;
        const size_t packedAt = out.size();
        out.resize(out.size() + size_t(2 * bits), 0);
        for (unsigned m = 0; m < 16; ++m) {
            const unsigned v = std::min<unsigned>(group[m], sentinel);
            // 1-bit: least significant bit first; 2- and 4-bit: most significant first (Appendix A).
            const unsigned shift = bits == 1 ? (m & 7) : bits == 2 ? 6 - 2 * (m & 3) : 4 - 4 * (m & 1);
            out[packedAt + m * unsigned(bits) / 8] |= uint8_t(v << shift);
        }
        for (unsigned m = 0; m < 16; ++m)
            if (group[m] >= sentinel) out.push_back(group[m]);
    }
}

// The channel mode byte for channel `c` that stores its deltas in fewest bytes over the whole stream.
uint8_t chooseChannelMode(const uint8_t* data, size_t count, size_t stride, size_t c, const uint8_t* baseline,
                          std::vector<uint8_t>& scratch) {
    const size_t block = blockElements(stride);
    uint8_t best = 0;
    size_t bestBytes = kNever;
    for (unsigned candidate = 0; candidate < 18; ++candidate) {
        const uint8_t mode = candidate < 2 ? uint8_t(candidate) : uint8_t(2 | (candidate - 2) << 4);
        channelDeltas(data, count, stride, 4 * c, mode, baseline, scratch.data());
        size_t bytes = 0;
        for (size_t j = 0; j < 4 && bytes < bestBytes; ++j)
            for (size_t start = 0; start < count; start += block)
                bytes += bestControl(scratch.data() + j * count + start, std::min(block, count - start)).second;
        if (bytes < bestBytes) {
            bestBytes = bytes;
            best = mode;
        }
    }
    return best;
}

}  // namespace

std::vector<uint8_t> encodeVertexStreamV1(const uint8_t* data, size_t count, size_t stride) {
    const size_t channels = stride / 4, block = blockElements(stride);
    std::vector<uint8_t> baseline(stride, 0);  // the first element: its delta is zero
    if (count > 0) std::memcpy(baseline.data(), data, stride);

    // deltas[(4c + j) * count + i]: byte j of channel c's delta of element i.
    std::vector<uint8_t> deltas(stride * count), scratch(4 * count);
    std::vector<uint8_t> modes(channels);
    for (size_t c = 0; c < channels; ++c) {
        modes[c] = chooseChannelMode(data, count, stride, c, baseline.data(), scratch);
        channelDeltas(data, count, stride, 4 * c, modes[c], baseline.data(), deltas.data() + 4 * c * count);
    }

    std::vector<uint8_t> out{0xa1};
    for (size_t start = 0; start < count; start += block) {
        const size_t n = std::min(block, count - start);
        std::vector<int> control(stride);
        const size_t controlAt = out.size();
        out.resize(out.size() + channels, 0);
        for (size_t k = 0; k < stride; ++k) {
            control[k] = bestControl(deltas.data() + k * count + start, n).first;
            out[controlAt + k / 4] |= uint8_t(control[k] << (2 * (k % 4)));
        }
        for (size_t k = 0; k < stride; ++k) {
            const uint8_t* d = deltas.data() + k * count + start;
            if (control[k] == 3) out.insert(out.end(), d, d + n);
            else if (control[k] != 2) writeSentinelBlock(d, n, control[k], out);
        }
    }
    const size_t tail = stride + channels;
    if (tail < kTailMinV1) out.resize(out.size() + kTailMinV1 - tail, 0);
    out.insert(out.end(), baseline.begin(), baseline.end());
    out.insert(out.end(), modes.begin(), modes.end());
    return out;
}

}  // namespace morphkit
