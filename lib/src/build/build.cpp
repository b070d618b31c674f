// The embedding API's two builds (morphkit/build.hpp): OBJ files or arrays in, a glTF file or its
// bytes out, and a report. The CLI's `build` is buildFile; both run the stages in this order:
// clips (checked before any mesh is read), import, encode, output checks, write.
#include "build/build_stages.hpp"
#include "morphkit/options.hpp"
#include "rig/rig_ops.hpp"

#include <chrono>
#include <cstring>
#include <filesystem>
#include <future>
#include <set>
#include "obj/obj.hpp"
#include "gltf/gltf_model.hpp"
#include "mesh/mesh.hpp"
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string lowerExtension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

bool isGlb(const std::vector<uint8_t>& bytes) { return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0; }

std::vector<std::string> namesOf(const std::vector<TargetInput>& targets) {
    std::vector<std::string> names;
    for (const auto& t : targets) names.push_back(t.name);
    return names;
}

// The mesh's name: --name, else the output's stem, read as Latin-1 where it is not UTF-8 (a Linux
// file name is bytes; glTF JSON is UTF-8).
std::string meshName(const std::string& name, const std::string& output) {
    if (!name.empty()) return name;
    bool latin1 = false;
    return output.empty() ? "mesh" : toUtf8(fs::path(output).stem().string(), latin1);
}

// What both builds share after the import: encode (freeing deltas as they go), check the outputs
// against the inputs (the .mtl files and textures are known now), write or return the bytes, report.
Result<BuildReport> finish(Asset& asset, const BuildOptions& build, const std::string& output, bool fsync,
                           std::vector<std::string> inputs, size_t inputBytes, const Timeline& timeline,
                           BuildReport report, Diagnostics& diag, size_t firstWarning) {
    auto t = Clock::now();
    // Without an output the bytes are a .glb's; the name only tells the encoder which form to make.
    auto files = encodeAssetReleasing(asset, build, output.empty() ? asset.mesh.name + ".glb" : output);
    report.encodeSeconds = since(t);
    if (!files) return files.error();
    t = Clock::now();
    // The size report reads the file's JSON (bytes by category from a .glb's; the quantization
    // error the encoder measured, as recorded in the .glb or the .gltf), on its own thread while
    // the files are written: both are serial, 10-20 ms each on a 57-target rig.
    const EncodedFile* primary = &files.value().front();
    for (const auto& f : files.value())
        if (lowerExtension(f.path) != ".bin") primary = &f;
    auto glbSummary = std::async(workerCount(build) > 1 ? std::launch::async : std::launch::deferred,
                                 [primary] { return glbSummaryOf(primary->bytes); });
    if (!output.empty()) {
        std::vector<std::string> outputs;
        for (const auto& f : files.value()) outputs.push_back(f.path);
        inputs.insert(inputs.end(), asset.mesh.sourceFiles.begin(), asset.mesh.sourceFiles.end());
        for (const auto& c : captureInputs({}, &timeline)) inputs.push_back(c);
        if (auto ok = checkOutputsNotInputs(outputs, inputs); !ok) return ok.error();
        if (auto ok = writeFilesAtomically(files.value(), fsync); !ok) return ok.error();
        report.files = outputs;
    } else {
        report.glb = files.value().front().joined();
    }
    report.writeSeconds = since(t);

    for (const auto& p : asset.mesh.primitives) {
        report.vertices += p.positions.size();
        report.triangles += p.indices.size() / 3;
    }
    report.primitives = asset.mesh.primitives.size();
    report.targets = asset.targets.size();
    report.clips = asset.clips.size();
    report.inputBytes = inputBytes;
    for (const auto& m : asset.mesh.materials) report.inputBytes += m.textureBytes.size();
    for (const auto& f : files.value()) report.outputBytes += f.size();
    auto summary = glbSummary.get();
    if (summary) {
        if (isGlb(primary->bytes)) report.bytesByCategory = std::move(summary.value().bytesByCategory);
        report.quantization = summary.value().quantization;
    }
    report.warnings.assign(diag.warnings.begin() + long(firstWarning), diag.warnings.end());
    return report;
}

}  // namespace

std::vector<std::string> plannedOutputs(const std::string& output) {
    if (output.empty()) return {};
    if (lowerExtension(output) != ".gltf") return {output};
    return {output, gltfBinPath(output)};
}

Result<Unit> checkOutputPath(const std::string& output) {
    const std::string ext = lowerExtension(output);
    if (ext != ".glb" && ext != ".gltf")
        return Error{ErrorKind::Usage, output, 0, "output must end in .glb or .gltf",
                     "use -o NAME.glb (binary glTF) or -o NAME.gltf (JSON plus .bin)"};
    const fs::path dir = fs::path(output).parent_path();
    std::error_code ec;
    if (!dir.empty() && !fs::is_directory(dir, ec))
        return Error{ErrorKind::Output, output, 0, "the output folder does not exist", "create it first"};
    return Unit{};
}

