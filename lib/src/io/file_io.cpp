// Stage 6: bytes -> disk, atomically. Each output is written to an unnamed file in its folder
// (Linux O_TMPFILE), flushed, then given a name and renamed over the target; a kill before that
// leaves nothing. Where the file system has no O_TMPFILE, a named `.NAME.XXXXXX` is used instead,
// and such leftovers of ours older than kStaleSeconds are removed by the next write to the folder.
// docs/limits.md ("Writing outputs").
#include "io/file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace io {
namespace {

// A temporary of ours untouched this long belongs to a run that was killed (ours live for the
// seconds it takes to write one file).
constexpr std::time_t kStaleSeconds = 15 * 60;

// The advice follows the cause: a full disk or a quota is not a folder to check.
std::string outputAdvice(int err) {
    if (err == ENOSPC || err == EDQUOT) return "free space on the output's file system (or its quota), or write elsewhere";
    if (err == EFBIG) return "the output passes the file size this process may write (ulimit -f) or the file system holds";
    return "check that the folder exists and is writable";
}

Error outputError(const std::string& path, const std::string& what, int err = errno) {
    return Error{ErrorKind::Output, path, 0, what + ": " + std::strerror(err), outputAdvice(err)};
}

std::string folderOf(const std::string& target) {
    const fs::path dir = fs::path(target).parent_path();
    return dir.empty() ? "." : dir.string();
}

std::string namedTemplate(const std::string& target) {
    return (fs::path(folderOf(target)) / ("." + fs::path(target).filename().string() + ".XXXXXX")).string();
}

Result<TempFile> createNamed(const std::string& target) {
    std::string tmpl = namedTemplate(target);
    const int fd = mkstemp(tmpl.data());
    if (fd < 0) return outputError(target, "cannot create a file in " + folderOf(target));
    return TempFile{fd, tmpl, target};
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

Result<TempFile> createTemp(const std::string& target, TempMode mode) {
    removeStaleTemps(folderOf(target), std::time(nullptr) - kStaleSeconds);
#ifdef O_TMPFILE
    if (mode == TempMode::Auto) {
        const int fd = ::open(folderOf(target).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
        if (fd >= 0) return TempFile{fd, "", target};
        // EOPNOTSUPP / EISDIR / EINVAL: the file system (or kernel) has no O_TMPFILE: use a name.
        if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL)
            return outputError(target, "cannot create a file in " + folderOf(target));
    }
#endif
    return createNamed(target);
}

// Every byte of [data, data + size) to fd; false with errno set when that fails.
static bool writeAll(int fd, const uint8_t* data, size_t size) {
    size_t done = 0;
    while (done < size) {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = ENOSPC;
            return false;
        }
        done += size_t(n);
    }
    return true;
}

Result<Unit> fillTemp(TempFile& temp, const std::vector<uint8_t>& bytes,
                      const std::vector<std::vector<uint8_t>>& tail, bool flushToDisk) {
    bool ok = writeAll(temp.fd, bytes.data(), bytes.size());
    for (size_t i = 0; ok && i < tail.size(); ++i) ok = writeAll(temp.fd, tail[i].data(), tail[i].size());
    if (!ok) {
        Error e = outputError(temp.target, "cannot write", errno);
        discardTemp(temp);
        return e;
    }
    ::fchmod(temp.fd, 0644);  // mkstemp makes 0600; outputs are ordinary files
    if (flushToDisk && ::fsync(temp.fd) != 0) {
        Error e = outputError(temp.target, "cannot flush");
        discardTemp(temp);
        return e;
    }
    return Unit{};
}

Result<Unit> commitTemp(TempFile& temp) {
    if (temp.name.empty()) {
        // Name the unnamed file (linkat cannot replace a file), then rename it over the target: the
        // name exists for the microseconds between the two calls only.
        std::string tmpl = namedTemplate(temp.target);
        const int placeholder = mkstemp(tmpl.data());  // a unique name; linkat needs it free
        if (placeholder < 0) {
            Error e = outputError(temp.target, "cannot create a file in " + folderOf(temp.target));
            discardTemp(temp);
            return e;
        }
        ::close(placeholder);
        ::unlink(tmpl.c_str());
        const std::string self = "/proc/self/fd/" + std::to_string(temp.fd);
        if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmpl.c_str(), AT_SYMLINK_FOLLOW) != 0) {
            Error e = outputError(temp.target, "cannot name the written file (is /proc mounted?)");
            discardTemp(temp);
            return e;
        }
        temp.name = tmpl;
    }
    if (::close(temp.fd) != 0) {
        temp.fd = -1;
        Error e = outputError(temp.target, "cannot flush");
        discardTemp(temp);
        return e;
    }
    temp.fd = -1;
    if (std::rename(temp.name.c_str(), temp.target.c_str()) != 0) {
        Error e = outputError(temp.target, "cannot replace");
        discardTemp(temp);
        return e;
    }
    temp.name.clear();
    return Unit{};
}

