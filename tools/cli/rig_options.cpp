// `morphkit build --rig` / `--write-rig` (docs/rig.md) and the rig lines of the build summary.
#include "rig_options.hpp"

#include "output_options.hpp"
#include "table_options.hpp"

#include <cstdio>

namespace morphkit::cli {
namespace {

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
    cmd->add_flag("--inbetweens", args.inbetweens,
                  "Targets named NAME@W (0 < W < 1) are in-betweens of NAME at driver weight W, as in a rig file");
    cmd->add_option("--split", args.splits,
                    "Cut a target in two along a plane: FROM=LEFT,RIGHT[,FALLOFF[,AXIS]] (LEFT: the positive side; "
                    "FALLOFF in output units, default 0; AXIS x, y or z, default x); repeatable")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->type_name("SPEC");
    cmd->add_option("--mirror", args.mirrors,
                    "Make TO from FROM across a plane: FROM=TO[,AXIS[,TOLERANCE[,zero]]] (zero: vertices without a "
                    "mirror vertex get no delta, with a warning); repeatable")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->type_name("SPEC");
    cmd->add_option("--corrective", args.correctives,
                    "A combination shape: SHAPE=A+B[+C...][,min] (the target SHAPE is sculpted with A, B, ... at 1; "
                    "its weight is their product, or min); repeatable")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->type_name("SPEC");
    cmd->add_option("--combine", args.combines,
                    "A new target whose deltas are the weighted sum of existing targets': NAME=W1*A+W2*B[+...] "
                    "(a term without W* has weight 1; exact, positions and normals); repeatable")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->type_name("SPEC");
    cmd->add_option("--add-visemes", args.addVisemes,
                    "Add viseme targets made from ARKit-named ones: oculus (the 15 Oculus visemes viseme_sil ... "
                    "viseme_U, docs/speech.md); ARKit shapes the rig lacks are dropped with a warning")
        ->expected(1)
        ->check(CLI::IsMember({"oculus"}).description(""))  // the help names the recipes
        ->type_name("RECIPE");
    cmd->add_option("--write-rig", args.writePath,
                    "After a successful build, write its rig file (paths relative to the file's folder), which "
                    "--rig builds into the same output")
        ->type_name("RIG.json");
}

std::vector<std::string> rigFileHolds(const CLI::App& cmd) {
    std::vector<std::string> given;
    for (const char* name : {"neutral", "--target", "--targets-dir", "--exclude", "--name", "--inbetweens", "--split", "--mirror",
                             "--corrective", "--combine", "--add-visemes"})
        if (cmd.count(name) > 0) given.push_back(name);
    return given;
}

Result<Unit> addCommandLineRig(const RigArgs& args, BuildFileOptions& build) {
    RigSpecs specs;
    specs.inbetweens = args.inbetweens, specs.splits = args.splits, specs.mirrors = args.mirrors;
    specs.correctives = args.correctives, specs.combines = args.combines, specs.addVisemes = args.addVisemes;
    return addRigSpecs(specs, [](const std::string& key) { return spellKey(key, cliSpelling); }, build.rig);
}

Result<Unit> checkWriteRig(const RigArgs& args, const BuildFileOptions& build) {
    if (args.writePath.empty()) return Unit{};
    std::vector<std::string> inputs{build.neutral, build.clips.timelineFile, build.clips.capture.mapPath, args.file};
    for (const auto& t : build.targets) inputs.push_back(t.path);
    for (const auto& c : build.clips.captures) inputs.push_back(c);
    for (const auto& c : {build.clips.speech, build.clips.speechOptions.mapPath}) inputs.push_back(c);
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
    for (const auto& r : reports) {  // one summary line per operation (note: silent with --quiet)
        std::string line = "morphkit: rig: " + r.op + " " + r.source + " -> " + joined(r.targets);
        char buf[128];
        if (r.op == "inbetween" || r.op == "corrective") {
            if (r.keys > 0) {
                std::snprintf(buf, sizeof buf, "; %zu keys, %s, max weight error %.3g", r.keys,
                              r.fitted ? "fitted" : "exact", r.maxError);
                line += buf;
            } else {
                line += "; no clips";
            }
        }
        if (r.op == "combine") line = "morphkit: rig: combine " + joined(r.targets) + " = " + r.source;
        if (r.op == "mirror" && r.unmatched > 0) {
            std::snprintf(buf, sizeof buf, "; %zu vertices unmatched (no delta)", r.unmatched);
            line += buf;
        }
        note("%s\n", line.c_str());
    }
}

}  // namespace morphkit::cli
