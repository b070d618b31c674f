// Stage 1a: OBJ text -> geometry, in one pass over the bytes (no per-line copies, no streams).
// It follows tinyobjloader's reading of valid files exactly (tests/obj_reader_test.cpp runs both over
// every OBJ we have): lines end at \n, \r\n or \r; leading blanks skipped; `#` comments; `v x y z
// [w | r g b]` (only x y z kept), `vt u [v [w]]`, `vn x y z`; `f` corners v, v/vt, v//vn, v/vt/vn with
// negative indices relative to the elements read so far; `usemtl NAME` (first word), `mtllib` names;
// everything else (o, g, s, l, p, vp, ...) ignored. Where tinyobjloader silently reads nonsense
// (an index that overflows int, "1e39", "nan", "1,5", a word for a number) this is an error at its line.
#include "obj_parse.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <optional>
#include "io/input.hpp"

namespace morphkit::obj {
namespace {

bool isBlank(char c) { return c == ' ' || c == '\t'; }

const char* skipBlanks(const char* p, const char* end) {
    while (p < end && isBlank(*p)) ++p;
    return p;
}

const char* tokenEnd(const char* p, const char* end) {
    while (p < end && !isBlank(*p)) ++p;
    return p;
}

// std::from_chars for int, with the common case (plain digits, at most 9) done inline: faces are
// most of a mesh's text and this runs once per corner index.
std::from_chars_result parseIndex(const char* b, const char* end, int& v) {
    const char* q = b;
    int x = 0;
    while (q < end && q - b < 9 && unsigned(*q - '0') < 10) x = x * 10 + (*q++ - '0');
    if (q > b && (q == end || unsigned(*q - '0') >= 10)) {
        v = x;
        return {q, std::errc()};
    }
    return std::from_chars(b, end, v);  // signs, 10+ digits (overflow), not a number
}

}  // namespace

// Clinger's fast path: a plain decimal [-]digits[.digits] whose digits, read as one integer m, stay
// below 2^24 with at most 10 after the point is m / 10^k with both operands exact floats, and one
// IEEE division rounds it correctly: the same float std::from_chars gives, in a few nanoseconds.
// OBJ exporters write "%f"-style numbers (6 decimals), so nearly every coordinate takes it.
bool parseDecimalFast(const char* b, const char* e, float& x) {
    static constexpr float kPow10[11] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 1e7f, 1e8f, 1e9f, 1e10f};
    const bool negative = b < e && *b == '-';
    const char* p = b + negative;
    uint32_t m = 0;
    int digits = 0, decimals = 0;
    for (; p < e && unsigned(*p - '0') < 10 && digits < 9; ++p, ++digits) m = m * 10 + uint32_t(*p - '0');
    if (digits == 0) return false;
    if (p < e && *p == '.') {
        const char* q = ++p;
        for (; p < e && unsigned(*p - '0') < 10 && digits < 9; ++p, ++digits) m = m * 10 + uint32_t(*p - '0');
        decimals = int(p - q);
        if (decimals == 0) return false;  // "1." is left to from_chars
    }
    if (p != e || m >= (uint32_t(1) << 24) || decimals > 10) return false;
    const float v = float(m) / kPow10[decimals];
    x = negative ? -v : v;
    return true;
}

