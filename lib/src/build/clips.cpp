// The clips a build exports: from a timeline (file or struct) or --frames, plus capture takes
// fitted to keys (docs/timeline.md, docs/capture.md). Checked before any OBJ is read.
#include "build/build_stages.hpp"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <set>

namespace morphkit {
namespace {

Error usage(const std::string& what, const std::string& advice) { return Error{ErrorKind::Usage, "", 0, what, advice}; }

Result<CaptureSummary> fitTake(const std::string& path, const std::string& name, CaptureOptions options,
                               AnimationChannels written, bool normalized, const std::vector<std::string>& targetNames,
                               const Limits& limits, Diagnostics& diag, Clip& clip) {
    options.perTarget = written == AnimationChannels::Pointer;
    options.normalizedOutputs = normalized && !options.perTarget;  // pointer clips stay float (gltf_build.cpp)
    auto loaded = loadCaptureClip(path, name, targetNames, options, limits, diag);
    if (!loaded) return loaded.error();
    CaptureClip& c = loaded.value();
    std::set<size_t> channels, targets;
    for (const auto& d : c.mapping.drives) channels.insert(d.channel), targets.insert(d.target);
    CaptureSummary s{path, c.fitted.clip.name, c.format, channels.size(), targets.size(), c.fitted.report, "", "", 0};
    if (s.fit.worstTarget < targetNames.size()) s.worstTarget = targetNames[s.fit.worstTarget];
    clip = std::move(c.fitted.clip);
    return s;
}

Result<CaptureSummary> fitSpeech(const std::string& path, const std::string& name, const SpeechOptions& options,
                                 CaptureOptions fit, AnimationChannels written, bool normalized,
                                 const std::vector<std::string>& targetNames, const Limits& limits, Diagnostics& diag,
                                 const Clip* over, Clip& clip) {
    fit.perTarget = written == AnimationChannels::Pointer;  // keys per target, as a capture take's
    fit.normalizedOutputs = normalized && !fit.perTarget;
    auto loaded = loadSpeechClip(path, name, targetNames, options, fit, limits, diag, over);
    if (!loaded) return loaded.error();
    SpeechClip& c = loaded.value();
    CaptureSummary s{path, c.fitted.clip.name, CaptureFormat::Csv, c.values, c.driven.size(), c.fitted.report, "",
                     speechFormatName(c.format), c.cues};
    if (s.fit.worstTarget < targetNames.size()) s.worstTarget = targetNames[s.fit.worstTarget];
    clip = std::move(c.fitted.clip);
    return s;
}

// A speech clip's "over": the clip of that name among those made so far.
Result<const Clip*> overClip(const TimelineCapture& tc, const std::vector<Clip>& clips) {
    if (tc.over.empty()) return static_cast<const Clip*>(nullptr);
    for (const auto& c : clips)
        if (c.name == tc.over) return &c;
    return Error{ErrorKind::Input, tc.path, 0,
                 "clip '" + tc.name + "': \"over\" names clip '" + tc.over + "', which the timeline does not have "
                 "before it",
                 "name an authored clip, or a capture clip listed before this one"};
}

bool finite(const std::vector<double>& v) {
    for (double x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

// What parseTimeline checks of a file, for a Timeline built in memory ("<timeline>" in messages,
// the clip and key named in the message).
Result<Unit> checkTimelineStruct(const Timeline& timeline, size_t targetCount, const Limits& limits) {
    const std::string file = "<timeline>";
    auto bad = [&](const std::string& what, const std::string& advice) {
        return Error{ErrorKind::Input, file, 0, what, advice};
    };
    if (!(timeline.fps > 0) || !std::isfinite(timeline.fps)) return bad("fps must be a positive number", "");
    std::set<std::string> names;
    for (const auto& clip : timeline.clips) {
        const std::string c = "clip '" + clip.name + "'";
        if (clip.name.empty()) return bad("a clip has an empty name", "name every clip");
        if (!names.insert(clip.name).second) return bad("two clips are named '" + clip.name + "'", "rename one");
        if (!(clip.fps > 0) || !std::isfinite(clip.fps)) return bad(c + ": fps must be a positive number", "");
        if (clip.keys.empty()) return bad(c + " has no keys", "give it at least one key");
        for (size_t t : clip.targets)
            if (t >= targetCount)
                return bad(c + " owns target " + std::to_string(t) + ", beyond the rig's " +
                               std::to_string(targetCount) + " targets",
                           "list target indices below the target count in targets");
        if (clip.keys.size() > limits.maxKeys)
            return bad(c + " has " + std::to_string(clip.keys.size()) + " keys, more than the limit of " +
                           std::to_string(limits.maxKeys),
                       "split the clip, or raise limits.maxKeys (docs/limits.md)");
        for (size_t k = 0; k < clip.keys.size(); ++k) {
            const TimelineKey& key = clip.keys[k];
            const std::string at = c + " key " + std::to_string(k);
            if (!(key.time >= 0) || !(key.time <= FLT_MAX))
                return bad(at + ": time must be >= 0 seconds and within the float seconds glTF stores (3.4e38)", "");
            if (key.weights.size() != targetCount)
                return bad(at + " has " + std::to_string(key.weights.size()) + " weights, the rig " +
                               std::to_string(targetCount) + " targets",
                           "give one weight per target, in the targets' order");
            const bool cubic = clip.curve == Curve::Cubic;
            const size_t slopes = cubic ? targetCount : 0;
            if (key.inSlope.size() != slopes || key.outSlope.size() != slopes)
                return bad(at + (cubic ? ": a cubic clip needs one in and one out slope per target"
                                       : ": slopes apply to cubic clips only"),
                           cubic ? "fill inSlope and outSlope" : "leave inSlope and outSlope empty");
            if (!finite(key.weights) || !finite(key.inSlope) || !finite(key.outSlope))
                return bad(at + ": weights and slopes must be finite numbers", "");
            if (k > 0 && !(keyTime(key.time) > keyTime(clip.keys[k - 1].time)))
                return bad(at + " is not after the previous key",
                           "list keys in time order, each later than the one before");
        }
    }
    return Unit{};
}

}  // namespace

Result<std::vector<Clip>> withCaptureClips(std::vector<Clip> clips, const Timeline& timeline, const ClipInputs& in,
                                           const std::vector<std::string>& targetNames, const Limits& limits,
                                           Diagnostics& diag, std::vector<CaptureSummary>& summaries) {
    for (const auto& tc : timeline.captures) {  // file order: each one's position is final once the earlier are in
        Clip clip;
        auto over = overClip(tc, clips);
        if (!over) return over.error();
        auto s = tc.speech ? fitSpeech(tc.path, tc.name, tc.speechOptions, tc.options, in.animation.channels,
                                       in.animation.normalizedWeights,
                                       targetNames, limits, diag, over.value(), clip)
                           : fitTake(tc.path, tc.name, tc.options, in.animation.channels, in.animation.normalizedWeights,
                                     targetNames, limits, diag, clip);
        if (!s) return s.error();
        clips.insert(clips.begin() + long(std::min(tc.position, clips.size())), std::move(clip));
        summaries.push_back(s.value());
    }
    for (const auto& take : in.captures) {
        Clip clip;
        auto s = fitTake(take, in.clipName, in.capture, in.animation.channels, in.animation.normalizedWeights,
                         targetNames, limits, diag, clip);
        if (!s) return s.error();
        clips.push_back(std::move(clip));
        summaries.push_back(s.value());
    }
    if (!in.speech.empty()) {
        Clip clip;
        auto s = fitSpeech(in.speech, in.captures.empty() ? in.clipName : "", in.speechOptions, in.capture,
                           in.animation.channels, in.animation.normalizedWeights, targetNames, limits, diag, nullptr, clip);
        if (!s) return s.error();
        clips.push_back(std::move(clip));
        summaries.push_back(s.value());
    }
    std::set<std::string> names;
    for (const auto& c : clips)
        if (!names.insert(c.name).second)
            return usage("two clips are named '" + c.name + "'",
                         "each clip becomes a glTF animation and needs its own name: rename a take, or use "
                         "{clipName} with a single {captures}");
    if (in.animation.bakeFps > 0)
        for (const auto& s : summaries)
            if (s.fit.mode == FitMode::Hermite)
                diag.warnings.push_back({s.file, 0, "{bake} leaves capture clip '" + s.clip +
                                                        "' as fitted (CUBICSPLINE); fit it with {fit} linear for LINEAR keys"});
    return clips;
}

Result<std::vector<Clip>> planClips(const ClipInputs& in, const std::vector<std::string>& targetNames,
                                    const Limits& limits, Timeline& timeline, Diagnostics& diag,
                                    std::vector<CaptureSummary>& captures) {
    if (!in.timelineFile.empty() && in.timeline)
        return usage("clips from a timeline file and a Timeline struct at once", "give one of them");
    if (!in.clipName.empty() && in.captures.size() > 1)
        return usage("{clipName} names one clip; " + std::to_string(in.captures.size()) + " {captures} takes given",
                     "leave it out: each take's clip is named after its file stem");
    if (!in.captures.empty() || !in.speech.empty())
        if (auto ok = checkCaptureOptions(in.capture); !ok) return ok.error();
    if (!in.speech.empty())
        if (auto ok = checkSpeechOptions(in.speechOptions); !ok) return ok.error();
    const bool bake = in.animation.bakeFps > 0;
    if (in.timelineFile.empty() && !in.timeline && in.animation.frames == 0) {
        if (bake && in.captures.empty() && in.speech.empty())
            return usage("{bake} needs clips to bake", "add {timeline} FILE or {frames} N");
        return withCaptureClips({}, timeline, in, targetNames, limits, diag, captures);
    }
    if (!in.timelineFile.empty()) {
        auto loaded = loadTimeline(in.timelineFile, targetNames, limits);
        if (!loaded) return loaded.error();
        timeline = std::move(loaded.value());
    } else if (in.timeline) {
        if (auto ok = checkTimelineStruct(*in.timeline, targetNames.size(), limits); !ok) return ok.error();
        timeline = *in.timeline;
    } else {
        // --frames N at --fps F: each clip lasts N / F seconds, stored as float (--fps 1e-300 made 1e301).
        if (!(in.animation.fps > 0) || !(in.animation.frames / in.animation.fps <= FLT_MAX)) {
            char what[160];
            std::snprintf(what, sizeof what, "{frames} %d at {fps} %g lasts %g s, beyond the float seconds glTF stores "
                          "(3.4e38)", in.animation.frames, in.animation.fps, in.animation.frames / in.animation.fps);
            return usage(what, "give a positive {fps} such that {frames} / {fps} is at most 3.4e38 seconds");
        }
        timeline = seedTimeline(targetNames, in.animation);
    }
    auto clips = exportClips(timeline, in.animation, limits);
    if (!clips && clips.error().file.empty() && !in.timelineFile.empty()) {  // e.g. --bake beyond --max-frames
        Error e = clips.error();
        e.file = in.timelineFile;
        return e;
    }
    if (!clips) return clips;
    return withCaptureClips(std::move(clips.value()), timeline, in, targetNames, limits, diag, captures);
}

std::vector<std::string> captureInputs(const ClipInputs& in, const Timeline* timeline) {
    std::vector<std::string> inputs = in.captures;
    if (!in.capture.mapPath.empty()) inputs.push_back(in.capture.mapPath);
    if (!in.speech.empty()) inputs.push_back(in.speech);
    if (!in.speechOptions.mapPath.empty()) inputs.push_back(in.speechOptions.mapPath);
    if (timeline)
        for (const auto& tc : timeline->captures) {
            inputs.push_back(tc.path);
            if (!tc.options.mapPath.empty()) inputs.push_back(tc.options.mapPath);
            if (!tc.speechOptions.mapPath.empty()) inputs.push_back(tc.speechOptions.mapPath);
        }
    return inputs;
}

}  // namespace morphkit
