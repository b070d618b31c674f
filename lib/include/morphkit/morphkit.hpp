// morphkit's library API: each pipeline stage's entry points, over the plain data in types.hpp.
// Stages return errors as values; warnings go to the caller's Diagnostics. Nothing here prints.
#pragma once

#include "morphkit/types.hpp"
#include "morphkit/version.hpp"
#include "morphkit/animation.hpp"
#include "morphkit/capture.hpp"
#include "morphkit/speech.hpp"
#include "morphkit/compress.hpp"

#include <array>
#include <functional>
#include <map>
#include <optional>

namespace morphkit {

// --- obj_import.cpp ----------------------------------------------------------------------------
MORPHKIT_API Result<std::string> readTextFile(const std::string& path);
enum class ObjRead { WithMaterials, GeometryOnly };  // targets need no materials
// Reads an OBJ and (WithMaterials) every mtllib it names, relative to the OBJ.
// The OBJ is read with limits.maxInputBytes; each mtllib must resolve inside the OBJ's folder tree
// (symlinks followed) unless limits.allowOutsidePaths, and is read with limits.maxSideFileBytes: one
// refused or missing is a warning, its materials white. Errors (bad number, index 0, an index out of
// range or overflowing, a coordinate non-finite or above limits.maxCoordinate) name the file and line.
MORPHKIT_API Result<ObjFile> parseObjFile(const std::string& path, Diagnostics& diag,
                                          ObjRead read = ObjRead::WithMaterials, const Limits& limits = Limits{});
// The same from memory: `path` is used in messages, `textureDir` resolves map_Kd. `mtlText`
// (all material libraries) is read at the first `mtllib` line, as tinyobjloader does.
MORPHKIT_API Result<ObjFile> parseObjText(const std::string& text, const std::string& mtlText,
                                          const std::string& path, const std::string& textureDir, Diagnostics& diag,
                                          const Limits& limits = Limits{});

// --- text.cpp --------------------------------------------------------------------------------
// `text` as UTF-8: bytes that are not valid UTF-8 are read as Latin-1; `changed` is set if any were.
MORPHKIT_API std::string toUtf8(const std::string& text, bool& changed);

// --- triangulate.cpp ---------------------------------------------------------------------------
// Triangles as corner indices into `polygon`, winding preserved; handles concave polygons.
// Up to kLargePolygon corners: exhaustive ear clipping (O(n^2), the triangles every release made);
// above: triangulateLarge, near-linear, earcut's walk over a grid of the concave corners (docs/design.md).
constexpr size_t kLargePolygon = 256;
MORPHKIT_API std::vector<std::array<uint32_t, 3>> triangulatePolygon(const std::vector<glm::vec3>& polygon);
MORPHKIT_API std::vector<std::array<uint32_t, 3>> triangulateLarge(const std::vector<glm::vec3>& polygon);

// --- mesh_build.cpp ----------------------------------------------------------------------------
MORPHKIT_API Result<Mesh> buildMesh(const ObjFile& neutral, const BuildOptions& options, Diagnostics& diag);
// Every triangle of the mesh as OBJ position indices (3 per triangle).
MORPHKIT_API std::vector<uint32_t> positionTriangles(const Mesh& mesh);

// --- normals.cpp -------------------------------------------------------------------------------
// Area-weighted smooth normals per position; zero-length ones become +Z and are counted in `fixed`.
MORPHKIT_API std::vector<glm::vec3> smoothNormals(const std::vector<glm::vec3>& positions,
                                                  const std::vector<uint32_t>& triangles, size_t& fixed);
MORPHKIT_API glm::vec3 unitOr(const glm::vec3& n, size_t& fixed);

// --- morph.cpp ---------------------------------------------------------------------------------
// What every target's deltas are computed against, computed once per neutral.
struct MorphBasis {
    std::vector<uint32_t> triangles;      // positionTriangles(mesh)
    std::vector<glm::vec3> smoothNormals;  // of the neutral, per OBJ position
};
MORPHKIT_API MorphBasis makeMorphBasis(const ObjFile& neutral, const Mesh& mesh);
// Same vertex count and the same face list (corner for corner); the error names the first difference.
MORPHKIT_API Result<Unit> checkCorrespondence(const ObjFile& neutral, const ObjFile& target);
// Dense deltas -> the DeltaArray that keeps them in the least memory, and back (zeros filled in).
MORPHKIT_API DeltaArray compactDeltas(const std::vector<glm::vec3>& dense);
MORPHKIT_API void expandDeltas(const DeltaArray& deltas, std::vector<glm::vec3>& dense);
MORPHKIT_API std::vector<glm::vec3> expandDeltas(const DeltaArray& deltas);
MORPHKIT_API Result<Target> computeTarget(const std::string& name, const ObjFile& neutral, const ObjFile& target,
                                          const Mesh& mesh, const MorphBasis& basis, const BuildOptions& options,
                                          Diagnostics& diag);
// What computeTarget needs of a target whose faces are already known to match the neutral's
// (the streaming target reader checks them as it reads, parseTargetObj): its `v` and `vn` lines
// and, per corner in the neutral's order, the `vn` index it uses (-1 for none).
struct TargetView {
    const std::string& path;
    const std::vector<glm::vec3>& positions;
    const std::vector<glm::vec3>& normals;
    const std::vector<int>& cornerNormal;
    // cornerNormal is left empty: every corner uses the neutral's `vn` index (the common case; a
    // worker then holds no per-corner array).
    bool neutralCornerNormals = false;
};
// Whether computeTarget reads `basis` for this target: it has no normals of its own, or the
// neutral has none. Otherwise an empty MorphBasis will do (importRig makes it only when needed).
MORPHKIT_API bool needsMorphBasis(const ObjFile& neutral, const TargetView& target, const Mesh& mesh);
MORPHKIT_API Result<Target> computeTarget(const std::string& name, const ObjFile& neutral, const TargetView& target,
                                          const Mesh& mesh, const MorphBasis& basis, const BuildOptions& options,
                                          Diagnostics& diag);

// --- obj_import.cpp: targets -------------------------------------------------------------------
// A worker's buffers, reused from one target to the next: a worker touches fresh pages only for a
// file larger than any before.
struct ObjScratch {
    std::string text;              // one block of the file being read (about 1 MiB)
    ObjFile obj;                   // its positions and normals (the fallback: the whole file)
    std::vector<int> cornerNormal;
    bool fullRead = false;         // the last target was read again in full (it differed or failed)
    bool neutralCornerNormals = false;  // cornerNormal is empty: the neutral's vn indices (TargetView)
    TargetView view() const { return TargetView{obj.path, obj.positions, obj.normals, cornerNormal, neutralCornerNormals}; }
};
// Reads a target OBJ against the neutral, streaming: faces are checked as they are read and not
// stored, the text is never held whole. When anything differs or fails, the file is read again in
// full (parseObjFile, GeometryOnly) and checked with checkCorrespondence, so every error and warning
// is the one that path gives. On success scratch.view() is the target.
MORPHKIT_API Result<Unit> parseTargetObj(const std::string& path, const ObjFile& neutral, Diagnostics& diag,
                                         const Limits& limits, ObjScratch& scratch);

// --- pipeline.cpp ------------------------------------------------------------------------------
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
// options.threads, or the hardware's when 0; at least 1.
MORPHKIT_API unsigned workerCount(const BuildOptions& options);
// `--targets-dir`: every .obj in `dir` except `neutralPath`, in name order, named by file stem.
MORPHKIT_API Result<std::vector<TargetInput>> targetsInDir(const std::string& dir, const std::string& neutralPath);

// --- gltf_build.cpp + gltf_write.cpp -----------------------------------------------------------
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
// .glb -> one file; .gltf -> the JSON and a .bin beside it (same stem). Nothing touches the disk.
MORPHKIT_API Result<std::vector<EncodedFile>> encodeAsset(const Asset& asset, const BuildOptions& options,
                                                          const std::string& outputPath);
// The same, freeing each target's deltas as soon as they are encoded, so that the deltas and the
// output bytes are not both in memory (the CLI's build). Afterwards every Target keeps its name and
// source file, but its positionDeltas/normalDeltas are empty; the mesh and clips are untouched.
MORPHKIT_API Result<std::vector<EncodedFile>> encodeAssetReleasing(Asset& asset, const BuildOptions& options,
                                                                   const std::string& outputPath);

// --- io/input.cpp ------------------------------------------------------------------------------
// Every input file is read through this: it must be a regular file (a FIFO, device or folder is an
// input error before any byte is read) of at most `maxBytes` bytes.
MORPHKIT_API Result<std::vector<uint8_t>> readInputFile(const std::string& path, uint64_t maxBytes);
MORPHKIT_API Result<std::string> readInputText(const std::string& path, uint64_t maxBytes);
// A glTF input (.glb or .gltf) through the same checks, its kind decided from its first bytes
// before the rest is read: a GLB's 12-byte header (version 2, a length no larger than the file; only
// that length is read, bytes after it are a warning), or a '{' after a UTF-8 BOM and white space.
// Anything else is "not a glTF file" at once, whatever its size (docs/limits.md).
MORPHKIT_API Result<std::vector<uint8_t>> readGltfInput(const std::string& path, uint64_t maxBytes, Diagnostics& diag);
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
// Errors: the file itself (not a regular file, too large, not a glTF file, JSON nested too deep).
MORPHKIT_API Result<GltfBundle> readGltfBundle(const std::string& path, const Limits& limits, Diagnostics& diag);
// An input file read in blocks, for parsers that stream: opened with the same checks.
class MORPHKIT_API InputFile {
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
MORPHKIT_API Result<Unit> checkJsonDepth(const char* text, size_t size, int maxDepth, const std::string& file);
// Path policy for files an input names (mtllib, map_Kd, glTF buffer and image URIs): `ref`
// resolved against `baseDir`, symlinks followed, must lie inside the folder tree `root` (usually the
// input file's own folder) unless `allowOutside`. Returns the resolved path; the error names `from`
// (the file that names `ref`).
MORPHKIT_API Result<std::string> resolveInside(const std::string& ref, const std::string& baseDir,
                                               const std::string& root, bool allowOutside, const std::string& from);

// --- file_io.cpp -------------------------------------------------------------------------------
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
MORPHKIT_API Result<std::vector<uint8_t>> readBinaryFile(const std::string& path);

// --- inspect.cpp -------------------------------------------------------------------------------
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
// The quantization record of a .glb or .gltf (JSON) file's bytes, when it has one.
MORPHKIT_API std::optional<InspectQuantization> quantizationRecordOf(const std::vector<uint8_t>& fileBytes);

}  // namespace morphkit
