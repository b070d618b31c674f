// Per-target clips (KHR_animation_pointer, docs/pointer.md): the timeline's "targets", the split
// of shared keys into channels (each evaluates as its column did), baking and capture fitting per
// channel, and the pointer syntax the reader accepts.
#include "fixtures.hpp"
#include "gltf/pointer_read.hpp"
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

using namespace morphkit;

namespace {

const std::vector<std::string> kNames{"blink", "jaw", "brow", "smile"};

using fixtures::modeOf;
using fixtures::samplerOutput;

Timeline parsed(const std::string& json) {
    auto t = parseTimeline(json, "inline.json", kNames);
    INFO((t.ok() ? std::string() : t.error().message));
    REQUIRE(t.ok());
    return t.value();
}

// Every channel of `split` against column `target` of `shared`, at 1/240 s steps past the end.
void checkSameAsShared(const Clip& shared, const Clip& split) {
    const size_t n = shared.values.size() / shared.times.size();
    const auto output = samplerOutput(shared, n);
    for (const auto& ch : split.channels) {
        Clip one;
        one.interpolation = split.interpolation, one.times = ch.times, one.values = ch.values;
        one.inTangents = ch.inTangents, one.outTangents = ch.outTangents;
        const auto chOut = samplerOutput(one, 1);
        for (double t = 0; t <= double(shared.times.back()) + 0.1; t += 1.0 / 240) {
            INFO("target " << ch.target << " t " << t);
            CHECK(evaluateSampler(ch.times, chOut, modeOf(split.interpolation), 1, 0, t) ==
                  Approx(evaluateSampler(shared.times, output, modeOf(shared.interpolation), n, ch.target, t)).margin(1e-6));
        }
    }
}

}  // namespace

TEST_CASE("a timeline clip owns its \"targets\", else the targets its keys name", "[pointer]") {
    const Timeline t = parsed(R"({"fps": 24, "clips": [
        {"name": "blink", "interpolation": "linear", "targets": ["blink", "brow"],
         "keys": [{"frame": 0, "weights": {}}, {"frame": 6, "weights": {"blink": 1}}]},
        {"name": "talk", "interpolation": "linear",
         "keys": [{"frame": 0, "weights": {"jaw": 0}}, {"frame": 6, "weights": {"jaw": 1, "smile": 0.5}}]}]})");
    CHECK(ownedTargets(t.clips[0]) == std::vector<size_t>{0, 2});
    CHECK(ownedTargets(t.clips[1]) == std::vector<size_t>{1, 3});
}

TEST_CASE("a key naming a target outside the clip's \"targets\" is an error naming its JSON pointer", "[pointer]") {
    auto t = parseTimeline(R"({"clips": [{"name": "blink", "interpolation": "linear", "targets": ["blink"],
        "keys": [{"frame": 0, "weights": {}}, {"frame": 6, "weights": {"jaw": 1}}]}]})", "bad.json", kNames);
    REQUIRE(!t.ok());
    CHECK(t.error().message.find("/clips/0/keys/1/weights/jaw") != std::string::npos);
    CHECK(t.error().message.find("not among the clip's \"targets\"") != std::string::npos);
}

TEST_CASE("split channels keep only the keys they need and evaluate as the shared clip", "[pointer]") {
    for (const char* curve : {"step", "linear", "hermite", "catmull-rom"}) {
        INFO(curve);
        const Timeline t = parsed(std::string(R"({"fps": 24, "clips": [{"name": "c", "interpolation": ")") + curve +
                                  R"(", "targets": ["blink", "jaw", "brow"], "keys": [
            {"frame": 0, "weights": {"jaw": 0.5}}, {"frame": 6, "weights": {"blink": 1, "jaw": 0.5}},
            {"frame": 12, "weights": {"jaw": 0.5}}, {"frame": 18, "weights": {"jaw": 0.5, "blink": 0.25}},
            {"frame": 24, "weights": {"jaw": 1}}]}]})");
        AnimationOptions o;
        o.channels = AnimationChannels::Pointer;
        auto split = pointerClip(t.clips[0], o);
        REQUIRE(split.ok());
        REQUIRE(split.value().channels.size() == 3);
        CHECK(split.value().times.empty());
        const auto& brow = split.value().channels[2];
        CHECK(brow.target == 2);
        CHECK(brow.times.size() == 2);  // flat at 0: first and last key only
        const auto& jaw = split.value().channels[1];
        // 0.5 held to frame 18, then 1: STEP needs the first and last key, LINEAR and Hermite frame 18
        // too, Catmull-Rom also frame 12 (frame 18's in-tangent is not 0).
        const std::string c = curve;
        CHECK(jaw.times.size() == (c == "step" ? 2u : c == "catmull-rom" ? 4u : 3u));
        checkSameAsShared(exportClip(t.clips[0]), split.value());
    }
}

