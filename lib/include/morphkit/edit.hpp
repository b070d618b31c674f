// Editing glTF files morphkit did not make (docs/editing.md): extract a mesh's morph targets and
// clips to OBJ and timeline files, add or replace weight clips, add/replace/remove/rename/reorder
// targets. Every other part of the file is kept as written. Nothing here prints or touches the disk
// but to read inputs: each returns the files to write (writeFilesAtomically writes them).
#pragma once

#include "morphkit/animation.hpp"
#include "morphkit/files.hpp"
#include "morphkit/rig.hpp"

#include <map>

namespace morphkit {

// Which mesh of a file to work on: its name, or its index (decimal). Empty: the only mesh with
// morph targets (an error lists them when there are several).
struct MeshSelector {
    std::string mesh;
};

// ---------------------------------------------------------------------------------------------
// extract (edit/extract.cpp)

struct ExtractOptions {
    MeshSelector select;
    float scale = 1.0f;  // multiplies positions and deltas written to the OBJs
    Limits limits;
};

struct ExtractReport {
    std::string mesh;                        // index and name: "0 'Face'" (or "0" when unnamed)
    size_t primitives = 0;
    size_t vertices = 0;                     // glTF vertices, all primitives (= OBJ `v` lines)
    std::vector<std::string> targets;        // target names, in the file's order
    std::vector<std::string> targetFiles;    // [target]: its OBJ's path
    std::vector<std::string> clipFiles;      // one timeline JSON per weight clip, file order
    std::string neutralFile;
    bool dequantized = false;                // positions went through the node's transform (docs/editing.md)
    std::vector<std::string> sourceFiles;    // files beside the input that were read (buffers, images): never outputs
    std::vector<EncodedFile> files;          // everything to write, DIR/...
};
// The mesh of `path` as DIR/neutral.obj (+ neutral.mtl and the base-colour images as stored), one
// OBJ per target (named after targetNames, target<i> when unnamed) and one timeline per weight clip.
MORPHKIT_API Result<ExtractReport> extractGltf(const std::string& path, const std::string& dir,
                                               const ExtractOptions& options, Diagnostics& diag);

// ---------------------------------------------------------------------------------------------
// animate (edit/animate.cpp)

enum class ClipMerge {
    Keep,     // existing animations stay; a new clip named like one is a usage error
    Replace,  // every weights channel driving the mesh is removed first (other channels stay)
};

struct AnimateReport {
    std::string mesh;
    std::vector<std::string> added;    // clip names, in the file's new order
    std::vector<std::string> removed;  // animations dropped (Replace: left without channels)
    size_t channelsRemoved = 0;
    std::vector<EncodedFile> files;
};
// `clips` come from exportClips over a timeline parsed against the mesh's target names
// (targetNamesOf); each has one weight per target per key.
MORPHKIT_API Result<AnimateReport> animateGltf(const std::string& path, const std::string& outputPath,
                                               const MeshSelector& select, const std::vector<Clip>& clips,
                                               ClipMerge merge, Diagnostics& diag, const Limits& limits = Limits{});
// The target names of the selected mesh (targetNames, target<i> when unnamed): what a timeline for
// `animate` addresses.
MORPHKIT_API Result<std::vector<std::string>> targetNamesOf(const std::string& path, const MeshSelector& select,
                                                            Diagnostics& diag, const Limits& limits = Limits{});

// ---------------------------------------------------------------------------------------------
// targets (edit/targets.cpp)

struct TargetEdits {
    std::vector<std::pair<std::string, std::string>> add;      // name, OBJ path (extract's neutral topology)
    std::vector<std::pair<std::string, std::string>> replace;  // name, OBJ path
    std::vector<std::string> remove;
    std::vector<std::pair<std::string, std::string>> rename;   // old, new
    std::vector<std::string> renameSource;  // per rename: the --rename-map file it came from; "" for --rename
    std::vector<std::string> reorder;                          // every target's new position (all names)
    float scale = 1.0f;                                        // the --scale the OBJs were extracted with
    // New targets as weighted sums of the input's targets (docs/rig.md "combine"), made first, from
    // the targets as the file has them; recorded in mesh.extras.derivedTargets.
    std::vector<CombineOp> combine;
};
struct TargetsReport {
    std::string mesh;
    std::vector<std::string> before, after;  // target names
    size_t clipsRemapped = 0;                // weight samplers rewritten
    std::vector<EncodedFile> files;
};
// Edits in this order: combine, replace, remove, rename, add, reorder. Every primitive keeps the same target
// count and order, default weights and every weights clip follow (each keeps driving the same shapes).
MORPHKIT_API Result<TargetsReport> editTargets(const std::string& path, const std::string& outputPath,
                                               const MeshSelector& select, const TargetEdits& edits,
                                               Diagnostics& diag, const Limits& limits = Limits{});
// A rename map file: a JSON object {"old": "new", ...} (e.g. to ARKit names).
MORPHKIT_API Result<std::vector<std::pair<std::string, std::string>>> loadRenameMap(const std::string& path,
                                                                                    const Limits& limits);

}  // namespace morphkit
