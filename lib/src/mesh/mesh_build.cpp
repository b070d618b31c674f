// Stage 2: the neutral ObjFile -> Mesh: triangulated, one primitive per material, glTF vertices
// made from unique (position, texcoord, normal) index triples, normals from the file or smoothed.
#include "morphkit/morphkit.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <unordered_map>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

struct CornerKey {
    int p, t, n;
    bool operator==(const CornerKey& o) const { return p == o.p && t == o.t && n == o.n; }
};
struct CornerKeyHash {
    size_t operator()(const CornerKey& k) const {
        uint64_t h = uint64_t(uint32_t(k.p)) * 0x9E3779B97F4A7C15ull;
        h ^= uint64_t(uint32_t(k.t)) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
        h ^= uint64_t(uint32_t(k.n)) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
        return size_t(h);
    }
};

// The glTF vertex of each (position, texcoord, normal) triple, per primitive. Chained per OBJ
// position, since a position has one vertex or a few (UV seams): 20 bytes per vertex and 5 per
// position, no hashing, against about 40 bytes per entry of a node-based hash map (22 MB on a
// 200k-vertex grid, then the peak of a build without targets). A position past kChain vertices
// (a hostile file: one position with a million texture coordinates) continues in a hash map, so
// no chain walk is long.
class VertexIndex {
public:
    explicit VertexIndex(size_t positions) : head_(positions, kNone), length_(positions, 0) {}

    // The vertex for `key` in `prim`; `next` (and added = true) when there is none yet.
    uint32_t findOrAdd(uint32_t prim, const CornerKey& key, uint32_t next, bool& added) {
        const size_t p = size_t(key.p);
        for (uint32_t e = head_[p]; e != kNone; e = entries_[e].next)
            if (entries_[e].prim == prim && entries_[e].t == key.t && entries_[e].n == key.n) {
                added = false;
                return entries_[e].vertex;
            }
        if (length_[p] == kChain) {
            auto [it, fresh] = overflow_.emplace(std::make_pair(prim, key), next);
            added = fresh;
            return it->second;
        }
        ++length_[p];
        entries_.push_back({prim, next, key.t, key.n, head_[p]});
        head_[p] = uint32_t(entries_.size() - 1);
        added = true;
        return next;
    }

private:
    static constexpr uint32_t kNone = UINT32_MAX;
    static constexpr uint8_t kChain = 32;
    struct Entry {
        uint32_t prim, vertex;
        int t, n;
        uint32_t next;
    };
    struct OverflowHash {
        size_t operator()(const std::pair<uint32_t, CornerKey>& k) const {
            return CornerKeyHash{}(k.second) ^ (size_t(k.first) * 0x9E3779B97F4A7C15ull);
        }
    };
    struct OverflowEq {
        bool operator()(const std::pair<uint32_t, CornerKey>& a, const std::pair<uint32_t, CornerKey>& b) const {
            return a.first == b.first && a.second == b.second;
        }
    };
    std::vector<uint32_t> head_;   // per position: its latest entry
    std::vector<uint8_t> length_;  // per position: entries in its chain, at most kChain
    std::vector<Entry> entries_;
    std::unordered_map<std::pair<uint32_t, CornerKey>, uint32_t, OverflowHash, OverflowEq> overflow_;
};

bool allCornersHave(const ObjFile& obj, int ObjCorner::*field, size_t count) {
    if (count == 0) return false;
    for (const auto& c : obj.corners)
        if (c.*field < 0 || size_t(c.*field) >= count) return false;
    return true;
}