void discardTemp(TempFile& temp) {
    if (temp.fd >= 0) ::close(temp.fd);
    temp.fd = -1;
    if (!temp.name.empty()) ::unlink(temp.name.c_str());
    temp.name.clear();
}

bool isOurTempName(const std::string& filename) {
    if (filename.size() < 1 + 5 + 7 || filename[0] != '.') return false;
    const std::string suffix = filename.substr(filename.size() - 6);
    for (char c : suffix)
        if (!std::isalnum(static_cast<unsigned char>(c))) return false;
    const std::string stem = filename.substr(0, filename.size() - 7);  // without ".XXXXXX"
    if (filename[filename.size() - 7] != '.') return false;
    return endsWith(stem, ".glb") || endsWith(stem, ".gltf") || endsWith(stem, ".bin");
}

size_t removeStaleTemps(const std::string& dir, std::time_t before) {
    DIR* d = ::opendir(dir.c_str());
    if (!d) return 0;
    size_t removed = 0;
    const uid_t me = ::geteuid();
    while (const dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (!isOurTempName(name)) continue;
        struct stat st {};
        if (::fstatat(::dirfd(d), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) continue;
        if (!S_ISREG(st.st_mode) || st.st_uid != me || st.st_mtime >= before) continue;
        if (::unlinkat(::dirfd(d), name.c_str(), 0) == 0) ++removed;
    }
    ::closedir(d);
    return removed;
}

}  // namespace io

Result<Unit> writeFilesAtomically(const std::vector<EncodedFile>& files, bool flushToDisk) {
    // A target that is a folder would fail its rename only after the files before it were renamed
    // into place (-o out.gltf naming a folder left out.bin): refused before anything is written.
    for (const auto& f : files) {
        if (const std::string shown = pathWithNul(f.path); !shown.empty())
            return Error{ErrorKind::Usage, shown, 0, "the output path holds a NUL byte",
                         "remove it: the system would write another file"};
        struct stat st {};
        if (::lstat(f.path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
            return Error{ErrorKind::Output, f.path, 0, "is a folder: the output cannot replace it",
                         "choose an output path that is not a folder (or remove the folder)"};
    }
    std::vector<io::TempFile> temps;
    auto cleanup = [&]() {
        for (auto& t : temps) io::discardTemp(t);
    };
    for (const auto& f : files) {
        auto t = io::createTemp(f.path, io::TempMode::Auto);
        if (!t) {
            cleanup();
            return t.error();
        }
        temps.push_back(t.value());
        if (auto ok = io::fillTemp(temps.back(), f.bytes, f.tail, flushToDisk); !ok) {
            cleanup();
            return ok.error();
        }
    }
    // Named and renamed last, in order (a .gltf's .bin before its JSON), once every byte is on disk.
    for (auto& t : temps)
        if (auto ok = io::commitTemp(t); !ok) {
            cleanup();
            return ok.error();
        }
    return Unit{};
}

Result<Unit> checkOutputsNotInputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
    for (const auto& out : outputs) {
        struct stat o {};
        if (::stat(out.c_str(), &o) != 0) continue;  // not there yet: cannot be an input
        for (const auto& in : inputs) {
            struct stat i {};
            if (in.empty() || ::stat(in.c_str(), &i) != 0) continue;
            // The same file whatever the spelling: symlinks followed by stat, hard links by inode.
            if (o.st_dev != i.st_dev || o.st_ino != i.st_ino) continue;
            std::error_code ec;
            const std::string real = fs::weakly_canonical(in, ec).string();
            return Error{ErrorKind::Usage, out, 0,
                         "the output is the input " + in + (real != in && !real.empty() ? " (" + real + ")" : "") +
                             ": writing it would destroy that input",
                         "choose an output path that is none of the inputs"};
        }
    }
    return Unit{};
}

Result<Unit> checkOutputsDistinct(const std::vector<std::string>& outputs) {
    std::vector<std::pair<fs::path, std::string>> seen;
    for (const auto& out : outputs) {
        if (out.empty()) continue;
        std::error_code ec;
        const fs::path real = fs::weakly_canonical(fs::absolute(out, ec), ec);
        for (const auto& [other, name] : seen)
            if (other == real)
                return Error{ErrorKind::Usage, out, 0, "two outputs of the command are this one file (also given as " + name + ")",
                             "give each output (the glTF file, the report, the rig file) its own name"};
        seen.emplace_back(real, out);
    }
    return Unit{};
}

Result<std::vector<uint8_t>> readBinaryFile(const std::string& path) {
    if (const std::string shown = pathWithNul(path); !shown.empty())
        return Error{ErrorKind::Input, shown, 0, "the path holds a NUL byte", "remove it"};
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{ErrorKind::Input, path, 0, std::string("cannot open file: ") + std::strerror(errno),
                     "check the path"};
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace morphkit
