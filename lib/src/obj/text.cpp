// Text that goes into glTF JSON must be UTF-8. OBJ and MTL files from older tools often carry
// Latin-1 names ("Terraind\xe6k"): bytes that are not valid UTF-8 are read as Latin-1 instead.
#include "morphkit/morphkit.hpp"
#include "obj/obj.hpp"

namespace morphkit {
namespace {

// Length of the valid UTF-8 sequence starting at s[i], 0 when it is not one.
size_t utf8Length(const std::string& s, size_t i) {
    const auto c = static_cast<unsigned char>(s[i]);
    size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (size_t k = 1; k < n; ++k)
        if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
    if (n == 2 && c < 0xC2) return 0;  // overlong
    return n;
}

}  // namespace

std::string toUtf8(const std::string& text, bool& changed) {
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size();) {
        if (const size_t n = utf8Length(text, i)) {
            out.append(text, i, n);
            i += n;
            continue;
        }
        const auto c = static_cast<unsigned char>(text[i++]);  // Latin-1 code point c
        out += char(0xC0 | (c >> 6));
        out += char(0x80 | (c & 0x3F));
        changed = true;
    }
    return out;
}

}  // namespace morphkit