// The MIME type a file name claims, empty when it claims neither PNG nor JPEG.
std::string mimeOfName(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (auto& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    if (ext == ".png") return "image/png";
    if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
    return {};
}


// The inputs' folders an image may come from: the OBJ's (as named, and the real one when it is a
// symlink) and each material library's real folder, so a folder of links to a rig kept elsewhere
// embeds that rig's textures; nothing outside them (docs/limits.md). The first root's error is kept.
Result<std::string> resolveTexture(const ObjFile& obj, const std::string& texturePath, const Limits& limits) {
    std::error_code ec;
    std::vector<std::string> roots{fs::path(obj.path).parent_path().string(),
                                   fs::weakly_canonical(obj.path, ec).parent_path().string()};
    for (const auto& lib : obj.materialLibraries) roots.push_back(fs::path(lib).parent_path().string());
    Result<std::string> first = resolveInside(texturePath, "", roots[0], limits.allowOutsidePaths, obj.path);
    for (size_t i = 1; i < roots.size() && !first; ++i)
        if (auto r = resolveInside(texturePath, "", roots[i], false, obj.path)) return r;
    return first;
}

// map_Kd -> bytes to embed, or a warning and nothing. Untrusted: the path must stay inside the
// neutral's folder tree (symlinks resolved) unless --allow-outside-paths, the file must be regular
// and at most limits.maxSideFileBytes, and its bytes must be PNG or JPEG: a "skin.png" that is a
// link to /etc/shadow, a folder, a FIFO or a text file embeds nothing.
void loadTexture(const ObjFile& obj, const ObjMaterial& src, const Limits& limits, Material& m, Diagnostics& diag) {
    const std::string what = "texture '" + src.textureName + "' of material '" + m.name + "' not embedded: ";
    auto skip = [&](const std::string& why) {
        diag.warnings.push_back({obj.path, 0, what + why + "; the material has no texture"});
    };
    auto real = resolveTexture(obj, src.texturePath, limits);
    if (!real) return skip(real.error().message + " (pass {allowOutsidePaths} if you trust it)");
    auto bytes = readInputFile(real.value(), limits.maxSideFileBytes);
    if (!bytes) return skip(real.value() + " " + bytes.error().message);
    const std::string mime = imageMimeOfBytes(bytes.value());
    if (mime.empty())
        return skip(real.value() + " is not a PNG or JPEG image (glTF embeds only those; its first bytes are "
                                   "neither signature)");
    const std::string named = mimeOfName(src.texturePath);
    if (named != mime)
        diag.warnings.push_back({obj.path, 0, "texture '" + src.textureName + "' of material '" + m.name +
                                                  "' is " + (mime == "image/png" ? "a PNG" : "a JPEG") +
                                                  " image whatever its name says; embedded as " + mime});
    m.texturePath = real.value();
    m.textureMime = mime;
    m.textureBytes = std::move(bytes.value());
}

Material loadMaterial(const ObjFile& obj, int id, const Limits& limits, Diagnostics& diag) {
    Material m;
    if (id < 0 || size_t(id) >= obj.materials.size()) {
        m.name = "default";
        return m;
    }
    const ObjMaterial& src = obj.materials[size_t(id)];
    bool latin1 = false;
    m.name = toUtf8(src.name, latin1);
    if (latin1)
        diag.warnings.push_back({obj.path, 0, "material name '" + m.name +
                                                  "' was not UTF-8; it was read as Latin-1"});
    m.baseColor = glm::clamp(src.baseColor, glm::vec4(0.0f), glm::vec4(1.0f));
    if (!src.texturePath.empty()) loadTexture(obj, src, limits, m, diag);
    return m;
}

std::string g(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// Every neutral position times --scale must be finite and within the coordinate limit, as the file's
// own coordinates are: a scale that overflows float (--scale 1e30 on coordinates of 1e9) or makes
// absurd coordinates (--scale 1e30 on metres) is the caller's mistake, named with the vertex
// (1-based, as OBJ counts).
Result<Unit> checkScaledPositions(const ObjFile& obj, float scale, double maxCoordinate) {
    auto within = [maxCoordinate](double x) { return std::abs(x) <= maxCoordinate; };  // false for NaN
    for (size_t i = 0; i < obj.positions.size(); ++i) {
        const glm::vec3 p = obj.positions[i];
        const glm::dvec3 q = glm::dvec3(p) * double(scale);
        if (within(q.x) && within(q.y) && within(q.z)) continue;
        const std::string v = "vertex " + std::to_string(i + 1) + " (" + g(p.x) + " " + g(p.y) + " " + g(p.z) + ")";
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return Error{ErrorKind::Input, obj.path, 0, v + " is not a finite number", "fix the coordinate"};
        return Error{ErrorKind::Usage, obj.path, 0,
                     "{scale} " + g(scale) + " makes " + v + " larger than the coordinate limit " + g(maxCoordinate),
                     "check {scale}: 0.01 turns centimetres into metres (docs/limits.md)"};
    }
    return Unit{};
}

// What the glTF material would hold, the name aside (gltf_build.cpp writes colour and texture).
bool sameWrittenValues(const Material& a, const Material& b) {
    return a.baseColor == b.baseColor && a.textureMime == b.textureMime && a.textureBytes == b.textureBytes &&
           a.alphaMode == b.alphaMode && a.alphaCutoff == b.alphaCutoff && a.doubleSided == b.doubleSided;
}

// --merge-materials: one warning naming every merge and the vertices it welded (`own` = the vertex
// count the OBJ materials would have had as separate primitives).
void warnMerged(const Mesh& mesh, size_t own, const std::string& path, Diagnostics& diag) {
    size_t merged = 0;
    for (const auto& prim : mesh.primitives) merged += prim.objPosition.size();
    std::string what;
    for (const auto& m : mesh.materials) {
        if (m.mergedFrom.empty()) continue;
        std::string from;
        for (const auto& n : m.mergedFrom) from += (from.empty() ? "'" : ", '") + n + "'";
        what += std::string(what.empty() ? "" : "; ") + from + " into '" + m.name + "'";
    }
    if (!what.empty())
        diag.warnings.push_back({path, 0, "materials with the same colour and texture merged ({mergeMaterials}): " +
                                              what + "; their names are kept in material.extras.mergedFrom; " +
                                              std::to_string(own - merged) + " vertices they shared welded"});
}

}  // namespace

// PNG: 89 'PNG' CR LF 1A LF; JPEG: FF D8 FF.
std::string imageMimeOfBytes(const std::vector<uint8_t>& b) {
    static const uint8_t png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (b.size() >= 8 && std::equal(png, png + 8, b.begin())) return "image/png";
    if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
    return {};
}

Result<Mesh> buildMesh(const ObjFile& obj, const BuildOptions& options, Diagnostics& diag) {
    if (auto ok = checkScaledPositions(obj, options.scale, options.limits.maxCoordinate); !ok) return ok.error();
    const bool hasTexcoords = allCornersHave(obj, &ObjCorner::texcoord, obj.texcoords.size());
    const bool fileNormals = options.normals == NormalsMode::Auto &&
                             allCornersHave(obj, &ObjCorner::normal, obj.normals.size());
    if (!hasTexcoords && std::any_of(obj.corners.begin(), obj.corners.end(),
                                     [](const ObjCorner& c) { return c.texcoord >= 0; }))
        diag.warnings.push_back({obj.path, 0, "texture coordinates ignored: only some face corners have them"});
    if (options.normals == NormalsMode::Auto && !fileNormals &&
        std::any_of(obj.corners.begin(), obj.corners.end(), [](const ObjCorner& c) { return c.normal >= 0; }))
        diag.warnings.push_back({obj.path, 0, "normals in the file ignored: only some face corners have them; "
                                              "smooth normals are computed instead"});

    auto settings = loadMaterialSettings(options.materialsFile, options.limits);
    if (!settings) return settings.error();
    std::vector<std::string> usedNames;  // the mesh's material names, for the settings' check
    Mesh mesh;
    mesh.name = fs::path(obj.path).stem().string();
    mesh.sourceFiles = obj.materialLibraries;
    if (!settings.value().file.empty()) mesh.sourceFiles.push_back(settings.value().file);
    // Primitives in the order their material is first used in the file.
    std::map<int, size_t> primitiveOf;
    VertexIndex vertexOf(obj.positions.size());
    // --drop-unused-texcoords: a primitive whose material has no texture gets no TEXCOORD_0, and its
    // vertices are made from (position, normal) only, so UV-seam duplicates weld.
    std::vector<bool> dropUV;
    std::vector<std::unordered_map<CornerKey, uint32_t, CornerKeyHash>> withUV;  // to count the welded ones
    std::map<int, std::unordered_map<CornerKey, uint32_t, CornerKeyHash>> ownKeys;  // per OBJ material
    std::vector<glm::vec3> poly;
    const size_t faces = obj.faceStart.size() - 1;
    for (size_t f = 0; f < faces; ++f) {
        const int matId = obj.faceMaterial[f];
        auto it = primitiveOf.find(matId);
        if (it == primitiveOf.end()) {
            Material m = loadMaterial(obj, matId, options.limits, diag);
            if (const auto set = settings.value().byName.find(m.name); set != settings.value().byName.end())
                applyMaterialSetting(set->second, m);
            usedNames.push_back(m.name);
            if (!m.texturePath.empty()) mesh.sourceFiles.push_back(m.texturePath);  // merged or not
            size_t into = mesh.primitives.size();
            if (options.mergeMaterials)
                for (size_t p = 0; p < mesh.materials.size() && into == mesh.primitives.size(); ++p)
                    if (sameWrittenValues(mesh.materials[p], m)) into = p;
            it = primitiveOf.emplace(matId, into).first;
            if (into < mesh.primitives.size()) {
                mesh.materials[into].mergedFrom.push_back(m.name);
            } else {
                mesh.primitives.emplace_back();
                mesh.primitives.back().material = int(mesh.materials.size());
                mesh.materials.push_back(std::move(m));
                dropUV.push_back(options.dropUnusedTexcoords && hasTexcoords && mesh.materials.back().textureBytes.empty());
                withUV.emplace_back();
            }
        }
        const bool keepUV = hasTexcoords && !dropUV[it->second];
        Primitive& prim = mesh.primitives[it->second];
        const uint32_t first = obj.faceStart[f], count = obj.faceStart[f + 1] - first;
        poly.clear();
        for (uint32_t c = 0; c < count; ++c) poly.push_back(obj.positions[size_t(obj.corners[first + c].position)]);
        for (const auto& tri : triangulatePolygon(poly)) {
            for (uint32_t k : tri) {
                const uint32_t corner = first + k;
                const ObjCorner& oc = obj.corners[corner];
                const CornerKey key{oc.position, keepUV ? oc.texcoord : -1, fileNormals ? oc.normal : -1};
                if (dropUV[it->second])
                    withUV[it->second].emplace(CornerKey{oc.position, oc.texcoord, fileNormals ? oc.normal : -1}, 0);
                if (options.mergeMaterials) ownKeys[matId].emplace(key, 0);
                bool added = false;
                const uint32_t vertex =
                    vertexOf.findOrAdd(uint32_t(it->second), key, uint32_t(prim.objPosition.size()), added);
                if (added) {
                    prim.objPosition.push_back(uint32_t(oc.position));
                    prim.objCorner.push_back(corner);
                    prim.positions.push_back(obj.positions[size_t(oc.position)] * options.scale);
                    if (keepUV) {
                        const glm::vec2 uv = obj.texcoords[size_t(oc.texcoord)];
                        prim.texcoords.push_back({uv.x, 1.0f - uv.y});  // OBJ v points up, glTF v down
                    }
                }
                prim.indices.push_back(vertex);
            }
        }
    }
    if (auto ok = checkMaterialSettingsUsed(settings.value(), usedNames, options.strictMaterials, diag); !ok)
        return ok.error();
    {
        std::string names;
        size_t dropped = 0, welded = 0;
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            if (!dropUV[p]) continue;
            ++dropped;
            welded += withUV[p].size() - mesh.primitives[p].objPosition.size();
            names += (names.empty() ? "'" : ", '") + mesh.materials[size_t(mesh.primitives[p].material)].name + "'";
        }
        if (dropped > 0)
            diag.warnings.push_back({obj.path, 0, "TEXCOORD_0 dropped from " + std::to_string(dropped) +
                                                      " primitive(s) (material " + names +
                                                      "): their material has no texture "
                                                      "({dropUnusedTexcoords}); " + std::to_string(welded) +
                                                      " vertices that differed only by texture coordinate welded"});
    }
    if (options.mergeMaterials) {
        size_t own = 0;  // vertices the OBJ materials would have had apart
        for (const auto& [id, keys] : ownKeys) own += keys.size();
        warnMerged(mesh, own, obj.path, diag);
    }
    if (options.normals == NormalsMode::Auto) {
        size_t fixed = 0;
        mesh.normalSource = fileNormals ? NormalSource::File : NormalSource::Smooth;
        if (fileNormals) {
            for (auto& prim : mesh.primitives) {
                prim.normals.reserve(prim.objCorner.size());
                for (uint32_t corner : prim.objCorner)
                    prim.normals.push_back(unitOr(obj.normals[size_t(obj.corners[corner].normal)], fixed));
            }
        } else {
            const auto smooth = smoothNormals(obj.positions, positionTriangles(mesh), fixed);
            for (auto& prim : mesh.primitives)
                for (uint32_t p : prim.objPosition) prim.normals.push_back(smooth[p]);
        }
        if (fixed > 0)
            diag.warnings.push_back({obj.path, 0, std::to_string(fixed) +
                                                      " normal(s) of zero length (degenerate faces) set to +Z"});
    }
    return mesh;
}

std::vector<uint32_t> positionTriangles(const Mesh& mesh) {
    std::vector<uint32_t> tris;
    for (const auto& prim : mesh.primitives)
        for (uint32_t i : prim.indices) tris.push_back(prim.objPosition[i]);
    return tris;
}

}  // namespace morphkit