TEST_CASE("a clip that owns no target is refused with pointer channels", "[pointer]") {
    const Timeline t = parsed(R"({"clips": [{"name": "still", "interpolation": "linear",
        "keys": [{"frame": 0, "weights": {}}, {"frame": 6, "weights": {}}]}]})");
    AnimationOptions o;
    o.channels = AnimationChannels::Pointer;
    auto c = pointerClip(t.clips[0], o);
    REQUIRE(!c.ok());
    CHECK(c.error().message.find("'still' animates no target") != std::string::npos);
}

TEST_CASE("bake per channel: each channel's samples kept within the tolerance on its own", "[pointer]") {
    const Timeline t = parsed(R"({"fps": 24, "clips": [{"name": "c", "interpolation": "hermite",
        "targets": ["blink", "jaw"], "keys": [
        {"frame": 0, "weights": {}}, {"frame": 24, "weights": {"blink": 1}}, {"frame": 48, "weights": {}}]}]})");
    const Clip baked = bakeClipChannels(t.clips[0], 30, 1e-4, {0, 1});
    REQUIRE(baked.channels.size() == 2);
    CHECK(baked.interpolation == Interpolation::Linear);
    CHECK(baked.channels[1].times.size() == 2);   // jaw is flat
    CHECK(baked.channels[0].times.size() > 10);   // the blink's curve needs keys
    const auto out = samplerOutput(Clip{"", Interpolation::Linear, "", 24, baked.channels[0].times,
                                        baked.channels[0].values, {}, {}, {}}, 1);
    for (double s = 0; s <= 2; s += 1.0 / 30)
        CHECK(evaluateSampler(baked.channels[0].times, out, SamplerMode::Linear, 1, 0, s) ==
              Approx(evaluateClip(t.clips[0], s)[0]).margin(1.1e-4));
}

TEST_CASE("capture fit per channel: a flat target gets two keys, the tolerance holds per target", "[pointer]") {
    std::vector<double> times;
    std::vector<std::vector<double>> curves(3);
    for (int j = 0; j <= 120; ++j) {
        const double t = j / 60.0;
        times.push_back(t);
        curves[0].push_back(0.5 + 0.5 * std::sin(6 * t));
        curves[1].push_back(0.0);
        curves[2].push_back(j > 60 ? 1.0 : 0.0);
    }
    for (FitMode mode : {FitMode::Linear, FitMode::Hermite}) {
        auto fitted = fitClipChannels("take", times, curves, {0, 1}, mode, 1e-3, 60);
        REQUIRE(fitted.ok());
        const Clip& c = fitted.value().clip;
        REQUIRE(c.channels.size() == 2);  // target 2 is not driven: not in the clip
        CHECK(c.channels[1].times.size() == 2);
        CHECK(fitted.value().report.keys == c.channels[0].times.size() + 2);
        CHECK(fitted.value().report.maxError <= 1e-3);
    }
}

TEST_CASE("weight pointers: /nodes/N/weights/K, the whole array, and nothing else", "[pointer]") {
    CHECK(weightPointer(0, 12) == "/nodes/0/weights/12");
    auto p = parseWeightPointer("/nodes/3/weights/7");
    REQUIRE(p);
    CHECK(p->node == 3);
    CHECK(*p->target == 7);
    p = parseWeightPointer("/nodes/0/weights");
    REQUIRE(p);
    CHECK(!p->target);
    for (const char* other : {"/nodes/0/translation", "/materials/0/pbrMetallicRoughness/baseColorFactor",
                              "/nodes/01/weights/1", "/nodes/0/weights/-1", "/nodes/0/weights/1/2", "nodes/0/weights/1"})
        CHECK(!parseWeightPointer(other));
}

TEST_CASE("samples/timelines/au/layers.json passes the schema and resolves against the AU head's targets", "[pointer]") {
    const std::vector<std::string> au{"AU01_inner_brow_raise", "AU02_outer_brow_raise", "AU04_brow_lower",
                                      "AU05_upper_lid_raise",  "AU06_cheek_raise",      "AU07_lid_tighten",
                                      "AU09_nose_wrinkle",     "AU12_lip_corner_pull",  "AU15_lip_corner_depress",
                                      "AU20_lip_stretch",      "AU23_lip_tighten",      "AU26_jaw_drop"};
    const std::filesystem::path root = fixtures::kSourceDir;  // the repository
    auto t = loadTimeline((root / "samples" / "timelines" / "au" / "layers.json").string(), au);
    INFO((t.ok() ? std::string() : t.error().message));
    REQUIRE(t.ok());
    REQUIRE(t.value().clips.size() == 3);
    CHECK(ownedTargets(t.value().clips[0]) == std::vector<size_t>{3, 5});
}