namespace {

// Eight ASCII bytes, the first in the lowest byte: how many leading ones are digits (0..8).
// Per byte, b - '0' is below 10 exactly for digits; a borrow or carry out of a non-digit byte only
// reaches later bytes, so the count is exact.
inline int leadingDigits(uint64_t v) {
    const uint64_t t = v - 0x3030303030303030ull;
    const uint64_t notDigit = (t | (t + 0x7676767676767676ull)) & 0x8080808080808080ull;
    return notDigit == 0 ? 8 : __builtin_ctzll(notDigit) >> 3;
}

// The value of the first n (1..8) digits of v (fast_float's parse_eight_digits_unrolled, after
// shifting the n digits to the top and filling the bottom with '0's).
inline uint32_t digitsValue(uint64_t v, int n) {
    if (n < 8) v = (v << (8 * (8 - n))) | (0x3030303030303030ull >> (8 * n));
    v -= 0x3030303030303030ull;
    v = (v * 10) + (v >> 8);
    v = (((v & 0x000000FF000000FFull) * 0x000F424000000064ull) +
         (((v >> 16) & 0x000000FF000000FFull) * 0x0000271000000001ull)) >> 32;
    return uint32_t(v);
}

uint64_t load8(const char* p) {
    uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
}

// parseDecimalFast without finding the token's end first: the digits are taken eight at a time.
// Inlined into the scanner's number loop (once per coordinate); parseDecimalAt is the same, callable.
inline __attribute__((always_inline)) const char* decimalAt(const char* p, const char* end, const char* readable,
                                                           float& x) {
    static constexpr float kPow10[10] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 1e7f, 1e8f, 1e9f};
    static constexpr uint32_t kScale[10] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000,
                                            1000000000};
    const bool negative = p < end && *p == '-';
    const char* q = p + negative;
    // The whole part digit by digit (it is short: "-2.482510"), the decimals eight at a time.
    const char* r = q;
    uint32_t m = 0;
    while (r < end && unsigned(*r - '0') < 10 && r - q < 8) m = m * 10 + uint32_t(*r++ - '0');
    const int whole = int(r - q);
    if (whole == 0 || whole == 8) return nullptr;
    int decimals = 0;
    if (r < end && *r == '.') {
        const char* f = r + 1;
        if (readable - f < 8) return nullptr;
        decimals = std::min<long>(leadingDigits(load8(f)), end - f);
        if (decimals == 0 || whole + decimals > 9) return nullptr;
        m = m * kScale[decimals] + digitsValue(load8(f), decimals);
        r = f + decimals;
    }
    if ((r != end && !isBlank(*r)) || m >= (uint32_t(1) << 24)) return nullptr;
    const float v = float(m) / kPow10[decimals];
    x = negative ? -v : v;
    return r;
}

}  // namespace

const char* parseDecimalAt(const char* p, const char* end, const char* readable, float& x) {
    return decimalAt(p, end, readable, x);
}

namespace {

// A number token's value, parsed as from_chars does (correctly rounded to float) but also taking a
// leading '+' as tinyobjloader does. Underflow reads as (signed) zero, as tinyobjloader's does.
enum class NumberStatus { Ok, Malformed, Overflow };
NumberStatus parseFloat(const char* s, const char* e, float& x) {
    const char* b = s + (*s == '+');
    if (b == e || *b == '+' || (b != s && *b == '-')) return NumberStatus::Malformed;
    if (parseDecimalFast(b, e, x)) return NumberStatus::Ok;
    auto [ptr, ec] = std::from_chars(b, e, x, std::chars_format::general);
    if (ec == std::errc() && ptr == e) return NumberStatus::Ok;
    if (ec != std::errc::result_out_of_range || ptr != e) return NumberStatus::Malformed;
    double d = 0;
    const std::errc dec = std::from_chars(b, e, d, std::chars_format::general).ec;
    // Out of double's range too: tiny when the exponent is negative (1e-400), else too large.
    const char* exp = b;
    while (exp < e && *exp != 'e' && *exp != 'E') ++exp;
    const bool tiny = dec == std::errc() ? std::abs(d) < 1.0 : (exp + 1 < e && exp[1] == '-');
    if (!tiny) return NumberStatus::Overflow;
    x = dec == std::errc() ? float(d) : (*b == '-') ? -0.0f : 0.0f;
    return NumberStatus::Ok;
}

// The neutral's face text kept for the byte comparison (ObjFile::faceText): enough for rigs like
// ICT's (1.2 MB), small next to a build's other memory; a larger mesh reads its targets' faces
// by parsing them, as before.
constexpr size_t kFaceTextBudget = size_t(8) << 20;

struct Scanner {
    const std::string& path;
    const ScanOptions& options;
    ObjFile& out;
    Diagnostics& diag;
    ObjScan scan;
    std::optional<Error> error;
    size_t texcoordCount = 0;  // `vt` lines so far (parsed, or only counted for geometryOnly)
    int maxIndex[3] = {-1, -1, -1};  // largest 0-based position, texcoord, normal index used
    // Target mode (scanTargetAgainst): faces are compared with the neutral's as they are read, not
    // stored; only each corner's normal index is kept. At the first difference `diverged` is set and
    // the scan stops: the caller reads the file again in full, for the exact message.
    const ObjFile* against = nullptr;
    std::vector<int>* cornerNormal = nullptr;  // stays empty while every corner has the neutral's vn
    bool ownNormals = false;                   // some corner's vn differs: cornerNormal holds them all
    bool textFaces = false;                    // some face was taken from the neutral's faceText
    size_t face = 0;
    bool diverged = false;
    bool keepFaceText = false;  // neutral mode: ObjFile::faceText is being filled
    // Bytes may be read (never used) up to here, past the line being scanned: numbers are read
    // eight digits at a time. The end of the text, or of the block buffer it sits in.
    const char* readable = nullptr;
    float maxCoordinate = float(options.maxCoordinate);

