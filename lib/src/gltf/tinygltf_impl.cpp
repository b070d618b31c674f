// The one translation unit that compiles tinygltf (and the stb image code it uses).
// Compiled into morphkit with hidden visibility: Debian's libdraco exports an older, ABI-incompatible
// tinygltf, and our copy must never bind to it (see docs/design.md).
// No TINYGLTF_ENABLE_DRACO: tinygltf's Draco path trusts the bufferView and attribute ids (a bad one
// crashes); gltf_read.cpp decodes KHR_draco_mesh_compression itself after checking them.
// TINYGLTF_NO_EXTERNAL_IMAGE: tinygltf never opens an image file; images are not decoded anyway, and
// every external file goes through our URI policy (docs/gltf-reading.md).
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>
