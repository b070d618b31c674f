// The build's stages, for a caller that assembles its own pipeline (docs/library.md): the OBJs in,
// an Asset out (importRig), then the Asset encoded as .glb/.gltf bytes (encodeAsset). buildFile
// (build.hpp) runs exactly these. Nothing here prints or writes.
#pragma once

#include "morphkit/files.hpp"
#include "morphkit/types.hpp"
#include <functional>
#include <string>
#include <vector>

namespace morphkit {

struct TargetInput {
    std::string name;  // unique
    std::string path;
};
// How far importRig has got, for a caller that shows progress (the library never prints).
struct ImportProgress {
    size_t targetsRead = 0;   // targets read and turned into deltas so far
    size_t targetsTotal = 0;
    uint64_t bytesRead = 0;   // OBJ bytes of those targets
    double seconds = 0;       // since the first target started
};
struct ImportHooks {
    // Called after each target, from whichever worker thread finished it, one call at a time.
    std::function<void(const ImportProgress&)> progress;
};
// The neutral and every target, imported and turned into an Asset (no clips yet). Targets are read
// on options.threads workers; each keeps only its compact deltas (the OBJ text is dropped).
MORPHKIT_API Result<Asset> importRig(const std::string& neutralPath, const std::vector<TargetInput>& targets,
                                     const BuildOptions& options, Diagnostics& diag, const ImportHooks& hooks = {});
// `--targets-dir`: every .obj in `dir` except `neutralPath` and the files whose name matches one of
// `exclude` (shell globs, `--exclude 'identity*'`, matched against the file name), in name order,
// named by file stem. An exclusion that leaves no .obj of a folder that had some is an input error.
MORPHKIT_API Result<std::vector<TargetInput>> targetsInDir(const std::string& dir, const std::string& neutralPath,
                                                           const std::vector<std::string>& exclude = {});

// .glb -> one file; .gltf -> the JSON and a .bin beside it (same stem). Nothing touches the disk.
MORPHKIT_API Result<std::vector<EncodedFile>> encodeAsset(const Asset& asset, const BuildOptions& options,
                                                          const std::string& outputPath);
// The same, freeing each target's deltas as soon as they are encoded, so that the deltas and the
// output bytes are not both in memory (the CLI's build). Afterwards every Target keeps its name and
// source file, but its positionDeltas/normalDeltas are empty; the mesh and clips are untouched.
MORPHKIT_API Result<std::vector<EncodedFile>> encodeAssetReleasing(Asset& asset, const BuildOptions& options,
                                                                   const std::string& outputPath);

}  // namespace morphkit
