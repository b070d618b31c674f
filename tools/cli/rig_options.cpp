// `morphkit build --rig` / `--write-rig` (docs/rig.md) and the rig lines of the build summary.
#include "rig_options.hpp"

#include <cstdio>

namespace morphkit::cli {
namespace {

// What a rig file holds: with --rig these belong in it, not on the command line.
const char* const kInRigFile[] = {
    "neutral", "--target", "--targets-dir", "--name", "--scale", "--normals", "--sparse", "--delta-epsilon",
    "--quantize", "--position-bits", "--position-error", "--morph-rounding", "--normal-deltas", "--compress",
    "--drop-unused-texcoords", "--merge-materials", "--timeline", "--frames", "--interpolation", "--fps", "--bake",
    "--capture", "--capture-map", "--capture-format", "--clip-name", "--fit", "--fit-tolerance", "--trim",
    "--timecode-fps", "--strict"};

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

}  // namespace

void addRigOptions(CLI::App* cmd, RigArgs& args) {
    cmd->add_option("--rig", args.file,
                    "Build what a rig file holds: neutral, targets, options, animation, and in-between, corrective, "
                    "split and mirror operations (docs/rig.md); not with the neutral or the options it holds")
        ->type_name("RIG.json");
    cmd->add_option("--write-rig", args.writePath,
                    "After a successful build, write its rig file (paths relative to the file's folder), which "
                    "--rig builds into the same output")
        ->type_name("RIG.json");
}

Result<std::optional<BuildFileOptions>> rigBuildOptions(const CLI::App& cmd, const RigArgs& args,
                                                        const std::string& output, const BuildOptions& cli) {
    if (args.file.empty()) {
        if (cmd.count("neutral") == 0)
            return Error{ErrorKind::Usage, "", 0, "build needs the neutral OBJ, or --rig RIG.json",
                         "see 'morphkit build --help'"};
        return std::optional<BuildFileOptions>{};
    }
    for (const char* name : kInRigFile)
        if (cmd.count(name) > 0)
            return Error{ErrorKind::Usage, "", 0,
                         std::string(name) + " is not taken with --rig: the rig file holds it",
                         "set it in the rig file (docs/rig.md), or build without --rig"};
    auto rig = loadRigFile(args.file, cli.limits);
    if (!rig) return rig.error();
    BuildFileOptions build = std::move(rig.value());
    build.output = output;
    build.build.limits = cli.limits;
    if (cmd.count("--threads") > 0) build.build.threads = cli.threads;
    if (cmd.count("--fsync") > 0) build.fsync = true;
    return std::optional<BuildFileOptions>(std::move(build));
}

Result<Unit> checkWriteRig(const RigArgs& args, const BuildFileOptions& build) {
    if (args.writePath.empty()) return Unit{};
    std::vector<std::string> inputs{build.neutral, build.clips.timelineFile, build.clips.capture.mapPath, args.file};
    for (const auto& t : build.targets) inputs.push_back(t.path);
    for (const auto& c : build.clips.captures) inputs.push_back(c);
    for (const auto& o : plannedOutputs(build.output)) inputs.push_back(o);
    if (auto ok = checkOutputsNotInputs({args.writePath}, inputs); !ok) return ok;
    // What a rig file cannot hold is refused now, before the build writes anything.
    if (auto text = rigFileText(build, args.writePath); !text) return text.error();
    return Unit{};
}

Result<Unit> writeRig(const RigArgs& args, const BuildFileOptions& build) {
    if (args.writePath.empty()) return Unit{};
    auto text = rigFileText(build, args.writePath);
    if (!text) return text.error();
    const std::string& t = text.value();
    return writeFilesAtomically({EncodedFile{args.writePath, std::vector<uint8_t>(t.begin(), t.end())}}, build.fsync);
}

void printRigReport(const std::vector<RigOpReport>& reports) {
    for (const auto& r : reports) {
        std::printf("morphkit: rig: %s %s -> %s", r.op.c_str(), r.source.c_str(), joined(r.targets).c_str());
        if (r.op == "inbetween" || r.op == "corrective") {
            if (r.keys > 0)
                std::printf("; %zu keys, %s, max weight error %.3g", r.keys, r.fitted ? "fitted" : "exact", r.maxError);
            else
                std::printf("; no clips");
        }
        if (r.op == "mirror" && r.unmatched > 0) std::printf("; %zu vertices unmatched (no delta)", r.unmatched);
        std::printf("\n");
    }
}

}  // namespace morphkit::cli
