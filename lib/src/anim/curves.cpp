// Curves: the seed's runs, tangents, the timeline's own evaluation, and export to glTF-ready Clips.
// Cubic curves are cubic Hermite segments (glTF Appendix C) with tangents in weight per second:
//   v(s) = h00 v_k + td h10 b_k + h01 v_k+1 + td h11 a_k+1,  td = t_k+1 - t_k,  s = (t - t_k) / td.
// Hermite (seed eq. 3-5) is the case a = b = 0: v = f1 v_k + f2 v_k+1.
#include "morphkit/morphkit.hpp"
#include "io/name_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace morphkit {
namespace {

constexpr std::array<std::pair<Curve, const char*>, 5> kCurveNames{{
    {Curve::Step, "step"},
    {Curve::Linear, "linear"},
    {Curve::Hermite, "hermite"},
    {Curve::CatmullRom, "catmull-rom"},
    {Curve::Cubic, "cubic"},
}};

bool isCubic(Curve c) { return c == Curve::Hermite || c == Curve::CatmullRom || c == Curve::Cubic; }

// Index k of the segment [t_k, t_k+1) holding `seconds` (0 before the first key, the last
// segment's start at or after the last key).
size_t segmentAt(const TimelineClip& clip, double seconds) {
    const auto& keys = clip.keys;
    const auto after = std::upper_bound(keys.begin(), keys.end(), seconds,
                                        [](double t, const TimelineKey& key) { return t < key.time; });
    const size_t k = after == keys.begin() ? 0 : size_t(after - keys.begin()) - 1;
    return std::min(k, keys.size() >= 2 ? keys.size() - 2 : 0);
}

double hermite(double v0, double b0, double v1, double a1, double td, double s) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * v0 + td * (s3 - 2 * s2 + s) * b0 + (-2 * s3 + 3 * s2) * v1 + td * (s3 - s2) * a1;
}

}  // namespace

// One channel per owned target (docs/pointer.md): baked per channel, or exported and split.
Result<Clip> pointerClip(const TimelineClip& clip, const AnimationOptions& options) {
    const std::vector<size_t> owned = ownedTargets(clip);
    const size_t n = clip.keys.empty() ? 0 : clip.keys[0].weights.size();
    if (owned.empty() || owned.back() >= n)
        return Error{ErrorKind::Usage, "", 0,
                     "clip '" + clip.name + "' " + (owned.empty() ? "animates no target" : "owns a target it has no weight for") +
                         ": with {animationChannels} pointer a clip has one channel per target it owns",
                     "give it \"targets\" (docs/pointer.md), or a non-zero weight"};
    if (options.bakeFps > 0 && clip.curve != Curve::Step)
        return bakeClipChannels(clip, options.bakeFps, options.bakeTolerance, owned);
    const Clip shared = exportClip(clip);
    return splitClipChannels(options.stepHolds ? stepAsLinearHolds(shared) : shared, owned);
}

std::optional<Curve> curveFromName(const std::string& name) { return valueOfName(kCurveNames, name); }

const char* curveName(Curve curve) { return nameOfValue(kCurveNames, curve, "linear"); }

float keyTime(double seconds) {
    float f = float(seconds);
    if (double(f) > seconds) f = std::nextafter(f, 0.0f);
    return f;
}

Timeline seedTimeline(const std::vector<std::string>& targetNames, const AnimationOptions& options) {
    Timeline timeline;
    timeline.fps = options.fps;
    const size_t n = targetNames.size();
    for (size_t i = 0; i < n; ++i) {
        TimelineClip clip{targetNames[i], options.interpolation, options.fps, {}, {i}};  // owns its target
        std::vector<double> target(n, 0.0);
        target[i] = 1.0;
        // Seed eq. 1: t = (frame - first) / (last - first), first = 0 and last = N.
        clip.keys.push_back({0.0, 0.0, std::vector<double>(n, 0.0), {}, {}});
        clip.keys.push_back({options.frames / options.fps, double(options.frames), target, {}, {}});
        if (options.interpolation == Curve::Cubic)
            for (auto& key : clip.keys) key.inSlope = key.outSlope = std::vector<double>(n, 0.0);
        timeline.clips.push_back(std::move(clip));
    }
    return timeline;
}

void clipTangents(const TimelineClip& clip, std::vector<std::vector<double>>& in,
                  std::vector<std::vector<double>>& out) {
    const size_t keys = clip.keys.size();
    const size_t n = keys ? clip.keys[0].weights.size() : 0;
    in.assign(keys, std::vector<double>(n, 0.0));
    out = in;
    if (clip.curve == Curve::Cubic) {
        for (size_t k = 0; k < keys; ++k) in[k] = clip.keys[k].inSlope, out[k] = clip.keys[k].outSlope;
    } else if (clip.curve == Curve::CatmullRom) {
        // Inner keys only: m_k = (v_k+1 - v_k-1) / (t_k+1 - t_k-1), weight per second; the ends stay 0.
        for (size_t k = 1; k + 1 < keys; ++k)
            for (size_t i = 0; i < n; ++i)
                in[k][i] = out[k][i] = (clip.keys[k + 1].weights[i] - clip.keys[k - 1].weights[i]) /
                                       (clip.keys[k + 1].time - clip.keys[k - 1].time);
    }
}

