// Baking: any curve -> LINEAR keys, for engines whose CUBICSPLINE support is weak (glTFast, old Godot).
// Samples at every multiple of 1/fps inside the clip plus its authored keys (peaks and corners sit
// there), then drops each sample that the linear interpolation of its kept neighbours reproduces
// within the tolerance (weight units) at every sampled instant it would cover.
#include "morphkit/morphkit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace morphkit {
namespace {

// Authored key times and the grid k / fps strictly between the first and last key, in order,
// without instants that would share a float key time.
std::vector<double> sampleTimes(const TimelineClip& clip, double fps) {
    std::vector<double> times;
    for (const auto& key : clip.keys) times.push_back(key.time);
    const double first = clip.keys.front().time, last = clip.keys.back().time;
    for (long k = long(std::floor(first * fps)) + 1; double(k) / fps < last; ++k)
        if (double(k) / fps > first) times.push_back(double(k) / fps);
    std::sort(times.begin(), times.end());
    std::vector<double> unique;
    for (double t : times)
        if (unique.empty() || keyTime(t) > keyTime(unique.back())) unique.push_back(t);
    return unique;
}

// Whether lerp(rows[a], rows[b]) matches every row strictly between a and b within `tolerance`.
bool linearCovers(const std::vector<double>& times, const std::vector<std::vector<double>>& rows, size_t a, size_t b,
                  double tolerance) {
    for (size_t j = a + 1; j < b; ++j) {
        const double s = (times[j] - times[a]) / (times[b] - times[a]);
        for (size_t i = 0; i < rows[j].size(); ++i)
            if (std::abs(rows[a][i] + s * (rows[b][i] - rows[a][i]) - rows[j][i]) > tolerance) return false;
    }
    return true;
}

// Greedy, left to right: keep a sample only when skipping it would break the tolerance.
std::vector<size_t> keptSamples(const std::vector<double>& times, const std::vector<std::vector<double>>& rows,
                                double tolerance) {
    std::vector<size_t> kept{0};
    for (size_t j = 1; j + 1 < times.size(); ++j)
        if (!linearCovers(times, rows, kept.back(), j + 1, tolerance)) kept.push_back(j);
    if (times.size() > 1) kept.push_back(times.size() - 1);
    return kept;
}

}  // namespace

double bakeSampleCount(const TimelineClip& clip, double fps) {
    if (clip.keys.size() < 2) return double(clip.keys.size());
    // Grid instants between the first and last key, plus the authored keys (an upper bound).
    const double grid = std::ceil(clip.keys.back().time * fps) - std::floor(clip.keys.front().time * fps);
    return grid + double(clip.keys.size());
}

Result<Unit> checkBakeFrames(const TimelineClip& clip, double fps, const Limits& limits) {
    if (clip.curve == Curve::Step) return Unit{};  // step clips are exported as they are
    const double count = bakeSampleCount(clip, fps);
    auto g = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.4g", v);
        return std::string(buf);
    };
    // Each sample is a weight per target: 1,000 targets at --bake 1000 over a minute is 6e7 numbers.
    const double numbers = count * double(clip.keys.empty() ? 0 : clip.keys.front().weights.size());
    if (count <= double(limits.maxFrames)) {  // false for NaN too
        if (!(numbers > double(limits.maxSampleValues))) return Unit{};
        return Error{ErrorKind::Usage, "", 0,
                     "{bake} " + g(fps) + ": clip '" + clip.name + "' would take " + g(count) + " samples of " +
                         std::to_string(clip.keys.front().weights.size()) + " weights, " + g(numbers) +
                         " numbers, more than the limit of " + std::to_string(limits.maxSampleValues),
                     "bake at a lower rate (30 is plenty for most engines), or raise {maxSampleValues} (docs/limits.md)"};
    }
    const std::string message = "{bake} " + g(fps) + ": clip '" + clip.name + "' (" +
                                g(clip.keys.back().time - clip.keys.front().time) + " s) would take " + g(count) +
                                " samples, more than the limit of " + std::to_string(limits.maxFrames);
    return Error{ErrorKind::Usage, "", 0, message,
                 "bake at a lower rate (30 is plenty for most engines), or raise {maxFrames} (docs/limits.md)"};
}

Clip stepAsLinearHolds(const Clip& clip) {
    if (clip.interpolation != Interpolation::Step || clip.times.empty()) return clip;
    const size_t n = clip.values.size() / clip.times.size();
    Clip c = clip;
    c.interpolation = Interpolation::Linear;
    c.times.clear(), c.values.clear();
    for (size_t k = 0; k < clip.times.size(); ++k) {
        const auto key = clip.values.begin() + long(k * n);
        c.times.push_back(clip.times[k]);
        c.values.insert(c.values.end(), key, key + long(n));
        if (k + 1 == clip.times.size()) break;
        // The hold: the largest float time below the next key (a player at frame / fps is never
        // inside the ramp: keyTime rounds key times toward zero, so the frame is at or after it).
        const float hold = std::nextafter(clip.times[k + 1], -INFINITY);
        if (hold > clip.times[k]) {
            c.times.push_back(hold);
            c.values.insert(c.values.end(), key, key + long(n));
        }
    }
    return c;
}

Clip bakeClip(const TimelineClip& clip, double fps, double tolerance) {
    if (clip.curve == Curve::Step || clip.keys.size() < 2) return exportClip(clip);
    const std::vector<double> times = sampleTimes(clip, fps);
    const std::vector<std::vector<double>> rows = sampleClip(clip, times);
    Clip c;
    c.name = clip.name;
    c.curve = curveName(clip.curve);  // the authored curve; the sampler says LINEAR
    c.fps = clip.fps;
    c.interpolation = Interpolation::Linear;
    for (size_t j : keptSamples(times, rows, tolerance)) {
        c.times.push_back(keyTime(times[j]));
        for (double w : rows[j]) c.values.push_back(float(w));
    }
    return c;
}

}  // namespace morphkit
