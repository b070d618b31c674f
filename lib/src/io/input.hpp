// Reading inputs (internal): every file a stage reads goes through these checks (regular file, size
// limit, path policy, JSON depth; docs/limits.md). Not installed.
#pragma once

#include <functional>

#include "morphkit/types.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace morphkit {

// A path holding a NUL byte (a JSON "\u0000", a Python str): the system would cut it there and open
// another file, so every read and write refuses it. The path with the NUL shown as \0, or "" if none.
std::string pathWithNul(const std::string& path);

// Every input file is read through this: it must be a regular file (a FIFO, device or folder is an
// input error before any byte is read) of at most `maxBytes` bytes.
// `admit`, when given, is asked about the file's size before any byte is read; its error is
// returned instead (validate's own limit).
using Admit = std::function<Result<Unit>(uint64_t)>;
Result<std::vector<uint8_t>> readInputFile(const std::string& path, uint64_t maxBytes, const Admit& admit = {});
Result<std::string> readInputText(const std::string& path, uint64_t maxBytes);
// A glTF input (.glb or .gltf) through the same checks, its kind decided from its first bytes
// before the rest is read: a GLB's 12-byte header (version 2, a length no larger than the file; only
// that length is read, bytes after it are a warning), or a '{' after a UTF-8 BOM and white space.
// Anything else is "not a glTF file" at once, whatever its size (docs/limits.md).
// `admit` is asked about the bytes to be read: the GLB's declared length, else the file's size.
Result<std::vector<uint8_t>> readGltfInput(const std::string& path, uint64_t maxBytes, Diagnostics& diag,
                                           const Admit& admit = {});
// An input file read in blocks, for parsers that stream: opened with the same checks.
class InputFile {
public:
    static Result<InputFile> open(const std::string& path, uint64_t maxBytes);
    InputFile(InputFile&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) { other.fd_ = -1; }
    InputFile& operator=(InputFile&&) = delete;
    ~InputFile();
    // Up to `n` bytes into `into`; 0 at the end of the file.
    Result<size_t> read(char* into, size_t n);

private:
    InputFile(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
    int fd_ = -1;
    std::string path_;
};
// JSON text nested deeper than `maxDepth` arrays/objects is an input error naming `file` and the
// line (checked before any JSON parser sees it: nlohmann recurses and would overflow the stack).
Result<Unit> checkJsonDepth(const char* text, size_t size, int maxDepth, const std::string& file);
// Path policy for files an input names (mtllib, map_Kd, glTF buffer and image URIs): `ref`
// resolved against `baseDir`, symlinks followed, must lie inside the folder tree `root` (usually the
// input file's own folder) unless `allowOutside`. Returns the resolved path; the error names `from`
// (the file that names `ref`).
Result<std::string> resolveInside(const std::string& ref, const std::string& baseDir,
                                               const std::string& root, bool allowOutside, const std::string& from);
// An OBJ's `mtllib` (docs/limits.md, "Symlinks"): the name as written must stay inside `baseDir`
// (no "..", not absolute), and a symlink there is then followed wherever it points, as the user
// who made a folder of links to a rig kept elsewhere meant. Returns the resolved path.
Result<std::string> resolveNamedBeside(const std::string& ref, const std::string& baseDir, bool allowOutside,
                                       const std::string& from);


Result<std::vector<uint8_t>> readBinaryFile(const std::string& path);

// options.threads, or the hardware's when 0; at least 1 (pipeline.cpp).
unsigned workerCount(const BuildOptions& options);

}  // namespace morphkit
