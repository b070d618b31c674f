// Stage 6: bytes -> disk, atomically: temporary file beside the output, flushed, then renamed.
#include "morphkit/morphkit.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace morphkit {
namespace {

Error outputError(const std::string& path, const std::string& what) {
    return Error{ErrorKind::Output, path, 0, what + ": " + std::strerror(errno),
                 "check that the folder exists and is writable"};
}

// Writes `bytes` to a fresh temporary file in the target's folder; returns its path.
Result<std::string> writeTemp(const EncodedFile& file) {
    const fs::path target(file.path);
    const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
    const int fd = mkstemp(tmpl.data());
    if (fd < 0) return outputError(file.path, "cannot create a file in " + dir.string());
    size_t done = 0;
    while (done < file.bytes.size()) {
        const ssize_t n = ::write(fd, file.bytes.data() + done, file.bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            Error e = outputError(file.path, "cannot write");
            ::close(fd);
            std::remove(tmpl.c_str());
            return e;
        }
        done += size_t(n);
    }
    fchmod(fd, 0644);  // mkstemp makes 0600; outputs are ordinary files
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
        Error e = outputError(file.path, "cannot flush");
        std::remove(tmpl.c_str());
        return e;
    }
    return tmpl;
}

}  // namespace

Result<Unit> writeFilesAtomically(const std::vector<EncodedFile>& files) {
    std::vector<std::string> temps;
    auto cleanup = [&]() {
        for (const auto& t : temps) std::remove(t.c_str());
    };
    for (const auto& f : files) {
        auto t = writeTemp(f);
        if (!t) {
            cleanup();
            return t.error();
        }
        temps.push_back(t.value());
    }
    // Renames last, in order (a .gltf's .bin before its JSON), once every byte is on disk.
    for (size_t i = 0; i < files.size(); ++i) {
        if (std::rename(temps[i].c_str(), files[i].path.c_str()) != 0) {
            Error e = outputError(files[i].path, "cannot replace");
            cleanup();
            return e;
        }
        temps[i].clear();
    }
    return Unit{};
}

Result<std::vector<uint8_t>> readBinaryFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{ErrorKind::Input, path, 0, std::string("cannot open file: ") + std::strerror(errno),
                     "check the path"};
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace morphkit
