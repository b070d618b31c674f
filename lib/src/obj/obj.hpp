// The OBJ stage (internal): reading OBJ/MTL text, UTF-8 repair, triangulation, the streaming target
// reader. Not installed: front ends go through build.hpp / import.hpp.
#pragma once

#include "morphkit/types.hpp"
#include "mesh/mesh.hpp"
#include <array>
#include <string>
#include <vector>

namespace morphkit {

Result<std::string> readTextFile(const std::string& path);
enum class ObjRead { WithMaterials, GeometryOnly };  // targets need no materials
// Reads an OBJ and (WithMaterials) every mtllib it names, relative to the OBJ.
// The OBJ is read with limits.maxInputBytes; each mtllib must resolve inside the OBJ's folder tree
// (symlinks followed) unless limits.allowOutsidePaths, and is read with limits.maxSideFileBytes: one
// refused or missing is a warning, its materials white. Errors (bad number, index 0, an index out of
// range or overflowing, a coordinate non-finite or above limits.maxCoordinate) name the file and line.
Result<ObjFile> parseObjFile(const std::string& path, Diagnostics& diag,
                                          ObjRead read = ObjRead::WithMaterials, const Limits& limits = Limits{});
// The same from memory: `path` is used in messages, `textureDir` resolves map_Kd. `mtlText`
// (all material libraries) is read at the first `mtllib` line, as tinyobjloader does.
Result<ObjFile> parseObjText(const std::string& text, const std::string& mtlText,
                                          const std::string& path, const std::string& textureDir, Diagnostics& diag,
                                          const Limits& limits = Limits{});

// --- text.cpp --------------------------------------------------------------------------------
// `text` as UTF-8: bytes that are not valid UTF-8 are read as Latin-1; `changed` is set if any were.
std::string toUtf8(const std::string& text, bool& changed);

// --- triangulate.cpp ---------------------------------------------------------------------------
// Triangles as corner indices into `polygon`, winding preserved; handles concave polygons.
// Up to kLargePolygon corners: exhaustive ear clipping (O(n^2), the triangles every release made);
// above: triangulateLarge, near-linear, earcut's walk over a grid of the concave corners (docs/design.md).
constexpr size_t kLargePolygon = 256;
std::vector<std::array<uint32_t, 3>> triangulatePolygon(const std::vector<glm::vec3>& polygon);
std::vector<std::array<uint32_t, 3>> triangulateLarge(const std::vector<glm::vec3>& polygon);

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
Result<Unit> parseTargetObj(const std::string& path, const ObjFile& neutral, Diagnostics& diag,
                                         const Limits& limits, ObjScratch& scratch);

}  // namespace morphkit
