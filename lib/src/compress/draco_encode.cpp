// KHR_draco_mesh_compression for one primitive's base attributes and indices (docs/compression.md).
// The vertex order must survive: morph targets stay plain accessors indexed by our vertex numbers.
// So the draco::Mesh has one point per glTF vertex, every attribute mapped identity (no
// deduplication), and the sequential connectivity method, which stores points in point-id order and
// faces in face order. Every encode is decoded again here and compared, vertex by vertex.
#include "compress/compress.hpp"

#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>
#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace morphkit {
namespace {

Error dracoError(const std::string& what) {
    return Error{ErrorKind::Output, "", 0, "Draco compression failed: " + what,
                 "build without {compress} draco, or use {compress} meshopt"};
}

template <class V>
int addAttribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, const std::vector<V>& values, int comps) {
    draco::GeometryAttribute ga;
    ga.Init(type, nullptr, int8_t(comps), draco::DT_FLOAT32, false, int64_t(sizeof(float) * size_t(comps)), 0);
    const int id = mesh.AddAttribute(ga, true, uint32_t(values.size()));  // identity: point i = value i
    draco::PointAttribute* att = mesh.attribute(id);
    for (size_t i = 0; i < values.size(); ++i) {
        float v[3] = {0, 0, 0};
        for (int c = 0; c < comps; ++c) v[c] = values[i][c];
        att->SetAttributeValue(draco::AttributeValueIndex(uint32_t(i)), v);
    }
    return id;
}

// Draco's quantiser: range = the largest extent of the attribute's bounding box, step = range / (2^bits - 1).
double quantizationStep(const std::vector<glm::vec3>& p, int bits) {
    if (p.empty()) return 0;
    glm::vec3 lo = p[0], hi = p[0];
    for (const auto& v : p) { lo = glm::min(lo, v); hi = glm::max(hi, v); }
    const glm::vec3 ext = hi - lo;
    return double(std::max({ext.x, ext.y, ext.z})) / double((1u << unsigned(bits)) - 1u);
}

}  // namespace

Result<DracoPrimitive> dracoEncodePrimitive(const Primitive& prim, const DracoSettings& settings) {
    const size_t n = prim.positions.size();
    if (n == 0 || prim.indices.size() % 3 != 0) return dracoError("a primitive has no vertices or a partial triangle");
    if ((!prim.normals.empty() && prim.normals.size() != n) || (!prim.texcoords.empty() && prim.texcoords.size() != n))
        return dracoError("attribute counts differ within a primitive");
    draco::Mesh mesh;
    mesh.set_num_points(uint32_t(n));
    mesh.SetNumFaces(prim.indices.size() / 3);
    for (size_t f = 0; f < prim.indices.size() / 3; ++f)
        mesh.SetFace(draco::FaceIndex(uint32_t(f)), {draco::PointIndex(prim.indices[3 * f]),
                                                     draco::PointIndex(prim.indices[3 * f + 1]),
                                                     draco::PointIndex(prim.indices[3 * f + 2])});
    DracoPrimitive out;
    const int pos = addAttribute(mesh, draco::GeometryAttribute::POSITION, prim.positions, 3);
    const int nrm = prim.normals.empty() ? -1 : addAttribute(mesh, draco::GeometryAttribute::NORMAL, prim.normals, 3);
    const int uv = prim.texcoords.empty() ? -1 : addAttribute(mesh, draco::GeometryAttribute::TEX_COORD, prim.texcoords, 2);
    out.attributes["POSITION"] = int(mesh.attribute(pos)->unique_id());
    if (nrm >= 0) out.attributes["NORMAL"] = int(mesh.attribute(nrm)->unique_id());
    if (uv >= 0) out.attributes["TEXCOORD_0"] = int(mesh.attribute(uv)->unique_id());

    draco::ExpertEncoder encoder(mesh);
    encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);  // keeps point and face order
    encoder.SetSpeedOptions(0, 0);
    encoder.options().SetGlobalBool("compress_connectivity", true);
    encoder.SetAttributeQuantization(pos, settings.positionBits);
    if (nrm >= 0) encoder.SetAttributeQuantization(nrm, settings.normalBits);
    if (uv >= 0) encoder.SetAttributeQuantization(uv, settings.texcoordBits);
    draco::EncoderBuffer buffer;
    const draco::Status status = encoder.EncodeToBuffer(&buffer);
    if (!status.ok()) return dracoError(status.error_msg_string());
    out.bytes.assign(reinterpret_cast<const uint8_t*>(buffer.data()),
                     reinterpret_cast<const uint8_t*>(buffer.data()) + buffer.size());

    // Decode it again: the same points in the same order (positions within the bound), the same faces.
    draco::DecoderBuffer in;
    in.Init(buffer.data(), buffer.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    if (!decoded.ok()) return dracoError("the encoded mesh does not decode: " + decoded.status().error_msg_string());
    const draco::Mesh& m = *decoded.value();
    if (m.num_points() != n || m.num_faces() != prim.indices.size() / 3)
        return dracoError("the decoded mesh has " + std::to_string(m.num_points()) + " points and " +
                          std::to_string(m.num_faces()) + " faces, expected " + std::to_string(n) + " and " +
                          std::to_string(prim.indices.size() / 3));
    for (size_t f = 0; f < m.num_faces(); ++f) {
        const auto& face = m.face(draco::FaceIndex(uint32_t(f)));
        for (int k = 0; k < 3; ++k)
            if (face[k].value() != prim.indices[3 * f + size_t(k)]) return dracoError("the decoded indices differ");
    }
    const draco::PointAttribute* dp = m.GetAttributeByUniqueId(uint32_t(out.attributes["POSITION"]));
    if (!dp) return dracoError("the decoded mesh has no positions");
    out.positionStep = quantizationStep(prim.positions, settings.positionBits);
    // Half a step, plus float rounding of the dequantisation (min + q * step) at the data's magnitude.
    float mag = 0.0f;
    for (const auto& v : prim.positions) mag = std::max({mag, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
    const double bound = out.positionStep / 2 + 8 * double(std::numeric_limits<float>::epsilon()) * double(mag);
    out.positionMin = glm::vec3(std::numeric_limits<float>::infinity());
    out.positionMax = -out.positionMin;
    for (size_t i = 0; i < n; ++i) {
        glm::vec3 v;
        if (!dp->ConvertValue<float, 3>(dp->mapped_index(draco::PointIndex(uint32_t(i))), &v.x))
            return dracoError("decoded positions are unreadable");
        for (int c = 0; c < 3; ++c)
            out.maxPositionError = std::max(out.maxPositionError, double(std::fabs(v[c] - prim.positions[i][c])));
        out.positionMin = glm::min(out.positionMin, v);
        out.positionMax = glm::max(out.positionMax, v);
    }
    if (out.maxPositionError > bound)
        return dracoError("decoded positions are " + std::to_string(out.maxPositionError) +
                          " from ours, beyond half a quantisation step: the vertex order was not kept");
    return out;
}

}  // namespace morphkit
