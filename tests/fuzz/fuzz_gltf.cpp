// libFuzzer target: the glTF reading layer behind `inspect` and `sample`. parseModel on the bytes,
// readAccessor on every accessor, then inspectFile and sampleFile on the same bytes as a file
// (they take paths) in a private scratch folder.
#include "fuzz_common.hpp"
#include "gltf/gltf_model.hpp"

using namespace morphkit;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<uint8_t> bytes(data, data + size);
    const std::string path = morphkit_fuzz::scratchDir() + "/fuzz.glb";
    Diagnostics diag;
    auto model = parseModel(bytes, path, diag);
    if (!model) return 0;
    for (size_t i = 0; i < model.value().accessors.size(); ++i) {
        int components = 0;
        (void)readAccessor(model.value(), int(i), components);
    }
    morphkit_fuzz::writeScratch("fuzz.glb", data, size);
    (void)inspectFile(path, diag);
    SampleOptions options;
    options.fps = 4;  // few frames: sampling cost is the clip length times this
    (void)sampleFile(path, options, diag);
    return 0;
}
