// Internal: decoding one KHR_draco_mesh_compression bitstream for the glTF reader (gltf_read.cpp),
// with every id, count and size checked; no Draco type leaks out.
#pragma once

#include "morphkit/types.hpp"

#include <cstdint>
#include <vector>

namespace morphkit {

// One attribute to extract: the Draco unique id, converted to the accessor's glTF componentType
// with `components` values per point (must equal the Draco attribute's own count).
struct DracoAttributeRequest {
    uint32_t uniqueId = 0;
    int componentType = 0;  // 5120..5126
    int components = 0;
};
struct DracoDecoded {
    uint64_t points = 0;
    uint64_t faces = 0;
    std::vector<uint8_t> indices;                 // faces x 3 indices of `indexBytes` each
    std::vector<std::vector<uint8_t>> attributes; // per request: points x components, tightly packed
};

// `indexBytes` 0: no index accessor. `maxBytes` bounds the decoded output (checked before it is
// allocated). Errors are messages without a file (the caller adds the file and JSON pointer).
Result<DracoDecoded> dracoDecode(const uint8_t* data, size_t size, int indexBytes,
                                 const std::vector<DracoAttributeRequest>& requests, uint64_t maxBytes);

}  // namespace morphkit
