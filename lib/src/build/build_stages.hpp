// Internal to the embedding API (build.cpp, clips.cpp, arrays.cpp).
#pragma once

#include "morphkit/build.hpp"
#include "mesh/mesh.hpp"
#include "compress/compress.hpp"

namespace morphkit {

// `clips` with the timeline's capture clips put back at their places and the takes appended. Clip
// names must be unique across all of them.
Result<std::vector<Clip>> withCaptureClips(std::vector<Clip> clips, const Timeline& timeline, const ClipInputs& in,
                                           const std::vector<std::string>& targetNames, const Limits& limits,
                                           Diagnostics& diag, std::vector<CaptureSummary>& summaries);

// inspect.cpp: bytesByCategoryOfGlb and quantizationRecordOf from one parse of the file's JSON
// (a .glb's, or a .gltf's own): the build's size report (a 57-target rig's JSON is 0.3 MB).
struct GlbSummary {
    std::map<std::string, size_t> bytesByCategory;
    std::optional<InspectQuantization> quantization;
};
Result<GlbSummary> glbSummaryOf(const std::vector<uint8_t>& fileBytes);

// pipeline.cpp: the option checks importRig makes first (--scale, --delta-epsilon).
Result<Unit> checkBuildOptions(const BuildOptions& options);

// The neutral arrays as the OBJ reader would have read them (checked the same way).
Result<ObjFile> objFromArrays(const MeshArrays& mesh, const Limits& limits);
// A target's arrays as a TargetView's data: positions per neutral position, normals, per-corner normal.
struct TargetData {
    std::string path;  // "<target NAME>"
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<int> cornerNormal;
};
Result<TargetData> targetFromArrays(const TargetArrays& target, const ObjFile& neutral, const MeshArrays& mesh,
                                    const Limits& limits);

}  // namespace morphkit
