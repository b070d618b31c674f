// --compress draco (lib/src/draco_encode.cpp): decoded with Debian's Draco decoder directly (not
// through morphkit), the points come back in our vertex order, within the quantisation bound, and the
// indices are identical; the glTF side follows KHR_draco_mesh_compression.
#include "gltf/gltf_model.hpp"
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>
#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include "mesh/mesh.hpp"
#include "compress/compress.hpp"

using namespace morphkit;

namespace {

// A jittered grid, its vertices shuffled, plus exact duplicates of some vertices (a deduplicating
// encoder would merge them) and one vertex no triangle uses.
Primitive scrambledGrid() {
    uint32_t seed = 12345;
    auto rnd = [&seed] { seed = seed * 1664525u + 1013904223u; return float(seed >> 8) / float(1 << 24); };
    const int side = 30;
    std::vector<glm::vec3> pos, nrm;
    std::vector<glm::vec2> uv;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            pos.push_back({0.01f * float(x) + 0.002f * rnd(), 0.01f * float(y), 0.03f * std::sin(0.3f * float(x)) + 0.1f});
            nrm.push_back(glm::normalize(glm::vec3(rnd() - 0.5f, rnd() - 0.5f, 1.0f)));
            uv.push_back({float(x) / float(side - 1), float(y) / float(side - 1)});
        }
    std::vector<uint32_t> idx;
    for (int y = 0; y + 1 < side; ++y)
        for (int x = 0; x + 1 < side; ++x) {
            const uint32_t a = uint32_t(y * side + x), b = a + 1, c = a + uint32_t(side), d = c + 1;
            idx.insert(idx.end(), {a, b, d, a, d, c});
        }
    // Shuffle the vertex order (Fisher-Yates) and renumber the triangles.
    std::vector<uint32_t> perm(pos.size());
    for (uint32_t i = 0; i < perm.size(); ++i) perm[i] = i;
    for (size_t i = perm.size() - 1; i > 0; --i) std::swap(perm[i], perm[size_t(rnd() * float(i + 1)) % (i + 1)]);
    Primitive p;
    p.positions.resize(pos.size());
    p.normals.resize(pos.size());
    p.texcoords.resize(pos.size());
    for (size_t i = 0; i < perm.size(); ++i) {
        p.positions[perm[i]] = pos[i];
        p.normals[perm[i]] = nrm[i];
        p.texcoords[perm[i]] = uv[i];
    }
    for (auto& i : idx) i = perm[i];
    // Exact duplicates of the first 50 vertices, used by copies of the first 50 triangles.
    const uint32_t n0 = uint32_t(p.positions.size());
    for (uint32_t i = 0; i < 50; ++i) {
        p.positions.push_back(p.positions[i]);
        p.normals.push_back(p.normals[i]);
        p.texcoords.push_back(p.texcoords[i]);
    }
    for (size_t t = 0; t < 50 * 3; ++t) idx.push_back(idx[t] < 50 ? n0 + idx[t] : idx[t]);
    p.positions.push_back({0.5f, 0.5f, 0.5f});  // unreferenced
    p.normals.push_back({0, 0, 1});
    p.texcoords.push_back({0.5f, 0.5f});
    p.indices = idx;
    p.objPosition.assign(p.positions.size(), 0);
    p.objCorner.assign(p.positions.size(), 0);
    return p;
}

double extent(const std::vector<glm::vec3>& v) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const auto& x : v) { lo = glm::min(lo, x); hi = glm::max(hi, x); }
    return double(std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}));
}

}  // namespace

