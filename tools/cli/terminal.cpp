// Names from files reach the terminal (target, material and clip names in inspect and the build's
// summaries, file names in warnings): a name holding ESC [ 2 J or an OSC 52 sequence would clear the
// screen or write the clipboard. When stdout or stderr is a terminal, its stream goes through a
// filter that writes every control character as an escape (\x1b) instead; a pipe or file gets the
// bytes unchanged, and JSON output never holds raw control characters anyway.
#include "cli.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace morphkit::cli {
namespace {

struct Filter {
    FILE* out;            // the original stream
    bool pendingC2 = false;  // a 0xC2 byte ended the last write (a C1 control may follow)
};

void hex(std::string& s, unsigned char c) {
    static const char* digits = "0123456789abcdef";
    s += "\\x";
    s += digits[c >> 4];
    s += digits[c & 15];
}

ssize_t filteredWrite(void* cookie, const char* data, size_t size) {
    Filter& f = *static_cast<Filter*>(cookie);
    std::string s;
    s.reserve(size + 16);
    for (size_t i = 0; i < size; ++i) {
        const unsigned char c = static_cast<unsigned char>(data[i]);
        if (f.pendingC2) {
            f.pendingC2 = false;
            if (c >= 0x80 && c <= 0x9f) {  // U+0080..U+009F: C1 controls (CSI is U+009B)
                s += "\\u00";  // the code point is the byte itself
                s += "0123456789abcdef"[c >> 4];
                s += "0123456789abcdef"[c & 15];
                continue;
            }
            s += char(0xc2);
        }
        if (c == 0xc2) {
            f.pendingC2 = true;
            continue;
        }
        // \n ends lines, \t aligns, \r rewrites the progress line in place.
        if ((c < 0x20 && c != '\n' && c != '\t' && c != '\r') || c == 0x7f) hex(s, c);
        else s += char(c);
    }
    if (!s.empty() && std::fwrite(s.data(), 1, s.size(), f.out) != s.size()) return -1;
    std::fflush(f.out);
    return ssize_t(size);
}

int filteredClose(void* cookie) {
    Filter& f = *static_cast<Filter*>(cookie);
    if (f.pendingC2) std::fputc(0xc2, f.out);
    return std::fflush(f.out);
}

FILE* filtered(FILE* stream) {
    static Filter filters[2];
    Filter& f = filters[stream == stdout ? 0 : 1];
    f.out = stream;
    cookie_io_functions_t io{};
    io.write = filteredWrite;
    io.close = filteredClose;
    FILE* wrapped = fopencookie(&f, "w", io);
    if (!wrapped) return stream;
    setvbuf(wrapped, nullptr, stream == stdout ? _IOLBF : _IONBF, 0);
    return wrapped;
}

}  // namespace

void escapeTerminalControls() {
    if (isatty(STDOUT_FILENO)) stdout = filtered(stdout);
    if (isatty(STDERR_FILENO)) stderr = filtered(stderr);
}

}  // namespace morphkit::cli