    bool fail(int line, std::string message, std::string advice) {
        error = Error{ErrorKind::Input, path, line, std::move(message), std::move(advice)};
        return false;
    }

    // Reads `count` numbers of a `kind` line into x[]; the first `required` must be there, the
    // others default to 0 as in tinyobjloader (`vt u` means v = 0). Anything after is ignored.
    bool numbers(const char* p, const char* end, int line, const char* kind, int count, int required, float* x) {
        for (int k = 0; k < count; ++k) {
            p = skipBlanks(p, end);
            if (const char* r = decimalAt(p, end, readable, x[k]); r && std::abs(x[k]) <= maxCoordinate) {
                p = r;  // the common case: a plain decimal, finite and within the limit
                continue;
            }
            const char* e = tokenEnd(p, end);
            x[k] = 0.0f;
            if (p == e) {
                if (k < required)
                    return fail(line, std::string("'") + kind + "' line has " + std::to_string(k) +
                                          " number(s), it needs " + std::to_string(required),
                                "write each '" + std::string(kind) + "' line with its coordinates");
                continue;
            }
            const NumberStatus st = parseFloat(p, e, x[k]);
            if (st == NumberStatus::Malformed)
                return fail(line, "'" + std::string(p, e) + "' is not a number",
                            "write plain decimal numbers such as -1.25e-3");
            if (st == NumberStatus::Overflow || !std::isfinite(x[k]) || std::abs(x[k]) > maxCoordinate)
                return fail(line, "coordinate " + std::string(p, e) + " is not finite or larger than " + limitText(),
                            "fix the exporter's output; coordinates beyond the limit are refused "
                            "(Limits::maxCoordinate, docs/limits.md)");
            p = e;
        }
        return true;
    }

    std::string limitText() const {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", options.maxCoordinate);
        return buf;
    }

