// Internal: a glTF file opened for editing (lib/src/edit; docs/editing.md). Two views of one file,
// both through the checked reading layer: `model`, decoded (meshopt, Draco, sparse) for reading
// data, and `doc`, the JSON as written, which is what gets edited and written back. Edits only
// append views and accessors (and rewrite members of the mesh, its nodes and weight samplers), so
// every index and every other byte of the file stays as it was.
#pragma once

#include "morphkit/edit.hpp"
#include "gltf/gltf_model.hpp"

#include <glm/mat4x4.hpp>

namespace morphkit {

struct EditDoc {
    std::string path;
    tinygltf::Model model;   // decoded; its accessor, mesh, node and animation indices are doc's
    nlohmann::json doc;      // as written
    std::vector<uint8_t> bin;  // the output's buffer 0: the input's data buffers joined, then appended views
    std::vector<int> bufferMap;  // [input buffer]: its index in the output
    std::vector<std::string> readFiles;  // the input and every external buffer and image it read: never outputs
};
Result<EditDoc> openEditDoc(const std::string& path, Diagnostics& diag, const Limits& limits);

// The mesh `select` names, or the only one with morph targets (usage error listing them otherwise).
// `needTargets`: a mesh without targets is an error; without it, a file's only mesh is chosen even
// when it has no targets yet.
Result<int> selectMesh(const tinygltf::Model& model, const MeshSelector& select, const std::string& path,
                       bool needTargets = true);
// targetNames when it names every target once, else target<i> (a warning says why when present but unusable).
std::vector<std::string> meshTargetNames(const tinygltf::Model& model, int mesh, Diagnostics* diag,
                                         const std::string& path);
std::string meshLabel(const tinygltf::Model& model, int mesh);
// Nodes instancing `mesh`, in index order.
std::vector<int> nodesOfMesh(const tinygltf::Model& model, int mesh);

// One primitive of a morph mesh, read as floats (normalized integers mapped, sparse applied).
struct MorphPrimitive {
    int material = -1;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;    // empty when absent
    std::vector<glm::vec2> texcoords;  // TEXCOORD_0, glTF convention; empty when absent
    std::vector<uint32_t> indices;     // triangle list (strips and fans converted)
    std::vector<std::vector<glm::vec3>> positionDeltas;  // [target]; empty when the target has no POSITION
    std::vector<std::vector<glm::vec3>> normalDeltas;    // [target]; empty when the target has no NORMAL
};
struct MorphMesh {
    int index = -1;
    std::string label;
    std::vector<std::string> targetNames;
    size_t targetCount = 0;
    std::vector<MorphPrimitive> primitives;
};
Result<MorphMesh> readMorphMesh(const tinygltf::Model& model, int mesh, const std::string& path, Diagnostics& diag);

// One weights channel on a node of the mesh, its sampler read out.
struct WeightClip {
    int animation = -1;
    int channel = -1;
    int sampler = -1;
    std::string name;      // the animation's name, or animation<i>
    std::string interpolation;  // STEP, LINEAR, CUBICSPLINE
    double fps = 0;        // extras.fps when present, else 0
    std::string curve;     // extras.curve (morphkit's) when present
    std::vector<float> times;
    std::vector<float> output;  // as stored: keys x targets (x3 for CUBICSPLINE: in, value, out)
};
// Every weights channel whose node instances `mesh`, in animation then channel order. Errors: a
// sampler whose output does not hold keys x targets values.
Result<std::vector<WeightClip>> readWeightClips(const tinygltf::Model& model, int mesh, const std::string& path);

// Appends a bufferView of `bytes` to buffer 0 (4-byte aligned); target 0 = none. Returns its index.
int appendView(EditDoc& d, const void* bytes, size_t size, int target = 0);
// Appends an accessor; returns its index.
int appendAccessor(EditDoc& d, nlohmann::json accessor);
// A float SCALAR accessor (min/max when `bounds`), its own view.
int appendFloats(EditDoc& d, const std::vector<float>& values, bool bounds);
// A float VEC3 attribute accessor (a morph target's deltas), dense or sparse whichever is smaller;
// an all-zero one stays dense (some engines crash on accessors without a bufferView). Exact min/max.
int appendDeltas(EditDoc& d, const std::vector<glm::vec3>& deltas, bool bounds);
// A new sampler output (keys x n values) for an existing weights sampler, replacing its `output`.
void setSamplerOutput(EditDoc& d, const WeightClip& clip, const std::vector<float>& output);

// The edited file as the output: `.glb` (one buffer, the BIN chunk) or `.gltf` + `.bin`.
Result<std::vector<EncodedFile>> encodeEditDoc(EditDoc& d, const std::string& outputPath);

// The transform `extract` applies to positions (docs/editing.md): identity, or, for a quantized
// POSITION (integer components) used by one node without a skin, that node's local matrix.
glm::mat4 dequantizeTransform(const tinygltf::Model& model, int mesh, bool& applied);

}  // namespace morphkit
