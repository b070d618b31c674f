// Looking at a glTF file, any tool's: what `inspect` reports (inspectFile), and the file with every
// external file it names, read under the path policy (readGltfBundle, what `validate` hands the
// Khronos validator). `sample` (sampleFile) is in animation.hpp. Nothing here prints.
#pragma once

#include "morphkit/types.hpp"
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace morphkit {

struct InspectTarget {
    std::string name;
    // Largest |POSITION delta| over the mesh's primitives, with the scale of the node that uses the
    // mesh applied: output units for quantized files (whose node scale is one grid step).
    double maxDisplacement = 0;
    bool sparse = false;         // any of its POSITION accessors sparse
    std::optional<TargetOrigin> origin;  // mesh.extras.derivedTargets (a rig's derived target)
};
struct InspectPrimitive {
    size_t vertices = 0;
    size_t triangles = 0;  // 0 for non-triangle modes
    int mode = 4;
    std::string material;
    std::vector<std::string> attributes;
    std::vector<std::string> compression;  // extensions on the primitive (e.g. draco)
};
struct InspectMesh {
    std::string name;
    // The node whose scale maxDisplacement includes (the first node using the mesh; -1 when none
    // or when it has no scale), and that scale: a quantized file's dequantisation lives there.
    int scaleNode = -1;
    double scale[3] = {1, 1, 1};
    std::vector<InspectPrimitive> primitives;
    std::vector<InspectTarget> targets;
};
struct InspectAnimation {
    std::string name;
    double duration = 0;      // seconds
    size_t keys = 0;          // of its largest sampler
    std::vector<std::string> interpolations;
    std::string curve;        // morphkit's authored curve, from extras, when present
    double fps = 0;           // from extras, 0 when absent
    size_t channels = 0;
    // The lowest and highest weight its weights samplers key (values only, not tangents); both 0
    // without weights channels. glTF allows any value; some engines clamp (docs/engines.md).
    double minWeight = 0, maxWeight = 0;
    // A CUBICSPLINE weights sampler with a non-zero tangent: what an importer that drops tangents
    // (Blender 3.4) plays differently; zero tangents (--interpolation hermite) it plays right.
    bool cubicTangents = false;
    // A CUBICSPLINE weights sampler with a middle key strictly between its neighbours (rising or
    // falling through it) for some target: Blender 3.4's importer drops the tangents and gives
    // such a key a sloped automatic handle, so even zero tangents play differently there.
    bool cubicSlopedKeys = false;
    // KHR_animation_pointer channels on morph weights (/nodes/{n}/weights[/k], docs/pointer.md),
    // and the pointers to any other property: kept by the editing commands, not read.
    size_t pointerChannels = 0;
    std::vector<std::string> otherPointers;
    // A weights sampler output stored as normalized integers (--weight-outputs normalized, or
    // another tool's quantized animation): the engines that read it as float are in docs/engines.md.
    bool normalizedOutputs = false;
};
// What `build --quantize` measured against the float data and recorded in asset.extras.morphkit.
struct InspectQuantization {
    double step = 0;             // one grid step, output units
    double maxBaseError = 0;     // largest per-axis error of a base position
    double maxMorphedError = 0;  // of base + one target at weight 1
};
struct InspectReport {
    std::string file;
    std::optional<InspectQuantization> quantization;  // absent when the file has no record
    std::string generator;
    std::vector<std::string> extensionsUsed;
    std::vector<std::string> extensionsRequired;  // a reader that lacks one must refuse the file
    std::vector<InspectMesh> meshes;
    std::vector<InspectAnimation> animations;
    std::map<std::string, size_t> bytesByCategory;  // geometry, targets, animation, images, other
    size_t fileBytes = 0;
};
MORPHKIT_API Result<InspectReport> inspectFile(const std::string& path, Diagnostics& diag,
                                               const Limits& limits = Limits{});


// A glTF file and the external files it names (buffer and image URIs), each read through the checks
// every input gets: the path policy (inside the file's folder unless limits.allowOutsidePaths),
// regular files only, limits.maxInputBytes each. For `validate`, which hands the Khronos validator
// these bytes and nothing else. A URI that is refused has no bytes and the error saying why.
struct GltfResource {
    std::string uri;      // as written in the file (percent-encoded)
    std::string pointer;  // of its first use, e.g. /images/0/uri
    std::vector<uint8_t> bytes;
    std::optional<Error> refused;  // outside the folder, not a regular file, too large, missing
};
struct GltfBundle {
    std::string path;
    std::vector<uint8_t> bytes;            // the file (a GLB: its declared length)
    std::vector<GltfResource> resources;   // empty when the JSON does not parse (the validator says so)
    size_t refusedCount = 0;
};
// Errors: the file itself (not a regular file, too large, not a glTF file, JSON nested too deep),
// or the file and what it names coming to more than maxTotalBytes (validate passes
// Limits::maxValidateBytes; asked before each file is read).
MORPHKIT_API Result<GltfBundle> readGltfBundle(const std::string& path, const Limits& limits, Diagnostics& diag,
                                               uint64_t maxTotalBytes = UINT64_MAX);

// ---------------------------------------------------------------------------------------------
// validate: the Khronos glTF-Validator pinned in package.json (npm gltf-validator), run by node
// through tools/js/validate.mjs. Every byte it sees is read here first (readGltfBundle), so node
// reads no input file itself (docs/limits.md).

struct ValidateRequest {
    std::vector<std::string> files;  // .glb / .gltf
    Limits limits;                   // the readers' limits for the files and what they name
    // tools/js/validate.mjs; empty: $MORPHKIT_VALIDATOR, else the source tree's this library was
    // built from. The npm module is looked for in node_modules beside tools/.
    std::string validatorScript;
    std::string node;  // empty: $MORPHKIT_NODE, else `node` on PATH
};
struct ValidateMessage {
    int severity = 0;          // 0 error, 1 warning, 2 info, 3 hint (the validator's numbers)
    std::string code;          // e.g. ACCESSOR_MIN_MISMATCH
    std::string where;         // a JSON pointer, or "byte N" for GLB/binary issues; may be empty
    std::string message;
    // "glTF-Validator", "KHR_texture_basisu check" (tools/js/basisu_check.mjs) or
    // "KHR_animation_pointer check" (tools/js/pointer_check.mjs)
    std::string source;
};
struct ValidateFile {
    std::string file;
    int errors = 0, warnings = 0, infos = 0, hints = 0;  // the validator's counts
    std::string rejected;                    // why the validator rejected the file outright; empty when not
    std::vector<ValidateMessage> messages;   // every message, file order
    // The validator's messages on KTX2 images answered by the KHR_texture_basisu check instead (it
    // does not know the extension): out of the counts, kept so they are not lost.
    std::vector<ValidateMessage> replaced;
    std::vector<Error> refused;              // URIs morphkit did not read (path policy, size, not a file)
    // KHR_animation_pointer channels, checked by tools/js/pointer_check.mjs for what the pinned
    // validator cannot judge (docs/pointer.md); all 0 and empty in a file without any.
    int pointerChannels = 0, pointerWeightChannels = 0, pointerErrors = 0;
    std::vector<std::string> otherPointers;  // pointers to other properties: not checked
    bool ok() const { return errors == 0 && refused.empty() && rejected.empty(); }
};
struct ValidateReport {
    std::string validatorVersion;  // package.json's, "?" when unreadable
    std::string validatorModule;   // that package.json's path
    std::vector<ValidateFile> files;  // request order
    bool ok() const {
        for (const auto& f : files)
            if (!f.ok()) return false;
        return true;
    }
    size_t warnings() const {
        size_t n = 0;
        for (const auto& f : files) n += size_t(f.warnings);
        return n;
    }
};
// Errors: a file that cannot be read (Input), node or the module missing (MissingTool), the
// validator ending without a complete report (ToolFailed). A file with errors is not an Error: its
// ValidateFile says so (report.ok() is false).
MORPHKIT_API Result<ValidateReport> runValidate(const ValidateRequest& request, Diagnostics& diag);

}  // namespace morphkit
