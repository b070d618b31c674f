// Arrays in memory -> the ObjFile and target data the OBJ reader would have made of the same mesh,
// checked as strictly as a file: every length, index and number is checked before any is used.
#include "build/build_stages.hpp"

#include <climits>
#include <cmath>
#include <cstdio>

namespace morphkit {
namespace {

Error bad(const std::string& file, size_t element, const std::string& what, const std::string& advice = "") {
    return Error{ErrorKind::Input, file, int(std::min<size_t>(element, INT_MAX)), what, advice};
}

std::string n(size_t v) { return std::to_string(v); }

// Every value finite and within the coordinate limit; `width` values per element (for the message).
Result<Unit> checkNumbers(const std::vector<float>& values, size_t width, const std::string& array,
                          const std::string& file, double maxCoordinate) {
    for (size_t i = 0; i < values.size(); ++i) {
        const double v = values[i];
        if (std::isfinite(v) && std::abs(v) <= maxCoordinate) continue;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return bad(file, i / width + 1,
                   array + " " + n(i / width + 1) + " has " + buf +
                       (std::isfinite(v) ? ", larger than the coordinate limit" : ", not a finite number"),
                   "fix the value (limits.maxCoordinate is " + std::to_string(maxCoordinate) + ")");
    }
    return Unit{};
}

Result<Unit> checkMultiple(const std::vector<float>& values, size_t width, const std::string& array,
                           const std::string& file) {
    if (values.size() % width == 0) return Unit{};
    return bad(file, 0, array + " has " + n(values.size()) + " numbers, not a multiple of " + n(width),
               "give " + n(width) + " numbers per element");
}

// Per-corner indices into an array of `count` elements; empty means "the position index" and then
// the array must have one element per position (or none).
Result<Unit> checkCornerIndices(const std::vector<uint32_t>& indices, size_t corners, size_t count, size_t positions,
                                const std::string& array, const std::string& file) {
    if (indices.empty()) {
        if (count != 0 && count != positions)
            return bad(file, 0, array + " has " + n(count) + " elements but no " + array + " indices, and " +
                                    n(positions) + " positions",
                       "give one per position, or per-corner " + array + " indices");
        return Unit{};
    }
    if (indices.size() != corners)
        return bad(file, 0, n(indices.size()) + " " + array + " indices for " + n(corners) + " face corners",
                   "give one per corner, face after face");
    for (size_t c = 0; c < indices.size(); ++c)
        if (indices[c] >= count)
            return bad(file, 0, "corner " + n(c + 1) + " names " + array + " " + n(size_t(indices[c]) + 1) + " of " +
                                    n(count),
                       "indices are 0-based and must be below the element count");
    return Unit{};
}

std::vector<glm::vec3> vec3s(const std::vector<float>& v) {
    std::vector<glm::vec3> out(v.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    return out;
}

}  // namespace

Result<ObjFile> objFromArrays(const MeshArrays& mesh, const Limits& limits) {
    const std::string file = "<neutral>";
    if (auto ok = checkMultiple(mesh.positions, 3, "positions", file); !ok) return ok.error();
    if (auto ok = checkMultiple(mesh.normals, 3, "normals", file); !ok) return ok.error();
    if (auto ok = checkMultiple(mesh.texcoords, 2, "texcoords", file); !ok) return ok.error();
    const size_t positions = mesh.positions.size() / 3, normals = mesh.normals.size() / 3,
                 texcoords = mesh.texcoords.size() / 2;
    if (positions == 0) return bad(file, 0, "the neutral has no positions");
    if (mesh.faceSizes.empty()) return bad(file, 0, "the neutral has no faces", "give faceSizes and indices");
    if (positions >= size_t(INT_MAX) || normals >= size_t(INT_MAX) || texcoords >= size_t(INT_MAX) ||
        mesh.indices.size() >= size_t(UINT32_MAX))
        return bad(file, 0, "more than 2^31 elements in one array");
    uint64_t corners = 0;
    for (size_t f = 0; f < mesh.faceSizes.size(); ++f) {
        if (mesh.faceSizes[f] < 3)
            return bad(file, f + 1, "face " + n(f + 1) + " has " + n(mesh.faceSizes[f]) + " corners",
                       "every face needs at least 3 corners");
        corners += mesh.faceSizes[f];
    }
    if (corners != mesh.indices.size())
        return bad(file, 0, "the faces have " + std::to_string(corners) + " corners but there are " +
                                n(mesh.indices.size()) + " indices",
                   "give one position index per corner, face after face (the sum of faceSizes)");
    for (size_t c = 0; c < mesh.indices.size(); ++c)
        if (mesh.indices[c] >= positions)
            return bad(file, 0, "corner " + n(c + 1) + " names position " + n(size_t(mesh.indices[c]) + 1) + " of " +
                                    n(positions),
                       "indices are 0-based and must be below the position count");
    if (auto ok = checkCornerIndices(mesh.normalIndices, mesh.indices.size(), normals, positions, "normals", file); !ok)
        return ok.error();
    if (auto ok = checkCornerIndices(mesh.texcoordIndices, mesh.indices.size(), texcoords, positions, "texcoords",
                                     file);
        !ok)
        return ok.error();
    if (!mesh.faceMaterials.empty() && mesh.faceMaterials.size() != mesh.faceSizes.size())
        return bad(file, 0, n(mesh.faceMaterials.size()) + " face materials for " + n(mesh.faceSizes.size()) + " faces",
                   "give one per face (-1 for none), or none");
    for (size_t f = 0; f < mesh.faceMaterials.size(); ++f)
        if (mesh.faceMaterials[f] < -1 || mesh.faceMaterials[f] >= int64_t(mesh.materials.size()))
            return bad(file, f + 1, "face " + n(f + 1) + " names material " + std::to_string(mesh.faceMaterials[f]) +
                                        " of " + n(mesh.materials.size()),
                       "material indices are 0-based; -1 for none");
    for (size_t k = 0; k < mesh.materials.size(); ++k)  // NaN or infinity would be written as JSON null
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(mesh.materials[k].baseColor[c]))
                return bad(file, 0, "material " + n(k) + " ('" + mesh.materials[k].name + "'): color component " +
                                        n(size_t(c)) + " is not a finite number",
                           "give colours as numbers from 0 to 1");
    if (auto ok = checkNumbers(mesh.positions, 3, "position", file, limits.maxCoordinate); !ok) return ok.error();
    if (auto ok = checkNumbers(mesh.normals, 3, "normal", file, limits.maxCoordinate); !ok) return ok.error();
    if (auto ok = checkNumbers(mesh.texcoords, 2, "texcoord", file, limits.maxCoordinate); !ok) return ok.error();

