// Reading untrusted input files: regular files only, bounded size, JSON nesting bounded before parsing.
#include "morphkit/morphkit.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

Error inputError(const std::string& path, int line, std::string message, std::string advice) {
    return Error{ErrorKind::Input, path, line, std::move(message), std::move(advice)};
}

std::string kindOf(mode_t mode) {
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

// Opens `path` and checks it is a regular file of at most maxBytes; returns the fd and its size.
// O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused by fstat right after.
Result<std::pair<int, uint64_t>> openRegular(const std::string& path, uint64_t maxBytes) {
    if (const std::string shown = pathWithNul(path); !shown.empty())
        return inputError(shown, 0, "the path holds a NUL byte", "remove it: the system would read another file");
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        return inputError(path, 0, "cannot open file: " + std::string(std::strerror(errno)), "check the path");
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        const std::string what = ::fstat(fd, &st) == 0 ? kindOf(st.st_mode) : "not readable";
        ::close(fd);
        return inputError(path, 0, "is " + what + ", not a regular file", "pass the file itself");
    }
    if (uint64_t(st.st_size) > maxBytes) {
        ::close(fd);
        return inputError(path, 0,
                          "is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                              std::to_string(maxBytes),
                          "if the file is genuine, raise the limit with {maxInputBytes} (meshes, glTF) or "
                          "{maxSideFileBytes} (.mtl, textures, timelines); see docs/limits.md");
    }
    return std::make_pair(fd, uint64_t(st.st_size));
}

template <class Buffer>
Result<Unit> readAllInto(const std::string& path, uint64_t maxBytes, Buffer& out, const Admit& admit = {}) {
    auto opened = openRegular(path, maxBytes);
    if (!opened) return opened.error();
    const auto [fd, size] = opened.value();
    if (admit)
        if (auto ok = admit(size); !ok) {
            ::close(fd);
            return ok.error();
        }
    out.resize(size_t(size));
    size_t done = 0;
    while (done < out.size()) {
        const ssize_t n = ::read(fd, &out[done], out.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int e = errno;
            ::close(fd);
            return inputError(path, 0, "cannot read file: " + std::string(std::strerror(e)), "check the file");
        }
        if (n == 0) break;  // shrank while we read: keep what is there
        done += size_t(n);
    }
    ::close(fd);
    out.resize(done);
    return Unit{};
}

template <class Buffer>
Result<Buffer> readAll(const std::string& path, uint64_t maxBytes, const Admit& admit = {}) {
    Buffer out;
    if (auto ok = readAllInto(path, maxBytes, out, admit); !ok) return ok.error();
    return out;
}

}  // namespace

std::string pathWithNul(const std::string& path) {
    if (path.find('\0') == std::string::npos) return "";
    std::string shown;
    for (char c : path) shown += c == '\0' ? std::string("\\0") : std::string(1, c);
    return shown;
}

Result<std::vector<uint8_t>> readInputFile(const std::string& path, uint64_t maxBytes, const Admit& admit) {
    return readAll<std::vector<uint8_t>>(path, maxBytes, admit);
}

Result<std::string> readInputText(const std::string& path, uint64_t maxBytes) {
    return readAll<std::string>(path, maxBytes);
}

namespace {

// Up to `n` bytes at `offset` (fewer at the end of the file); false with errno set on an error.
bool readAt(int fd, uint8_t* into, size_t n, uint64_t offset, size_t& got) {
    got = 0;
    while (got < n) {
        const ssize_t r = ::pread(fd, into + got, n - got, off_t(offset + got));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) return false;
        if (r == 0) break;
        got += size_t(r);
    }
    return true;
}

uint32_t u32At(const uint8_t* b) { return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24; }

bool jsonSpace(uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

constexpr const char* kNotGltfAdvice = "pass a .glb or .gltf file";

// The bytes of the file worth reading: the GLB's declared length, or the whole of a JSON file
// once its first byte after a BOM and white space is '{'. Decided from the first bytes only.
Result<uint64_t> gltfLength(int fd, uint64_t size, const std::string& path, Diagnostics& diag) {
    uint8_t head[4096];
    size_t got = 0;
    if (!readAt(fd, head, 12, 0, got))
        return inputError(path, 0, "cannot read file: " + std::string(std::strerror(errno)), "check the file");
    if (got >= 4 && std::memcmp(head, "glTF", 4) == 0) {
        if (got < 12) return inputError(path, 0, "not a readable GLB file: shorter than the 12-byte GLB header", kNotGltfAdvice);
        if (u32At(head + 4) != 2)
            return inputError(path, 0, "not a readable GLB file: version " + std::to_string(u32At(head + 4)) + ", not 2",
                              "glTF 1.0 binary files are not read; convert the file to glTF 2.0");
        const uint64_t length = u32At(head + 8);
        if (length < 20)
            return inputError(path, 0, "not a readable GLB file: its header says " + std::to_string(length) +
                                           " bytes, less than a header and one chunk header (20)", "the file is damaged");
        if (length > size)
            return inputError(path, 0, "not a readable GLB file: its header says " + std::to_string(length) +
                                           " bytes, the file has " + std::to_string(size) + ": it is truncated",
                              "the file is damaged or was not copied whole");
        if (length < size)
            diag.warnings.push_back(Warning{path, 0, "its GLB header says " + std::to_string(length) + " bytes: the " +
                                                         std::to_string(size - length) + " bytes after them are ignored"});
        return length;
    }
    // JSON: a BOM (EF BB BF), white space, then the object. Blocks of white space are skipped
    // without keeping them, so a huge file of spaces costs no memory.
    uint64_t at = got >= 3 && head[0] == 0xEF && head[1] == 0xBB && head[2] == 0xBF ? 3 : 0;
    for (;;) {
        if (!readAt(fd, head, sizeof head, at, got))
            return inputError(path, 0, "cannot read file: " + std::string(std::strerror(errno)), "check the file");
        size_t i = 0;
        while (i < got && jsonSpace(head[i])) ++i;
        if (i < got) {
            if (head[i] == '{') return size;
            char byte[8];
            std::snprintf(byte, sizeof byte, "0x%02X", unsigned(head[i]));
            return inputError(path, 0, "not a glTF file: byte " + std::to_string(at + i) + " is " + byte +
                                           ", where a GLB starts with \"glTF\" and a .gltf with a JSON object ('{')",
                              kNotGltfAdvice);
        }
        if (got < sizeof head)
            return inputError(path, 0, size == 0 ? "not a glTF file: it is empty" : "not a glTF file: only white space",
                              kNotGltfAdvice);
        at += got;
    }
}

}  // namespace

