// The editing commands as requests (morphkit/commands.hpp): everything the CLI's extract, animate
// and targets did around the edit functions, once, for every front end.
#include "morphkit/commands.hpp"

#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace morphkit {
namespace {

// The name the edit functions encode an in-memory result under (a .glb: one file, no .bin).
const char* const kInMemory = "memory.glb";

Error argumentError(const char* option, std::string message, std::string advice = "") {
    Error e{ErrorKind::Usage, "", 0, std::move(message), std::move(advice)};
    e.option = option;
    return e;
}

// Writes `files` unless the request has no output (then the caller returns their bytes).
Result<Unit> writeOutputs(const std::string& output, const std::vector<EncodedFile>& files) {
    if (output.empty()) return Unit{};
    return writeFilesAtomically(files);
}

Result<std::pair<std::string, std::string>> splitPair(const char* option, const std::string& value) {
    const size_t eq = value.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == value.size())
        return argumentError(option, "'" + value + "': expected NAME=VALUE");
    return std::make_pair(value.substr(0, eq), value.substr(eq + 1));
}

std::vector<std::string> commaList(const std::string& text) {
    std::vector<std::string> out;
    size_t at = 0;
    while (at <= text.size()) {
        const size_t comma = std::min(text.find(',', at), text.size());
        out.push_back(text.substr(at, comma - at));
        at = comma + 1;
    }
    return out;
}

}  // namespace

Result<ExtractReport> runExtract(const ExtractRequest& request, Diagnostics& diag) {
    if (!(request.options.scale > 0.0f) || !std::isfinite(request.options.scale))
        return argumentError("scale", "must be a positive number");
    if (request.outputDir.find('\0') != std::string::npos)  // its folders are made before the files are written
        return argumentError("output", "the folder's path holds a NUL byte");
    auto report = extractGltf(request.input, request.outputDir, request.options, diag);
    if (!report) return report.error();
    ExtractReport& r = report.value();
    if (request.outputDir.empty()) return report;
    std::vector<std::string> outputs;
    for (const auto& f : r.files) outputs.push_back(f.path);
    std::vector<std::string> inputs = r.sourceFiles;
    inputs.push_back(request.input);
    if (auto ok = checkOutputsNotInputs(outputs, inputs); !ok) return ok.error();
    // The folders the files need, each made here remembered: a failure (a clips.json that is a
    // folder, a full disk) then takes them away again, and leaves the output folder as it was.
    std::error_code ec;
    std::vector<fs::path> made;
    auto unmake = [&]() {
        for (auto it = made.rbegin(); it != made.rend(); ++it) fs::remove(*it, ec);  // only if still empty
    };
    for (const auto& f : r.files) {
        std::vector<fs::path> missing;
        for (fs::path p = fs::path(f.path).parent_path(); !p.empty() && !fs::exists(fs::symlink_status(p, ec));
             p = p.parent_path())
            missing.push_back(p);
        for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
            if (!fs::create_directory(*it, ec) && ec) {
                const std::string why = ec.message();
                unmake();
                return Error{ErrorKind::Output, it->string(), 0, "could not create the folder: " + why, ""};
            }
            made.push_back(*it);
        }
    }
    if (auto ok = writeFilesAtomically(r.files); !ok) {
        unmake();
        return ok.error();
    }
    return report;
}

