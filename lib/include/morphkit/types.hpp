// morphkit's plain data: every stage reads and writes these structs, nothing else.
// No behaviour here beyond trivial accessors; invariants are written as trailing comments.
#pragma once

#include "morphkit/export.hpp"  // MORPHKIT_API: the functions a shared libmorphkit exports

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace morphkit {

// ---------------------------------------------------------------------------------------------
// Errors and warnings (library code never prints: it returns these)

enum class ErrorKind {
    Usage,   // the caller asked for something inconsistent (bad option value, duplicate name)
    Input,   // an input file is missing, unreadable or does not correspond
    Output,  // the output could not be written
    MissingTool,  // a tool the command runs is not installed (validate: Node.js, the npm validator)
    ToolFailed,   // a tool the command runs ended without a complete answer
};

struct Error {
    ErrorKind kind = ErrorKind::Input;
    std::string file;     // the file at fault, empty when none
    int line = 0;         // 1-based line in `file`, 0 when unknown or not applicable
    std::string message;  // what is wrong
    std::string advice;   // what to do about it, may be empty
    // The option at fault (its key in morphkit/options.hpp), empty when none. The message then reads
    // after the option's name, which each front end spells its own way (--scale, scale=, /options/scale).
    std::string option = {};
};

struct Warning {
    std::string file;     // the file concerned, may be empty
    int line = 0;         // 1-based, 0 when not applicable
    std::string message;  // names what was ignored or changed, and why
    std::string option = {};  // as Error::option: the message reads after the option's name when set
};

// A sink the caller owns; stages append to it.
struct Diagnostics {
    std::vector<Warning> warnings;
};

template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : v_(std::move(value)) {}
    Result(Error error) : v_(std::move(error)) {}
    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() { return std::get<0>(v_); }
    const T& value() const { return std::get<0>(v_); }
    const Error& error() const { return std::get<1>(v_); }

private:
    std::variant<T, Error> v_;
};

struct Unit {};  // the value of a Result that carries nothing but success

// ---------------------------------------------------------------------------------------------
// Limits on untrusted input (docs/limits.md): every reader takes these, every one has an option
// that raises it. One source of truth for the defaults; the CLI's --help prints them from here.

struct Limits {
    uint64_t maxInputBytes = uint64_t(4) << 30;  // bytes per mesh or glTF input (OBJ, .glb, .gltf, .bin)
    // Bytes per side file: .mtl, texture image, timeline. Lower than maxInputBytes because a JSON
    // DOM takes about 10x its text in memory.
    uint64_t maxSideFileBytes = uint64_t(64) << 20;  // bytes per .mtl, texture image or timeline
    int maxJsonDepth = 64;                       // nesting of arrays/objects in any JSON input
    double maxCoordinate = 1e30;                 // |x| above this (or non-finite) is an input error
    // Frames `sample` prints or `--bake` samples per clip: 100,000 is 55 min at 30 fps; sample keeps
    // frames x weights doubles in memory (100,000 x 52 ARKit targets: 42 MB).
    uint64_t maxFrames = 100000;
    uint64_t maxKeys = 10000000;                 // keys in one clip (timeline or glTF sampler)
    // Numbers `sample` keeps for one file: frames x weights over its clips, and the sampler values it
    // reads to make them. 10 million doubles are 80 MB as rows (about 400 MB as a JSON report); ARKit's
    // 52 targets over 100,000 frames are 5.2 million. A 94 KB file of 1,000 nodes x 1,000 targets asks
    // 241 million for a 10 s clip.
    uint64_t maxSampleValues = 10000000;
    // Columns of a capture take (CSV header, Audio2Face facsNames): Live Link Face writes 63. Each
    // costs about 100 bytes before any row is read; 32M one-letter columns fit in 64 MiB.
    uint64_t maxCaptureColumns = 10000;
    bool allowOutsidePaths = false;              // mtllib, map_Kd, glTF URIs may leave the input's folder
    // Bytes `validate` hands the validator at once: a file and every file it names, checked before
    // each is read. The validator holds about three copies of them in node, and morphkit one until
    // they are sent: a 500 MB GLB peaks at 1.5 GB in node (docs/limits.md, tools/bench/validate_memory.sh).
    uint64_t maxValidateBytes = uint64_t(512) << 20;
};

