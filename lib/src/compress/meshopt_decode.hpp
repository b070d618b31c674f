// Internal: decoding one EXT_meshopt_compression or KHR_meshopt_compression bufferView
// (meshopt_encode.cpp), for the glTF reader.
#pragma once

#include "morphkit/types.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace morphkit {

// Decodes `srcBytes` of compressed data into `out` (count x stride bytes, allocated by the caller)
// and undoes the filter. The caller has checked mode, filter, stride and count (gltf_check.cpp).
// EXT: meshoptimizer 0.18 (vertex codec 0); KHR: vertex codec 0 or 1 (meshopt_v1_decode.cpp),
// index codecs with the header bytes the KHR extension allows (0xe1, 0xd1), and the COLOR filter.
Result<Unit> meshoptDecodeView(uint8_t* out, uint64_t count, uint64_t stride, const std::string& mode,
                               const std::string& filter, const uint8_t* src, size_t srcBytes,
                               MeshoptExtension extension);

// The meshopt extension a bufferView or buffer JSON object carries: "EXT_meshopt_compression",
// "KHR_meshopt_compression" or nullptr (gltf_check.cpp refuses an object with both).
const char* meshoptExtensionOf(const nlohmann::json& object);

}  // namespace morphkit