Result<Unit> checkReportPath(const std::string& report, const std::string& output) {
    if (report.empty()) return Unit{};
    auto bad = [&](ErrorKind kind, std::string message, std::string advice) {
        Error e{kind, report, 0, std::move(message), std::move(advice)};
        e.option = "report";
        return e;
    };
    std::error_code ec;
    const fs::path dir = fs::path(report).parent_path();
    if (!dir.empty() && !fs::is_directory(dir, ec))
        return bad(ErrorKind::Output, "names a folder that does not exist: " + dir.string(),
                   "create it first, or write the report elsewhere");
    // A folder is refused before the build, so that nothing is written (it failed after the build,
    // leaving the glTF file, with "cannot write the build report").
    if (fs::is_directory(report, ec))
        return bad(ErrorKind::Output, "names a folder", "name a file, such as build-report.json");
    for (const auto& planned : plannedOutputs(output))
        if (fs::weakly_canonical(planned, ec) == fs::weakly_canonical(report, ec))
            return bad(ErrorKind::Usage, "names a file the build writes",
                       "give the report its own name, such as build-report.json");
    return Unit{};
}

// The glTF mesh's and node's name (a manifest's or rig file's "\u0000" would reach the JSON).
static Result<Unit> checkMeshName(const std::string& name) {
    if (name.find('\0') == std::string::npos) return Unit{};
    return Error{ErrorKind::Usage, "", 0, "the mesh name holds a NUL byte", "name the mesh without one"};
}

Result<BuildReport> buildFile(const BuildFileOptions& options, Diagnostics& diag) {
    if (auto ok = checkMeshName(options.name); !ok) return ok.error();
    if (!options.targetEngine.empty()) {  // the preset first, as finishBuildRequest applies it
        BuildFileOptions preset = options;
        if (auto applied = applyTargetEngine(preset); !applied) return applied.error();
        return buildFile(preset, diag);
    }
    if (auto ok = checkOptionRanges(options); !ok) return ok.error();
    const size_t firstWarning = diag.warnings.size();
    if (!options.output.empty())
        if (auto ok = checkOutputPath(options.output); !ok) return ok.error();
    // Every file the build reads that the options name (the .mtl files and textures are known after
    // the import). No input is ever overwritten: refused before any work (docs/limits.md).
    std::vector<std::string> inputs{options.neutral, options.clips.timelineFile, options.rig.file,
                                    options.build.materialsFile};
    for (const auto& t : options.targets) inputs.push_back(t.path);
    for (const auto& c : captureInputs(options.clips, nullptr)) inputs.push_back(c);
    if (auto ok = checkOutputsNotInputs(plannedOutputs(options.output), inputs); !ok) return ok.error();

    BuildReport report;
    Timeline timeline;
    // A rig (docs/rig.md): the timeline animates its controls; the clips and targets are then mapped
    // to the exported targets (checked before any mesh is read, like the clips).
    std::optional<rig::Plan> plan;
    if (options.rig.enabled) {
        // The rig maps each clip's shared keys onto the targets it derives; per-target channels
        // would need that mapping per channel (not done yet).
        if (options.clips.animation.channels == AnimationChannels::Pointer)
            return Error{ErrorKind::Usage, options.rig.file, 0, "pointer is not supported with a rig yet",
                         "build with {animationChannels} weights (docs/pointer.md)", "animationChannels"};
        auto p = rig::makePlan(options.targets, options.rig);
        if (!p) return p.error();
        plan = std::move(p.value());
    }
    ClipInputs clipInputs = options.clips;  // fits leave room for normalized outputs' rounding
    clipInputs.animation.normalizedWeights = options.build.weightOutputs == WeightOutputs::Normalized;
    auto clips = planClips(clipInputs, plan ? plan->controls : namesOf(options.targets), options.build.limits,
                           timeline, diag, report.captures);
    if (!clips) return clips.error();
    if (plan) {
        auto mapped = rig::applyToClips(std::move(clips.value()), *plan, options.rig, report.rig);
        if (!mapped) return mapped.error();
        clips.value() = std::move(mapped.value());
        // Keys added at crossings and by fits count against the same limit as authored ones.
        for (const Clip& c : clips.value())
            if (c.times.size() > options.build.limits.maxKeys)
                return Error{ErrorKind::Input, options.rig.file, 0,
                             "clip '" + c.name + "' has " + std::to_string(c.times.size()) +
                                 " keys with the rig's in-betweens and correctives, more than the limit of " +
                                 std::to_string(options.build.limits.maxKeys),
                             "raise it with {maxKeys} if it is genuine (docs/limits.md)"};
    }
    const auto t = Clock::now();
    auto asset = importRig(options.neutral, options.targets, options.build, diag, options.hooks);
    if (asset && plan) {
        auto targets = rig::applyToTargets(std::move(asset.value().targets), asset.value().mesh, *plan, options.rig,
                                           diag, report.rig);
        if (!targets) return targets.error();
        asset.value().targets = std::move(targets.value());
    }
    report.readSeconds = since(t);
    if (!asset) return asset.error();
    asset.value().clips = std::move(clips.value());
    asset.value().mesh.name = meshName(options.name, options.output);
    size_t inputBytes = 0;
    std::error_code ec;
    for (size_t i = 0; i < 1 + options.targets.size(); ++i) {
        const auto n = fs::file_size(i == 0 ? options.neutral : options.targets[i - 1].path, ec);
        if (!ec) inputBytes += size_t(n);
    }
    return finish(asset.value(), options.build, options.output, options.fsync, std::move(inputs), inputBytes,
                  timeline, std::move(report), diag, firstWarning);
}

