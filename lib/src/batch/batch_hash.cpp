// What makes a batch output up to date (docs/batch.md, "Incremental"): SHA-256 over the morphkit
// version, the line's request (its JSON, keys sorted) and every input's bytes, recorded in the
// sidecar OUTPUT.morphkit-hash. A sidecar, not asset.extras: `build` outputs stay byte-identical to
// a plain build's, extract's output is a folder, and checking needs no glTF reader.
#include "batch_internal.hpp"

#include "morphkit/morphkit.hpp"
#include "morphkit/version.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstring>
#include <filesystem>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#include <immintrin.h>
#include "io/input.hpp"
#define MORPHKIT_SHA_NI 1
#endif

namespace fs = std::filesystem;

namespace morphkit::batch {
namespace {

constexpr uint32_t kRound[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5, 0xd807aa98,
    0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
    0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8,
    0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
    0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819,
    0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
    0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
    0xc67178f2};

uint32_t rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

#ifdef MORPHKIT_SHA_NI
// The x86 SHA extensions: 64-byte blocks at about 1.5 GB/s instead of 0.15 GB/s (the hash reads every
// input of every job, 5.4 MB for a sample head with six targets). Intel's reference order of
// sha256rnds2/msg1/msg2, four rounds per step, the message schedule in four registers.
bool haveShaNi() {
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d) || !(b & (1u << 29))) return false;  // SHA
    return __get_cpuid(1, &a, &b, &c, &d) && (c & (1u << 19));                         // SSE4.1
}

__attribute__((target("sha,sse4.1,ssse3"))) void blocksShaNi(uint32_t state[8], const uint8_t* p, size_t n) {
    const __m128i mask = _mm_set_epi64x(0x0c0d0e0f08090a0bULL, 0x0405060700010203ULL);  // big-endian words
    __m128i tmp = _mm_shuffle_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(&state[0])), 0xB1);
    __m128i s1 = _mm_shuffle_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(&state[4])), 0x1B);
    __m128i s0 = _mm_alignr_epi8(tmp, s1, 8);  // ABEF
    s1 = _mm_blend_epi16(s1, tmp, 0xF0);       // CDGH
    for (; n > 0; --n, p += 64) {
        const __m128i abef = s0, cdgh = s1;
        __m128i w[4];
        for (int g = 0; g < 4; ++g)
            w[g] = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * g)), mask);
        for (int g = 0; g < 16; ++g) {
            __m128i msg = _mm_add_epi32(w[g & 3], _mm_loadu_si128(reinterpret_cast<const __m128i*>(&kRound[4 * g])));
            s1 = _mm_sha256rnds2_epu32(s1, s0, msg);
            if (g >= 3 && g <= 14) {
                __m128i& next = w[(g + 1) & 3];
                next = _mm_sha256msg2_epu32(_mm_add_epi32(next, _mm_alignr_epi8(w[g & 3], w[(g - 1) & 3], 4)), w[g & 3]);
            }
            msg = _mm_shuffle_epi32(msg, 0x0E);
            s0 = _mm_sha256rnds2_epu32(s0, s1, msg);
            if (g >= 1 && g <= 12) w[(g - 1) & 3] = _mm_sha256msg1_epu32(w[(g - 1) & 3], w[g & 3]);
        }
        s0 = _mm_add_epi32(s0, abef);
        s1 = _mm_add_epi32(s1, cdgh);
    }
    tmp = _mm_shuffle_epi32(s0, 0x1B);  // FEBA
    s1 = _mm_shuffle_epi32(s1, 0xB1);   // DCHG
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&state[0]), _mm_blend_epi16(tmp, s1, 0xF0));  // DCBA
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&state[4]), _mm_alignr_epi8(s1, tmp, 8));     // HGFE
}
#endif

