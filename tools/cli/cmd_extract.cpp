// `morphkit extract`: a glTF mesh's base, targets and weight clips as OBJ and timeline files that
// `build` reads back (docs/editing.md).
#include "cli.hpp"
#include "output_options.hpp"
#include "limit_options.hpp"

#include "morphkit/commands.hpp"

#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace morphkit::cli {
namespace {

int runExtractCommand(const ExtractRequest& request) {
    Diagnostics diag;
    auto report = runExtract(request, diag);
    reportWarnings(diag);
    if (!report) return reportError(report.error());
    const ExtractReport& r = report.value();
    note("morphkit: extracted mesh %s of %s to %s: %zu primitives, %zu vertices, %zu targets, %zu clips%s\n",
         r.mesh.c_str(), request.input.c_str(), request.outputDir.c_str(), r.primitives, r.vertices, r.targets.size(),
         r.clipFiles.size(), r.dequantized ? " (positions dequantized with the node's transform)" : "");
    std::string rebuild = "morphkit build " + r.neutralFile + " --targets-dir " + request.outputDir;
    if (!r.clipFiles.empty()) rebuild += " --timeline " + (fs::path(request.outputDir) / "clips.json").string();
    note("morphkit: rebuild with: %s -o OUT.glb\n", rebuild.c_str());
    return kOk;
}

}  // namespace

void addExtractCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<ExtractRequest>();
    CLI::App* cmd = app.add_subcommand(
        "extract", "Write a glTF mesh's base as DIR/neutral.obj (+ .mtl, textures), one OBJ per morph target "
                   "and its weight clips as timelines (DIR/clips.json, DIR/clips/NAME.json), for 'build' to read back");
    cmd->add_option("input", args->input, "A .glb or .gltf file (any tool's)")->required();
    cmd->add_option("-o,--output", args->outputDir, "Folder to write into (created when missing)")->required();
    cmd->add_option("--mesh", args->options.select.mesh,
                    "The mesh, by name or index (default: the only mesh with morph targets)");
    cmd->add_option("--scale", args->options.scale, "Multiplies positions and deltas written")
        ->capture_default_str();
    addLimitOptions(cmd, args->options.limits, kMaxInputBytes | kMaxSideFileBytes | kMaxJsonDepth | kAllowOutsidePaths);
    cmd->callback([args, &exitCode]() { exitCode = runExtractCommand(*args); });
}

}  // namespace morphkit::cli
