// Internal: decoding one EXT_meshopt_compression bufferView (meshopt_encode.cpp), for the glTF reader.
#pragma once

#include "morphkit/types.hpp"

#include <string>

namespace morphkit {

// Decodes `srcBytes` of compressed data into `out` (count x stride bytes, allocated by the caller)
// and undoes the filter. The caller has checked mode, filter, stride and count (gltf_check.cpp).
Result<Unit> meshoptDecodeView(uint8_t* out, uint64_t count, uint64_t stride, const std::string& mode,
                               const std::string& filter, const uint8_t* src, size_t srcBytes);

}  // namespace morphkit