std::vector<std::vector<double>> sampleClip(const TimelineClip& clip, const std::vector<double>& times) {
    const auto& keys = clip.keys;
    std::vector<std::vector<double>> in, out;
    if (isCubic(clip.curve)) clipTangents(clip, in, out);  // once for every instant
    std::vector<std::vector<double>> rows;
    rows.reserve(times.size());
    for (double t : times) {
        if (keys.empty()) {
            rows.emplace_back();
            continue;
        }
        const size_t k = segmentAt(clip, t);
        if (t <= keys.front().time || t >= keys.back().time || clip.curve == Curve::Step) {
            rows.push_back(t >= keys.back().time ? keys.back().weights : keys[k].weights);  // clamped / held
            continue;
        }
        const TimelineKey& a = keys[k];
        const TimelineKey& b = keys[k + 1];
        const double td = b.time - a.time;
        const double s = (t - a.time) / td;
        std::vector<double> w(a.weights.size());
        for (size_t i = 0; i < w.size(); ++i)
            w[i] = clip.curve == Curve::Linear ? a.weights[i] + s * (b.weights[i] - a.weights[i])
                                               : hermite(a.weights[i], out[k][i], b.weights[i], in[k + 1][i], td, s);
        rows.push_back(std::move(w));
    }
    return rows;
}

std::vector<double> evaluateClip(const TimelineClip& clip, double seconds) { return sampleClip(clip, {seconds})[0]; }

Clip exportClip(const TimelineClip& clip) {
    Clip c;
    c.name = clip.name;
    c.curve = curveName(clip.curve);
    c.fps = clip.fps;
    c.interpolation = clip.curve == Curve::Step     ? Interpolation::Step
                      : clip.curve == Curve::Linear ? Interpolation::Linear
                                                    : Interpolation::CubicSpline;
    for (const auto& key : clip.keys) {
        c.times.push_back(keyTime(key.time));
        c.values.insert(c.values.end(), key.weights.begin(), key.weights.end());
    }
    if (!isCubic(clip.curve)) return c;
    std::vector<std::vector<double>> in, out;
    clipTangents(clip, in, out);
    // The first in-tangent and the last out-tangent never take part in evaluation; the spec
    // recommends zero there, so a user's value is not carried into the file.
    std::fill(in.front().begin(), in.front().end(), 0.0);
    std::fill(out.back().begin(), out.back().end(), 0.0);
    for (size_t k = 0; k < clip.keys.size(); ++k) {
        c.inTangents.insert(c.inTangents.end(), in[k].begin(), in[k].end());
        c.outTangents.insert(c.outTangents.end(), out[k].begin(), out[k].end());
    }
    return c;
}

Result<Unit> checkAnimationOptions(const AnimationOptions& options) {
    auto usage = [](const std::string& what, const std::string& advice) {
        return Error{ErrorKind::Usage, "", 0, what, advice};
    };
    if (options.frames < 0) return usage("{frames} must be 1 or more", "for a one-second run at 24 fps use {frames} 24");
    if (!(options.fps > 0) || !std::isfinite(options.fps)) return usage("{fps} must be a positive number", "");
    if (!(options.bakeFps >= 0) || !std::isfinite(options.bakeFps))
        return usage("{bake} must be a positive frame rate", "for example {bake} 30");
    if (!(options.bakeTolerance >= 0) || !std::isfinite(options.bakeTolerance))
        return usage("the bake tolerance must be zero or positive", "");
    return Unit{};
}

Result<std::vector<Clip>> exportClips(const Timeline& timeline, const AnimationOptions& options,
                                      const Limits& limits) {
    if (auto ok = checkAnimationOptions(options); !ok) return ok.error();
    if (options.bakeFps > 0)
        for (const auto& clip : timeline.clips)
            if (auto ok = checkBakeFrames(clip, options.bakeFps, limits); !ok) return ok.error();
    std::vector<Clip> clips;
    for (const auto& clip : timeline.clips) {
        if (options.channels == AnimationChannels::Pointer) {
            auto c = pointerClip(clip, options);
            if (!c) return c.error();
            clips.push_back(std::move(c.value()));
            continue;
        }
        Clip c = options.bakeFps > 0 ? bakeClip(clip, options.bakeFps, options.bakeTolerance) : exportClip(clip);
        clips.push_back(options.stepHolds ? stepAsLinearHolds(c) : std::move(c));
    }
    return clips;
}

}  // namespace morphkit