TEST_CASE("Draco keeps our vertex order: Debian's decoder gives our points, in order, within the bound") {
    const Primitive p = scrambledGrid();
    const DracoSettings settings;
    auto enc = dracoEncodePrimitive(p, settings);
    REQUIRE(enc.ok());
    const DracoPrimitive& d = enc.value();
    REQUIRE(d.attributes.size() == 3);
    CHECK(d.positionStep == Approx(extent(p.positions) / 65535.0));

    draco::DecoderBuffer in;
    in.Init(reinterpret_cast<const char*>(d.bytes.data()), d.bytes.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    REQUIRE(decoded.ok());
    const draco::Mesh& m = *decoded.value();
    REQUIRE(m.num_points() == p.positions.size());  // duplicates and the unused vertex survive
    REQUIRE(m.num_faces() * 3 == p.indices.size());
    for (uint32_t f = 0; f < m.num_faces(); ++f)
        for (int k = 0; k < 3; ++k) REQUIRE(m.face(draco::FaceIndex(f))[k].value() == p.indices[3 * f + size_t(k)]);

    const auto* pos = m.GetAttributeByUniqueId(uint32_t(d.attributes.at("POSITION")));
    const auto* nrm = m.GetAttributeByUniqueId(uint32_t(d.attributes.at("NORMAL")));
    const auto* uv = m.GetAttributeByUniqueId(uint32_t(d.attributes.at("TEXCOORD_0")));
    REQUIRE(pos);
    REQUIRE(nrm);
    REQUIRE(uv);
    CHECK(pos->attribute_type() == draco::GeometryAttribute::POSITION);
    CHECK(uv->num_components() == 2);
    const double posBound = d.positionStep / 2 + 1e-7;
    const double uvBound = 1.0 / 4095 / 2 + 1e-6;  // texcoords span [0, 1]: 12 bits
    double worstPos = 0, worstNormal = 0, worstUv = 0;
    for (uint32_t i = 0; i < m.num_points(); ++i) {
        float a[3], b[3], c[2];
        REQUIRE(pos->ConvertValue<float, 3>(pos->mapped_index(draco::PointIndex(i)), a));
        REQUIRE(nrm->ConvertValue<float, 3>(nrm->mapped_index(draco::PointIndex(i)), b));
        REQUIRE(uv->ConvertValue<float, 2>(uv->mapped_index(draco::PointIndex(i)), c));
        for (int k = 0; k < 3; ++k) {
            worstPos = std::max(worstPos, double(std::fabs(a[k] - p.positions[i][k])));
            worstNormal = std::max(worstNormal, double(std::fabs(b[k] - p.normals[i][k])));
        }
        for (int k = 0; k < 2; ++k) worstUv = std::max(worstUv, double(std::fabs(c[k] - p.texcoords[i][k])));
    }
    INFO("position step " << d.positionStep << ", worst " << worstPos << "; normal " << worstNormal << "; uv " << worstUv);
    CHECK(worstPos <= posBound);
    CHECK(worstPos > 0);  // it is quantised
    CHECK(worstPos == Approx(d.maxPositionError).margin(1e-9));
    CHECK(worstNormal <= 0.01);  // 10-bit octahedral normals
    CHECK(worstUv <= uvBound);

    // Deterministic: the same input gives the same bytes.
    auto again = dracoEncodePrimitive(p, settings);
    REQUIRE(again.ok());
    CHECK(again.value().bytes == d.bytes);
}

TEST_CASE("compress draco: base accessors without bufferView, the extension required, targets plain") {
    Asset asset;
    asset.mesh.name = "grid";
    asset.mesh.materials.push_back(Material{});
    Primitive p = scrambledGrid();
    p.material = 0;
    asset.mesh.primitives.push_back(p);
    Target t;
    t.name = "lift";
    std::vector<glm::vec3> lift(p.positions.size(), glm::vec3(0));
    lift[7] = {0, 0, 0.01f};
    t.positionDeltas.push_back(compactDeltas(lift));
    t.normalDeltas.push_back(compactDeltas(std::vector<glm::vec3>(p.positions.size(), glm::vec3(0))));
    asset.targets.push_back(t);
    BuildOptions options;
    options.compress = Compression::Draco;
    auto model = assembleModel(asset, options);
    REQUIRE(model.ok());
    const auto& m = model.value();
    CHECK(m.extensionsUsed == std::vector<std::string>{"KHR_draco_mesh_compression"});
    CHECK(m.extensionsRequired == std::vector<std::string>{"KHR_draco_mesh_compression"});
    const auto& prim = m.meshes[0].primitives[0];
    REQUIRE(prim.extensions.count("KHR_draco_mesh_compression") == 1);
    const auto& ext = prim.extensions.at("KHR_draco_mesh_compression");
    REQUIRE(ext.Get("bufferView").IsInt());
    CHECK(ext.Get("attributes").Keys() == std::vector<std::string>{"NORMAL", "POSITION", "TEXCOORD_0"});
    for (const auto& [name, acc] : prim.attributes) {
        CHECK(m.accessors[size_t(acc)].bufferView == -1);
        CHECK(m.accessors[size_t(acc)].count == p.positions.size());
        CHECK(m.accessors[size_t(acc)].componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
    }
    CHECK(m.accessors[size_t(prim.indices)].bufferView == -1);
    CHECK(m.accessors[size_t(prim.indices)].count == p.indices.size());
    CHECK(m.accessors[size_t(prim.attributes.at("POSITION"))].minValues.size() == 3);
    REQUIRE(prim.targets.size() == 1);
    const auto& delta = m.accessors[size_t(prim.targets[0].at("POSITION"))];
    CHECK((delta.bufferView >= 0 || delta.sparse.isSparse));  // plain data, sparse or dense

    options.quantize = true;
    auto refused = assembleModel(asset, options);
    REQUIRE_FALSE(refused.ok());
    CHECK(refused.error().kind == ErrorKind::Usage);
}
