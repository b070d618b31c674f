// Speech cues -> weight curves -> one fitted clip (docs/speech.md). Coarticulation: each cue's
// weight rises over a crossfade centred on its start and falls over one centred on its end
// (smoothstep ramps); at a boundary between two cues the outgoing and the incoming share one ramp,
// so they blend and sum to 1 there. Attack is the width into a sounding viseme, release the width
// into silence or rest. A closure's (PP, FF, Rhubarb A) ramps are cut to its length so it reaches
// its full pose at its midpoint. The rows are then fitted by the capture fitter (capture_fit.cpp).
#include "morphkit/speech.hpp"
#include "morphkit/morphkit.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

namespace morphkit {
namespace {

// 3x^2 - 2x^3 on [0, 1]: slope 0 at both ends (no pop), at most 1.5 / width in the middle.
double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

// Rising edge centred on `at`, `width` seconds wide (0: a step).
double rise(double t, double at, double width) {
    if (width <= 0) return t >= at ? 1.0 : 0.0;
    return smoothstep((t - at) / width + 0.5);
}

bool contiguous(const SpeechCue& a, const SpeechCue& b) { return std::abs(b.start - a.end) <= 1e-9; }

// Distinct as the float seconds glTF stores, and at least 0.1 ms apart (a row that close to
// another adds nothing to the fit).
std::vector<double> distinctRows(std::vector<double> t) {
    std::sort(t.begin(), t.end());
    std::vector<double> out;
    for (double x : t)
        if (out.empty() || (x - out.back() >= 1e-4 && keyTime(x) > keyTime(out.back()))) out.push_back(x);
    return out;
}

std::vector<double> rowTimes(const SpeechTrack& track, const std::vector<CueRamps>& ramps, double atLeast) {
    const double end = std::max(track.cues.back().end + ramps.back().out / 2, atLeast);
    std::vector<double> t;
    for (size_t k = 0; double(k) / kSpeechRowsPerSecond < end; ++k) t.push_back(double(k) / kSpeechRowsPerSecond);
    t.push_back(end);
    // Every ramp's ends and every cue's midpoint are rows: the curve is exact there after the fit.
    for (size_t i = 0; i < track.cues.size(); ++i) {
        const SpeechCue& c = track.cues[i];
        for (double x : {c.start - ramps[i].in / 2, c.start + ramps[i].in / 2, (c.start + c.end) / 2,
                         c.end - ramps[i].out / 2, c.end + ramps[i].out / 2})
            if (x >= 0 && x <= end) t.push_back(x);
    }
    return t;
}

// `over`'s weight of target i at t, as a glTF player evaluates the clip.
double overWeight(const Clip& over, size_t n, size_t i, double t) {
    const size_t keys = over.times.size();
    std::vector<float> output;
    if (over.interpolation != Interpolation::CubicSpline) {
        output = over.values;
    } else {
        for (size_t k = 0; k < keys; ++k) {
            output.insert(output.end(), over.inTangents.begin() + long(k * n), over.inTangents.begin() + long((k + 1) * n));
            output.insert(output.end(), over.values.begin() + long(k * n), over.values.begin() + long((k + 1) * n));
            output.insert(output.end(), over.outTangents.begin() + long(k * n), over.outTangents.begin() + long((k + 1) * n));
        }
    }
    const SamplerMode mode = over.interpolation == Interpolation::Step     ? SamplerMode::Step
                             : over.interpolation == Interpolation::Linear ? SamplerMode::Linear
                                                                           : SamplerMode::CubicSpline;
    return evaluateSampler(over.times, output, mode, n, i, t);
}

// The targets the speech does not drive take `over`'s weights at every row.
void playOver(SpeechCurves& rows, const std::vector<size_t>& driven, const Clip& over) {
    const size_t n = rows.curves.size();
    std::vector<bool> speaks(n, false);
    for (size_t k : driven) speaks[k] = true;
    for (size_t i = 0; i < n; ++i)
        if (!speaks[i])
            for (size_t j = 0; j < rows.times.size(); ++j) rows.curves[i][j] = overWeight(over, n, i, rows.times[j]);
}

}  // namespace

std::vector<CueRamps> cueRamps(const SpeechTrack& track, const SpeechOptions& options) {
    const auto& cues = track.cues;
    std::vector<CueRamps> r(cues.size());
    auto into = [&](size_t i) { return isSilence(track.set, cues[i].value) ? options.release : options.attack; };
    for (size_t i = 0; i < cues.size(); ++i) {
        r[i].in = into(i);
        r[i].out = i + 1 < cues.size() && contiguous(cues[i], cues[i + 1]) ? into(i + 1) : options.release;
        if (isClosure(track.set, cues[i].value)) {
            const double length = cues[i].end - cues[i].start;
            r[i].in = std::min(r[i].in, length), r[i].out = std::min(r[i].out, length);
        }
    }
    // Both sides of a boundary use one width, so the crossfade sums to 1.
    for (size_t i = 0; i + 1 < cues.size(); ++i)
        if (contiguous(cues[i], cues[i + 1])) r[i].out = r[i + 1].in = std::min(r[i].out, r[i + 1].in);
    return r;
}

namespace {

SpeechCurves curvesAt(const SpeechTrack& track, const SpeechMapping& mapping, size_t targetCount,
                      const SpeechOptions& options, const Clip* over) {
    const std::vector<CueRamps> ramps = cueRamps(track, options);
    SpeechCurves out;
    std::vector<double> rows = rowTimes(track, ramps, over && !over->times.empty() ? double(over->times.back()) : 0.0);
    if (over)
        for (float k : over->times) rows.push_back(k);
    out.times = distinctRows(std::move(rows));
    out.curves.assign(targetCount, std::vector<double>(out.times.size(), 0.0));
    const double widest = std::max(options.attack, options.release);
    std::vector<const SpeechPose*> poses;
    for (const auto& c : track.cues) poses.push_back(&mapping.poses.at(c.value));
    std::vector<double> sum(targetCount, 0.0);
    size_t lo = 0;
    for (size_t j = 0; j < out.times.size(); ++j) {
        const double t = out.times[j];
        while (lo < track.cues.size() && track.cues[lo].end + widest / 2 < t) ++lo;
        double total = 0;
        for (size_t i = lo; i < track.cues.size() && track.cues[i].start - widest / 2 <= t; ++i) {
            const SpeechCue& c = track.cues[i];
            const double a = std::min(rise(t, c.start, ramps[i].in), 1 - rise(t, c.end, ramps[i].out));
            if (a <= 0) continue;
            total += a;
            for (const auto& [target, w] : *poses[i]) sum[target] += a * w;
        }
        // Where a short cue's two ramps overlap the shares sum past 1: normalise so the pose stays
        // a blend of its neighbours'. Below 1 (fading in from rest or out to it) they stay as they are.
        const double scale = total > 1 ? 1 / total : 1.0;
        for (size_t k : mapping.driven) {
            out.curves[k][j] = std::clamp(sum[k] * scale, 0.0, 1.0);
            sum[k] = 0;
        }
    }
    if (over) playOver(out, mapping.driven, *over);
    return out;
}

}  // namespace

SpeechCurves speechCurves(const SpeechTrack& track, const SpeechMapping& mapping, size_t targetCount,
                          const SpeechOptions& options) {
    return curvesAt(track, mapping, targetCount, options, nullptr);
}

Result<Unit> checkSpeechOptions(const SpeechOptions& options) {
    auto usage = [](const std::string& key, const std::string& what) {
        Error e{ErrorKind::Usage, "", 0, what, "for speech 0.05 to 0.1 s is usual (docs/speech.md)"};
        e.option = key;
        return e;
    };
    if (!(options.attack >= 0) || !(options.attack <= 10)) return usage("speechAttack", "must be 0 to 10 seconds");
    if (!(options.release >= 0) || !(options.release <= 10)) return usage("speechRelease", "must be 0 to 10 seconds");
    return Unit{};
}

namespace {

// Azure blend-shape frames: a take of 52 ARKit channels, mapped by the capture rules and fitted.
Result<SpeechClip> framesClip(const SpeechTrack& track, const std::string& name,
                              const std::vector<std::string>& targetNames, const CaptureOptions& fit,
                              Diagnostics& diag, const Clip* over) {
    const CaptureTake& take = *track.frames;
    auto mapping = mapCapture(take, targetNames, nullptr, fit.strict, diag);
    if (!mapping) return mapping.error();
    if (mapping.value().drives.empty())
        return Error{ErrorKind::Input, track.file, 0, "the blend-shape frames drive no target of the rig (no ARKit-named targets)",
                     "name the rig's targets as ARKit does (jawOpen, mouthSmile_L, ...); docs/speech.md"};
    std::set<size_t> driven, channels;
    for (const auto& d : mapping.value().drives) driven.insert(d.target), channels.insert(d.channel);
    SpeechCurves rows{take.times, targetCurves(take, mapping.value(), targetNames.size())};
    const std::vector<size_t> drivenList(driven.begin(), driven.end());
    if (over) playOver(rows, drivenList, *over);  // at the frames' times only
    auto fitted = fitClipStored(name, rows.times, rows.curves, fit.fit, fit.tolerance, take.fps,
                                fit.normalizedOutputs && !fit.perTarget);
    if (!fitted) return fitted.error();
    return SpeechClip{std::move(fitted.value()), track.file, track.format, take.times.size(), channels.size(),
                      drivenList};
}

}  // namespace

Result<SpeechClip> loadSpeechClip(const std::string& path, const std::string& clipName,
                                  const std::vector<std::string>& targetNames, const SpeechOptions& options,
                                  const CaptureOptions& fit, const Limits& limits, Diagnostics& diag,
                                  const Clip* over) {
    if (auto ok = checkSpeechOptions(options); !ok) return ok.error();
    if (auto ok = checkCaptureOptions(fit); !ok) return ok.error();
    std::optional<SpeechMap> map;
    if (!options.mapPath.empty()) {
        auto loaded = loadSpeechMap(options.mapPath, limits);
        if (!loaded) return loaded.error();
        map = std::move(loaded.value());
    }
    auto track = loadSpeech(path, options.format, limits, diag);
    if (!track) return track.error();
    const std::string name = clipName.empty() ? std::filesystem::path(path).stem().string() : clipName;
    Result<SpeechClip> clip = Error{};
    if (track.value().frames) {
        if (map) diag.warnings.push_back({map->file, 0, "{speechMap} ignored: the blend-shape frames of " + path +
                                                            " drive the ARKit targets by name"});
        clip = framesClip(track.value(), name, targetNames, fit, diag, over);
    } else {
        auto mapping = mapSpeech(track.value(), targetNames, map ? &*map : nullptr, fit.strict, diag);
        if (!mapping) return mapping.error();
        const SpeechCurves rows = curvesAt(track.value(), mapping.value(), targetNames.size(), options, over);
        auto fitted = fitClipStored(name, rows.times, rows.curves, fit.fit, fit.tolerance, kSpeechRowsPerSecond,
                                    fit.normalizedOutputs && !fit.perTarget);
        if (!fitted) clip = fitted.error();
        else
            clip = SpeechClip{std::move(fitted.value()), path, track.value().format, track.value().cues.size(),
                              mapping.value().poses.size(), mapping.value().driven};
    }
    if (!clip && clip.error().file.empty()) {
        Error e = clip.error();
        e.file = path;
        return e;
    }
    return clip;
}

}  // namespace morphkit
