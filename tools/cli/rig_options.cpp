// `morphkit build --rig` / `--write-rig` (docs/rig.md) and the rig lines of the build summary.
#include "rig_options.hpp"

#include "output_options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace morphkit::cli {
namespace {

// What a rig file holds: with --rig these belong in it, not on the command line.
const char* const kInRigFile[] = {
    "neutral", "--target", "--targets-dir", "--name", "--scale", "--normals", "--sparse", "--delta-epsilon",
    "--quantize", "--position-bits", "--position-error", "--morph-rounding", "--normal-deltas", "--compress",
    "--drop-unused-texcoords", "--merge-materials", "--timeline", "--frames", "--interpolation", "--fps", "--bake",
    "--capture", "--capture-map", "--capture-format", "--clip-name", "--fit", "--fit-tolerance", "--trim",
    "--timecode-fps", "--strict", "--inbetweens", "--split", "--mirror", "--corrective"};

std::vector<std::string> splitOn(const std::string& s, char sep) {
    std::vector<std::string> out(1);
    for (char c : s) {
        if (c == sep) out.emplace_back();
        else out.back().push_back(c);
    }
    return out;
}

Error badSpec(const char* option, const std::string& spec, const char* form) {
    return Error{ErrorKind::Usage, "", 0, std::string(option) + " '" + spec + "' is not " + form, "see docs/rig.md"};
}

// "x", "y" or "z" -> 0..2; -1 otherwise.
int axisOf(const std::string& a) { return a == "x" ? 0 : a == "y" ? 1 : a == "z" ? 2 : -1; }

bool numberOf(const std::string& text, double& out) {
    char* end = nullptr;
    out = std::strtod(text.c_str(), &end);
    return !text.empty() && *end == '\0' && std::isfinite(out);
}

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

Result<Unit> addCommandLineRig(const RigArgs& args, BuildFileOptions& build) {
    if (!args.inbetweens && args.splits.empty() && args.mirrors.empty() && args.correctives.empty()) return Unit{};
    RigOperations& rig = build.rig;
    rig.enabled = true;
    for (const auto& spec : args.splits) {
        const size_t eq = spec.find('=');
        const auto parts = splitOn(eq == std::string::npos ? "" : spec.substr(eq + 1), ',');
        SplitOp op;
        op.pointer = "--split " + spec;
        if (eq == std::string::npos || eq == 0 || parts.size() < 2 || parts.size() > 4 || parts[0].empty() ||
            parts[1].empty() || (parts.size() > 2 && !(numberOf(parts[2], op.falloff) && op.falloff >= 0)) ||
            (parts.size() > 3 && (op.axis = axisOf(parts[3])) < 0))
            return badSpec("--split", spec, "FROM=LEFT,RIGHT[,FALLOFF[,AXIS]]");
        op.from = spec.substr(0, eq), op.into[0] = parts[0], op.into[1] = parts[1];
        rig.splits.push_back(op);
    }
    for (const auto& spec : args.mirrors) {
        const size_t eq = spec.find('=');
        const auto parts = splitOn(eq == std::string::npos ? "" : spec.substr(eq + 1), ',');
        MirrorOp op;
        op.pointer = "--mirror " + spec;
        if (eq == std::string::npos || eq == 0 || parts.size() > 4 || parts[0].empty() ||
            (parts.size() > 1 && (op.axis = axisOf(parts[1])) < 0) ||
            (parts.size() > 2 && !(numberOf(parts[2], op.tolerance) && op.tolerance > 0)) ||
            (parts.size() > 3 && parts[3] != "zero"))
            return badSpec("--mirror", spec, "FROM=TO[,AXIS[,TOLERANCE[,zero]]]");
        op.from = spec.substr(0, eq), op.to = parts[0], op.zeroUnmatched = parts.size() > 3;
        rig.mirrors.push_back(op);
    }
    for (const auto& spec : args.correctives) {
        const size_t eq = spec.find('=');
        const auto parts = splitOn(eq == std::string::npos ? "" : spec.substr(eq + 1), ',');
        CorrectiveOp op;
        op.pointer = "--corrective " + spec;
        if (eq == std::string::npos || eq == 0 || parts.size() > 2 || (parts.size() == 2 && parts[1] != "min"))
            return badSpec("--corrective", spec, "SHAPE=A+B[+C...][,min]");
        op.shape = spec.substr(0, eq), op.drivers = splitOn(parts[0], '+'), op.useMin = parts.size() == 2;
        for (const auto& d : op.drivers)
            if (d.empty()) return badSpec("--corrective", spec, "SHAPE=A+B[+C...][,min]");
        rig.correctives.push_back(op);
    }
    return Unit{};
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
        if (r.op == "mirror" && r.unmatched > 0) {
            std::snprintf(buf, sizeof buf, "; %zu vertices unmatched (no delta)", r.unmatched);
            line += buf;
        }
        note("%s\n", line.c_str());
    }
}

}  // namespace morphkit::cli
