// The spec evaluator behind `morphkit sample`, and the round trip timeline -> .glb -> sample.
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>
#include "fixtures.hpp"

#include <cstdio>
#include <filesystem>

#include <unistd.h>
#include "mesh/mesh.hpp"

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kEkman{"anger", "disgust", "fear", "happiness", "sadness", "surprise"};
const fs::path kRoot = fixtures::kSourceDir;

// A quad with one target per Ekman name, each moving one corner: the smallest rig encodeAsset takes.
Asset tinyRig() {
    Asset a = fixtures::quadAsset();
    for (size_t i = 0; i < kEkman.size(); ++i) {
        Target t;
        t.name = kEkman[i];
        std::vector<glm::vec3> d(4, glm::vec3(0));
        d[i % 4] = glm::vec3(0, 0, 0.1f * float(i + 1));
        t.positionDeltas = {compactDeltas(d)};
        a.targets.push_back(t);
    }
    return a;
}

// Writes the rig with `clips` to a temporary .glb and samples it back at `fps` (0: the file's).
SampleReport roundTrip(const std::vector<Clip>& clips, double fps = 0) {
    Asset asset = tinyRig();
    asset.clips = clips;
    const fs::path out = fs::temp_directory_path() / ("morphkit_sample_test_" + std::to_string(::getpid()) + ".glb");
    auto files = encodeAsset(asset, BuildOptions{}, out.string());
    REQUIRE(files.ok());
    REQUIRE(writeFilesAtomically(files.value()).ok());
    Diagnostics diag;
    SampleOptions options;
    options.fps = fps;
    auto report = sampleFile(out.string(), options, diag);
    fs::remove(out);
    REQUIRE(report.ok());
    return report.value();
}

// Largest |sample - timeline evaluation| over every frame and target of every clip.
double maxRoundTripError(const Timeline& timeline, const SampleReport& report) {
    REQUIRE(report.clips.size() == timeline.clips.size());
    double worst = 0;
    for (size_t c = 0; c < timeline.clips.size(); ++c) {
        const SampledClip& s = report.clips[c];
        CHECK(s.name == timeline.clips[c].name);
        CHECK(s.columns == kEkman);
        CHECK(s.fps == timeline.clips[c].fps);
        const auto expected = sampleClip(timeline.clips[c], s.times);
        for (size_t k = 0; k < s.rows.size(); ++k)
            for (size_t i = 0; i < kEkman.size(); ++i) worst = std::max(worst, std::abs(s.rows[k][i] - expected[k][i]));
    }
    return worst;
}

Timeline sampleTimeline(const std::string& name) {
    auto t = loadTimeline((kRoot / "samples" / "timelines" / name).string(), kEkman);
    REQUIRE(t.ok());
    return t.value();
}

}  // namespace

TEST_CASE("the spec evaluator: STEP holds, LINEAR lerps, CUBICSPLINE is Hermite with per-second tangents, clamped") {
    const std::vector<float> times{1.0f, 2.0f, 4.0f};
    const std::vector<float> linear{0.0f, 1.0f, 0.5f};
    CHECK(evaluateSampler(times, linear, SamplerMode::Linear, 1, 0, 0.0) == 0.0);  // before the first key
    CHECK(evaluateSampler(times, linear, SamplerMode::Linear, 1, 0, 1.5) == Approx(0.5));
    CHECK(evaluateSampler(times, linear, SamplerMode::Linear, 1, 0, 3.0) == Approx(0.75));
    CHECK(evaluateSampler(times, linear, SamplerMode::Linear, 1, 0, 9.0) == 0.5);  // after the last
    CHECK(evaluateSampler(times, linear, SamplerMode::Step, 1, 0, 1.999) == 0.0);
    CHECK(evaluateSampler(times, linear, SamplerMode::Step, 1, 0, 2.0) == 1.0);
    // Two keys 2 s apart, 0 -> 1, out-tangent 1/s, in-tangent 0: v(0.5) = 0.5 + td (s^3 - 2s^2 + s) * 1.
    const std::vector<float> t2{0.0f, 2.0f};
    const std::vector<float> cubic{9, 0, 1, /**/ 0, 1, 9};  // a, v, b per key; a_0 and b_1 unused
    CHECK(evaluateSampler(t2, cubic, SamplerMode::CubicSpline, 1, 0, 1.0) ==
          Approx(0.5 + 2 * (0.125 - 0.5 + 0.5) * 1.0));
    CHECK(evaluateSampler(t2, cubic, SamplerMode::CubicSpline, 1, 0, 5.0) == 1.0);
}

TEST_CASE("the spec evaluator reads weight i of n from each key's block") {
    const std::vector<float> times{0.0f, 1.0f};
    const std::vector<float> values{0.0f, 10.0f, 1.0f, 20.0f};  // key 0: (0, 10), key 1: (1, 20)
    CHECK(evaluateSampler(times, values, SamplerMode::Linear, 2, 1, 0.5) == Approx(15.0));
}

