// libFuzzer target: the glTF reading layer behind `inspect` and `sample`. parseModel on the bytes,
// readAccessor on every accessor, then inspectFile and sampleFile on the same bytes as a file
// (they take paths) in a private scratch folder.
#include "fuzz_common.hpp"
#include "gltf/gltf_model.hpp"

#include <cstring>

using namespace morphkit;

namespace {
// A GLB's header states the file length: mutations that grow or shrink the file would all stop at
// that one check, so it is set to the real length (the chunk lengths inside stay as mutated).
void fixGlbLength(std::vector<uint8_t>& b) {
    if (b.size() < 12 || std::memcmp(b.data(), "glTF", 4) != 0) return;
    const uint32_t n = uint32_t(b.size());
    std::memcpy(b.data() + 8, &n, 4);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<uint8_t> bytes(data, data + size);
    fixGlbLength(bytes);
    const std::string path = morphkit_fuzz::scratchDir() + "/fuzz.glb";
    Diagnostics diag;
    auto model = parseModel(bytes, path, diag);  // a copy: `bytes` is written below
    if (!model) return 0;
    for (size_t i = 0; i < model.value().accessors.size(); ++i) {
        int components = 0;
        (void)readAccessor(model.value(), int(i), components);
    }
    morphkit_fuzz::writeScratch("fuzz.glb", bytes.data(), bytes.size());
    (void)inspectFile(path, diag);
    SampleOptions options;
    options.fps = 4;  // few frames: sampling cost is the clip length times this
    (void)sampleFile(path, options, diag);
    return 0;
}
