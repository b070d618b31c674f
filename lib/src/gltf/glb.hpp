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

// The JSON chunk's text (unparsed) and the BIN chunk of a GLB, every length checked.
struct GlbChunks {
    std::string json;
    std::vector<uint8_t> bin;
};
Result<GlbChunks> splitGlb(const std::vector<uint8_t>& bytes);
Result<GlbFile> parseGlb(const std::vector<uint8_t>& bytes);
// JSON padded with spaces, BIN with zeros, both to 4 bytes; no BIN chunk when `bin` is empty.
std::vector<uint8_t> writeGlb(const nlohmann::json& doc, std::vector<uint8_t> bin);

}  // namespace morphkit
