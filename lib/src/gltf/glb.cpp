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

Result<GlbChunks> splitGlb(const std::vector<uint8_t>& glb) {
    auto bad = [](const std::string& what) {
        return Error{ErrorKind::Input, "", 0, "not a readable GLB file: " + what, ""};
    };
    if (glb.size() < 20 || readU32(glb, 0) != kMagic) return bad("no 20-byte GLB header");
    if (readU32(glb, 4) != 2) return bad("version " + std::to_string(readU32(glb, 4)) + ", not 2");
    GlbChunks out;
    bool haveJson = false, haveBin = false;
    size_t at = 12;
    while (at + 8 <= glb.size()) {
        const uint64_t len = readU32(glb, at), type = readU32(glb, at + 4);
        if (len > glb.size() - at - 8)  // no overflow: at + 8 <= size
            return bad("the chunk at byte " + std::to_string(at) + " claims " + std::to_string(len) +
                       " bytes, only " + std::to_string(glb.size() - at - 8) + " follow");
        if (at == 12 && type != kJsonChunk) return bad("the first chunk is not JSON");
        if (type == kJsonChunk && !haveJson) {
            out.json.assign(reinterpret_cast<const char*>(glb.data() + at + 8), size_t(len));
            haveJson = true;
        } else if (type == kBinChunk && !haveBin) {
            out.bin = glb.data() + at + 8;
            out.binSize = size_t(len);
            haveBin = true;
        }
        at += 8 + size_t(len);
    }
    if (!haveJson) return bad("no JSON chunk");
    return out;
}

Result<GlbFile> parseGlb(const std::vector<uint8_t>& glb) {
    auto chunks = splitGlb(glb);
    if (!chunks) return Error{ErrorKind::Input, "", 0, "not a GLB file", ""};
    GlbFile out;
    out.doc = nlohmann::json::parse(chunks.value().json, nullptr, false);
    if (out.doc.is_discarded()) return Error{ErrorKind::Input, "", 0, "not a GLB file", ""};
    out.bin = chunks.value().binCopy();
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
