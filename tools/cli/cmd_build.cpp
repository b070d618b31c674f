// `morphkit build`: neutral + targets -> .glb / .gltf.
#include "build_report.hpp"
#include "build_summary.hpp"
#include "engine_options.hpp"
#include "cli.hpp"
#include "output_options.hpp"
#include "rig_options.hpp"
#include "table_options.hpp"

#include <chrono>
#include <cstdio>
#include <unistd.h>
#include <filesystem>

namespace fs = std::filesystem;

namespace morphkit::cli {
namespace {

// What the command line gives besides the table's options (inputs, outputs, how to run).
struct BuildArgs {
    std::string neutral;
    std::vector<std::string> targets;  // NAME=PATH or PATH
    std::vector<std::string> targetDirs;
    std::vector<std::string> exclude;  // --exclude GLOB: file names of every --targets-dir left out
    std::string output;
    std::string name;  // of the glTF mesh and node; empty: the output's file stem
    std::shared_ptr<GivenOptions> options = std::make_shared<GivenOptions>();  // the option table's flags
    RigArgs rig;                // --rig, --write-rig, the rig operations (rig_options.cpp)
    int progress = -1;          // --progress 1, --no-progress 0, -1: when stderr is a terminal
    bool timings = false;       // --timings: wall time of each stage on stderr (benchmarks)
    std::string report;         // --report FILE.json, empty for none (build_report.cpp)
};

// Wall time of the build's stages, for --timings (tools/bench/speed.sh, docs/benchmarks.md).
struct StageClock {
    using Clock = std::chrono::steady_clock;
    Clock::time_point start = Clock::now(), last = start;
    std::string text;
    void lap(const char* stage) {
        const auto now = Clock::now();
        add(stage, std::chrono::duration<double>(now - last).count());
        last = now;
    }
    void add(const char* stage, double seconds) {  // a stage the library timed (BuildReport)
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s %.3f s", text.empty() ? "" : ", ", stage, seconds);
        text += buf;
    }
    double total() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
    void print() const { std::fprintf(stderr, "morphkit: timings: %s; total %.3f s\n", text.c_str(), total()); }
};

// One line on stderr, rewritten in place after each target: targets read / total and MB/s.
struct ProgressLine {
    bool shown = false;
    void update(const ImportProgress& p) {
        const double mb = double(p.bytesRead) / 1e6;
        std::fprintf(stderr, "\rmorphkit: read %zu/%zu targets, %.0f MB, %.0f MB/s   ", p.targetsRead, p.targetsTotal,
                     mb, p.seconds > 0 ? mb / p.seconds : 0.0);
        std::fflush(stderr);
        shown = true;
    }
    void finish() {
        if (shown) std::fprintf(stderr, "\n");
        shown = false;
    }
};

TargetInput parseTargetSpec(const std::string& spec) {
    const size_t eq = spec.find('=');
    // NAME=PATH unless what precedes '=' looks like a path itself.
    if (eq != std::string::npos && eq > 0 && spec.substr(0, eq).find('/') == std::string::npos)
        return {spec.substr(0, eq), spec.substr(eq + 1)};
    return {fs::path(spec).stem().string(), spec};
}

// --target and --targets-dir in the order they were given on the command line.
Result<std::vector<TargetInput>> collectTargets(const CLI::App& cmd, const BuildArgs& args) {
    std::vector<TargetInput> out;
    size_t nextTarget = 0, nextDir = 0;
    for (const CLI::Option* opt : cmd.parse_order()) {
        if (opt->get_name() == "--target" && nextTarget < args.targets.size()) {
            out.push_back(parseTargetSpec(args.targets[nextTarget++]));
        } else if (opt->get_name() == "--targets-dir" && nextDir < args.targetDirs.size()) {
            auto dir = targetsInDir(args.targetDirs[nextDir++], args.neutral, args.exclude);
            if (!dir) return dir.error();
            out.insert(out.end(), dir.value().begin(), dir.value().end());
        }
    }
    return out;
}

// Every file the build reads that the command line names, for the check before the clips are planned.
std::vector<std::string> namedInputs(const BuildFileOptions& build) {
    std::vector<std::string> inputs{build.neutral, build.clips.timelineFile, build.rig.file};
    for (const auto& t : build.targets) inputs.push_back(t.path);
    for (const auto& c : build.clips.captures) inputs.push_back(c);
    if (!build.clips.capture.mapPath.empty()) inputs.push_back(build.clips.capture.mapPath);
    if (!build.clips.speech.empty()) inputs.push_back(build.clips.speech);
    if (!build.clips.speechOptions.mapPath.empty()) inputs.push_back(build.clips.speechOptions.mapPath);
    return inputs;
}

// --report, on success and failure alike; a report that cannot be written fails the build (exit 4).
int finishReport(const BuildArgs& args, const BuildFileOptions& request, const StageClock& clock, const BuildReport* r,
                 const Error* e, int code) {
    if (args.report.empty()) return code;
    if (auto ok = writeBuildReport(args.report, args.output, &request, r, e, clock.total(), code); !ok) {
        const int failed = reportError(ok.error());
        return code == kOk ? failed : code;
    }
    return code;
}

// The request the command line makes: from a rig file (only overrides on top), or from the
// neutral, the targets and the table's options.
Result<BuildRequest> commandLineRequest(const CLI::App& cmd, const BuildArgs& args) {
    if (!args.rig.file.empty()) {
        const auto held = rigFileHolds(cmd);
        if (!held.empty())
            return Error{ErrorKind::Usage, "", 0, held.front() + " is not taken with --rig: the rig file holds it",
                         "set it in the rig file (docs/rig.md), or build without --rig"};
        auto request = rigBuildRequest(args.rig.file, args.options->values);
        if (!request) return request.error();
        request.value().build.output = args.output;
        return request;
    }
    if (cmd.count("neutral") == 0)
        return Error{ErrorKind::Usage, "", 0, "build needs the neutral OBJ, or --rig RIG.json",
                     "see 'morphkit build --help'"};
    BuildRequest request;
    for (const auto& [key, value] : args.options->values)
        if (auto ok = setBuildOption(request, key, value); !ok) return ok.error();
    BuildFileOptions& build = request.build;
    build.neutral = args.neutral;
    build.output = args.output;
    build.name = args.name;
    auto targets = collectTargets(cmd, args);
    if (!targets) return targets.error();
    build.targets = std::move(targets.value());
    if (auto ok = addCommandLineRig(args.rig, build); !ok) return ok.error();
    return request;
}

// The command line's request, checked whole (the library's rules between options, the paths), then
// buildFile: the library's build, which the embedding API offers as it is (morphkit/build.hpp).
int runBuild(const CLI::App& cmd, BuildArgs& args) {
    if (auto ok = checkOutputPath(args.output); !ok) return reportError(ok.error());
    if (auto ok = checkReportPath(args.report, args.output); !ok) return reportError(ok.error());
    auto request = commandLineRequest(cmd, args);
    if (!request) return reportError(request.error());
    Diagnostics rules;
    auto finished = finishBuildRequest(request.value(), rules);
    reportWarnings(rules);
    if (!finished) return reportError(finished.error());
    BuildFileOptions& build = request.value().build;
    // Every file the command writes (the glTF file and its .bin, the report, the rig file): no input
    // is ever overwritten and no output replaces another, refused before any work (docs/limits.md);
    // buildFile checks its own outputs again.
    std::vector<std::string> outputs = plannedOutputs(build.output);
    outputs.push_back(args.report);
    outputs.push_back(args.rig.writePath);
    if (auto ok = checkOutputsDistinct(outputs); !ok) return reportError(ok.error());
    if (auto ok = checkOutputsNotInputs(outputs, namedInputs(build)); !ok) return reportError(ok.error());
    if (auto ok = checkWriteRig(args.rig, build); !ok) return reportError(ok.error());
    const auto engineOption = args.options->get("targetEngine");
    const std::string engine = engineOption ? std::get<std::string>(*engineOption) : std::string();
    if (!engine.empty()) {  // what the preset set, with --verbose
        const char* label = engineLabel(*engineFromName(engine));
        if (request.value().engineChanges.empty())
            detail("morphkit: --target-engine %s (%s): no option changed\n", engine.c_str(), label);
        for (const auto& change : request.value().engineChanges)
            detail("morphkit: --target-engine %s (%s): %s\n", engine.c_str(), label,
                   spellOptions(change, cliSpelling).c_str());
    }
    ProgressLine line;
    if (!output().quiet && (args.progress == 1 || (args.progress < 0 && isatty(STDERR_FILENO))))
        build.hooks.progress = [&line](const ImportProgress& p) { line.update(p); };
    StageClock clock;
    Diagnostics diag;
    auto report = buildFile(build, diag);
    line.finish();
    reportWarnings(diag);
    if (!report) return finishReport(args, build, clock, nullptr, &report.error(), reportError(report.error()));
    const BuildReport& r = report.value();
    warnAboutOutput(engine, args.output, build.build.limits);
    clock.add("read", r.readSeconds);
    clock.add("encode", r.encodeSeconds);
    clock.add("write", r.writeSeconds);
    clock.last = StageClock::Clock::now();
    note("morphkit: wrote %s: %s, %s, %s, %s, %s, %zu bytes\n", args.output.c_str(),
         counted(r.vertices, "vertex", "vertices").c_str(), counted(r.triangles, "triangle").c_str(),
         counted(r.primitives, "primitive").c_str(), counted(r.targets, "target").c_str(),
         counted(r.clips, "clip").c_str(), r.outputBytes);
    printSizeReport(r);
    printCaptureReport(r.captures);
    printRigReport(r.rig);
    if (auto ok = writeRig(args.rig, build); !ok) return reportError(ok.error());
    clock.lap("report");
    if (args.timings || output().verbose) clock.print();
    return finishReport(args, build, clock, &r, nullptr, kOk);
}

}  // namespace

void addBuildCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<BuildArgs>();
    CLI::App* cmd = app.add_subcommand("build", "Build a glTF file with one morph target per expression OBJ");
    cmd->add_option("neutral", args->neutral, "The neutral (rest) OBJ mesh (required unless --rig)")->type_name("NEUTRAL.obj");
    cmd->add_option("--target", args->targets,
                    "A target OBJ, as NAME=PATH or PATH (the name is then the file stem); repeatable, "
                    "order kept")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->type_name("[NAME=]PATH");
    cmd->add_option("--targets-dir", args->targetDirs,
                    "Add every .obj in DIR except the neutral, in name order, named by file stem")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->type_name("DIR");
    cmd->add_option("--exclude", args->exclude,
                    "A shell glob of file names that --targets-dir leaves out (e.g. 'identity*'); repeatable")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->needs("--targets-dir")
        ->type_name("GLOB");
    cmd->add_option("-o,--output", args->output, "Output file: .glb (binary) or .gltf (JSON + .bin)")->required();
    cmd->add_option("--name", args->name, "Name of the glTF mesh and node (default: the output file's stem)");
    // Every option of the table (morphkit/options.hpp): the flags, their help and defaults.
    addTableOptions(cmd, args->options, [](const OptionSpec& s) { return (s.commands & kBuildCommand) != 0; });
    // Two flags, not CLI11's "!--no-progress" (its help then reads "--progress,--no-progress{false}").
    CLI::Option* progress = cmd->add_flag_function(
        "--progress", [args](int64_t) { args->progress = 1; },
        "Show targets read and MB/s on one stderr line (default: when stderr is a terminal)");
    cmd->add_flag_function("--no-progress", [args](int64_t) { args->progress = 0; }, "Never show that line")
        ->excludes(progress);
    cmd->add_flag("--timings", args->timings, "Print the wall time of each stage (read, encode, write, report) on stderr");
    cmd->footer("Examples:\n"
                "  morphkit build neutral.obj --targets-dir expressions --frames 24 -o face.glb\n"
                "  morphkit build neutral.obj --targets-dir expressions --timeline clips.json --bake 30 -o face.glb\n"
                "  morphkit build neutral.obj --targets-dir expressions --quantize --compress meshopt -o face.glb\n"
                "  morphkit build neutral.obj --targets-dir expressions --quiet --warnings-as-errors \\\n"
                "      --report build.json -o face.glb   # CI: exit 5 on any warning, the report in build.json");
    addBuildReportOption(cmd, args->report);
    addRigOptions(cmd, args->rig);
    cmd->callback([cmd, args, &exitCode]() { exitCode = runBuild(*cmd, *args); });
}

}  // namespace morphkit::cli