    ObjFile obj;
    obj.path = file;
    obj.positions = vec3s(mesh.positions);
    obj.normals = vec3s(mesh.normals);
    obj.texcoords.resize(texcoords);
    for (size_t i = 0; i < texcoords; ++i) obj.texcoords[i] = {mesh.texcoords[2 * i], mesh.texcoords[2 * i + 1]};
    obj.corners.resize(mesh.indices.size());
    for (size_t c = 0; c < obj.corners.size(); ++c) {
        const int p = int(mesh.indices[c]);
        ObjCorner& corner = obj.corners[c];
        corner.position = p;
        corner.normal = normals == 0 ? -1 : mesh.normalIndices.empty() ? p : int(mesh.normalIndices[c]);
        corner.texcoord = texcoords == 0 ? -1 : mesh.texcoordIndices.empty() ? p : int(mesh.texcoordIndices[c]);
    }
    obj.faceStart.reserve(mesh.faceSizes.size() + 1);
    uint32_t start = 0;
    for (size_t f = 0; f < mesh.faceSizes.size(); ++f) {
        obj.faceStart.push_back(start);
        start += mesh.faceSizes[f];
        obj.faceLine.push_back(int(std::min<size_t>(f + 1, INT_MAX)));  // the face number stands for the line
    }
    obj.faceStart.push_back(start);
    if (mesh.faceMaterials.empty()) obj.faceMaterial.assign(mesh.faceSizes.size(), -1);
    else obj.faceMaterial.assign(mesh.faceMaterials.begin(), mesh.faceMaterials.end());
    for (const auto& m : mesh.materials) obj.materials.push_back({m.name, m.baseColor, m.texture, m.texture});
    return obj;
}

Result<TargetData> targetFromArrays(const TargetArrays& target, const ObjFile& neutral, const MeshArrays& mesh,
                                    const Limits& limits) {
    TargetData out;
    out.path = "<target " + target.name + ">";
    const std::string& file = out.path;
    const size_t positions = neutral.positions.size();
    const bool sparse = !target.indices.empty() || !target.deltas.empty();
    if (sparse && !target.positions.empty())
        return bad(file, 0, "target has both positions and sparse deltas", "give one of them");
    if (!sparse) {
        if (target.positions.empty()) {
            out.positions = neutral.positions;  // no positions and no deltas: the neutral itself
        } else {
            if (target.positions.size() != positions * 3)
                return bad(file, 0, "target has " + n(target.positions.size()) + " position numbers; the neutral " +
                                        n(positions) + " positions (" + n(positions * 3) + " numbers)",
                           "give x y z for every neutral position, in the neutral's order");
            if (auto ok = checkNumbers(target.positions, 3, "position", file, limits.maxCoordinate); !ok)
                return ok.error();
            out.positions = vec3s(target.positions);
        }
    } else {
        if (target.deltas.size() != target.indices.size() * 3)
            return bad(file, 0, n(target.indices.size()) + " sparse indices but " + n(target.deltas.size()) +
                                    " delta numbers",
                       "give x y z per index");
        if (auto ok = checkNumbers(target.deltas, 3, "delta", file, limits.maxCoordinate); !ok) return ok.error();
        out.positions = neutral.positions;
        std::vector<bool> seen(positions, false);
        for (size_t k = 0; k < target.indices.size(); ++k) {
            const uint32_t i = target.indices[k];
            if (i >= positions)
                return bad(file, k + 1, "sparse index " + n(k + 1) + " names position " + n(size_t(i) + 1) + " of " +
                                            n(positions),
                           "indices are 0-based and must be below the neutral's position count");
            if (seen[i]) return bad(file, k + 1, "position " + n(size_t(i) + 1) + " is listed twice", "list each once");
            seen[i] = true;
            // In double, rounded once to float: what reading the target's OBJ text would give.
            for (int a = 0; a < 3; ++a)
                out.positions[i][a] = float(double(neutral.positions[i][a]) + double(target.deltas[3 * k + size_t(a)]));
        }
        if (auto ok = checkNumbers(std::vector<float>(&out.positions[0].x, &out.positions[0].x + 3 * positions), 3,
                                   "position", file, limits.maxCoordinate);
            !ok)
            return ok.error();
    }
    out.cornerNormal.assign(neutral.corners.size(), -1);
    if (!target.normals.empty()) {
        if (neutral.normals.empty())
            return bad(file, 0, "target has normals but the neutral has none", "give the neutral's normals too");
        if (target.normals.size() != mesh.normals.size())
            return bad(file, 0, "target has " + n(target.normals.size()) + " normal numbers; the neutral " +
                                    n(mesh.normals.size()),
                       "give one normal per neutral normal, in the same order");
        if (auto ok = checkNumbers(target.normals, 3, "normal", file, limits.maxCoordinate); !ok) return ok.error();
        out.normals = vec3s(target.normals);
        for (size_t c = 0; c < neutral.corners.size(); ++c) out.cornerNormal[c] = neutral.corners[c].normal;
    }
    return out;
}

}  // namespace morphkit