    // One index of a corner: 1-based or negative (relative to the `count` elements read so far).
    bool index(const char*& p, const char* end, int line, int count, int kind, int& out0) {
        static const char* const names[3] = {"vertex", "texture coordinate", "normal"};
        const char* b = p + (p < end && *p == '+');
        int v = 0;
        auto [ptr, ec] = parseIndex(b, end, v);
        if (ec == std::errc::result_out_of_range)
            return fail(line, std::string(names[kind]) + " index " + std::string(p, ptr) + " is out of range",
                        "indices must be between 1 and the number of elements in the file");
        if (ec != std::errc() || (b != p && *b == '-'))
            return fail(line, "face corner '" + std::string(p, tokenEnd(p, end)) + "' is not v, v/vt, v//vn or v/vt/vn",
                        "write face corners as 1-based (or negative) whole numbers");
        if (v == 0)
            return fail(line, std::string(names[kind]) + " index 0 in a face: OBJ indices start at 1",
                        "indices must be between 1 and the number of elements (or negative, counting back)");
        if (v < 0) dropFaceText();  // relative indices mean different corners after different counts
        out0 = v > 0 ? v - 1 : count + v;
        if (out0 < 0)
            return fail(line, std::string(names[kind]) + " index " + std::to_string(v) + " points before the first one (" +
                                  std::to_string(count) + " read so far)",
                        "negative indices count back from the last element read");
        if (out0 > maxIndex[kind]) maxIndex[kind] = out0;
        p = ptr;
        return true;
    }

    // v, v/vt, v//vn or v/vt/vn, ending at a blank or the end of the line.
    bool corner(const char*& p, const char* end, int line, ObjCorner& c) {
        const char* start = p;
        const int np = int(out.positions.size()), nt = int(texcoordCount), nn = int(out.normals.size());
        if (!index(p, end, line, np, 0, c.position)) return false;
        if (p < end && *p == '/') {
            ++p;
            if (p < end && *p != '/' && !index(p, end, line, nt, 1, c.texcoord)) return false;
            if (p < end && *p == '/') {
                ++p;
                if (!index(p, end, line, nn, 2, c.normal)) return false;
            } else if (p[-1] == '/') {
                return fail(line, "face corner '" + std::string(start, tokenEnd(start, end)) + "' is incomplete",
                            "write face corners as v, v/vt, v//vn or v/vt/vn");
            }
        }
        if (p < end && !isBlank(*p))
            return fail(line, "face corner '" + std::string(start, tokenEnd(start, end)) + "' is not v, v/vt, v//vn or v/vt/vn",
                        "write face corners as 1-based (or negative) whole numbers");
        return true;
    }

    bool diverge() {
        diverged = true;
        return false;
    }

    void startFaces() {
        out.faceStart.assign(1, 0);
        keepFaceText = options.keepFaceText;
        out.faceText.clear();
        out.faceTextStart.assign(keepFaceText ? 1 : 0, 0);
    }

    void dropFaceText() {
        if (!keepFaceText) return;
        keepFaceText = false;
        std::string().swap(out.faceText);
        std::vector<uint32_t>().swap(out.faceTextStart);
    }

    // Neutral mode: face `out.faceLine.size() - 1` was just stored from the bytes [p, end).
    void keepFace(const char* p, const char* end) {
        if (!keepFaceText) return;
        if (out.faceText.size() + size_t(end - p) > kFaceTextBudget) return dropFaceText();
        out.faceText.append(p, end);
        out.faceTextStart.push_back(uint32_t(out.faceText.size()));
    }

    // Target mode, a face line written byte for byte as the neutral's: its corners are the
    // neutral's (no index is relative, faceText says), taken without parsing.
    bool sameFaceText(const char* p, const char* end) {
        const std::vector<uint32_t>& at = against->faceTextStart;
        if (at.size() != against->faceStart.size() || face + 1 >= at.size()) return false;
        const size_t n = size_t(end - p);
        if (at[face + 1] - at[face] != n || std::memcmp(against->faceText.data() + at[face], p, n) != 0) return false;
        // Its indices count as the largest of all the neutral's faces (scanTargetAgainst): an upper
        // bound, and when it reaches past the target's counts the file is read in full anyway.
        textFaces = true;
        if (ownNormals)
            for (uint32_t c = against->faceStart[face]; c < against->faceStart[face + 1]; ++c)
                cornerNormal->push_back(against->corners[c].normal);
        ++face;
        return true;
    }