Result<BuildReport> buildFile(const BuildFileOptions& options) {
    Diagnostics diag;
    return buildFile(options, diag);
}

Result<BuildReport> buildFromArrays(const BuildArraysOptions& options, Diagnostics& diag) {
    if (auto ok = checkMeshName(options.name); !ok) return ok.error();
    {
        BuildFileOptions ranges;  // the table's rows read a BuildFileOptions
        ranges.build = options.build;
        ranges.clips.animation = options.clips.animation;
        ranges.clips.capture = options.clips.capture;
        if (auto ok = checkOptionRanges(ranges); !ok) return ok.error();
    }
    const size_t firstWarning = diag.warnings.size();
    if (!options.output.empty())
        if (auto ok = checkOutputPath(options.output); !ok) return ok.error();
    std::vector<std::string> inputs{options.clips.timelineFile, options.build.materialsFile};
    for (const auto& c : captureInputs(options.clips, nullptr)) inputs.push_back(c);
    for (const auto& m : options.neutral.materials) inputs.push_back(m.texture);
    if (auto ok = checkOutputsNotInputs(plannedOutputs(options.output), inputs); !ok) return ok.error();
    std::vector<std::string> names;
    std::set<std::string> unique;
    for (const auto& t : options.targets) {
        bool latin1 = false;
        toUtf8(t.name, latin1);
        const std::string where = "<target " + t.name + ">";
        if (t.name.empty()) return Error{ErrorKind::Usage, where, 0, "target has an empty name", "name every target"};
        if (t.name.find('\0') != std::string::npos)
            return Error{ErrorKind::Usage, where, 0, "target name holds a NUL byte", "name every target without one"};
        if (latin1) return Error{ErrorKind::Usage, where, 0, "target name '" + t.name + "' is not UTF-8", ""};
        if (!unique.insert(t.name).second)
            return Error{ErrorKind::Usage, where, 0, "duplicate target name '" + t.name + "'",
                         "give each target a unique name"};
        names.push_back(t.name);
    }

    BuildReport report;
    Timeline timeline;
    ClipInputs clipInputs = options.clips;  // fits leave room for normalized outputs' rounding
    clipInputs.animation.normalizedWeights = options.build.weightOutputs == WeightOutputs::Normalized;
    auto clips = planClips(clipInputs, names, options.build.limits, timeline, diag, report.captures);
    if (!clips) return clips.error();
    const auto t0 = Clock::now();
    // The stages importRig runs, on the arrays (one thread: there is no text to parse).
    auto neutral = objFromArrays(options.neutral, options.build.limits);
    if (!neutral) return neutral.error();
    const BuildOptions& build = options.build;
    if (auto ok = checkBuildOptions(build); !ok) return ok.error();  // what importRig checks first
    auto mesh = buildMesh(neutral.value(), build, diag);
    if (!mesh) return mesh.error();
    const MorphBasis basis = makeMorphBasis(neutral.value(), mesh.value());
    Asset asset;
    size_t inputBytes = options.neutral.positions.size() * 4 + options.neutral.normals.size() * 4 +
                        options.neutral.texcoords.size() * 4 + options.neutral.indices.size() * 4;
    for (const auto& ta : options.targets) {
        auto data = targetFromArrays(ta, neutral.value(), options.neutral, build.limits);
        if (!data) return data.error();
        const TargetData& d = data.value();
        const TargetView view{d.path, d.positions, d.normals, d.cornerNormal};
        auto target = computeTarget(ta.name, neutral.value(), view, mesh.value(), basis, build, diag);
        if (!target) return target.error();
        asset.targets.push_back(std::move(target.value()));
        inputBytes += (ta.positions.size() + ta.deltas.size() + ta.normals.size() + ta.indices.size()) * 4;
    }
    report.readSeconds = since(t0);
    asset.mesh = std::move(mesh.value());
    asset.clips = std::move(clips.value());
    asset.mesh.name = meshName(options.name, options.output);
    return finish(asset, build, options.output, options.fsync, std::move(inputs), inputBytes, timeline,
                  std::move(report), diag, firstWarning);
}

Result<BuildReport> buildFromArrays(const BuildArraysOptions& options) {
    Diagnostics diag;
    return buildFromArrays(options, diag);
}

}  // namespace morphkit
