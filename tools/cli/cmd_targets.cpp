// `morphkit targets`: add, replace, remove, rename and reorder a mesh's morph targets in an existing
// glTF file; clips are remapped so each keeps driving the same shapes (docs/editing.md).
#include "cli.hpp"
#include "output_options.hpp"
#include "limit_options.hpp"

#include "morphkit/build.hpp"
#include "morphkit/edit.hpp"

#include <cstdio>

namespace morphkit::cli {
namespace {

struct TargetsArgs {
    std::string input;
    std::string output;
    MeshSelector select;
    std::vector<std::string> add, replace, remove, rename, renameMaps;
    std::string reorder;
    TargetEdits edits;
    Limits limits;
};

Result<std::pair<std::string, std::string>> splitPair(const std::string& option, const std::string& value) {
    const size_t eq = value.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == value.size())
        return Error{ErrorKind::Usage, "", 0, option + " " + value + ": expected NAME=VALUE", ""};
    return std::make_pair(value.substr(0, eq), value.substr(eq + 1));
}

int runTargets(TargetsArgs& args) {
    TargetEdits& e = args.edits;
    std::vector<std::string> inputs{args.input};
    for (const auto& [option, values, into] :
         {std::tuple{"--add", &args.add, &e.add}, std::tuple{"--replace", &args.replace, &e.replace},
          std::tuple{"--rename", &args.rename, &e.rename}})
        for (const auto& v : *values) {
            auto pair = splitPair(option, v);
            if (!pair) return reportError(pair.error());
            into->push_back(pair.value());
            if (into != &e.rename) inputs.push_back(pair.value().second);
        }
    for (const auto& map : args.renameMaps) {
        auto loaded = loadRenameMap(map, args.limits);
        if (!loaded) return reportError(loaded.error());
        e.rename.insert(e.rename.end(), loaded.value().begin(), loaded.value().end());
        inputs.push_back(map);
    }
    e.remove = args.remove;
    if (!args.reorder.empty()) {
        size_t at = 0;
        while (at <= args.reorder.size()) {
            const size_t comma = std::min(args.reorder.find(',', at), args.reorder.size());
            e.reorder.push_back(args.reorder.substr(at, comma - at));
            at = comma + 1;
        }
    }
    if (e.add.empty() && e.replace.empty() && e.remove.empty() && e.rename.empty() && e.reorder.empty())
        return reportError(Error{ErrorKind::Usage, "", 0, "no edits given",
                                 "pass --add, --replace, --remove, --rename, --rename-map or --reorder"});
    if (auto ok = checkOutputsNotInputs(plannedOutputs(args.output), inputs); !ok) return reportError(ok.error());
    Diagnostics diag;
    auto report = editTargets(args.input, args.output, args.select, e, diag, args.limits);
    reportWarnings(diag);
    if (!report) return reportError(report.error());
    if (auto ok = writeFilesAtomically(report.value().files); !ok) return reportError(ok.error());
    const TargetsReport& r = report.value();
    std::string after;
    for (const auto& name : r.after) after += (after.empty() ? "" : ", ") + name;
    const std::string counts = "mesh " + r.mesh + ", " + std::to_string(r.before.size()) + " -> " +
                               counted(r.after.size(), "target");
    const std::string remapped = counted(r.clipsRemapped, "weights sampler") + " remapped";
    if (after.size() <= 60) {
        note("morphkit: wrote %s: %s (%s), %s\n", args.output.c_str(), counts.c_str(), after.c_str(), remapped.c_str());
    } else {  // a rig's 50-odd names: wrapped under the summary, in order
        note("morphkit: wrote %s: %s, %s; in order:\n", args.output.c_str(), counts.c_str(), remapped.c_str());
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
    auto args = std::make_shared<TargetsArgs>();
    CLI::App* cmd = app.add_subcommand(
        "targets", "Edit a mesh's morph targets in an existing glTF file (in this order: replace, remove, rename, "
                   "add, reorder); clips are remapped, everything else is kept as written");
    cmd->add_option("input", args->input, "A .glb or .gltf file")->required();
    cmd->add_option("-o,--output", args->output, "Output .glb (or .gltf + .bin)")->required();
    cmd->add_option("--mesh", args->select.mesh, "The mesh, by name or index (default: the only mesh with morph targets)");
    cmd->add_option("--add", args->add, "NAME=SHAPE.obj: a new target, an OBJ with 'extract''s neutral topology");
    cmd->add_option("--replace", args->replace, "NAME=SHAPE.obj: new deltas for an existing target");
    cmd->add_option("--remove", args->remove, "NAME: remove a target (its weights leave every clip)");
    cmd->add_option("--rename", args->rename, "OLD=NEW: rename a target (targetNames)");
    cmd->add_option("--rename-map", args->renameMaps, "A JSON object {\"old\": \"new\", ...}, e.g. to ARKit names");
    cmd->add_option("--reorder", args->reorder, "N1,N2,...: every target's name, in the new order");
    cmd->add_option("--scale", args->edits.scale, "The --scale the shape OBJs were extracted with")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    addLimitOptions(cmd, args->limits, kMaxInputBytes | kMaxSideFileBytes | kMaxJsonDepth | kMaxCoordinate | kAllowOutsidePaths);
    cmd->callback([args, &exitCode]() { exitCode = runTargets(*args); });
}

}  // namespace morphkit::cli
