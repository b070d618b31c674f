// `morphkit animate`: new weight clips (a timeline, --frames, capture takes) for a mesh of an
// existing glTF file; every other part of the file is kept as written (docs/editing.md).
#include "build_summary.hpp"
#include "cli.hpp"
#include "output_options.hpp"
#include "table_options.hpp"

#include "morphkit/commands.hpp"

#include <cstdio>

namespace morphkit::cli {
namespace {

struct AnimateArgs {
    AnimateRequest request;
    std::shared_ptr<GivenOptions> options = std::make_shared<GivenOptions>();  // the table's clip flags
    bool replace = false;
    bool keep = false;
};

int runAnimateCommand(AnimateArgs& args) {
    AnimateRequest& request = args.request;
    request.options = args.options->values;
    request.merge = args.replace ? ClipMerge::Replace : ClipMerge::Keep;
    Diagnostics diag;
    auto result = runAnimate(request, diag);
    reportWarnings(diag);
    if (!result) return reportError(result.error());
    const AnimateReport& r = result.value().report;
    size_t bytes = 0;
    for (const auto& f : r.files) bytes += f.size();
    std::string added;
    for (const auto& a : r.added) added += (added.empty() ? "" : ", ") + a;
    note("morphkit: wrote %s: %s added to mesh %s (%s), %zu bytes\n", request.output.c_str(),
         counted(r.added.size(), "clip").c_str(), r.mesh.c_str(), added.c_str(), bytes);
    if (r.channelsRemoved)
        note("morphkit: --replace-clips removed %s (%s left empty and dropped)\n",
             counted(r.channelsRemoved, "weights channel").c_str(), counted(r.removed.size(), "animation").c_str());
    printCaptureReport(result.value().captures);
    return kOk;
}

}  // namespace

void addAnimateCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<AnimateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "animate", "Add weight clips to a mesh of an existing glTF file (any tool's); nodes, skins, other "
                   "animations, materials and images are kept as written");
    cmd->add_option("input", args->request.input, "A .glb or .gltf file")->required();
    cmd->add_option("-o,--output", args->request.output, "Output .glb (or .gltf + .bin)")->required();
    cmd->add_option("--mesh", args->request.select.mesh,
                    "The mesh, by name or index (default: the only mesh with morph targets)");
    // build's clip options and limits, from the option table (a timeline addresses the mesh's targetNames).
    addTableOptions(cmd, args->options, [](const OptionSpec& s) { return (s.commands & kAnimateCommand) != 0; });
    CLI::Option* replace = cmd->add_flag("--replace-clips", args->replace,
                                         "Remove every weights channel driving the mesh first (other channels stay; "
                                         "an animation left empty is dropped)");
    CLI::Option* keep = cmd->add_flag("--keep-clips", args->keep,
                                      "Keep every existing animation (the default); a new clip named like one is an error");
    replace->excludes(keep);
    cmd->callback([args, &exitCode]() { exitCode = runAnimateCommand(*args); });
}

}  // namespace morphkit::cli
