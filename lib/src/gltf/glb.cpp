#include "gltf/glb.hpp"

#include <cstring>

namespace morphkit {
namespace {

constexpr uint32_t kMagic = 0x46546C67u;      // "glTF"
constexpr uint32_t kJsonChunk = 0x4E4F534Au;  // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942u;   // "BIN\0"

uint32_t readU32(const std::vector<uint8_t>& b, size_t at) {
    uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

void putU32(std::vector<uint8_t>& b, uint32_t v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    b.insert(b.end(), p, p + 4);
}

}  // namespace

Result<GlbFile> parseGlb(const std::vector<uint8_t>& glb) {
    const Error bad{ErrorKind::Input, "", 0, "not a GLB file", ""};
    if (glb.size() < 20 || readU32(glb, 0) != kMagic) return bad;
    GlbFile out;
    size_t at = 12;
    bool haveJson = false;
    while (at + 8 <= glb.size()) {
        const uint32_t len = readU32(glb, at), type = readU32(glb, at + 4);
        if (at + 8 + len > glb.size()) return bad;
        const auto* data = glb.data() + at + 8;
        if (type == kJsonChunk) {
            out.doc = nlohmann::json::parse(data, data + len, nullptr, false);
            haveJson = !out.doc.is_discarded();
        } else if (type == kBinChunk) {
            out.bin.assign(data, data + len);
        }
        at += 8 + len;
    }
    if (!haveJson) return bad;
    return out;
}

std::vector<uint8_t> writeGlb(const nlohmann::json& doc, std::vector<uint8_t> bin) {
    std::string text = doc.dump();
    text.resize((text.size() + 3) & ~size_t(3), ' ');
    bin.resize((bin.size() + 3) & ~size_t(3), 0);
    std::vector<uint8_t> out;
    putU32(out, kMagic);
    putU32(out, 2);
    putU32(out, uint32_t(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size())));
    putU32(out, uint32_t(text.size()));
    putU32(out, kJsonChunk);
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
        putU32(out, uint32_t(bin.size()));
        putU32(out, kBinChunk);
        out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
}

}  // namespace morphkit
