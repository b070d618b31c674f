// The limit options: one per Limits field, defaults from Limits{} (capture_default_str of the bound value).
#include "limit_options.hpp"

namespace morphkit::cli {

void addLimitOptions(CLI::App* cmd, Limits& limits, unsigned which) {
    const char* group = "Limits on input (docs/limits.md)";
    if (which & kMaxInputBytes)
        cmd->add_option("--max-input-bytes", limits.maxInputBytes,
                        "Largest mesh or glTF input file (OBJ, .glb, .gltf, .bin), in bytes")
            ->check(CLI::PositiveNumber)->capture_default_str()->group(group);
    if (which & kMaxSideFileBytes)
        cmd->add_option("--max-side-file-bytes", limits.maxSideFileBytes,
                        "Largest .mtl, texture image, timeline, capture take or capture map, in bytes")
            ->check(CLI::PositiveNumber)->capture_default_str()->group(group);
    if (which & kMaxJsonDepth)
        cmd->add_option("--max-json-depth", limits.maxJsonDepth,
                        "Deepest nesting of arrays/objects in a JSON input (timeline, glTF)")
            ->check(CLI::Range(1, 10000))->capture_default_str()->group(group);
    if (which & kMaxCoordinate)
        cmd->add_option("--max-coordinate", limits.maxCoordinate,
                        "Largest |coordinate| accepted in an OBJ (non-finite ones never are)")
            ->check(CLI::PositiveNumber)->capture_default_str()->group(group);
    if (which & kMaxFrames)
        cmd->add_option("--max-frames", limits.maxFrames, "Most frames per clip that sample prints or --bake samples")
            ->check(CLI::PositiveNumber)->capture_default_str()->group(group);
    if (which & kMaxKeys)
        cmd->add_option("--max-keys", limits.maxKeys, "Most keys in one clip (timeline or glTF sampler)")
            ->check(CLI::PositiveNumber)->capture_default_str()->group(group);
    if (which & kMaxCaptureColumns)
        cmd->add_option("--max-capture-columns", limits.maxCaptureColumns,
                        "Most columns in a capture take (CSV header or Audio2Face facsNames)")
            ->check(CLI::PositiveNumber)->capture_default_str()->group(group);
    if (which & kAllowOutsidePaths)
        cmd->add_flag("--allow-outside-paths", limits.allowOutsidePaths,
                      "Let mtllib, map_Kd and glTF URIs name files outside the input's folder tree "
                      "(symlinks resolved); off: such files are refused")
            ->group(group);
}

}  // namespace morphkit::cli
