// Internal to lib/src/batch: what the manifest reader, the hash and the runner share.
#pragma once

#include "morphkit/batch.hpp"

#include <string>
#include <vector>

namespace morphkit::batch {

// SHA-256 of a byte stream, fed in pieces (FIPS 180-4); hex() ends it.
class Sha256 {
public:
    // `portable`: never the SHA extensions (the tests compare both paths).
    explicit Sha256(bool portable = false);
    void add(const void* data, size_t size);
    void add(const std::string& s) { add(s.data(), s.size()); }
    std::string hex();  // 64 lowercase hex digits

private:
    void block(const uint8_t* p);               // one 64-byte block, portable C++
    void blocks(const uint8_t* p, size_t n);    // n blocks: the x86 SHA extensions when the CPU has them
    uint32_t h_[8];
    uint8_t buf_[64];
    size_t used_ = 0;
    uint64_t total_ = 0;  // bytes
    bool portable_ = false;
};

// `path` relative to `root` when it lies inside it (generic separators), else as it is.
std::string relativeTo(const std::string& path, const std::string& root);

// The side files an OBJ names (mtllib, and the map_* textures those libraries name) that exist,
// resolved inside the OBJ's folder: inputs of the build, so they are hashed too.
std::vector<std::string> objSideFiles(const std::string& objPath, uint64_t maxBytes);

}  // namespace morphkit::batch