Result<AnimateResult> runAnimate(const AnimateRequest& request, Diagnostics& diag) {
    BuildRequest clips;  // the table's clip rows, checked and related as build checks them
    for (const auto& [key, value] : request.options) {
        const OptionSpec* spec = findBuildOption(key);
        if (spec && !(spec->commands & kAnimateCommand))
            return argumentError(key.c_str(), "is an option of build, not of animate");
        if (auto ok = setBuildOption(clips, key, value); !ok) return ok.error();
    }
    if (auto ok = finishBuildRequest(clips, diag); !ok) return ok.error();
    const ClipInputs& in = clips.build.clips;
    const Limits& limits = clips.build.build.limits;
    if (in.timelineFile.empty() && in.animation.frames == 0 && in.captures.empty() && in.speech.empty())
        return Error{ErrorKind::Usage, "", 0, "no clips to add",
                     "give {timeline} T.json, {frames} N, {captures} TAKE or {speech} FILE"};
    const std::string output = request.output.empty() ? kInMemory : request.output;
    std::vector<std::string> inputs{request.input, in.timelineFile};
    for (const auto& c : captureInputs(in, nullptr)) inputs.push_back(c);
    if (!request.output.empty())
        if (auto ok = checkOutputsNotInputs(plannedOutputs(output), inputs); !ok) return ok.error();
    Diagnostics readDiag;  // the file's warnings: reported once, by this read
    auto names = targetNamesOf(request.input, request.select, readDiag, limits);
    diag.warnings.insert(diag.warnings.end(), readDiag.warnings.begin(), readDiag.warnings.end());
    if (!names) return names.error();
    Timeline timeline;
    AnimateResult result;
    auto all = planClips(in, names.value(), limits, timeline, diag, result.captures);
    if (!all) return all.error();
    Diagnostics editDiag;  // the same file read again: its warnings were given above
    auto report = animateGltf(request.input, output, request.select, all.value(), request.merge, editDiag, limits);
    if (!report) return report.error();
    for (const auto& c : captureInputs({}, &timeline)) inputs.push_back(c);
    std::vector<std::string> outputs;
    for (const auto& f : report.value().files) outputs.push_back(f.path);
    if (!request.output.empty())
        if (auto ok = checkOutputsNotInputs(outputs, inputs); !ok) return ok.error();
    if (auto ok = writeOutputs(request.output, report.value().files); !ok) return ok.error();
    result.report = std::move(report.value());
    return result;
}

Result<TargetsReport> runTargets(const TargetsRequest& request, Diagnostics& diag) {
    if (!(request.scale > 0.0f) || !std::isfinite(request.scale)) return argumentError("scale", "must be a positive number");
    TargetEdits e;
    e.scale = request.scale;
    std::vector<std::string> inputs{request.input};
    for (const auto& [option, values, into] :
         {std::tuple{"add", &request.add, &e.add}, std::tuple{"replace", &request.replace, &e.replace},
          std::tuple{"rename", &request.rename, &e.rename}})
        for (const auto& v : *values) {
            auto pair = splitPair(option, v);
            if (!pair) return pair.error();
            into->push_back(pair.value());
            if (into != &e.rename) inputs.push_back(pair.value().second);
        }
    for (const auto& map : request.renameMaps) {
        auto loaded = loadRenameMap(map, request.limits);
        if (!loaded) return loaded.error();
        e.renameSource.resize(e.rename.size());  // the --rename pairs before: from no file
        e.rename.insert(e.rename.end(), loaded.value().begin(), loaded.value().end());
        e.renameSource.resize(e.rename.size(), map);
        inputs.push_back(map);
    }
    e.remove = request.remove;
    if (!request.reorder.empty()) e.reorder = commaList(request.reorder);
    RigSpecs specs;
    specs.combines = request.combine, specs.addVisemes = request.addVisemes;
    RigOperations combines;
    if (auto ok = addRigSpecs(specs, [](const std::string& key) { return "{" + key + "}"; }, combines); !ok)
        return ok.error();
    e.combine = std::move(combines.combines);
    if (e.add.empty() && e.replace.empty() && e.remove.empty() && e.rename.empty() && e.reorder.empty() &&
        e.combine.empty())
        return Error{ErrorKind::Usage, "", 0, "no edits given",
                     "give {add}, {replace}, {remove}, {rename}, {renameMap}, {reorder}, {combine} or {addVisemes}"};
    const std::string output = request.output.empty() ? kInMemory : request.output;
    if (!request.output.empty())
        if (auto ok = checkOutputsNotInputs(plannedOutputs(output), inputs); !ok) return ok.error();
    auto report = editTargets(request.input, output, request.select, e, diag, request.limits);
    if (!report) return report.error();
    if (auto ok = writeOutputs(request.output, report.value().files); !ok) return ok.error();
    return report;
}

}  // namespace morphkit