// ---------------------------------------------------------------------------------------------
// OBJ import

struct ObjCorner {
    int position = -1;  // 0-based index into ObjFile::positions
    int texcoord = -1;  // 0-based, -1 when the corner has none
    int normal = -1;    // 0-based, -1 when the corner has none
};

struct ObjMaterial {
    std::string name;
    glm::vec4 baseColor{1.0f, 1.0f, 1.0f, 1.0f};  // Kd, alpha from d (or 1 - Tr)
    std::string textureName;                        // map_Kd as written in the .mtl, may be empty
    std::string texturePath;                        // map_Kd resolved against the .mtl folder
};

// One OBJ file as parsed, polygons untouched, faces in file order.
struct ObjFile {
    std::string path;
    std::vector<glm::vec3> positions;    // `v`, in file units
    std::vector<glm::vec2> texcoords;    // `vt`, OBJ convention (v up)
    std::vector<glm::vec3> normals;      // `vn`, as written (not necessarily unit length)
    std::vector<ObjCorner> corners;      // all face corners, face after face
    std::vector<uint32_t> faceStart;     // per face: first corner; size = faces + 1
    std::vector<int> faceMaterial;       // per face: index into `materials`, -1 for none
    std::vector<int> faceLine;           // per face: 1-based line of its `f` record
    std::vector<ObjMaterial> materials;  // from the mtllib files
    std::vector<std::string> materialLibraries;  // the .mtl files read, resolved paths (input-as-output check)
    // The neutral's `f` records as written (the bytes after "f "), for targets whose face lines are
    // byte-identical, which then need no parsing: face f is faceText[faceTextStart[f],
    // faceTextStart[f + 1]). Kept by an ObjRead::WithMaterials read of a file whose face text is at
    // most 8 MiB and has no negative (relative) index; otherwise both are empty.
    std::string faceText;
    std::vector<uint32_t> faceTextStart;
    // With faceText: the largest 0-based position, texcoord and normal index its faces use.
    int faceTextMaxIndex[3] = {-1, -1, -1};
};

// ---------------------------------------------------------------------------------------------
// The neutral mesh, ready for glTF: one primitive per material.

struct Material {
    std::string name;
    glm::vec4 baseColor{1.0f, 1.0f, 1.0f, 1.0f};  // linear RGBA factor
    std::string texturePath;                        // file to embed, empty for none
    std::vector<uint8_t> textureBytes;              // the image file's bytes (PNG or JPEG)
    std::string textureMime;                        // "image/png" or "image/jpeg"
    std::string alphaMode;                          // OPAQUE, MASK or BLEND; empty: BLEND when alpha < 1
    double alphaCutoff = 0.5;                       // with MASK
    bool doubleSided = false;
    // --merge-materials: the names of the OBJ materials merged into this one (same written values),
    // kept in the glTF material's extras.mergedFrom.
    std::vector<std::string> mergedFrom;
};

struct Primitive {
    int material = -1;                   // index into Mesh::materials
    std::vector<uint32_t> objPosition;   // per vertex: OBJ position index (targets are read by it)
    std::vector<uint32_t> objCorner;     // per vertex: first OBJ corner that made it (target normals)
    std::vector<glm::vec3> positions;    // per vertex, scaled (metres when --scale is right)
    std::vector<glm::vec3> normals;      // per vertex, unit length; empty when the mesh has none
    std::vector<glm::vec2> texcoords;    // per vertex, glTF convention (v down); empty when none
    std::vector<uint32_t> indices;       // triangle list, 3 per triangle, into this primitive's vertices
};

enum class NormalSource { None, File, Smooth };