    // Target mode: each corner is checked against the neutral's face `face` (count and vertex).
    bool targetFaceLine(const char* p, const char* end, int line) {
        if (sameFaceText(p, end)) return true;
        if (face + 1 >= against->faceStart.size()) return diverge();  // an extra face
        const uint32_t n0 = against->faceStart[face], nc = against->faceStart[face + 1] - n0;
        uint32_t k = 0;
        for (p = skipBlanks(p, end); p < end; p = skipBlanks(p, end), ++k) {
            ObjCorner c;
            if (!corner(p, end, line, c)) return false;
            if (k >= nc || c.position != against->corners[n0 + k].position) return diverge();
            if (!ownNormals && c.normal != against->corners[n0 + k].normal) {
                // The first corner whose vn differs from the neutral's: from here on all are kept.
                ownNormals = true;
                cornerNormal->reserve(against->corners.size());
                for (uint32_t i = 0; i < n0 + k; ++i) cornerNormal->push_back(against->corners[i].normal);
            }
            if (ownNormals) cornerNormal->push_back(c.normal);
        }
        if (k != nc) return diverge();  // fewer corners (also a face of fewer than 3, which is dropped)
        ++face;
        return true;
    }

    // Corners go straight into out.corners; a face of fewer than 3 is taken back out.
    bool faceLine(const char* p, const char* end, int line) {
        if (against) return targetFaceLine(p, end, line);
        const char* const text = p;
        const size_t first = out.corners.size();
        for (p = skipBlanks(p, end); p < end; p = skipBlanks(p, end)) {
            ObjCorner& c = out.corners.emplace_back();
            if (!corner(p, end, line, c)) return false;
        }
        const size_t n = out.corners.size() - first;
        if (n < 3) {  // tinyobjloader drops these too
            out.corners.resize(first);
            diag.warnings.push_back({path, line, "face with " + std::to_string(n) +
                                                     " corner(s) ignored: a face needs at least 3"});
            return true;
        }
        out.faceStart.push_back(uint32_t(out.corners.size()));
        out.faceLine.push_back(line);
        keepFace(text, end);
        return true;
    }

    bool vertexLine(const char* p, const char* end, int line, std::vector<glm::vec3>& into, const char* kind) {
        float x[3];
        if (!numbers(p, end, line, kind, 3, 3, x)) return false;
        into.emplace_back(x[0], x[1], x[2]);
        return true;
    }

    bool texcoordLine(const char* p, const char* end, int line) {
        ++texcoordCount;
        if (options.geometryOnly) return true;
        float x[2];
        if (!numbers(p, end, line, "vt", 2, 1, x)) return false;
        out.texcoords.emplace_back(x[0], x[1]);
        return true;
    }

    void mtllibLine(const char* s, const char* end, int line) {
        if (scan.firstMtllibLine == 0) scan.firstMtllibLine = line;
        for (const char* p = skipBlanks(s, end); p < end; p = skipBlanks(p, end)) {
            const char* e = tokenEnd(p, end);
            scan.mtllibs.emplace_back(p, e);
            p = e;
        }
    }

    // One line without its end; s is past the leading blanks.
    bool line(const char* s, const char* end, int number) {
        const size_t n = size_t(end - s);
        if (n < 2 || s[0] == '#') return true;
        if (s[0] == 'v') {
            if (isBlank(s[1])) return vertexLine(s + 2, end, number, out.positions, "v");
            if (n >= 3 && isBlank(s[2])) {
                if (s[1] == 't') return texcoordLine(s + 3, end, number);
                if (s[1] == 'n') return vertexLine(s + 3, end, number, out.normals, "vn");
            }
            return true;
        }
        if (s[0] == 'f' && isBlank(s[1])) return faceLine(s + 2, end, number);
        // tinyobjloader matches "usemtl" without a following blank and keeps the first word.
        if (n >= 6 && std::memcmp(s, "usemtl", 6) == 0) {
            if (!options.geometryOnly) {
                const char* p = skipBlanks(s + 6, end);
                scan.useMtl.push_back({out.faceLine.size(), number, std::string(p, tokenEnd(p, end))});
            }
            return true;
        }
        if (n >= 7 && std::memcmp(s, "mtllib", 6) == 0 && isBlank(s[6])) mtllibLine(s + 7, end, number);
        return true;
    }

