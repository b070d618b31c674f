// The one translation unit that compiles tinygltf (and the stb image code it uses).
// Compiled into morphkit with hidden visibility: Debian's libdraco exports an older, ABI-incompatible
// tinygltf, and our copy must never bind to it (see docs/design.md).
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>
