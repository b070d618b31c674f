// libFuzzer target: the MTL reader. A fixed OBJ naming a material library and using three
// materials; the fuzz input is the library's text (parseObjText's mtlText), then the mesh build.
#include "fuzz_common.hpp"
#include "morphkit/morphkit.hpp"
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"

using namespace morphkit;

namespace {
const char* const kObj =
    "mtllib fuzz.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\n"
    "usemtl skin\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
    "usemtl lips\nf 2/1/1 5/2/1 6/3/1\n"
    "usemtl missing\nf 2/1/1 6/3/1 3/4/1\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string mtl(reinterpret_cast<const char*>(data), size);
    Diagnostics diag;
    auto obj = parseObjText(kObj, mtl, "fuzz.obj", morphkit_fuzz::scratchDir(), diag);
    if (!obj) return 0;
    BuildOptions options;
    options.mergeMaterials = size % 2 == 1;  // both material paths, chosen by the input itself
    auto mesh = buildMesh(obj.value(), options, diag);
    if (!mesh) return 0;
    Asset asset;
    asset.mesh = std::move(mesh.value());
    (void)encodeAsset(asset, options, "fuzz.glb");
    return 0;
}
