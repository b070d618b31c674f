// Curves against the seed's formulas (eq. 1-5), frame by frame, both as the timeline evaluates
// them and as the exported glTF sampler data evaluates per the spec.
#include "fixtures.hpp"
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace morphkit;

namespace {

const std::vector<std::string> kEkman{"anger", "disgust", "fear", "happiness", "sadness", "surprise"};

double seedLinear(double t) { return t; }                            // eq. 2
double seedHermite(double t) { return -2 * t * t * t + 3 * t * t; }  // eq. 4, f2

using fixtures::modeOf;
using fixtures::samplerOutput;

// Checks target `target` of `clip` against `formula(t)`, t = (frame - first) / (last - first), at every frame.
void checkSeedFormula(const TimelineClip& clip, size_t target, double first, double last, double (*formula)(double)) {
    const Clip exported = exportClip(clip);
    const std::vector<float> output = samplerOutput(exported, kEkman.size());
    for (double frame = 0; frame <= last + 2; ++frame) {
        const double t = std::clamp((frame - first) / (last - first), 0.0, 1.0);  // eq. 1, clamped outside
        const double seconds = frame / clip.fps;
        INFO("clip " << clip.name << " frame " << frame);
        CHECK(evaluateClip(clip, seconds)[target] == Approx(formula(t)).margin(1e-12));
        CHECK(evaluateSampler(exported.times, output, modeOf(exported.interpolation), kEkman.size(), target, seconds) ==
              Approx(formula(t)).margin(1e-6));
    }
}

TimelineClip clipFrom(const std::string& json) {
    auto timeline = parseTimeline(json, "inline.json", kEkman);
    REQUIRE(timeline.ok());
    return timeline.value().clips.at(0);
}

}  // namespace

TEST_CASE("seed runs: linear w = t and Hermite w = -2t^3 + 3t^2 at every frame for 24, 12 and 6 frames") {
    for (int frames : {24, 12, 6})
        for (Curve curve : {Curve::Linear, Curve::Hermite}) {
            AnimationOptions options;
            options.frames = frames;
            options.interpolation = curve;
            const Timeline timeline = seedTimeline(kEkman, options);
            REQUIRE(timeline.clips.size() == kEkman.size());
            for (size_t i = 0; i < kEkman.size(); ++i) {
                CHECK(timeline.clips[i].name == kEkman[i]);
                checkSeedFormula(timeline.clips[i], i, 0, frames, curve == Curve::Linear ? seedLinear : seedHermite);
                for (size_t other = 0; other < kEkman.size(); ++other)
                    if (other != i) CHECK(evaluateClip(timeline.clips[i], 0.1)[other] == 0.0);
            }
        }
}

TEST_CASE("clips that start at a non-zero first frame follow the seed's t = (frame - first) / (last - first)") {
    for (int frames : {24, 12, 6})
        for (const char* curve : {"linear", "hermite"}) {
            const int first = 10, last = first + frames;
            const TimelineClip clip = clipFrom(R"({"fps": 24, "clips": [{"name": "c", "interpolation": ")" +
                                               std::string(curve) + R"(", "keys": [{"frame": )" + std::to_string(first) +
                                               R"(, "weights": {}}, {"frame": )" + std::to_string(last) +
                                               R"(, "weights": {"fear": 1}}]}]})");
            checkSeedFormula(clip, 2, first, last, std::string(curve) == "linear" ? seedLinear : seedHermite);
        }
}

TEST_CASE("a crossfade's weights sum to 1 in every frame, w_A = f1 and w_B = f2") {
    for (const char* curve : {"linear", "hermite", "catmull-rom", "step"}) {
        const TimelineClip clip = clipFrom(R"({"clips": [{"name": "x", "interpolation": ")" + std::string(curve) +
                                           R"(", "from": "happiness", "sequence": [{"to": "sadness", "frames": 12, "hold": 12}, {"to": "surprise", "frames": 6}]}]})");
        for (int frame = 0; frame <= 30; ++frame) {
            const auto w = evaluateClip(clip, frame / 24.0);
            INFO(curve << " frame " << frame);
            CHECK(w[3] + w[4] + w[5] == Approx(1.0).margin(1e-12));
            if (std::string(curve) == "hermite" && frame <= 12) {
                const double t = frame / 12.0;
                CHECK(w[3] == Approx(2 * t * t * t - 3 * t * t + 1).margin(1e-12));  // f1
                CHECK(w[4] == Approx(seedHermite(t)).margin(1e-12));                 // f2
            }
        }
    }
}

TEST_CASE("Catmull-Rom tangents: (v_k+1 - v_k-1) / (t_k+1 - t_k-1) per second at inner keys, 0 at the ends") {
    const TimelineClip clip = clipFrom(R"({"fps": 10, "clips": [{"name": "c", "interpolation": "catmull-rom", "keys": [
        {"frame": 0, "weights": {}}, {"frame": 5, "weights": {"anger": 1}}, {"frame": 10, "weights": {"anger": 0.2}},
        {"frame": 20, "weights": {}}]}]})");
    std::vector<std::vector<double>> in, out;
    clipTangents(clip, in, out);
    CHECK(in[0][0] == 0.0);
    CHECK(out[3][0] == 0.0);
    CHECK(in[1][0] == Approx((0.2 - 0.0) / 1.0));  // keys 0 and 2: 1 s apart
    CHECK(out[2][0] == Approx((0.0 - 1.0) / 1.5));  // keys 1 and 3: 1.5 s apart
    CHECK(in[1][0] == out[1][0]);
    // The curve passes through every key.
    for (const auto& key : clip.keys) CHECK(evaluateClip(clip, key.time)[0] == Approx(key.weights[0]).margin(1e-12));
}

