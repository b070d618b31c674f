// `morphkit animate`: new weight clips (a timeline, --frames, capture takes) for a mesh of an
// existing glTF file; every other part of the file is kept as written (docs/editing.md).
#include "cli.hpp"
#include "output_options.hpp"
#include "capture_options.hpp"
#include "limit_options.hpp"

#include "morphkit/build.hpp"
#include "morphkit/edit.hpp"

#include <cstdio>

namespace morphkit::cli {
namespace {

struct AnimateArgs {
    std::string input;
    std::string output;
    MeshSelector select;
    std::string timeline;
    std::string interpolation;
    AnimationOptions animation;
    CaptureArgs capture;
    bool replace = false;
    bool keep = false;
    Limits limits;
};

int runAnimate(const CLI::App& cmd, AnimateArgs& args) {
    if (args.timeline.empty() && args.animation.frames == 0 && args.capture.takes.empty())
        return reportError(Error{ErrorKind::Usage, "", 0, "no clips to add",
                                 "pass --timeline T.json, --frames N or --capture TAKE"});
    if (auto ok = checkCaptureArgs(cmd, args.capture, args.animation.fps); !ok) return reportError(ok.error());
    args.animation.interpolation = *curveFromName(args.interpolation);  // CLI11 checked the name
    ClipInputs in;
    in.timelineFile = args.timeline;
    in.animation = args.animation;
    in.captures = args.capture.takes;
    in.capture = args.capture.options;
    in.clipName = args.capture.clipName;
    std::vector<std::string> inputs{args.input, args.timeline};
    for (const auto& c : captureInputs(in, nullptr)) inputs.push_back(c);
    if (auto ok = checkOutputsNotInputs(plannedOutputs(args.output), inputs); !ok) return reportError(ok.error());
    Diagnostics diag;
    auto names = targetNamesOf(args.input, args.select, diag, args.limits);
    if (!names) {
        reportWarnings(diag);
        return reportError(names.error());
    }
    Timeline timeline;
    std::vector<CaptureSummary> captures;
    auto all = planClips(in, names.value(), args.limits, timeline, diag, captures);
    if (!all) {
        reportWarnings(diag);
        return reportError(all.error());
    }
    Diagnostics editDiag;  // the file's warnings were reported by targetNamesOf's read
    auto report = animateGltf(args.input, args.output, args.select, all.value(),
                              args.replace ? ClipMerge::Replace : ClipMerge::Keep, editDiag, args.limits);
    reportWarnings(diag);
    if (!report) return reportError(report.error());
    for (const auto& c : captureInputs({}, &timeline)) inputs.push_back(c);
    std::vector<std::string> outputs;
    for (const auto& f : report.value().files) outputs.push_back(f.path);
    if (auto ok = checkOutputsNotInputs(outputs, inputs); !ok) return reportError(ok.error());
    if (auto ok = writeFilesAtomically(report.value().files); !ok) return reportError(ok.error());
    const AnimateReport& r = report.value();
    size_t bytes = 0;
    for (const auto& f : r.files) bytes += f.size();
    std::string added;
    for (const auto& a : r.added) added += (added.empty() ? "" : ", ") + a;
    note("morphkit: wrote %s: %s added to mesh %s (%s), %zu bytes\n", args.output.c_str(),
         counted(r.added.size(), "clip").c_str(), r.mesh.c_str(), added.c_str(), bytes);
    if (r.channelsRemoved)
        note("morphkit: --replace-clips removed %s (%s left empty and dropped)\n",
             counted(r.channelsRemoved, "weights channel").c_str(), counted(r.removed.size(), "animation").c_str());
    printCaptureReport(captures);
    return kOk;
}

}  // namespace

void addAnimateCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<AnimateArgs>();
    args->interpolation = curveName(args->animation.interpolation);
    CLI::App* cmd = app.add_subcommand(
        "animate", "Add weight clips to a mesh of an existing glTF file (any tool's); nodes, skins, other "
                   "animations, materials and images are kept as written");
    cmd->add_option("input", args->input, "A .glb or .gltf file")->required();
    cmd->add_option("-o,--output", args->output, "Output .glb (or .gltf + .bin)")->required();
    cmd->add_option("--mesh", args->select.mesh, "The mesh, by name or index (default: the only mesh with morph targets)");
    CLI::Option* timeline =
        cmd->add_option("--timeline", args->timeline, "Clips from a timeline JSON file addressing the mesh's targetNames");
    CLI::Option* frames = cmd->add_option("--frames", args->animation.frames,
                                          "Without a timeline: one clip per target, neutral at frame 0 to 1 at frame N")
                              ->check(CLI::Range(1, 1000000));
    timeline->excludes(frames);
    cmd->add_option("--interpolation", args->interpolation, "Curve of the --frames clips: linear or hermite")
        ->check(CLI::IsMember({"linear", "hermite"}))
        ->needs(frames)
        ->capture_default_str();
    cmd->add_option("--fps", args->animation.fps, "Frames per second of the --frames clips")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--bake", args->animation.bakeFps, "Export every clip as LINEAR keys sampled at FPS")
        ->check(CLI::PositiveNumber)
        ->type_name("FPS");
    CLI::Option* replace = cmd->add_flag("--replace-clips", args->replace,
                                         "Remove every weights channel driving the mesh first (other channels stay; "
                                         "an animation left empty is dropped)");
    CLI::Option* keep = cmd->add_flag("--keep-clips", args->keep,
                                      "Keep every existing animation (the default); a new clip named like one is an error");
    replace->excludes(keep);
    addCaptureOptions(cmd, args->capture);
    addLimitOptions(cmd, args->limits, kAllLimits);
    cmd->callback([args, cmd, &exitCode]() { exitCode = runAnimate(*cmd, *args); });
}

}  // namespace morphkit::cli
