// `morphkit targets`: add, replace, remove, rename and reorder a mesh's morph targets in an existing
// glTF file; clips are remapped so each keeps driving the same shapes (docs/editing.md).
#include "cli.hpp"
#include "output_options.hpp"
#include "limit_options.hpp"

#include "morphkit/commands.hpp"

#include <cstdio>

namespace morphkit::cli {
namespace {

int runTargetsCommand(const TargetsRequest& request) {
    Diagnostics diag;
    auto report = runTargets(request, diag);
    reportWarnings(diag);
    if (!report) return reportError(report.error());
    const TargetsReport& r = report.value();
    std::string after;
    for (const auto& name : r.after) after += (after.empty() ? "" : ", ") + name;
    const std::string counts = "mesh " + r.mesh + ", " + std::to_string(r.before.size()) + " -> " +
                               counted(r.after.size(), "target");
    const std::string remapped = counted(r.clipsRemapped, "weights sampler") + " remapped";
    if (after.size() <= 60) {
        note("morphkit: wrote %s: %s (%s), %s\n", request.output.c_str(), counts.c_str(), after.c_str(), remapped.c_str());
    } else {  // a rig's 50-odd names: wrapped under the summary, in order
        note("morphkit: wrote %s: %s, %s; in order:\n", request.output.c_str(), counts.c_str(), remapped.c_str());
        std::string line = " ";
        for (size_t t = 0; t < r.after.size(); ++t) {
            const std::string item = " " + r.after[t] + (t + 1 < r.after.size() ? "," : "");
            if (line.size() + item.size() > 100) note("%s\n", line.c_str()), line = " ";
            line += item;
        }
        note("%s\n", line.c_str());
    }
    return kOk;
}

}  // namespace

void addTargetsCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<TargetsRequest>();
    CLI::App* cmd = app.add_subcommand(
        "targets", "Edit a mesh's morph targets in an existing glTF file (in this order: combine, replace, remove, "
                   "rename, add, reorder); clips are remapped, everything else is kept as written");
    cmd->add_option("input", args->input, "A .glb or .gltf file")->required();
    cmd->add_option("-o,--output", args->output, "Output .glb (or .gltf + .bin)")->required();
    cmd->add_option("--mesh", args->select.mesh, "The mesh, by name or index (default: the only mesh with morph targets)");
    cmd->add_option("--add", args->add, "NAME=SHAPE.obj: a new target, an OBJ with 'extract''s neutral topology");
    cmd->add_option("--replace", args->replace, "NAME=SHAPE.obj: new deltas for an existing target");
    cmd->add_option("--remove", args->remove, "NAME: remove a target (its weights leave every clip)");
    cmd->add_option("--rename", args->rename, "OLD=NEW: rename a target (targetNames)");
    cmd->add_option("--rename-map", args->renameMaps, "A JSON object {\"old\": \"new\", ...}, e.g. to ARKit names");
    cmd->add_option("--reorder", args->reorder, "N1,N2,...: every target's name, in the new order");
    cmd->add_option("--combine", args->combine,
                    "NAME=W1*A+W2*B[+...]: a new target, the weighted sum of the file's targets (exact; docs/rig.md)");
    cmd->add_option("--add-visemes", args->addVisemes,
                    "oculus: add the 15 Oculus viseme targets made from the file's ARKit-named ones (docs/speech.md)")
        ->check(CLI::IsMember({"oculus"}).description(""))
        ->type_name("RECIPE");
    cmd->add_option("--scale", args->scale, "The --scale the shape OBJs were extracted with")
        ->capture_default_str();
    addLimitOptions(cmd, args->limits, kTargetsCommand);
    cmd->callback([args, &exitCode]() { exitCode = runTargetsCommand(*args); });
}

}  // namespace morphkit::cli
