// libFuzzer target: the OBJ reader (parseObjText) and, on success, the mesh build, a morph target
// against itself and the glTF encoding: the path every `morphkit build` input takes.
#include "fuzz_common.hpp"
#include "morphkit/morphkit.hpp"

using namespace morphkit;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    Diagnostics diag;
    // No material text: `mtllib` lines resolve to nothing, map_Kd against an empty folder.
    auto obj = parseObjText(text, "", "fuzz.obj", morphkit_fuzz::scratchDir(), diag);
    if (!obj) return 0;
    BuildOptions options;
    auto mesh = buildMesh(obj.value(), options, diag);
    if (!mesh) return 0;
    (void)positionTriangles(mesh.value());
    const MorphBasis basis = makeMorphBasis(obj.value(), mesh.value());
    if (!checkCorrespondence(obj.value(), obj.value())) return 0;
    auto target = computeTarget("self", obj.value(), obj.value(), mesh.value(), basis, options, diag);
    if (!target) return 0;
    Asset asset;
    asset.mesh = std::move(mesh.value());
    asset.targets.push_back(std::move(target.value()));
    (void)encodeAsset(asset, options, "fuzz.glb");
    return 0;
}
