// libFuzzer target: the OBJ reader (parseObjText) and, on success, the mesh build, a morph target
// against itself and the glTF encoding: the path every `morphkit build` input takes. The same bytes
// also go through the streaming target reader (parseTargetObj), which must agree with the full
// reader: against the input itself (when it is a mesh) the deltas must match computeTarget's from the
// full ObjFile, and against a fixed quad it must give the full reader's verdict.
#include "fuzz_common.hpp"
#include "morphkit/morphkit.hpp"

#include <cstdlib>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"

using namespace morphkit;

namespace {

// The quad every input is also read against as a target (any text: errors, mismatches, matches).
const ObjFile& quadNeutral() {
    static const ObjFile quad = [] {
        Diagnostics diag;
        auto obj = parseObjText("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "", "quad.obj", ".", diag);
        if (!obj) std::abort();
        return obj.value();
    }();
    return quad;
}

// The streaming reader's verdict on `path` against `neutral` must be the full reader's.
void checkTargetReaders(const std::string& path, const ObjFile& neutral) {
    Diagnostics a, b;
    ObjScratch scratch;
    auto streamed = parseTargetObj(path, neutral, a, Limits{}, scratch);
    auto full = parseObjFile(path, b, ObjRead::GeometryOnly);
    bool fullOk = full.ok() && checkCorrespondence(neutral, full.value()).ok();
    if (streamed.ok() != fullOk) std::abort();
    if (!streamed.ok()) return;
    if (scratch.obj.positions != full.value().positions || scratch.obj.normals != full.value().normals) std::abort();
    // Each corner's vn index: the streamed reader's own, or (left empty) the neutral's.
    const size_t corners = full.value().corners.size();
    if (scratch.neutralCornerNormals ? !scratch.cornerNormal.empty() || neutral.corners.size() != corners
                                     : scratch.cornerNormal.size() != corners)
        std::abort();
    for (size_t c = 0; c < corners; ++c) {
        const int n = scratch.neutralCornerNormals ? neutral.corners[c].normal : scratch.cornerNormal[c];
        if (n != full.value().corners[c].normal) std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::string path = morphkit_fuzz::writeScratch("target.obj", data, size);
    checkTargetReaders(path, quadNeutral());
    Diagnostics diag;
    // No material text: `mtllib` lines resolve to nothing, map_Kd against an empty folder.
    auto obj = parseObjText(text, "", "fuzz.obj", morphkit_fuzz::scratchDir(), diag);
    if (!obj) return 0;
    checkTargetReaders(path, obj.value());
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
