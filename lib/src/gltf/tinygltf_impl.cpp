// The one translation unit that compiles tinygltf (and the stb image code it uses).
// Compiled into morphkit with hidden visibility: Debian's libdraco exports an older, ABI-incompatible
// tinygltf, and our copy must never bind to it (see docs/design.md).
// TINYGLTF_ENABLE_DRACO: the reader decodes KHR_draco_mesh_compression primitives (inspect, sample)
// with Debian's Draco bitstream decoder, which works beside our hidden copy.
#define TINYGLTF_ENABLE_DRACO
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>