struct Mesh {
    std::string name;                    // from the neutral's file stem
    NormalSource normalSource = NormalSource::None;
    std::vector<Primitive> primitives;   // never empty once imported
    std::vector<Material> materials;
    // The side files the mesh came from: the neutral's .mtl files and every embedded texture, resolved
    // paths. `build` refuses an output that is one of them (docs/limits.md).
    std::vector<std::string> sourceFiles;
};

// One attribute's deltas over one primitive's vertices, kept in the form that costs least memory
// (morph.cpp: compactDeltas): all zero (no values), sparse (the non-zero vertices only) or dense.
// A "zero" delta has all three components == 0 (so -0 counts as zero; the writer stores +0).
struct DeltaArray {
    size_t count = 0;                // the primitive's vertex count
    bool dense = false;              // values has `count` entries, indices is empty
    std::vector<uint32_t> indices;   // sparse: the vertices whose delta is not zero, increasing
    std::vector<glm::vec3> values;   // sparse: one per index; dense: one per vertex
    bool allZero() const { return values.empty(); }
};

// How a rig operation made a target (docs/rig.md); written to mesh.extras.derivedTargets.
struct TargetOrigin {
    std::string op;                 // "inbetween", "split", "mirror", "corrective"
    std::vector<std::string> from;  // its source target, or the corrective's drivers
    std::string detail;             // e.g. "weight 0.5", "x > 0, falloff 0.02", "product"
    // In-betweens and correctives with clips: the weight curves' largest error against the rig
    // formula (measured as `sample` evaluates the file), and whether they had to be fitted.
    std::optional<double> maxWeightError;
    bool fitted = false;
};

// A morph target: deltas over every vertex of every primitive of the Mesh.
struct Target {
    std::string name;
    std::string sourceFile;
    std::optional<TargetOrigin> origin;      // made by a rig operation; none for a target file
    std::vector<DeltaArray> positionDeltas;  // [primitive], scaled units
    std::vector<DeltaArray> normalDeltas;    // [primitive]; empty when the mesh has no normals
};

// ---------------------------------------------------------------------------------------------
// Animation

enum class Interpolation { Step, Linear, CubicSpline };  // the glTF sampler modes

// One target's weight track of a per-target clip: its own keys, the clip's interpolation.
struct ClipChannel {
    size_t target = 0;                  // the target index (the k of /nodes/{n}/weights/k)
    std::vector<float> times;           // seconds, strictly increasing
    std::vector<float> values;          // one weight per key
    std::vector<float> inTangents;      // one per key, weight per second; CubicSpline only
    std::vector<float> outTangents;
};

// One clip = one glTF animation with one `weights` channel on the mesh node.
struct Clip {
    std::string name;
    Interpolation interpolation = Interpolation::Linear;
    std::string curve;                  // authored curve: step, linear, hermite, catmull-rom, cubic
    double fps = 24.0;                  // the artist's frame rate, kept so viewers show frames
    std::vector<float> times;           // key times in seconds, strictly increasing
    std::vector<float> values;          // keys x targets: each key's weights together
    std::vector<float> inTangents;      // keys x targets, weight per second; CubicSpline only
    std::vector<float> outTangents;     // keys x targets, weight per second; CubicSpline only
    // KHR_animation_pointer (--animation-channels pointer, docs/pointer.md): one track per target
    // the clip owns, each its own sampler on /nodes/{n}/weights/{target}. When not empty, it is
    // what is written, and times/values/tangents above are empty.
    std::vector<ClipChannel> channels;
    // With WeightOutputs::Normalized: keep this clip's weights outputs float all the same. Set by a
    // capture or speech fit whose keys, rounded as stored, would leave its tolerance at some row.
    bool floatOutputs = false;
};

// ---------------------------------------------------------------------------------------------
// Options: every switch and its default, once. The CLI's --help prints these defaults.