// `text` without its comment; the first word after `keyword` (mtllib NAME, map_Kd [options] NAME).
std::string lastWord(const std::string& line) {
    const size_t end = line.find_last_not_of(" \t\r");
    if (end == std::string::npos) return {};
    const size_t start = line.find_last_of(" \t", end);
    return line.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

// The files named on lines starting with one of `keywords` (the last word of the line), resolved
// inside `dir` and existing; others are the reader's to warn about.
std::vector<std::string> namedFiles(const std::string& text, const std::vector<std::string>& keywords,
                                    const std::string& dir) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const size_t first = text.find_first_not_of(" \t", start);
        if (first < end) {
            for (const auto& k : keywords) {
                if (text.compare(first, k.size(), k) != 0 || first + k.size() >= end) continue;
                const char after = text[first + k.size()];
                if (after != ' ' && after != '\t') continue;
                const std::string name = lastWord(text.substr(first + k.size(), end - first - k.size()));
                auto p = resolveInside(name, dir, dir, false, "");
                std::error_code ec;
                if (p && fs::is_regular_file(p.value(), ec)) out.push_back(p.value());
            }
        }
        start = end + 1;
    }
    return out;
}

}  // namespace

Sha256::Sha256(bool portable) : portable_(portable) {
    const uint32_t init[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                              0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    std::memcpy(h_, init, sizeof h_);
}

void Sha256::block(const uint8_t* p) {
    uint32_t w[64];
    for (int i = 0; i < 16; ++i)
        w[i] = uint32_t(p[4 * i]) << 24 | uint32_t(p[4 * i + 1]) << 16 | uint32_t(p[4 * i + 2]) << 8 | p[4 * i + 3];
    for (int i = 16; i < 64; ++i) {
        const uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
        const uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
        w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3], e = h_[4], f = h_[5], g = h_[6], h = h_[7];
    for (int i = 0; i < 64; ++i) {
        const uint32_t t1 = h + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + kRound[i] + w[i];
        const uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
        h = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
    }
    h_[0] += a, h_[1] += b, h_[2] += c, h_[3] += d, h_[4] += e, h_[5] += f, h_[6] += g, h_[7] += h;
}

void Sha256::blocks(const uint8_t* p, size_t n) {
#ifdef MORPHKIT_SHA_NI
    static const bool shaNi = haveShaNi();
    if (shaNi && !portable_) return blocksShaNi(h_, p, n);
#endif
    for (; n > 0; --n, p += 64) block(p);
}

void Sha256::add(const void* data, size_t size) {
    const uint8_t* p = static_cast<const uint8_t*>(data);
    total_ += size;
    if (used_ > 0) {  // fill the partial block first
        const size_t n = std::min(size, sizeof buf_ - used_);
        std::memcpy(buf_ + used_, p, n);
        used_ += n, p += n, size -= n;
        if (used_ < sizeof buf_) return;
        blocks(buf_, 1), used_ = 0;
    }
    blocks(p, size / 64);  // whole blocks straight from the caller's bytes
    p += size / 64 * 64, size %= 64;
    std::memcpy(buf_, p, size);
    used_ = size;
}

std::string Sha256::hex() {
    const uint64_t bits = total_ * 8;
    const uint8_t pad = 0x80;
    add(&pad, 1);
    const uint8_t zero = 0;
    while (used_ != 56) add(&zero, 1);
    uint8_t len[8];
    for (int i = 0; i < 8; ++i) len[i] = uint8_t(bits >> (56 - 8 * i));
    add(len, 8);
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (uint32_t v : h_)
        for (int s = 28; s >= 0; s -= 4) out += digits[(v >> s) & 15];
    return out;
}

std::string relativeTo(const std::string& path, const std::string& root) {
    if (root.empty() || path.empty()) return path;
    const std::string prefix = root.back() == '/' ? root : root + "/";
    if (path.compare(0, prefix.size(), prefix) == 0) return path.substr(prefix.size());
    return path;
}

std::vector<std::string> objSideFiles(const std::string& objPath, uint64_t maxBytes) {
    const std::string dir = fs::path(objPath).parent_path().string();
    auto text = readInputText(objPath, maxBytes);
    if (!text) return {};
    std::vector<std::string> out = namedFiles(text.value(), {"mtllib"}, dir);
    const size_t libraries = out.size();
    for (size_t i = 0; i < libraries; ++i) {
        auto mtl = readInputText(out[i], maxBytes);
        if (!mtl) continue;
        const std::string mtlDir = fs::path(out[i]).parent_path().string();
        for (const auto& t : namedFiles(mtl.value(), {"map_Kd", "map_Ka", "map_Ks", "map_d", "map_Bump", "bump", "norm"}, mtlDir))
            out.push_back(t);
    }
    return out;
}

// The files a timeline names (capture takes and maps, speech files and maps, relative to it): the
// build reads them, so a change to one must rebuild. Not a timeline, or unreadable: none (the job
// itself reports the error).
std::vector<std::string> timelineSideFiles(const std::string& path, uint64_t maxBytes) {
    auto text = readInputText(path, maxBytes);
    if (!text) return {};
    const auto doc = nlohmann::json::parse(text.value(), nullptr, false);
    if (!doc.is_object() || !doc.contains("clips") || !doc["clips"].is_array()) return {};
    const fs::path dir = fs::path(path).parent_path();
    std::vector<std::string> out;
    for (const auto& clip : doc["clips"]) {
        if (!clip.is_object()) continue;
        for (const char* key : {"capture", "captureMap", "speech", "speechMap"})
            if (clip.contains(key) && clip[key].is_string()) out.push_back((dir / clip[key].get<std::string>()).string());
    }
    return out;
}

// The buffers and images a .gltf input names, with their bytes as readGltfBundle reads them
// (under the path policy): an edit reads them, so they count. Refused ones are the job's error.
void addGltfSideFiles(Sha256& sha, const std::string& path, const Limits& limits) {
    std::string ext = fs::path(path).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".gltf") return;
    Diagnostics diag;
    auto bundle = readGltfBundle(path, limits, diag);
    if (!bundle) return;
    for (const auto& r : bundle.value().resources)
        if (!r.refused) {
            sha.add(r.uri + "\n" + std::to_string(r.bytes.size()) + "\n");
            sha.add(r.bytes.data(), r.bytes.size());
        }
}

}  // namespace morphkit::batch

