// Reading untrusted input files: regular files only, bounded size, JSON nesting bounded before parsing.
#include "morphkit/morphkit.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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
Result<Unit> readAllInto(const std::string& path, uint64_t maxBytes, Buffer& out) {
    auto opened = openRegular(path, maxBytes);
    if (!opened) return opened.error();
    const auto [fd, size] = opened.value();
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
Result<Buffer> readAll(const std::string& path, uint64_t maxBytes) {
    Buffer out;
    if (auto ok = readAllInto(path, maxBytes, out); !ok) return ok.error();
    return out;
}

}  // namespace

Result<std::vector<uint8_t>> readInputFile(const std::string& path, uint64_t maxBytes) {
    return readAll<std::vector<uint8_t>>(path, maxBytes);
}

Result<std::string> readInputText(const std::string& path, uint64_t maxBytes) {
    return readAll<std::string>(path, maxBytes);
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

}  // namespace morphkit
