// Writing outputs, the one way every command does it: encoded files in memory, checked against the
// inputs, then written atomically (docs/limits.md). Nothing here prints.
#pragma once

#include "morphkit/types.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace morphkit {

struct EncodedFile {
    std::string path;
    std::vector<uint8_t> bytes;  // the file's bytes; with a `tail`, only its first ones
    // encodeAssetReleasing keeps a .glb's BIN chunk as the encoded views themselves, written after
    // `bytes` in order and never joined: the output is in memory once. Empty otherwise.
    std::vector<std::vector<uint8_t>> tail = {};
    size_t size() const {
        size_t n = bytes.size();
        for (const auto& t : tail) n += t.size();
        return n;
    }
    std::vector<uint8_t> joined() const {  // bytes + tail in one buffer
        std::vector<uint8_t> all;
        all.reserve(size());
        all.insert(all.end(), bytes.begin(), bytes.end());
        for (const auto& t : tail) all.insert(all.end(), t.begin(), t.end());
        return all;
    }
};
// Each file goes to a temporary file in its folder, then is renamed over the target: a failure
// leaves no partial file and the old outputs untouched.
// The unnamed file (O_TMPFILE) is given a name only to be renamed: a kill leaves nothing
// (docs/limits.md); where O_TMPFILE is missing, stale `.NAME.XXXXXX` of ours are cleaned up.
// `flushToDisk`: fsync each file before it is renamed, so that it survives a power loss too (a kill
// is covered either way); off by default, as in cp, gltfpack and Blender (CLI --fsync).
MORPHKIT_API Result<Unit> writeFilesAtomically(const std::vector<EncodedFile>& files, bool flushToDisk = false);
// An output that is one of the inputs (same device and inode: any spelling, symlink or hard link)
// is a usage error naming both. Outputs that do not exist yet pass.
MORPHKIT_API Result<Unit> checkOutputsNotInputs(const std::vector<std::string>& outputs,
                                                const std::vector<std::string>& inputs);
// No two of a command's outputs are the same file (the same path once normalised and symlinks
// resolved, whether or not it exists yet): the second write would replace the first.
MORPHKIT_API Result<Unit> checkOutputsDistinct(const std::vector<std::string>& outputs);

}  // namespace morphkit