namespace morphkit {

Result<std::string> jobHash(const BatchJob& job) {
    batch::Sha256 sha;
    sha.add(std::string("morphkit ") + kVersion + "\n");
    sha.add(job.requestKey + "\n");
    std::vector<std::string> files = job.inputs;
    // The neutral's material libraries and textures are read by the build: they count too.
    if (job.command == BatchCommand::Build && !job.build.build.neutral.empty())
        for (const auto& f : batch::objSideFiles(job.build.build.neutral, job.build.build.build.limits.maxSideFileBytes))
            files.push_back(f);
    for (const auto& f : files) {
        auto bytes = readInputFile(f, uint64_t(1) << 40);  // the job's own limits apply when it runs
        if (!bytes) return bytes.error();
        sha.add(batch::relativeTo(f, job.root) + "\n" + std::to_string(bytes.value().size()) + "\n");
        sha.add(bytes.value().data(), bytes.value().size());
    }
    // What the named inputs name in turn: a timeline's takes and maps (one that cannot be read is
    // hashed as missing: the job reports it), a .gltf's buffers and images.
    const Limits limits = job.build.build.build.limits;
    for (const auto& f : files) {
        for (const auto& t : batch::timelineSideFiles(f, limits.maxSideFileBytes)) {
            auto bytes = readInputFile(t, uint64_t(1) << 40);
            sha.add(batch::relativeTo(t, job.root) + "\n" + (bytes ? std::to_string(bytes.value().size()) : "missing") + "\n");
            if (bytes) sha.add(bytes.value().data(), bytes.value().size());
        }
        batch::addGltfSideFiles(sha, f, limits);
    }
    return sha.hex();
}

}  // namespace morphkit
