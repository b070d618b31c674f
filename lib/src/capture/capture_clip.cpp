// A capture take to one clip: read (and trim), map onto the rig's targets, fit (docs/capture.md).
#include "morphkit/morphkit.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace morphkit {

Result<Unit> checkCaptureOptions(const CaptureOptions& options) {
    auto usage = [](const std::string& what, const std::string& advice) {
        return Error{ErrorKind::Usage, "", 0, what, advice};
    };
    if (!(options.tolerance >= 0) || !std::isfinite(options.tolerance))
        return usage("{fitTolerance} must be zero or a positive weight", "for example {fitTolerance} 0.001");
    if (!(options.timecodeFps > 0) || !std::isfinite(options.timecodeFps))
        return usage("{timecodeFps} must be a positive frame rate", "Live Link Face records 60 by default");
    if (options.fps < 0 || !std::isfinite(options.fps)) return usage("{fps} must be a positive number", "");
    if (options.trim && !(options.trimStart >= 0 && options.trimEnd > options.trimStart && std::isfinite(options.trimEnd)))
        return usage("{trim} START:END needs 0 <= START < END (seconds from the take's first row)", "for example {trim} 1.5:12");
    return Unit{};
}

Result<CaptureClip> loadCaptureClip(const std::string& path, const std::string& clipName,
                                    const std::vector<std::string>& targetNames, const CaptureOptions& options,
                                    const Limits& limits, Diagnostics& diag) {
    if (auto ok = checkCaptureOptions(options); !ok) return ok.error();
    std::optional<CaptureMap> map;
    if (!options.mapPath.empty()) {
        auto loaded = loadCaptureMap(options.mapPath, limits);
        if (!loaded) return loaded.error();
        map = std::move(loaded.value());
    }
    auto take = loadCapture(path, options, limits, diag);
    if (!take) return take.error();
    auto mapping = mapCapture(take.value(), targetNames, map ? &*map : nullptr, options.strict, diag);
    if (!mapping) return mapping.error();
    const auto curves = targetCurves(take.value(), mapping.value(), targetNames.size());
    const std::string name = clipName.empty() ? std::filesystem::path(path).stem().string() : clipName;
    // Per target (docs/pointer.md): the clip owns what the take drives, each target fitted alone.
    std::vector<size_t> driven;
    for (const auto& d : mapping.value().drives) driven.push_back(d.target);
    std::sort(driven.begin(), driven.end());
    driven.erase(std::unique(driven.begin(), driven.end()), driven.end());
    auto fitted = options.perTarget
                      ? fitClipChannels(name, take.value().times, curves, driven, options.fit, options.tolerance,
                                        take.value().fps)
                      : fitClipStored(name, take.value().times, curves, options.fit, options.tolerance, take.value().fps,
                                      options.normalizedOutputs);
    if (!fitted) {
        Error e = fitted.error();
        if (e.file.empty()) e.file = path;
        return e;
    }
    return CaptureClip{std::move(fitted.value()), std::move(mapping.value()), path, take.value().format};
}

}  // namespace morphkit
