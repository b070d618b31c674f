// Stage 3: a target ObjFile -> Target: checked against the neutral vertex for vertex, then
// position and normal deltas over the neutral's glTF vertices.
#include "morphkit/morphkit.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include "mesh/mesh.hpp"

namespace morphkit {
namespace {

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

Error mismatch(const ObjFile& target, int line, std::string message) {
    return Error{ErrorKind::Input, target.path, line, std::move(message),
                 "every target must be the neutral mesh with moved vertices only: same vertex count, "
                 "same faces in the same order (re-export it from the same base mesh)"};
}

}  // namespace

namespace {

// The first face (< faces) whose corner count or corner positions differ; `faces` when none does.
// No strings here: this runs over every face of every target.
size_t firstDifferentFace(const ObjFile& neutral, const ObjFile& target, size_t faces) {
    if (neutral.faceStart.size() < faces + 1 || target.faceStart.size() < faces + 1) return 0;
    if (std::equal(neutral.faceStart.begin(), neutral.faceStart.begin() + long(faces + 1), target.faceStart.begin())) {
        // Same face layout: one pass over the corners' positions.
        const size_t corners = neutral.faceStart[faces];
        size_t c = 0;
        while (c < corners && neutral.corners[c].position == target.corners[c].position) ++c;
        if (c == corners) return faces;
        return size_t(std::upper_bound(neutral.faceStart.begin(), neutral.faceStart.begin() + long(faces + 1),
                                       uint32_t(c)) - neutral.faceStart.begin()) - 1;
    }
    for (size_t f = 0; f < faces; ++f) {
        const uint32_t n0 = neutral.faceStart[f], t0 = target.faceStart[f];
        const uint32_t nc = neutral.faceStart[f + 1] - n0, tc = target.faceStart[f + 1] - t0;
        if (nc != tc) return f;
        for (uint32_t c = 0; c < nc; ++c)
            if (neutral.corners[n0 + c].position != target.corners[t0 + c].position) return f;
    }
    return faces;
}

// The message for face f, which firstDifferentFace found to differ.
Error faceMismatch(const ObjFile& neutral, const ObjFile& target, size_t f) {
    const uint32_t n0 = neutral.faceStart[f], t0 = target.faceStart[f];
    const uint32_t nc = neutral.faceStart[f + 1] - n0, tc = target.faceStart[f + 1] - t0;
    const std::string where = "face " + std::to_string(f + 1) + " differs from the neutral's (" +
                              fileName(neutral.path) + ":" + std::to_string(neutral.faceLine[f]) + "): ";
    if (nc != tc)
        return mismatch(target, target.faceLine[f],
                        where + "it has " + std::to_string(tc) + " corners, the neutral's has " + std::to_string(nc));
    uint32_t c = 0;
    while (c + 1 < nc && neutral.corners[n0 + c].position == target.corners[t0 + c].position) ++c;
    const int np = neutral.corners[n0 + c].position, tp = target.corners[t0 + c].position;
    return mismatch(target, target.faceLine[f],
                    where + "corner " + std::to_string(c + 1) + " uses vertex " + std::to_string(tp + 1) +
                        ", the neutral's uses vertex " + std::to_string(np + 1));
}

}  // namespace

Result<Unit> checkCorrespondence(const ObjFile& neutral, const ObjFile& target) {
    if (target.positions.size() != neutral.positions.size())
        return mismatch(target, 0,
                        "has " + std::to_string(target.positions.size()) + " vertices; the neutral, " +
                            fileName(neutral.path) + ", has " + std::to_string(neutral.positions.size()));
    const size_t faces = std::min(neutral.faceLine.size(), target.faceLine.size());
    if (const size_t f = firstDifferentFace(neutral, target, faces); f < faces)
        return faceMismatch(neutral, target, f);
    if (target.faceLine.size() > faces)
        return mismatch(target, target.faceLine[faces],
                        "has " + std::to_string(target.faceLine.size()) + " faces; the neutral, " +
                            fileName(neutral.path) + ", has " + std::to_string(neutral.faceLine.size()) +
                            "; this is the first extra face");
    if (neutral.faceLine.size() > faces)
        return mismatch(target, 0,
                        "has " + std::to_string(target.faceLine.size()) + " faces; the neutral, " +
                            fileName(neutral.path) + ", has " + std::to_string(neutral.faceLine.size()) +
                            " (the first missing one is at " + fileName(neutral.path) + ":" +
                            std::to_string(neutral.faceLine[faces]) + ")");
    return Unit{};
}

DeltaArray compactDeltas(const std::vector<glm::vec3>& dense) {
    DeltaArray out;
    out.count = dense.size();
    auto zero = [](const glm::vec3& d) { return d.x == 0.0f && d.y == 0.0f && d.z == 0.0f; };
    size_t nonzero = 0;
    for (const auto& d : dense) nonzero += zero(d) ? 0 : 1;
    if (nonzero == 0) return out;
    // Sparse costs an index and a value (16 bytes) per non-zero vertex, dense 12 per vertex.
    if (nonzero * 16 >= dense.size() * 12) {
        out.dense = true;
        out.values = dense;
        return out;
    }
    out.indices.reserve(nonzero);
    out.values.reserve(nonzero);
    for (size_t i = 0; i < dense.size(); ++i)
        if (!zero(dense[i])) {
            out.indices.push_back(uint32_t(i));
            out.values.push_back(dense[i]);
        }
    return out;
}

void expandDeltas(const DeltaArray& d, std::vector<glm::vec3>& out) {
    if (d.dense) {
        out.assign(d.values.begin(), d.values.end());
        return;
    }
    out.assign(d.count, glm::vec3(0.0f));
    for (size_t j = 0; j < d.indices.size(); ++j) out[d.indices[j]] = d.values[j];
}

std::vector<glm::vec3> expandDeltas(const DeltaArray& d) {
    std::vector<glm::vec3> out;
    expandDeltas(d, out);
    return out;
}

MorphBasis makeMorphBasis(const ObjFile& neutral, const Mesh& mesh) {
    MorphBasis basis;
    basis.triangles = positionTriangles(mesh);
    size_t fixed = 0;  // already reported by buildMesh
    basis.smoothNormals = smoothNormals(neutral.positions, basis.triangles, fixed);
    return basis;
}

Result<Target> computeTarget(const std::string& name, const ObjFile& neutral, const ObjFile& target,
                             const Mesh& mesh, const MorphBasis& basis, const BuildOptions& options,
                             Diagnostics& diag) {
    if (auto ok = checkCorrespondence(neutral, target); !ok) return ok.error();
    std::vector<int> cornerNormal(target.corners.size());
    for (size_t c = 0; c < cornerNormal.size(); ++c) cornerNormal[c] = target.corners[c].normal;
    return computeTarget(name, neutral, TargetView{target.path, target.positions, target.normals, cornerNormal},
                         mesh, basis, options, diag);
}

namespace {

int normalIndexOf(const ObjFile& neutral, const TargetView& target, size_t corner) {
    return target.neutralCornerNormals ? neutral.corners[corner].normal : target.cornerNormal[corner];
}

// Every corner of the target names one of its own `vn` lines.
bool hasFileNormals(const ObjFile& neutral, const TargetView& target) {
    if (target.normals.empty()) return false;
    const size_t corners = target.neutralCornerNormals ? neutral.corners.size() : target.cornerNormal.size();
    for (size_t c = 0; c < corners; ++c)
        if (const int n = normalIndexOf(neutral, target, c); n < 0 || size_t(n) >= target.normals.size()) return false;
    return true;
}

}  // namespace

bool needsMorphBasis(const ObjFile& neutral, const TargetView& target, const Mesh& mesh) {
    if (mesh.normalSource == NormalSource::None) return false;
    return !(mesh.normalSource == NormalSource::File && hasFileNormals(neutral, target));
}

Result<Target> computeTarget(const std::string& name, const ObjFile& neutral, const TargetView& target,
                             const Mesh& mesh, const MorphBasis& basis, const BuildOptions& options,
                             Diagnostics& diag) {
    Target out;
    out.name = name;
    out.sourceFile = target.path;
    const double scale = options.scale;
    const float eps = options.deltaEpsilon;
    auto clean = [eps](glm::vec3 d) {
        if (eps > 0.0f)  // with the default 0 nothing is below it: skip the test per component
            for (int k = 0; k < 3; ++k)
                if (std::abs(d[k]) < eps) d[k] = 0.0f;
        return d;
    };
    std::vector<glm::vec3> deltas;  // one primitive's dense deltas, reused
    for (const auto& prim : mesh.primitives) {
        deltas.resize(prim.objPosition.size());
        for (size_t v = 0; v < deltas.size(); ++v) {
            const uint32_t p = prim.objPosition[v];
            // In double: the difference of two floats is exact there, rounded once to float.
            deltas[v] = clean(glm::vec3((glm::dvec3(target.positions[p]) - glm::dvec3(neutral.positions[p])) * scale));
        }
        for (size_t v = 0; v < deltas.size(); ++v)
            if (!std::isfinite(deltas[v].x) || !std::isfinite(deltas[v].y) || !std::isfinite(deltas[v].z))
                return Error{ErrorKind::Usage, target.path, 0,
                             "the delta of vertex " + std::to_string(prim.objPosition[v] + 1) +
                                 " is not a finite number after {scale} " + std::to_string(scale),
                             "use a smaller {scale}, or check the vertex's coordinates"};
        out.positionDeltas.push_back(compactDeltas(deltas));
    }
    if (mesh.normalSource == NormalSource::None) return out;

    // Normals from the target file when both files have them per corner; otherwise the change of the
    // smooth normal (computed identically for both) is applied to the neutral's normal.
    const bool targetFileNormals = hasFileNormals(neutral, target);
    const bool neutralFileNormals = mesh.normalSource == NormalSource::File;
    size_t fixed = 0;
    std::vector<glm::vec3> smooth;
    if (!(neutralFileNormals && targetFileNormals)) {
        smooth = smoothNormals(target.positions, basis.triangles, fixed);
        if (neutralFileNormals)
            diag.warnings.push_back({target.path, 0, "target has no normals of its own: its normal deltas "
                                                     "follow the change of the smooth normals"});
    }
    for (const auto& prim : mesh.primitives) {
        deltas.resize(prim.objPosition.size());
        for (size_t v = 0; v < deltas.size(); ++v) {
            const uint32_t p = prim.objPosition[v];
            glm::vec3 moved;
            if (smooth.empty())
                moved = unitOr(target.normals[size_t(normalIndexOf(neutral, target, prim.objCorner[v]))], fixed);
            else if (neutralFileNormals)
                moved = unitOr(prim.normals[v] + smooth[p] - basis.smoothNormals[p], fixed);
            else
                moved = smooth[p];
            deltas[v] = clean(moved - prim.normals[v]);
        }
        out.normalDeltas.push_back(compactDeltas(deltas));
    }
    if (fixed > 0)
        diag.warnings.push_back({target.path, 0, std::to_string(fixed) +
                                                     " normal(s) of zero length (degenerate faces) set to +Z"});
    return out;
}

}  // namespace morphkit
