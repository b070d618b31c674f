// The mesh stage (internal): the glTF mesh from the neutral OBJ, normals, and each target's deltas
// against it. Not installed.
#pragma once

#include "morphkit/types.hpp"
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace morphkit {

Result<Mesh> buildMesh(const ObjFile& neutral, const BuildOptions& options, Diagnostics& diag);
// The MIME type the bytes are (PNG or JPEG by signature), empty for anything else.
std::string imageMimeOfBytes(const std::vector<uint8_t>& bytes);

// --materials (materials_file.cpp, docs/materials.md): what a setting leaves out stays as the MTL says.
struct MaterialSetting {
    std::optional<glm::vec4> baseColor;
    std::optional<float> alpha;
    std::string alphaMode;  // empty: unchanged
    std::optional<double> alphaCutoff;
    std::optional<bool> doubleSided;
    std::string texturePath, textureMime;  // empty: unchanged
    std::vector<uint8_t> textureBytes;
};
struct MaterialSettings {
    std::string file;
    std::map<std::string, MaterialSetting> byName;
};
// Empty `file`: no settings.
Result<MaterialSettings> loadMaterialSettings(const std::string& file, const Limits& limits);
void applyMaterialSetting(const MaterialSetting& setting, Material& material);
// Names of the file that no material of the mesh has (`used`): a warning, or an error when `strict`.
Result<Unit> checkMaterialSettingsUsed(const MaterialSettings& settings, const std::vector<std::string>& used,
                                       bool strict, Diagnostics& diag);
// Every triangle of the mesh as OBJ position indices (3 per triangle).
std::vector<uint32_t> positionTriangles(const Mesh& mesh);

// Area-weighted smooth normals per position; zero-length ones become +Z and are counted in `fixed`.
std::vector<glm::vec3> smoothNormals(const std::vector<glm::vec3>& positions,
                                                  const std::vector<uint32_t>& triangles, size_t& fixed);
glm::vec3 unitOr(const glm::vec3& n, size_t& fixed);

// What every target's deltas are computed against, computed once per neutral.
struct MorphBasis {
    std::vector<uint32_t> triangles;      // positionTriangles(mesh)
    std::vector<glm::vec3> smoothNormals;  // of the neutral, per OBJ position
};
MorphBasis makeMorphBasis(const ObjFile& neutral, const Mesh& mesh);
// Same vertex count and the same face list (corner for corner); the error names the first difference.
Result<Unit> checkCorrespondence(const ObjFile& neutral, const ObjFile& target);
// Dense deltas -> the DeltaArray that keeps them in the least memory, and back (zeros filled in).
DeltaArray compactDeltas(const std::vector<glm::vec3>& dense);
void expandDeltas(const DeltaArray& deltas, std::vector<glm::vec3>& dense);
std::vector<glm::vec3> expandDeltas(const DeltaArray& deltas);
Result<Target> computeTarget(const std::string& name, const ObjFile& neutral, const ObjFile& target,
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
bool needsMorphBasis(const ObjFile& neutral, const TargetView& target, const Mesh& mesh);
Result<Target> computeTarget(const std::string& name, const ObjFile& neutral, const TargetView& target,
                                          const Mesh& mesh, const MorphBasis& basis, const BuildOptions& options,
                                          Diagnostics& diag);

}  // namespace morphkit
