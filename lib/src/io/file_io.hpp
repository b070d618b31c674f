// Internal to file_io.cpp, exposed for its tests: the temporary file behind writeFilesAtomically.
#pragma once

#include "morphkit/morphkit.hpp"

#include <ctime>

namespace morphkit::io {

enum class TempMode {
    Auto,   // O_TMPFILE (no name until committed) where the folder's file system has it, else Named
    Named,  // mkstemp: `.NAME.XXXXXX` beside the target, removed on failure
};

// An open temporary file for `target`, in the target's folder.
struct TempFile {
    int fd = -1;
    std::string name;  // empty while unnamed (O_TMPFILE): a kill leaves nothing behind
    std::string target;
};

Result<TempFile> createTemp(const std::string& target, TempMode mode);
// Writes `bytes` (then `tail`, in order), makes `temp` 0644 and, with flushToDisk, fsyncs it.
// On failure the temporary file is gone.
Result<Unit> fillTemp(TempFile& temp, const std::vector<uint8_t>& bytes,
                      const std::vector<std::vector<uint8_t>>& tail = {}, bool flushToDisk = false);
// Puts `temp` in place of its target (replacing it atomically) and closes it.
Result<Unit> commitTemp(TempFile& temp);
// Closes `temp` and removes its name if it has one.
void discardTemp(TempFile& temp);

// True for names of our named temporaries: `.` + an output name (.glb, .gltf, .bin) + `.XXXXXX`.
bool isOurTempName(const std::string& filename);
// Removes our named temporaries in `dir` that are ours (same user) and unmodified since `before`:
// leftovers of a run killed while writing. Returns how many it removed.
size_t removeStaleTemps(const std::string& dir, std::time_t before);

}  // namespace morphkit::io