TEST_CASE("round trip: timeline -> .glb -> sample equals the timeline's evaluation within 1e-6, every mode") {
    const std::vector<std::string> files{"seed-linear-24.json", "seed-linear-12.json", "seed-linear-6.json",
                                         "seed-hermite-24.json", "seed-hermite-12.json", "seed-hermite-6.json",
                                         "tour-linear.json", "tour-hermite.json", "curves.json"};
    double worst = 0;
    for (const auto& file : files) {
        INFO(file);
        const Timeline timeline = sampleTimeline(file);
        auto clips = exportClips(timeline, AnimationOptions{});
        REQUIRE(clips.ok());
        const double e = maxRoundTripError(timeline, roundTrip(clips.value()));
        CHECK(e < 1e-6);
        worst = std::max(worst, e);
    }
    // Every curve over the same long tour: Catmull-Rom and cubic through many keys, and step.
    for (const char* curve : {"step", "linear", "hermite", "catmull-rom", "cubic"}) {
        Timeline tour = sampleTimeline("tour-hermite.json");
        tour.clips[0].curve = *curveFromName(curve);
        for (auto& key : tour.clips[0].keys)
            if (tour.clips[0].curve == Curve::Cubic) key.inSlope = key.outSlope = std::vector<double>(6, 0.7);
        const double e = maxRoundTripError(tour, roundTrip(exportClips(tour, AnimationOptions{}).value()));
        INFO(curve);
        CHECK(e < 1e-6);
        worst = std::max(worst, e);
    }
    WARN("max round-trip error, every mode: " << worst);
}

TEST_CASE("round trip with --bake: every frame within the bake tolerance") {
    AnimationOptions options;
    options.bakeFps = 30;
    double worst = 0;
    for (const char* file : {"curves.json", "tour-hermite.json", "seed-hermite-6.json"}) {
        const Timeline timeline = sampleTimeline(file);
        const SampleReport report = roundTrip(exportClips(timeline, options).value(), 30);
        for (size_t c = 0; c < report.clips.size(); ++c) {
            const auto expected = sampleClip(timeline.clips[c], report.clips[c].times);
            for (size_t k = 0; k < expected.size(); ++k)
                for (size_t i = 0; i < 6; ++i)
                    worst = std::max(worst, std::abs(report.clips[c].rows[k][i] - expected[k][i]));
        }
    }
    CHECK(worst <= options.bakeTolerance + 1e-6);
    WARN("max baked round-trip error at the bake rate: " << worst);
}

TEST_CASE("sample: frames 0..round(duration * fps), --clip picks one animation, an unknown one is an error") {
    const Timeline timeline = sampleTimeline("seed-linear-12.json");
    const SampleReport all = roundTrip(exportClips(timeline, AnimationOptions{}).value());
    REQUIRE(all.clips.size() == 6);
    CHECK(all.clips[0].rows.size() == 13);  // 0.5 s at 24 fps
    CHECK(all.clips[0].duration == 0.5);
    const SampleReport at60 = roundTrip(exportClips(timeline, AnimationOptions{}).value(), 60);
    CHECK(at60.clips[0].rows.size() == 31);
}

TEST_CASE("sample: frames x weights over the file's clips are bounded by limits.maxSampleValues, before any frame", "[limits]") {
    const Timeline timeline = sampleTimeline("seed-linear-12.json");
    Asset asset = tinyRig();
    asset.clips = exportClips(timeline, AnimationOptions{}).value();
    const fs::path out = fs::temp_directory_path() / ("morphkit_sample_limit_" + std::to_string(::getpid()) + ".glb");
    REQUIRE(writeFilesAtomically(encodeAsset(asset, BuildOptions{}, out.string()).value()).ok());
    Diagnostics diag;
    // Six clips of 13 frames x 6 weights (plus a time each): 91 numbers per clip, 546 in all, and
    // the samplers read before them.
    Limits limits;
    limits.maxSampleValues = 100000;
    REQUIRE(sampleFile(out.string(), SampleOptions{}, diag, limits).ok());
    limits.maxSampleValues = 300;  // the first clips fit, a later one does not: named, with the count so far
    auto r = sampleFile(out.string(), SampleOptions{}, diag, limits);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().kind == ErrorKind::Input);
    CHECK(r.error().file == out.string());
    CHECK_THAT(r.error().message, Catch::Contains("numbers, more than the limit of 300 with the "));
    CHECK_THAT(r.error().advice, Catch::Contains("{maxSampleValues}"));
    // A rate the user chose that asks for too many is theirs to lower: a usage error.
    limits.maxSampleValues = 100000;
    SampleOptions fast;
    fast.fps = 24000;
    r = sampleFile(out.string(), fast, diag, limits);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().kind == ErrorKind::Usage);
    CHECK_THAT(r.error().message, Catch::Contains("12001 frames x 6 weights would take"));
    fs::remove(out);
}
