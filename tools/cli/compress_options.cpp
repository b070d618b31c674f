// `morphkit build` options for compact output, and the size report printed after a build.
#include "compress_options.hpp"
#include "output_options.hpp"

#include <cstdio>
#include <filesystem>

namespace morphkit::cli {

void addCompressionOptions(CLI::App* cmd, BuildOptions& options) {
    const std::map<std::string, Compression> modes{
        {"none", Compression::None}, {"meshopt", Compression::Meshopt}, {"draco", Compression::Draco}};
    std::string defaultMode;
    for (const auto& [name, mode] : modes)
        if (mode == options.compress) defaultMode = name;
    cmd->add_flag("--quantize", options.quantize,
                  "KHR_mesh_quantization: positions as 16-bit integers on a grid of --position-bits (node scale = "
                  "one step; error <= half a step per axis, morphed one step, or half with --morph-rounding position), their deltas on the same grid as "
                  "8-bit when they fit in +-127 steps (else 16-bit), normals and normal deltas as 8-bit, texcoords "
                  "in [0,1] as 16-bit");
    cmd->add_option("--position-bits", options.positionBits,
                    "with --quantize: grid of 2^N - 1 steps across the largest extent for positions and their "
                    "deltas (int16 storage; 16 = finest)")
        ->check(CLI::Range(8, 16))
        ->capture_default_str();
    cmd->add_option("--position-error", options.positionError,
                    "with --quantize, instead of --position-bits: the largest per-axis error wanted for base and "
                    "morphed positions alike, in output units (after --scale; 2e-5 = 20 um in metres). The grid "
                    "step is that (--morph-rounding delta) or twice it (position)")
        ->check(CLI::PositiveNumber)
        ->excludes("--position-bits");
    cmd->add_option_function<std::string>(
           "--morph-rounding",
           [&options](const std::string& v) {
               options.morphRounding = v == "position" ? MorphRounding::Position : MorphRounding::Delta;
           },
           "with --quantize: delta (each delta rounded to whole steps: morphed positions within one step, "
           "smallest files at a given step) or position (the target position rounded: morphed within half a step; "
           "~5% larger at the same step, smaller at the same --position-error)")
        ->check(CLI::IsMember({"delta", "position"}))
        ->default_str(options.morphRounding == MorphRounding::Position ? "position" : "delta");
    cmd->add_option_function<std::string>(
           "--normal-deltas",
           [&options](const std::string& v) { options.clampNormalDeltas = v == "clamp"; },
           "with --quantize: clamp (snorm8, components clamped to [-1, 1]) or float (float for a target "
           "whose normal deltas leave [-1, 1])")
        ->check(CLI::IsMember({"clamp", "float"}))
        ->default_str(options.clampNormalDeltas ? "clamp" : "float");
    cmd->add_option_function<std::string>(
           "--compress", [&options, modes](const std::string& name) { options.compress = modes.at(name); },
           "none; meshopt: EXT_meshopt_compression (targets are written dense); draco: KHR_draco_mesh_compression "
           "of the base mesh only, vertex order kept, targets stay plain (not with --quantize)")
        ->check(CLI::IsMember({"none", "meshopt", "draco"}))
        ->default_str(defaultMode);
    // TEMPORARY (issue 26 branch): the lead replaces this with the option table's row.
    cmd->add_option_function<std::string>(
           "--meshopt-extension",
           [&options](const std::string& v) {
               options.meshoptExtension = v == "khr" ? MeshoptExtension::Khr : MeshoptExtension::Ext;
           },
           "with --compress meshopt: ext (EXT_meshopt_compression, vertex codec 0) or khr "
           "(KHR_meshopt_compression, vertex codec 1: smaller; needs a meshoptimizer 1.x decoder)")
        ->check(CLI::IsMember({"ext", "khr"}))
        ->default_str(options.meshoptExtension == MeshoptExtension::Khr ? "khr" : "ext");
    cmd->add_flag("--drop-unused-texcoords", options.dropUnusedTexcoords,
                  "drop TEXCOORD_0 from primitives whose material has no texture and weld the vertices that then "
                  "coincide (a warning says what was dropped; gltfpack does this by default)")
        ->default_str(options.dropUnusedTexcoords ? "true" : "false");
    cmd->add_flag("--merge-materials", options.mergeMaterials,
                  "one primitive for all OBJ materials that would be written the same but for their name (colour, "
                  "texture): fewer draw calls, shared vertices welded; the other names go to "
                  "material.extras.mergedFrom and a warning lists the merges")
        ->default_str(options.mergeMaterials ? "true" : "false");
}

void warnIgnoredQuantizeOptions(const CLI::App& cmd, const BuildOptions& options) {
    if (options.quantize) return;
    for (const char* name : {"--position-bits", "--position-error", "--morph-rounding", "--normal-deltas"})
        if (cmd.count(name) > 0)
            warn({"", 0, std::string(name) + " ignored: it only applies with --quantize"});
}

void printSizeReport(const BuildReport& report) {
    note("morphkit: size: input %zu bytes, output %zu bytes", report.inputBytes, report.outputBytes);
    if (!report.bytesByCategory.empty()) {  // a .glb's (buildFile reads them from its JSON chunk)
        note(":");
        for (const char* k : {"geometry", "targets", "animation", "images", "other"}) {
            auto it = report.bytesByCategory.find(k);
            const size_t n = it == report.bytesByCategory.end() ? 0 : it->second;
            if (n > 0 || std::string(k) != "other") note(" %s %zu", k, n);
        }
    }
    note("\n");
    // The error the build measured against the float data, as recorded in the file (one computation).
    if (const auto& q = report.quantization)
        note("morphkit: quantization: step %.3g, max position error %.3g (base), %.3g (morphed, weight 1)\n",
                    q->step, q->maxBaseError, q->maxMorphedError);
}

}  // namespace morphkit::cli
