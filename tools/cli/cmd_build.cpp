// `morphkit build`: neutral + targets -> .glb / .gltf.
#include "build_report.hpp"
#include "capture_options.hpp"
#include "cli.hpp"
#include "compress_options.hpp"
#include "engine_options.hpp"
#include "limit_options.hpp"
#include "output_options.hpp"
#include "rig_options.hpp"

#include <chrono>
#include <cstdio>
#include <unistd.h>
#include <filesystem>

namespace fs = std::filesystem;

namespace morphkit::cli {
namespace {

struct BuildArgs {
    std::string neutral;
    std::vector<std::string> targets;  // NAME=PATH or PATH
    std::vector<std::string> targetDirs;
    std::string output;
    std::string name;  // of the glTF mesh and node; empty: the output's file stem
    std::string normals;
    std::string sparse;
    BuildOptions options;
    std::string timeline;       // --timeline FILE, empty for none
    std::string interpolation;  // --interpolation of --frames clips
    AnimationOptions animation;
    CaptureArgs capture;        // --capture takes and their switches (capture_options.cpp)
    RigArgs rig;                // --rig, --write-rig (rig_options.cpp)
    int progress = -1;          // --progress 1, --no-progress 0, -1: when stderr is a terminal
    bool timings = false;       // --timings: wall time of each stage on stderr (benchmarks)
    bool fsync = false;         // --fsync: each output flushed to disk before it is renamed into place
    std::string report;         // --report FILE.json, empty for none (build_report.cpp)
    std::string engine;         // --target-engine NAME, empty for none (engine_options.cpp)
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

const std::map<std::string, NormalsMode> kNormalsModes{{"auto", NormalsMode::Auto}, {"none", NormalsMode::None}};
const std::map<std::string, SparseMode> kSparseModes{
    {"auto", SparseMode::Auto}, {"always", SparseMode::Always}, {"never", SparseMode::Never}};

template <class E>
std::string nameOf(const std::map<std::string, E>& names, E value) {
    for (const auto& [k, v] : names)
        if (v == value) return k;
    return {};
}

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
            auto dir = targetsInDir(args.targetDirs[nextDir++], args.neutral);
            if (!dir) return dir.error();
            out.insert(out.end(), dir.value().begin(), dir.value().end());
        }
    }
    return out;
}

// Every file the build reads that the command line names, for the check before the clips are planned.
std::vector<std::string> namedInputs(const BuildArgs& args, const std::vector<TargetInput>& targets) {
    std::vector<std::string> inputs{args.neutral, args.timeline};
    for (const auto& t : targets) inputs.push_back(t.path);
    for (const auto& c : args.capture.takes) inputs.push_back(c);
    if (!args.capture.options.mapPath.empty()) inputs.push_back(args.capture.options.mapPath);
    return inputs;
}

// --report, on success and failure alike; a report that cannot be written fails the build (exit 4).
int finishReport(const BuildArgs& args, const StageClock& clock, const BuildReport* r, const Error* e, int code) {
    if (args.report.empty()) return code;
    if (auto ok = writeBuildReport(args.report, args.output, r, e, clock.total()); !ok) {
        const int failed = reportError(ok.error());
        return code == kOk ? failed : code;
    }
    return code;
}

