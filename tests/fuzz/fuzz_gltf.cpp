// libFuzzer target: the glTF reading layer behind `inspect` and `sample`. parseModel on the bytes,
// readAccessor on every accessor, then inspectFile and sampleFile on the same bytes as a file
// (they take paths) in a private scratch folder, and the editing commands (docs/editing.md):
// extract, animate (one clip) and targets (remove, rename, reorder), all in memory.
#include "fuzz_common.hpp"
#include "gltf/gltf_model.hpp"
#include "morphkit/edit.hpp"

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
    (void)extractGltf(path, morphkit_fuzz::scratchDir() + "/x", ExtractOptions{}, diag);
    auto names = targetNamesOf(path, MeshSelector{}, diag);
    if (!names || names.value().empty()) return 0;
    const size_t n = names.value().size();
    Clip clip;
    clip.name = "fuzz";
    clip.times = {0.0f, 1.0f};
    clip.values.assign(2 * n, 0.5f);
    (void)animateGltf(path, morphkit_fuzz::scratchDir() + "/a.glb", MeshSelector{}, {clip}, ClipMerge::Replace, diag);
    TargetEdits edits;
    edits.rename = {{names.value()[0], "renamed"}};
    edits.reorder.push_back("renamed");
    for (size_t i = n; i-- > 1;) edits.reorder.push_back(names.value()[i]);
    (void)editTargets(path, morphkit_fuzz::scratchDir() + "/t.glb", MeshSelector{}, edits, diag);
    edits = TargetEdits{};
    edits.remove = {names.value()[n - 1]};
    (void)editTargets(path, morphkit_fuzz::scratchDir() + "/t.glb", MeshSelector{}, edits, diag);
    return 0;
}