    // Forward references are legal (tinyobjloader checks against the final counts): checked once
    // at the end, and only when some index is too large, to name the first face at fault.
    bool checkRanges() {
        const size_t counts[3] = {out.positions.size(), texcoordCount, out.normals.size()};
        static const char* const names[3] = {"a vertex", "a texture coordinate", "a normal"};
        static const char* const lines[3] = {"'v'", "'vt'", "'vn'"};
        for (int k = 0; k < 3; ++k) {
            if (maxIndex[k] < int(counts[k])) continue;
            for (size_t f = 0; f + 1 < out.faceStart.size(); ++f)
                for (uint32_t c = out.faceStart[f]; c < out.faceStart[f + 1]; ++c) {
                    const ObjCorner& oc = out.corners[c];
                    const int i = k == 0 ? oc.position : k == 1 ? oc.texcoord : oc.normal;
                    if (i >= int(counts[k]))
                        return fail(out.faceLine[f],
                                    std::string("face refers to ") + names[k] + " that does not exist (index " +
                                        std::to_string(i + 1) + ", the file has " + std::to_string(counts[k]) + ")",
                                    std::string("indices must be between 1 and the number of ") + lines[k] + " lines");
                }
        }
        return true;
    }
};

// Every line of [data, data + size); `number` is the first one's 1-based number and ends past the
// last. Lines end at \n, \r\n or \r; most files have no \r at all, and then memchr finds each end.
// False when a line fails (sc.error set, or sc.diverged in target mode).
bool scanLines(Scanner& sc, const char* data, size_t size, int& number) {
    const char* p = data;
    const char* const end = data + size;
    const bool anyCR = std::memchr(data, '\r', size) != nullptr;
    for (; p < end; ++number) {
        const char* eol = p;
        if (anyCR) {
            while (eol < end && *eol != '\n' && *eol != '\r') ++eol;
        } else {
            eol = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
            if (!eol) eol = end;
        }
        if (!sc.line(skipBlanks(p, eol), eol, number)) return false;
        p = eol;
        if (p < end) p += (*p == '\r' && p + 1 < end && p[1] == '\n') ? 2 : 1;
    }
    return true;
}

}  // namespace

namespace {

// The checks once every line is read: a mesh at all, and no index past the end.
Result<ObjScan> finishScan(Scanner& sc, const std::string& path, const ObjFile& out) {
    if (out.positions.empty() || out.faceLine.empty())
        return Error{ErrorKind::Input, path, 0,
                     "no mesh found (" + std::to_string(out.positions.size()) + " 'v' lines, " +
                         std::to_string(out.faceLine.size()) + " faces)",
                     "pass a Wavefront OBJ file with vertices and faces"};
    if (!sc.checkRanges()) return *sc.error;
    if (sc.keepFaceText) std::copy(sc.maxIndex, sc.maxIndex + 3, sc.out.faceTextMaxIndex);
    return std::move(sc.scan);
}

enum class BlockStop { Done, Binary, Failed };

// Feeds `file` to `scan` in blocks of about 1 MiB through `buffer` (reused), each ending after a
// \n (the last at the end of the file); a block without any \n (a \r-only file, a huge line) grows
// until one comes. A NUL byte anywhere makes the file binary, and that wins over a failed scan
// (the rest of the file is read to look for one), as when the whole text is checked first.
Result<BlockStop> scanBlocks(InputFile& file, std::string& buffer, const std::function<bool(const char*, size_t)>& scan) {
    constexpr size_t kBlock = size_t(1) << 20;
    size_t have = 0;
    bool failed = false;
    for (bool atEnd = false; !atEnd;) {
        if (buffer.size() < have + kBlock) buffer.resize(have + kBlock);
        auto got = file.read(&buffer[have], kBlock);
        if (!got) return got.error();
        atEnd = got.value() == 0;
        if (std::memchr(buffer.data() + have, '\0', got.value())) return BlockStop::Binary;
        have += got.value();
        if (failed) {
            have = 0;
            continue;
        }
        size_t cut = have;
        if (!atEnd) {
            const char* nl = static_cast<const char*>(memrchr(buffer.data(), '\n', have));
            if (!nl) continue;
            cut = size_t(nl - buffer.data()) + 1;
        }
        if (!scan(buffer.data(), cut)) failed = true;
        std::memmove(&buffer[0], buffer.data() + cut, have - cut);
        have -= cut;
    }
    return failed ? BlockStop::Failed : BlockStop::Done;
}

}  // namespace