// The command line's checks (which options were given, in which order), then buildFile: the
// library's build, which the embedding API offers as it is (morphkit/build.hpp).
int runBuild(const CLI::App& cmd, BuildArgs& args) {
    auto fromRig = rigBuildOptions(cmd, args.rig, args.output, args.options);
    if (!fromRig) return reportError(fromRig.error());
    args.options.normals = kNormalsModes.at(args.normals);
    args.options.sparse = kSparseModes.at(args.sparse);
    if (auto ok = checkOutputPath(args.output); !ok) return reportError(ok.error());
    if (auto ok = checkReportPath(args.report, args.output); !ok) return reportError(ok.error());
    warnIgnoredQuantizeOptions(cmd, args.options);
    if (cmd.count("--fps") > 0 && args.animation.frames == 0 && args.capture.takes.empty())
        return reportError(Error{ErrorKind::Usage, "", 0, "--fps applies to --frames clips and --capture takes only",
                                 "add --frames N, or a --capture take with a frame column"});
    if (auto ok = checkCaptureArgs(cmd, args.capture, args.animation.fps); !ok) return reportError(ok.error());
    auto targets = collectTargets(cmd, args);
    if (!targets) return reportError(targets.error());
    // No input is ever overwritten: refused before any work (docs/limits.md); buildFile checks again.
    if (auto ok = checkOutputsNotInputs(plannedOutputs(args.output), namedInputs(args, targets.value())); !ok)
        return reportError(ok.error());
    args.animation.interpolation = *curveFromName(args.interpolation);  // CLI11 checked the name

    BuildFileOptions build;
    build.neutral = args.neutral;
    build.targets = std::move(targets.value());
    build.output = args.output;
    build.name = args.name;
    build.build = args.options;
    build.clips.timelineFile = args.timeline;
    build.clips.animation = args.animation;
    build.clips.captures = args.capture.takes;
    build.clips.capture = args.capture.options;
    build.clips.clipName = args.capture.clipName;
    build.fsync = args.fsync;
    if (fromRig.value()) build = std::move(*fromRig.value());
    else if (auto ok = addCommandLineRig(args.rig, build); !ok) return reportError(ok.error());
    if (auto ok = checkWriteRig(args.rig, build); !ok) return reportError(ok.error());
    if (auto ok = applyEngineOption(args.engine, build.build, build.clips); !ok) return reportError(ok.error());
    ProgressLine line;
    if (!output().quiet && (args.progress == 1 || (args.progress < 0 && isatty(fileno(stderr)))))
        build.hooks.progress = [&line](const ImportProgress& p) { line.update(p); };
    StageClock clock;
    Diagnostics diag;
    auto report = buildFile(build, diag);
    line.finish();
    reportWarnings(diag);
    if (!report) return finishReport(args, clock, nullptr, &report.error(), reportError(report.error()));
    const BuildReport& r = report.value();
    warnAboutOutput(args.engine, args.output, args.options.limits);
    clock.add("read", r.readSeconds);
    clock.add("encode", r.encodeSeconds);
    clock.add("write", r.writeSeconds);
    clock.last = StageClock::Clock::now();
    note("morphkit: wrote %s: %zu vertices, %zu triangles, %zu primitives, %zu targets, %zu clips, %zu bytes\n",
                args.output.c_str(), r.vertices, r.triangles, r.primitives, r.targets, r.clips, r.outputBytes);
    printSizeReport(r);
    printCaptureReport(r.captures);
    printRigReport(r.rig);
    if (auto ok = writeRig(args.rig, build); !ok) return reportError(ok.error());
    clock.lap("report");
    if (args.timings || output().verbose) clock.print();
    return finishReport(args, clock, &r, nullptr, kOk);
}

// Defaults come from AnimationOptions (bound below) and show in --help.
void addAnimationOptions(CLI::App& cmd, BuildArgs& args) {
    args.interpolation = curveName(args.animation.interpolation);
    CLI::Option* timeline = cmd.add_option("--timeline", args.timeline,
                                           "Animation clips from a timeline JSON file (docs/timeline.md)");
    CLI::Option* frames =
        cmd.add_option("--frames", args.animation.frames,
                       "Without a timeline: one clip per target, named after it, from neutral at frame 0 to the "
                       "target at weight 1 at frame N")
            ->check(CLI::Range(1, 1000000));
    timeline->excludes(frames);
    cmd.add_option("--interpolation", args.interpolation, "Curve of the --frames clips: linear (w = t) or hermite "
                                                          "(w = -2t^3 + 3t^2)")
        ->check(CLI::IsMember({"linear", "hermite"}))
        ->needs(frames)
        ->capture_default_str();
    cmd.add_option("--fps", args.animation.fps,
                   "Frames per second of the --frames clips, and of a --capture CSV's frame column")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    char bakeHelp[200];
    std::snprintf(bakeHelp, sizeof bakeHelp,
                  "Export every clip as LINEAR keys sampled at FPS, dropping keys that linear interpolation "
                  "reproduces within %g weight (step clips stay STEP)",
                  args.animation.bakeTolerance);
    cmd.add_option("--bake", args.animation.bakeFps, bakeHelp)->check(CLI::PositiveNumber)->type_name("FPS");
}

}  // namespace

void addBuildCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<BuildArgs>();
    const BuildOptions defaults;
    args->normals = nameOf(kNormalsModes, defaults.normals);
    args->sparse = nameOf(kSparseModes, defaults.sparse);
    CLI::App* cmd = app.add_subcommand("build", "Build a glTF file with one morph target per expression OBJ");
    cmd->add_option("neutral", args->neutral, "The neutral (rest) OBJ mesh (required unless --rig)");
    cmd->add_option("--target", args->targets,
                    "A target OBJ, as NAME=PATH or PATH (the name is then the file stem); repeatable, "
                    "order kept")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd->add_option("--targets-dir", args->targetDirs,
                    "Add every .obj in DIR except the neutral, in name order, named by file stem")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd->add_option("-o,--output", args->output, "Output file: .glb (binary) or .gltf (JSON + .bin)")->required();
    cmd->add_option("--name", args->name, "Name of the glTF mesh and node (default: the output file's stem)");
    cmd->add_option("--scale", args->options.scale, "Multiply positions and deltas (0.01: centimetres to metres)")
        ->capture_default_str();
    cmd->add_option("--normals", args->normals,
                    "auto: the neutral's normals, or smooth ones computed for neutral and targets; none: no normals")
        ->check(CLI::IsMember({"auto", "none"}))
        ->capture_default_str();
    cmd->add_option("--sparse", args->sparse, "Sparse target accessors: auto (when smaller), always, never")
        ->check(CLI::IsMember({"auto", "always", "never"}))
        ->capture_default_str();
    cmd->add_option("--delta-epsilon", args->options.deltaEpsilon,
                    "Delta components with magnitude below this (output units) count as zero")
        ->capture_default_str();
    cmd->add_option("--threads", args->options.threads,
                    "Worker threads for reading targets and encoding (0: one per core); the output is the same "
                    "whatever the count")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    cmd->add_flag_function(
        "--progress,!--no-progress", [args](int64_t n) { args->progress = n > 0 ? 1 : 0; },
        "Show targets read and MB/s on one stderr line (default: when stderr is a terminal)");
    cmd->add_flag("--fsync", args->fsync,
                  "Flush each output to disk (fsync) before renaming it into place, so it also survives a power "
                  "loss; a kill never leaves a partial file either way (docs/limits.md)");
    cmd->add_flag("--timings", args->timings, "Print the wall time of each stage (read, encode, write, report) on stderr");
    cmd->footer("Examples:\n"
                "  morphkit build neutral.obj --targets-dir expressions --frames 24 -o face.glb\n"
                "  morphkit build neutral.obj --targets-dir expressions --timeline clips.json --bake 30 -o face.glb\n"
                "  morphkit build neutral.obj --targets-dir expressions --quantize --compress meshopt -o face.glb\n"
                "  morphkit build neutral.obj --targets-dir expressions --quiet --warnings-as-errors \\\n"
                "      --report build.json -o face.glb   # CI: exit 5 on any warning, the report in build.json");
    addBuildReportOption(cmd, args->report);
    addEngineOption(cmd, args->engine,
                    "Write only what this engine reads correctly (docs/engines.md): blender and assimp get LINEAR "
                    "keys (--bake 60 unless --bake is given, capture takes --fit linear); an option the engine "
                    "misreads is refused (blender: --compress; assimp: --quantize, --compress)");
    addCompressionOptions(cmd, args->options);
    addAnimationOptions(*cmd, *args);
    addCaptureOptions(cmd, args->capture);
    addRigOptions(cmd, args->rig);
    addLimitOptions(cmd, args->options.limits, kAllLimits);
    cmd->callback([cmd, args, &exitCode]() { exitCode = runBuild(*cmd, *args); });
}

}  // namespace morphkit::cli
