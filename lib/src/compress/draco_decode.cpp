// KHR_draco_mesh_compression decoding for reading any tool's file (inspect, sample). Semantics as
// tinygltf 2.7's own Draco path (values converted to the accessor's component type), but every
// attribute id, component count and size is checked: tinygltf dereferences a missing attribute.
#include "compress/draco_decode.hpp"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <cstring>

namespace morphkit {
namespace {

Error dracoInput(const std::string& what) { return Error{ErrorKind::Input, "", 0, what, ""}; }

template <class T>
bool convertAll(const draco::Mesh& mesh, const draco::PointAttribute& att, uint8_t* out) {
    T values[16] = {};
    const int8_t n = att.num_components();
    for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
        if (!att.ConvertValue<T>(att.mapped_index(i), n, values)) return false;
        std::memcpy(out, values, sizeof(T) * size_t(n));
        out += sizeof(T) * size_t(n);
    }
    return true;
}

bool convert(int componentType, const draco::Mesh& mesh, const draco::PointAttribute& att, uint8_t* out) {
    switch (componentType) {
        case 5120: return convertAll<int8_t>(mesh, att, out);
        case 5121: return convertAll<uint8_t>(mesh, att, out);
        case 5122: return convertAll<int16_t>(mesh, att, out);
        case 5123: return convertAll<uint16_t>(mesh, att, out);
        case 5125: return convertAll<uint32_t>(mesh, att, out);
        case 5126: return convertAll<float>(mesh, att, out);
        default: return false;
    }
}

uint64_t componentSize(int componentType) {
    return componentType == 5120 || componentType == 5121 ? 1 : componentType == 5122 || componentType == 5123 ? 2 : 4;
}

}  // namespace

Result<DracoDecoded> dracoDecode(const uint8_t* data, size_t size, int indexBytes,
                                 const std::vector<DracoAttributeRequest>& requests, uint64_t maxBytes) {
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(data), size);
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) return dracoInput("the Draco bitstream does not decode: " + decoded.status().error_msg_string());
    const draco::Mesh& mesh = *decoded.value();
    DracoDecoded out;
    out.points = mesh.num_points();
    out.faces = mesh.num_faces();
    uint64_t total = 0;
    if (indexBytes > 0) {
        if (indexBytes == 1 && out.points > 256) return dracoInput("UNSIGNED_BYTE indices cannot name " + std::to_string(out.points) + " points");
        if (indexBytes == 2 && out.points > 65536) return dracoInput("UNSIGNED_SHORT indices cannot name " + std::to_string(out.points) + " points");
        total = out.faces * 3 * uint64_t(indexBytes);
    }
    for (const auto& r : requests) {
        const draco::PointAttribute* att = mesh.GetAttributeByUniqueId(r.uniqueId);
        if (!att) return dracoInput("the Draco bitstream has no attribute with id " + std::to_string(r.uniqueId));
        if (att->num_components() != r.components || r.components > 16)
            return dracoInput("Draco attribute " + std::to_string(r.uniqueId) + " has " +
                              std::to_string(att->num_components()) + " components, the accessor " +
                              std::to_string(r.components));
        total += out.points * uint64_t(r.components) * componentSize(r.componentType);
    }
    if (total > maxBytes)
        return dracoInput("decoded Draco data would take " + std::to_string(total) + " bytes, more than the " +
                          std::to_string(maxBytes) + " allowed (docs/gltf-reading.md)");
    if (indexBytes > 0) {
        out.indices.resize(size_t(out.faces * 3 * uint64_t(indexBytes)));
        uint8_t* p = out.indices.data();
        for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f)
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = mesh.face(f)[k].value();
                std::memcpy(p, &v, size_t(indexBytes));  // little-endian: the low bytes
                p += indexBytes;
            }
    }
    for (const auto& r : requests) {
        const draco::PointAttribute* att = mesh.GetAttributeByUniqueId(r.uniqueId);
        std::vector<uint8_t> bytes(size_t(out.points * uint64_t(r.components) * componentSize(r.componentType)));
        if (!convert(r.componentType, mesh, *att, bytes.data()))
            return dracoInput("Draco attribute " + std::to_string(r.uniqueId) + " cannot be converted to the accessor's type");
        out.attributes.push_back(std::move(bytes));
    }
    return out;
}

}  // namespace morphkit