enum class NormalsMode { Auto, None };        // auto: use the neutral's normals, else compute smooth ones
enum class SparseMode { Auto, Always, Never };  // auto: per accessor, sparse when smaller
// meshopt forces dense targets; draco compresses the base mesh only and refuses --quantize (docs/compression.md)
enum class Compression { None, Meshopt, Draco };
// Which meshopt extension --compress meshopt writes (docs/compression.md): EXT_meshopt_compression
// (vertex codec version 0, read by every engine with a meshopt decoder) or KHR_meshopt_compression
// (vertex codec version 1: smaller; needs a meshoptimizer 1.x decoder, e.g. three.js r187).
enum class MeshoptExtension { Ext, Khr };
// How --quantize rounds a position delta (compress.hpp, quantizeDeltas): delta = round(delta / step),
// morphed within one step; position = round(target) - round(base), morphed within half a step;
// bounded = delta rounding, moved by a step where that keeps base + delta within a 3D bound it
// would otherwise leave (the grid for --position-error E is then 2E / sqrt(3): every base and morphed
// position within E, Euclidean).
enum class MorphRounding { Delta, Position, Bounded };
// How `weights` animation sampler outputs are stored (docs/compression.md, "Compact animation"):
// float, or normalized integers where a clip's values (tangents included) allow: UNSIGNED_SHORT
// when all are in [0, 1], SHORT within [-1, 1] (8-bit where that rounds no worse than 16-bit's
// half step), float otherwise. The glTF 2.0 core spec allows all four for weights.
enum class WeightOutputs { Float, Normalized };

struct BuildOptions {
    float scale = 1.0f;                   // multiplies positions and deltas (cm -> m: 0.01)
    NormalsMode normals = NormalsMode::Auto;
    SparseMode sparse = SparseMode::Auto;
    float deltaEpsilon = 0.0f;            // delta components below this (scaled units) count as zero
    std::string generator;                // asset.generator, filled in by the library when empty
    bool quantize = false;                // KHR_mesh_quantization: int16 positions, int8 normals, uint16 UVs
    // With --quantize (docs/compression.md): positions and position deltas use a grid of 2^bits - 1
    // steps across the largest extent (stored as int16 whatever the bits). 14 = gltfpack's default;
    // its step is then smaller than gltfpack's on the ICT rig (whose grid also spans the deltas).
    int positionBits = 14;                // 8..16
    // > 0: the largest per-axis position error wanted instead (output units, e.g. metres), base and
    // morphed positions alike: the grid step is that (delta rounding) or twice it (position
    // rounding), and positionBits is not used.
    double positionError = 0;
    MorphRounding morphRounding = MorphRounding::Delta;
    // > 0, with --quantize: normal deltas may move a step from their rounding where that keeps each
    // morphed normal within this many degrees (or the rounding's own error, if larger) of the float
    // one, to make the streams smoother (docs/compression.md); 0: rounded.
    double normalDeltaError = 0;
    bool clampNormalDeltas = true;        // normal deltas always snorm8, components clamped to [-1, 1]
                                          // (false: float when any component leaves [-1, 1])
    Compression compress = Compression::None;
    MeshoptExtension meshoptExtension = MeshoptExtension::Ext;  // with Compression::Meshopt only
    WeightOutputs weightOutputs = WeightOutputs::Float;        // --weight-outputs
    // Drop TEXCOORD_0 from primitives whose material has no texture, welding the vertices that then
    // coincide (same OBJ position and normal); a warning names what was dropped. gltfpack does this.
    bool dropUnusedTexcoords = false;
    // One primitive for all OBJ materials whose glTF materials would be equal but for the name
    // (fewer draw calls; vertices they share weld); the other names go to material.extras.mergedFrom.
    bool mergeMaterials = false;
    // --materials (docs/materials.md): a JSON file of per-material settings by MTL name, applied
    // before --merge-materials compares them; a name the mesh lacks is a warning, or an error with
    // strictMaterials (--strict).
    std::string materialsFile;
    bool strictMaterials = false;
    Limits limits;                        // on every file this build reads (docs/limits.md)
    // Worker threads for reading targets and encoding: 0 = std::thread::hardware_concurrency().
    // The output is the same bytes whatever the count.
    unsigned threads = 0;
};

// What `build` puts in a glTF file.
struct Asset {
    Mesh mesh;
    std::vector<Target> targets;  // in the order given by the user
    std::vector<Clip> clips;
};

}  // namespace morphkit