TEST_CASE("cubic keys: slope sets both tangents, in / out override it per target, unnamed targets are 0") {
    const TimelineClip clip = clipFrom(R"({"clips": [{"name": "c", "interpolation": "cubic", "keys": [
        {"frame": 0, "weights": {}}, {"frame": 12, "weights": {"fear": 0.5}, "slope": {"fear": 2, "anger": 1}, "in": {"fear": -3}},
        {"frame": 24, "weights": {}}]}]})");
    const auto& key = clip.keys[1];
    CHECK(key.inSlope[2] == -3.0);
    CHECK(key.outSlope[2] == 2.0);
    CHECK(key.inSlope[0] == 1.0);
    CHECK(key.outSlope[0] == 1.0);
    CHECK(key.inSlope[1] == 0.0);
    // Exported tangents stay per second; the first in- and last out-tangent are written as 0.
    const Clip c = exportClip(clip);
    CHECK(c.interpolation == Interpolation::CubicSpline);
    CHECK(c.inTangents[1 * 6 + 2] == -3.0f);
    CHECK(c.outTangents[1 * 6 + 2] == 2.0f);
}

TEST_CASE("key times round toward zero so a player at exactly frame / fps is on the key") {
    for (int frame = 0; frame < 2000; ++frame)
        for (double fps : {24.0, 30.0, 25.0, 29.97}) {
            const double t = frame / fps;
            REQUIRE(double(keyTime(t)) <= t);
            REQUIRE(t - double(keyTime(t)) <= std::abs(t) * 1.2e-7);
        }
}

TEST_CASE("export maps curves to glTF samplers: step STEP, linear LINEAR, the cubic family CUBICSPLINE") {
    const std::map<std::string, Interpolation> expected{{"step", Interpolation::Step},
                                                        {"linear", Interpolation::Linear},
                                                        {"hermite", Interpolation::CubicSpline},
                                                        {"catmull-rom", Interpolation::CubicSpline},
                                                        {"cubic", Interpolation::CubicSpline}};
    for (const auto& [name, mode] : expected) {
        const Clip c = exportClip(clipFrom(R"({"fps": 12, "clips": [{"name": "c", "interpolation": ")" + name +
                                           R"(", "keys": [{"frame": 0, "weights": {}}, {"frame": 6, "weights": {"anger": 1}}]}]})"));
        CHECK(c.interpolation == mode);
        CHECK(c.curve == name);
        CHECK(c.fps == 12.0);
        CHECK(c.times == std::vector<float>{0.0f, 0.5f});
    }
}

namespace {

// Baked at 30 fps, the clip's LINEAR keys match its curve within the tolerance at every 1/30 s.
void checkBake(const TimelineClip& clip, bool expectDrops) {
    const double fps = 30, tolerance = AnimationOptions{}.bakeTolerance;
    const Clip baked = bakeClip(clip, fps, tolerance);
    CHECK(baked.interpolation == Interpolation::Linear);
    const size_t samples = size_t(48 / 24.0 * fps) + 1 + 2;  // the grid plus keys 7 and 19 off it
    if (expectDrops) CHECK(baked.times.size() < samples - 20);
    else CHECK(baked.times.size() <= samples);
    for (int k = 0; k <= 60; ++k) {
        const double t = k / fps;
        const auto w = evaluateClip(clip, t);
        for (size_t i = 0; i < 6; ++i)
            CHECK(evaluateSampler(baked.times, baked.values, SamplerMode::Linear, 6, i, t) ==
                  Approx(w[i]).margin(tolerance + 1e-6));
    }
}

}  // namespace

TEST_CASE("baking keeps every sampled frame within the tolerance and drops what linear reproduces") {
    for (const char* curve : {"hermite", "catmull-rom"}) {
        INFO(curve);
        // A hold from frame 19 to 40 (flat under hermite): its inner samples must go.
        const TimelineClip clip = clipFrom(R"({"clips": [{"name": "c", "interpolation": ")" + std::string(curve) +
                                           R"(", "keys": [{"frame": 0, "weights": {}}, {"frame": 7, "weights": {"anger": 1, "fear": 0.3}},
            {"frame": 19, "weights": {"fear": 1}}, {"frame": 40, "weights": {"fear": 1}}, {"frame": 48, "weights": {}}]}]})");
        checkBake(clip, std::string(curve) == "hermite");
    }
}

TEST_CASE("baking a linear clip gives back its own keys, a step clip stays STEP") {
    const TimelineClip linear = clipFrom(R"({"clips": [{"name": "c", "interpolation": "linear", "keys": [
        {"frame": 0, "weights": {}}, {"frame": 5, "weights": {"anger": 1}}, {"frame": 30, "weights": {}}]}]})");
    CHECK(bakeClip(linear, 30, 1e-4).times == exportClip(linear).times);
    TimelineClip step = linear;
    step.curve = Curve::Step;
    CHECK(bakeClip(step, 30, 1e-4).interpolation == Interpolation::Step);
}

TEST_CASE("animation options are checked before any work") {
    AnimationOptions o;
    o.fps = 0;
    CHECK_FALSE(checkAnimationOptions(o).ok());
    o = AnimationOptions{};
    o.bakeFps = -1;
    CHECK_FALSE(checkAnimationOptions(o).ok());
    CHECK(checkAnimationOptions(AnimationOptions{}).ok());
}