Result<std::vector<uint8_t>> readGltfInput(const std::string& path, uint64_t maxBytes, Diagnostics& diag,
                                           const Admit& admit) {
    auto opened = openRegular(path, maxBytes);
    if (!opened) return opened.error();
    const auto [fd, size] = opened.value();
    auto length = gltfLength(fd, size, path, diag);
    if (length && admit)
        if (auto ok = admit(length.value()); !ok) length = ok.error();
    if (!length) {
        ::close(fd);
        return length.error();
    }
    std::vector<uint8_t> out(size_t(length.value()));
    size_t got = 0;
    const bool ok = readAt(fd, out.data(), out.size(), 0, got);
    const int err = errno;
    ::close(fd);
    if (!ok) return inputError(path, 0, "cannot read file: " + std::string(std::strerror(err)), "check the file");
    out.resize(got);  // shrank while we read: keep what is there (the parser says what is missing)
    return out;
}

Result<InputFile> InputFile::open(const std::string& path, uint64_t maxBytes) {
    auto opened = openRegular(path, maxBytes);
    if (!opened) return opened.error();
    return InputFile(opened.value().first, path);
}

InputFile::~InputFile() {
    if (fd_ >= 0) ::close(fd_);
}

Result<size_t> InputFile::read(char* into, size_t n) {
    for (;;) {
        const ssize_t got = ::read(fd_, into, n);
        if (got >= 0) return size_t(got);
        if (errno != EINTR)
            return inputError(path_, 0, "cannot read file: " + std::string(std::strerror(errno)), "check the file");
    }
}


Result<Unit> checkJsonDepth(const char* text, size_t size, int maxDepth, const std::string& file) {
    int depth = 0, line = 1;
    bool inString = false;
    for (size_t i = 0; i < size; ++i) {
        const char c = text[i];
        if (c == '\n') ++line;
        if (inString) {
            if (c == '\\') ++i;  // the escaped character cannot end the string
            else if (c == '"') inString = false;
            continue;
        }
        if (c == '"') inString = true;
        else if (c == '[' || c == '{') {
            if (++depth > maxDepth)
                return inputError(file, line,
                                  "JSON nested deeper than " + std::to_string(maxDepth) + " arrays/objects",
                                  "no glTF or timeline file needs this; raise {maxJsonDepth} if yours is "
                                  "genuine (docs/limits.md)");
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return Unit{};
}

Result<std::string> resolveInside(const std::string& ref, const std::string& baseDir, const std::string& root,
                                  bool allowOutside, const std::string& from) {
    if (const std::string shown = pathWithNul(ref); !shown.empty())  // the system would resolve another file
        return inputError(from.empty() ? shown : from, 0, "'" + shown + "': the path holds a NUL byte", "remove it");
    std::error_code ec;
    const fs::path joined = fs::path(baseDir.empty() ? "." : baseDir) / ref;
    // weakly_canonical resolves every symlink of the part that exists: a link inside the folder that
    // points outside it is outside.
    const fs::path real = fs::weakly_canonical(joined, ec);
    if (ec) return inputError(from, 0, "cannot resolve '" + ref + "': " + ec.message(), "check the path");
    if (allowOutside) return real.string();
    const fs::path top = fs::weakly_canonical(fs::path(root.empty() ? "." : root), ec);
    if (ec) return inputError(from, 0, "cannot resolve the folder " + root + ": " + ec.message(), "check the path");
    auto t = top.begin();
    auto r = real.begin();
    for (; t != top.end() && !t->empty(); ++t, ++r)
        if (r == real.end() || *r != *t)
            return inputError(from, 0,
                              "'" + ref + "' resolves to " + real.string() + ", outside the input's folder " +
                                  top.string(),
                              "move the file next to the input, or pass {allowOutsidePaths} if you trust "
                              "it (docs/limits.md)");
    return real.string();
}

Result<std::string> resolveNamedBeside(const std::string& ref, const std::string& baseDir, bool allowOutside,
                                       const std::string& from) {
    if (const std::string shown = pathWithNul(ref); !shown.empty())  // the system would resolve another file
        return inputError(from.empty() ? shown : from, 0, "'" + shown + "': the path holds a NUL byte", "remove it");
    const fs::path base = fs::path(baseDir.empty() ? "." : baseDir).lexically_normal();
    const fs::path named = (base / ref).lexically_normal();
    const fs::path rel = named.lexically_relative(base);
    const bool beside = !fs::path(ref).is_absolute() && !rel.empty() && *rel.begin() != "..";
    if (!beside) return resolveInside(ref, baseDir, baseDir, allowOutside, from);  // the general rule decides
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(named, ec);
    if (ec) return inputError(from, 0, "cannot resolve '" + ref + "': " + ec.message(), "check the path");
    return real.string();
}

}  // namespace morphkit
