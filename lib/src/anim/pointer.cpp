// Per-target clips (KHR_animation_pointer, docs/pointer.md): a shared-key clip split into one
// channel per owned target, each with only the keys it needs; baking and capture fitting per channel.
#include "morphkit/morphkit.hpp"

#include <algorithm>
#include <cmath>

namespace morphkit {
namespace {

// Weight: a key this close to the straight line through its kept neighbours adds nothing a float
// weight can show (a float's step at 1 is 6e-8).
constexpr double kOnLine = 1e-7;

struct Track {
    std::vector<float> times, values, in, out;  // in/out: CubicSpline only
};

Track columnOf(const Clip& c, size_t n, size_t i) {
    Track t;
    t.times = c.times;
    const bool cubic = c.interpolation == Interpolation::CubicSpline;
    for (size_t k = 0; k < c.times.size(); ++k) {
        t.values.push_back(c.values[k * n + i]);
        if (!cubic) continue;
        t.in.push_back(c.inTangents[k * n + i]);
        t.out.push_back(c.outTangents[k * n + i]);
    }
    return t;
}

// Whether every key strictly between a and b lies on the line from a to b.
bool onLine(const Track& t, size_t a, size_t b) {
    const double ta = t.times[a], tb = t.times[b], va = t.values[a], vb = t.values[b];
    for (size_t j = a + 1; j < b; ++j) {
        const double s = (double(t.times[j]) - ta) / (tb - ta);
        if (!(std::abs(va + s * (vb - va) - double(t.values[j])) <= kOnLine)) return false;
    }
    return true;
}

// Whether key j (inner) is inside a flat cubic run: the same value as its kept predecessor `a` and
// its successor, with every tangent that shapes the two segments zero.
bool flatCubic(const Track& t, size_t a, size_t j) {
    return t.values[a] == t.values[j] && t.values[j] == t.values[j + 1] && t.out[a] == 0 && t.in[j] == 0 &&
           t.out[j] == 0 && t.in[j + 1] == 0;
}

// The keys the track keeps, first and last always.
std::vector<size_t> keptKeys(const Track& t, Interpolation mode) {
    const size_t keys = t.times.size();
    std::vector<size_t> kept{0};
    for (size_t j = 1; j + 1 < keys; ++j) {
        const size_t a = kept.back();
        bool drop = false;
        if (mode == Interpolation::Step) drop = t.values[j] == t.values[a];
        else if (mode == Interpolation::Linear) drop = onLine(t, a, j + 1);
        else drop = flatCubic(t, a, j);
        if (!drop) kept.push_back(j);
    }
    if (keys > 1) kept.push_back(keys - 1);
    return kept;
}

ClipChannel channelOf(const Track& t, size_t target, const std::vector<size_t>& kept) {
    ClipChannel ch;
    ch.target = target;
    for (size_t k : kept) {
        ch.times.push_back(t.times[k]);
        ch.values.push_back(t.values[k]);
        if (t.in.empty()) continue;
        ch.inTangents.push_back(t.in[k]);
        ch.outTangents.push_back(t.out[k]);
    }
    return ch;
}

Clip headerOf(const Clip& c) {
    Clip out;
    out.name = c.name;
    out.interpolation = c.interpolation;
    out.curve = c.curve;
    out.fps = c.fps;
    return out;
}

}  // namespace

std::string weightPointer(size_t node, size_t target) {
    return "/nodes/" + std::to_string(node) + "/weights/" + std::to_string(target);
}

std::vector<size_t> ownedTargets(const TimelineClip& clip) {
    if (!clip.targets.empty()) {
        std::vector<size_t> t = clip.targets;
        std::sort(t.begin(), t.end());
        t.erase(std::unique(t.begin(), t.end()), t.end());
        return t;
    }
    std::vector<size_t> owned;
    const size_t n = clip.keys.empty() ? 0 : clip.keys[0].weights.size();
    for (size_t i = 0; i < n; ++i)
        for (const auto& key : clip.keys)
            if (key.weights[i] != 0) {
                owned.push_back(i);
                break;
            }
    return owned;
}

Clip splitClipChannels(const Clip& shared, const std::vector<size_t>& owned) {
    Clip out = headerOf(shared);
    const size_t keys = shared.times.size();
    if (keys == 0) return out;
    const size_t n = shared.values.size() / keys;
    for (size_t i : owned) {
        if (i >= n) continue;  // not a target of this clip: the caller checked the indices
        const Track t = columnOf(shared, n, i);
        out.channels.push_back(channelOf(t, i, keptKeys(t, shared.interpolation)));
    }
    return out;
}

Clip bakeClipChannels(const TimelineClip& clip, double fps, double tolerance, const std::vector<size_t>& owned) {
    Clip shared = bakeClip(clip, fps, 0.0);  // every sample kept: the choice is made per channel below
    if (shared.interpolation != Interpolation::Linear || shared.times.size() < 3)
        return splitClipChannels(shared, owned);
    Clip out = headerOf(shared);
    const size_t keys = shared.times.size(), n = shared.values.size() / keys;
    // The sampled instants as bakeClip took them (its key times are those instants as float).
    const std::vector<double> times(shared.times.begin(), shared.times.end());
    for (size_t i : owned) {
        if (i >= n) continue;
        const Track t = columnOf(shared, n, i);
        // Greedy as bakeClip: keep a sample only when skipping it breaks the tolerance.
        std::vector<size_t> kept{0};
        for (size_t j = 1; j + 1 < keys; ++j) {
            const size_t a = kept.back();
            bool covers = true;
            for (size_t m = a + 1; m <= j && covers; ++m) {
                const double s = (times[m] - times[a]) / (times[j + 1] - times[a]);
                covers = std::abs(t.values[a] + s * (double(t.values[j + 1]) - t.values[a]) - t.values[m]) <= tolerance;
            }
            if (!covers) kept.push_back(j);
        }
        kept.push_back(keys - 1);
        out.channels.push_back(channelOf(t, i, kept));
    }
    return out;
}

Result<FittedClip> fitClipChannels(const std::string& name, const std::vector<double>& times,
                                   const std::vector<std::vector<double>>& curves, const std::vector<size_t>& targets,
                                   FitMode mode, double tolerance, double fps) {
    FittedClip out;
    FitReport& r = out.report;
    r.mode = mode, r.tolerance = tolerance, r.rows = times.size();
    for (size_t i : targets) {
        if (i >= curves.size()) continue;
        auto fitted = fitClip(name, times, {curves[i]}, mode, tolerance, fps);
        if (!fitted) {
            Error e = fitted.error();
            // fitClip names the one curve it was given as target 0.
            const std::string from = "target 0's", to = "target " + std::to_string(i) + "'s";
            if (const size_t at = e.message.find(from); at != std::string::npos) e.message.replace(at, from.size(), to);
            return e;
        }
        const Clip& c = fitted.value().clip;
        if (out.clip.name.empty()) out.clip = headerOf(c);
        out.clip.channels.push_back({i, c.times, c.values, c.inTangents, c.outTangents});
        const FitReport& f = fitted.value().report;
        r.keys += f.keys;
        r.seconds += f.seconds;
        if (f.maxError > r.maxError || std::isnan(f.maxError) || out.clip.channels.size() == 1)
            r.maxError = f.maxError, r.worstTarget = i, r.worstTime = f.worstTime;
    }
    if (out.clip.name.empty()) {  // no target driven: still a named, empty clip (the caller refuses it)
        out.clip.name = name;
        out.clip.fps = fps > 0 ? fps : 24.0;
    }
    return out;
}

}  // namespace morphkit
