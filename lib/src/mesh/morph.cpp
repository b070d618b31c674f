// Stage 3: a target ObjFile -> Target: checked against the neutral vertex for vertex, then
// position and normal deltas over the neutral's glTF vertices.
#include "morphkit/morphkit.hpp"

#include <glm/geometric.hpp>

#include <filesystem>

namespace morphkit {
namespace {

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

Error mismatch(const ObjFile& target, int line, std::string message) {
    return Error{ErrorKind::Input, target.path, line, std::move(message),
                 "every target must be the neutral mesh with moved vertices only: same vertex count, "
                 "same faces in the same order (re-export it from the same base mesh)"};
}

}  // namespace

Result<Unit> checkCorrespondence(const ObjFile& neutral, const ObjFile& target) {
    if (target.positions.size() != neutral.positions.size())
        return mismatch(target, 0,
                        "has " + std::to_string(target.positions.size()) + " vertices, the neutral " +
                            fileName(neutral.path) + " has " + std::to_string(neutral.positions.size()));
    const size_t faces = std::min(neutral.faceLine.size(), target.faceLine.size());
    for (size_t f = 0; f < faces; ++f) {
        const uint32_t n0 = neutral.faceStart[f], t0 = target.faceStart[f];
        const uint32_t nc = neutral.faceStart[f + 1] - n0, tc = target.faceStart[f + 1] - t0;
        const std::string where = "face " + std::to_string(f + 1) + " differs from the neutral's (" +
                                  fileName(neutral.path) + ":" + std::to_string(neutral.faceLine[f]) + "): ";
        if (nc != tc)
            return mismatch(target, target.faceLine[f],
                            where + "it has " + std::to_string(tc) + " corners, the neutral's has " +
                                std::to_string(nc));
        for (uint32_t c = 0; c < nc; ++c) {
            const int np = neutral.corners[n0 + c].position, tp = target.corners[t0 + c].position;
            if (np != tp)
                return mismatch(target, target.faceLine[f],
                                where + "corner " + std::to_string(c + 1) + " uses vertex " +
                                    std::to_string(tp + 1) + ", the neutral's uses vertex " +
                                    std::to_string(np + 1));
        }
    }
    if (target.faceLine.size() > faces)
        return mismatch(target, target.faceLine[faces],
                        "has " + std::to_string(target.faceLine.size()) + " faces, the neutral " +
                            fileName(neutral.path) + " has " + std::to_string(neutral.faceLine.size()) +
                            "; this is the first extra face");
    if (neutral.faceLine.size() > faces)
        return mismatch(target, 0,
                        "has " + std::to_string(target.faceLine.size()) + " faces, the neutral " +
                            fileName(neutral.path) + " has " + std::to_string(neutral.faceLine.size()) +
                            " (the first missing one is at " + fileName(neutral.path) + ":" +
                            std::to_string(neutral.faceLine[faces]) + ")");
    return Unit{};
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
    Target out;
    out.name = name;
    out.sourceFile = target.path;
    const double scale = options.scale;
    const float eps = options.deltaEpsilon;
    auto clean = [eps](glm::vec3 d) {
        for (int k = 0; k < 3; ++k)
            if (std::abs(d[k]) < eps) d[k] = 0.0f;
        return d;
    };
    for (const auto& prim : mesh.primitives) {
        std::vector<glm::vec3> deltas(prim.objPosition.size());
        for (size_t v = 0; v < deltas.size(); ++v) {
            const uint32_t p = prim.objPosition[v];
            // In double: the difference of two floats is exact there, rounded once to float.
            deltas[v] = clean(glm::vec3((glm::dvec3(target.positions[p]) - glm::dvec3(neutral.positions[p])) * scale));
        }
        out.positionDeltas.push_back(std::move(deltas));
    }
    if (mesh.normalSource == NormalSource::None) return out;

    // Normals from the target file when both files have them per corner; otherwise the change of the
    // smooth normal (computed identically for both) is applied to the neutral's normal.
    bool targetFileNormals = !target.normals.empty();
    for (const auto& c : target.corners)
        if (c.normal < 0 || size_t(c.normal) >= target.normals.size()) targetFileNormals = false;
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
        std::vector<glm::vec3> deltas(prim.objPosition.size());
        for (size_t v = 0; v < deltas.size(); ++v) {
            const uint32_t p = prim.objPosition[v];
            glm::vec3 moved;
            if (smooth.empty())
                moved = unitOr(target.normals[size_t(target.corners[prim.objCorner[v]].normal)], fixed);
            else if (neutralFileNormals)
                moved = unitOr(prim.normals[v] + smooth[p] - basis.smoothNormals[p], fixed);
            else
                moved = smooth[p];
            deltas[v] = clean(moved - prim.normals[v]);
        }
        out.normalDeltas.push_back(std::move(deltas));
    }
    if (fixed > 0)
        diag.warnings.push_back({target.path, 0, std::to_string(fixed) +
                                                     " normal(s) of zero length (degenerate faces) set to +Z"});
    return out;
}

}  // namespace morphkit
