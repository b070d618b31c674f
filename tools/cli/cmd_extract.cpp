// `morphkit extract`: a glTF mesh's base, targets and weight clips as OBJ and timeline files that
// `build` reads back (docs/editing.md).
#include "cli.hpp"
#include "output_options.hpp"
#include "limit_options.hpp"

#include "morphkit/commands.hpp"

#include <algorithm>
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
    note("morphkit: extracted mesh %s of %s to %s: %s, %s, %s, %s%s\n", r.mesh.c_str(), request.input.c_str(),
         request.outputDir.c_str(), counted(r.primitives, "primitive").c_str(),
         counted(r.vertices, "vertex", "vertices").c_str(), counted(r.targets.size(), "target").c_str(),
         counted(r.clipFiles.size(), "clip").c_str(), r.dequantized ? " (positions dequantized with the node's transform)" : "");
    // --targets-dir adds a folder's OBJs in name order; where that is not the file's order, one
    // --target per file keeps it (code indexing morphTargetInfluences by position keeps working).
    std::vector<fs::path> byName(r.targetFiles.begin(), r.targetFiles.end());
    std::sort(byName.begin(), byName.end());
    const bool nameOrder = std::equal(byName.begin(), byName.end(), r.targetFiles.begin(), r.targetFiles.end(),
                                      [](const fs::path& a, const std::string& b) { return a == fs::path(b); });
    std::string rebuild = "morphkit build " + r.neutralFile;
    if (nameOrder) rebuild += " --targets-dir " + request.outputDir;
    for (size_t t = 0; t < r.targetFiles.size() && !nameOrder; ++t) rebuild += " --target " + r.targetFiles[t];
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
    addLimitOptions(cmd, args->options.limits, kExtractCommand);
    cmd->callback([args, &exitCode]() { exitCode = runExtractCommand(*args); });
}

}  // namespace morphkit::cli
