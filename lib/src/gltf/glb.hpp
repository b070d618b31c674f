// Internal: the GLB container (glTF 2.0 "GLB File Format Specification"), split and joined.
// Used wherever we work on a whole file's bytes: .gltf output, meshopt encode/decode, reading.
#pragma once

#include "morphkit/types.hpp"

#include <nlohmann/json.hpp>

namespace morphkit {

struct GlbFile {
    nlohmann::json doc;         // the JSON chunk, parsed
    std::vector<uint8_t> bin;   // the BIN chunk (padding included), empty when absent
};

// The JSON chunk's text (unparsed) and where the BIN chunk lies in the GLB's bytes, every length
// checked. The BIN chunk is not copied: callers that only need the JSON (the size report, inspect's
// stored-JSON fields) would otherwise copy the whole binary payload.
struct GlbChunks {
    std::string json;
    const uint8_t* bin = nullptr;  // into the bytes given to splitGlb; null when there is no BIN chunk
    size_t binSize = 0;
    std::vector<uint8_t> binCopy() const { return bin ? std::vector<uint8_t>(bin, bin + binSize) : std::vector<uint8_t>{}; }
};
Result<GlbChunks> splitGlb(const std::vector<uint8_t>& bytes);
Result<GlbFile> parseGlb(const std::vector<uint8_t>& bytes);
// JSON padded with spaces, BIN with zeros, both to 4 bytes; no BIN chunk when `bin` is empty.
std::vector<uint8_t> writeGlb(const nlohmann::json& doc, std::vector<uint8_t> bin);

}  // namespace morphkit