Result<ObjScan> scanObj(const char* data, size_t size, const std::string& path, const ScanOptions& options,
                        ObjFile& out, Diagnostics& diag) {
    Scanner sc{path, options, out, diag, {}, {}, 0, {-1, -1, -1}};
    sc.startFaces();
    sc.readable = data + size;
    int number = 1;
    if (!scanLines(sc, data, size, number)) return *sc.error;
    return finishScan(sc, path, out);
}

Result<ObjScan> scanObjFile(InputFile& file, const std::string& path, const ScanOptions& options,
                            std::string& buffer, ObjFile& out, Diagnostics& diag) {
    Scanner sc{path, options, out, diag, {}, {}, 0, {-1, -1, -1}};
    sc.startFaces();
    int number = 1;
    auto stop = scanBlocks(file, buffer, [&](const char* data, size_t size) {
        sc.readable = buffer.data() + buffer.size();
        return scanLines(sc, data, size, number);
    });
    if (!stop) return stop.error();
    if (stop.value() == BlockStop::Binary)
        return Error{ErrorKind::Input, path, 0, "is a binary file, not an OBJ text file", "pass a Wavefront OBJ (text) file"};
    if (stop.value() == BlockStop::Failed) return *sc.error;
    return finishScan(sc, path, out);
}

Result<bool> scanTargetAgainst(InputFile& file, const std::string& path, const ObjFile& neutral,
                               const ScanOptions& options, std::string& buffer, ObjFile& out,
                               std::vector<int>& cornerNormal, Diagnostics& diag) {
    out.path = path;
    out.positions.clear();
    out.positions.reserve(neutral.positions.size());  // exactly: no doubled capacity to touch
    out.normals.clear();
    cornerNormal.clear();
    Scanner sc{path, options, out, diag, {}, {}, 0, {-1, -1, -1}};
    sc.against = &neutral;
    sc.cornerNormal = &cornerNormal;
    int number = 1;
    // A difference, an error or a NUL byte: the caller reads the file in full for the message.
    auto stop = scanBlocks(file, buffer, [&](const char* data, size_t size) {
        sc.readable = buffer.data() + buffer.size();
        return scanLines(sc, data, size, number);
    });
    if (!stop) return stop.error();
    if (stop.value() != BlockStop::Done) return false;
    if (sc.textFaces)
        for (int k = 0; k < 3; ++k) sc.maxIndex[k] = std::max(sc.maxIndex[k], neutral.faceTextMaxIndex[k]);
    const size_t counts[3] = {out.positions.size(), sc.texcoordCount, out.normals.size()};
    for (int k = 0; k < 3; ++k)
        if (sc.maxIndex[k] >= int(counts[k])) return false;  // an index past the end: the full read names it
    return sc.face + 1 == neutral.faceStart.size() && out.positions.size() == neutral.positions.size();
}

}  // namespace morphkit::obj
