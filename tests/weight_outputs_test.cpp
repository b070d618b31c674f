// Compact animation (issue 26, docs/compression.md "Compact animation"): weights outputs as
// normalized integers where a clip's values allow, float where not; the files read back by
// `sample` within the rounding bound, with meshopt (EXT and KHR) too; clips with equal key times
// share one input accessor; fitted takes stay within their tolerance as stored.
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>
#include "fixtures.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <unistd.h>
#include "anim/weight_storage.hpp"
#include "gltf/glb.hpp"
#include "mesh/mesh.hpp"

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

constexpr int kFloat = 5126, kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123;

Asset quadRig(size_t targets) {
    Asset a = fixtures::quadAsset();
    for (size_t i = 0; i < targets; ++i) {
        Target t;
        t.name = "t" + std::to_string(i);
        std::vector<glm::vec3> d(4, glm::vec3(0));
        d[i % 4] = glm::vec3(0, 0, 0.1f * float(i + 1));
        t.positionDeltas = {compactDeltas(d)};
        a.targets.push_back(t);
    }
    return a;
}

Clip linearClip(const std::string& name, std::vector<float> times, std::vector<float> values) {
    Clip c;
    c.name = name;
    c.interpolation = Interpolation::Linear;
    c.times = std::move(times);
    c.values = std::move(values);
    return c;
}

Clip cubicClip(const std::string& name, std::vector<float> times, std::vector<float> values, float tangent) {
    Clip c = linearClip(name, std::move(times), std::move(values));
    c.interpolation = Interpolation::CubicSpline;
    c.inTangents.assign(c.values.size(), tangent);
    c.outTangents.assign(c.values.size(), tangent);
    return c;
}

std::vector<float> randomWeights(size_t n, float lo, float hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    std::vector<float> v(n);
    for (float& x : v) x = u(rng);
    return v;
}

struct Written {
    std::vector<uint8_t> bytes;
    nlohmann::json doc;
    SampleReport sample;
};

Written write(const Asset& asset, BuildOptions options) {
    const fs::path out = fs::temp_directory_path() / ("morphkit_weight_outputs_" + std::to_string(::getpid()) + ".glb");
    auto files = encodeAsset(asset, options, out.string());
    REQUIRE(files.ok());
    REQUIRE(writeFilesAtomically(files.value()).ok());
    Written w;
    w.bytes = files.value()[0].bytes;
    auto glb = parseGlb(w.bytes);
    REQUIRE(glb.ok());
    w.doc = glb.value().doc;
    Diagnostics diag;
    SampleOptions so;
    so.fps = 97;  // between the keys, not on them
    auto report = sampleFile(out.string(), so, diag);
    fs::remove(out);
    REQUIRE(report.ok());
    w.sample = report.value();
    return w;
}

const nlohmann::json& outputOf(const Written& w, size_t animation) {
    const size_t a = w.doc["animations"][animation]["samplers"][0]["output"];
    return w.doc["accessors"][a];
}

double largestDifference(const SampleReport& a, const SampleReport& b) {
    REQUIRE(a.clips.size() == b.clips.size());
    double worst = 0;
    for (size_t c = 0; c < a.clips.size(); ++c) {
        REQUIRE(a.clips[c].rows.size() == b.clips[c].rows.size());
        for (size_t k = 0; k < a.clips[c].rows.size(); ++k)
            for (size_t i = 0; i < a.clips[c].rows[k].size(); ++i)
                worst = std::max(worst, std::abs(a.clips[c].rows[k][i] - b.clips[c].rows[k][i]));
    }
    return worst;
}

}  // namespace

TEST_CASE("weight storage is chosen from the data: unsigned in [0, 1], signed in [-1, 1], 8-bit only when exact enough",
          "[weight_outputs]") {
    CHECK(chooseWeightStorage({0.0f, 0.25f, 1.0f, 0.123f}).componentType == kUnsignedShort);
    CHECK(chooseWeightStorage({0.0f, 1.0f, 0.2f, 0.6f}).componentType == kUnsignedByte);  // 51/255, 153/255
    CHECK(chooseWeightStorage({-0.5f, 1.0f, 0.3f}).componentType == kShort);
    CHECK(chooseWeightStorage({-1.0f, 0.0f, 1.0f}).componentType == kByte);
    CHECK(chooseWeightStorage({0.0f, 1.5f}).componentType == kFloat);
    CHECK(chooseWeightStorage({-1.01f, 0.0f}).componentType == kFloat);
    CHECK(chooseWeightStorage({}).componentType == kFloat);
    // The bound: within half a 16-bit step of the float.
    for (float v : randomWeights(2000, 0.0f, 1.0f, 1)) {
        CHECK(std::abs(storedWeight(v, {kUnsignedShort}) - v) <= kUnorm16Rounding + 1e-7);
        CHECK(std::abs(storedWeight(-v, {kShort}) + v) <= kSnorm16Rounding + 1e-7);
    }
    CHECK(storedWeight(-1.0f, {kShort}) == -1.0f);
    CHECK(storedWeight(1.0f, {kUnsignedByte}) == 1.0f);
}

TEST_CASE("normalized outputs where a clip allows, float where not; sample reads them within the bound; "
          "equal key times share one input accessor; meshopt and thread counts keep the data",
          "[weight_outputs]") {
    const size_t n = 6;
    Asset asset = quadRig(n);
    const std::vector<float> t3{0.0f, 0.5f, 1.25f};
    asset.clips = {
        linearClip("unit", t3, randomWeights(3 * n, 0.0f, 1.0f, 2)),           // UNSIGNED_SHORT
        linearClip("onoff", t3, std::vector<float>{0, 1, 0, 0, 1, 0, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0}),  // UNSIGNED_BYTE
        linearClip("signed", t3, randomWeights(3 * n, -0.6f, 1.0f, 3)),        // SHORT
        linearClip("exaggerated", {0.0f, 2.0f}, randomWeights(2 * n, 0.0f, 1.5f, 4)),  // FLOAT (above 1)
        cubicClip("hermite", {0.0f, 2.0f}, randomWeights(2 * n, 0.0f, 1.0f, 5), 0.0f),  // UNSIGNED_SHORT: tangents 0
        cubicClip("steep", {0.0f, 2.0f}, randomWeights(2 * n, 0.0f, 1.0f, 6), 2.5f),    // FLOAT: tangents beyond 1
    };
    asset.clips[1].interpolation = Interpolation::Step;
    BuildOptions plain;
    BuildOptions compact;
    compact.weightOutputs = WeightOutputs::Normalized;
    const Written f = write(asset, plain);
    const Written c = write(asset, compact);
    const std::vector<int> want{kUnsignedShort, kUnsignedByte, kShort, kFloat, kUnsignedShort, kFloat};
    for (size_t a = 0; a < want.size(); ++a) {
        INFO(asset.clips[a].name);
        CHECK(outputOf(f, a)["componentType"] == kFloat);
        CHECK(outputOf(c, a)["componentType"] == want[a]);
        CHECK(outputOf(c, a).value("normalized", false) == (want[a] != kFloat));
    }
    // Each stored value within half a step of the float: the sampled weights too (a convex
    // combination for LINEAR; the Hermite clip's tangents are 0 and stay 0).
    const double d = largestDifference(f.sample, c.sample);
    CHECK(d <= kSnorm16Rounding + 1e-6);
    CHECK(d > 0);
    WARN("largest sampled difference, normalized vs float outputs: " << d);
    // "unit", "onoff" and "signed" have the same times: one input accessor; 3 distinct time sets.
    std::set<size_t> inputs;
    for (const auto& anim : c.doc["animations"]) inputs.insert(anim["samplers"][0]["input"].get<size_t>());
    CHECK(inputs.size() == 2);
    CHECK(c.doc["animations"][0]["samplers"][0]["input"] == c.doc["animations"][2]["samplers"][0]["input"]);
    CHECK(f.doc["animations"][0]["samplers"][0]["input"] == f.doc["animations"][1]["samplers"][0]["input"]);
    CHECK(c.bytes.size() < f.bytes.size());

    for (MeshoptExtension e : {MeshoptExtension::Ext, MeshoptExtension::Khr}) {
        BuildOptions packed = compact;
        packed.compress = Compression::Meshopt;
        packed.meshoptExtension = e;
        packed.threads = 1;
        const Written one = write(asset, packed);
        packed.threads = 2;
        const Written two = write(asset, packed);
        CHECK(one.bytes == two.bytes);
        CHECK(largestDifference(one.sample, c.sample) == 0);  // lossless on top of the rounding
        // Every animation view is compressed (ATTRIBUTES), the 16- and 8-bit ones included, with
        // one key's weights per element (6 x 2 = 12 bytes USHORT, 6 x 1 -> 12: two keys, UBYTE) or 4.
        const char* name = e == MeshoptExtension::Khr ? "KHR_meshopt_compression" : "EXT_meshopt_compression";
        std::set<int> compressedTypes;
        for (size_t a = 0; a < want.size(); ++a) {
            const auto& acc = outputOf(one, a);
            const auto& view = one.doc["bufferViews"][acc["bufferView"].get<size_t>()];
            INFO(a);
            REQUIRE(view.contains("extensions"));
            const auto& ext = view["extensions"][name];
            CHECK(ext["mode"] == "ATTRIBUTES");
            const int type = acc["componentType"];
            // One key per element, or 4 bytes where that codes smaller (CUBICSPLINE keys often do).
            const size_t stride = ext["byteStride"];
            CHECK((stride == (type == kFloat ? 24u : 12u) || stride == 4u));
            CHECK(size_t(ext["count"]) * stride == size_t(view["byteLength"]));
            compressedTypes.insert(type);
        }
        CHECK(compressedTypes.size() == 4);
    }
}

TEST_CASE("readers: inspect and targets --reorder read normalized outputs as sample does", "[weight_outputs]") {
    const size_t n = 4;
    Asset asset = quadRig(n);
    asset.clips = {linearClip("unit", {0.0f, 1.0f}, randomWeights(2 * n, 0.0f, 1.0f, 8)),
                   linearClip("signed", {0.0f, 1.0f}, randomWeights(2 * n, -0.9f, 0.9f, 9))};
    BuildOptions compact;
    compact.weightOutputs = WeightOutputs::Normalized;
    const fs::path dir = fs::temp_directory_path() / ("morphkit_weight_readers_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string in = (dir / "in.glb").string(), out = (dir / "out.glb").string();
    auto files = encodeAsset(asset, compact, in);
    REQUIRE(files.ok());
    REQUIRE(writeFilesAtomically(files.value()).ok());
    Diagnostics diag;
    auto info = inspectFile(in, diag);
    REQUIRE(info.ok());
    REQUIRE(info.value().animations.size() == 2);
    for (size_t a = 0; a < 2; ++a) {
        CHECK(info.value().animations[a].normalizedOutputs);
        float lo = 1, hi = -1;
        for (float v : asset.clips[a].values) lo = std::min(lo, v), hi = std::max(hi, v);
        CHECK(info.value().animations[a].minWeight == Approx(lo).margin(kSnorm16Rounding));
        CHECK(info.value().animations[a].maxWeight == Approx(hi).margin(kSnorm16Rounding));
    }
    TargetsRequest r;
    r.input = in;
    r.output = out;
    r.reorder = "t3,t2,t1,t0";
    auto edited = runTargets(r, diag);
    REQUIRE(edited.ok());
    SampleOptions so;
    so.fps = 10;
    auto before = sampleFile(in, so, diag), after = sampleFile(out, so, diag);
    REQUIRE(before.ok());
    REQUIRE(after.ok());
    for (size_t c = 0; c < 2; ++c)
        for (size_t k = 0; k < before.value().clips[c].rows.size(); ++k)
            for (size_t i = 0; i < n; ++i)
                CHECK(after.value().clips[c].rows[k][n - 1 - i] == Approx(before.value().clips[c].rows[k][i]).margin(1e-7));
    fs::remove_all(dir);
}

TEST_CASE("a fitted take stored normalized stays within its tolerance at every row", "[weight_outputs]") {
    // 6 s at 60 fps, two smooth channels in [0, 1] with a little noise.
    std::vector<double> times;
    std::vector<std::vector<double>> curves(2);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> noise(-2e-4, 2e-4);
    for (int j = 0; j < 360; ++j) {
        const double t = j / 60.0;
        times.push_back(t);
        curves[0].push_back(std::clamp(0.5 + 0.45 * std::sin(t * 2.1) + noise(rng), 0.0, 1.0));
        curves[1].push_back(std::clamp(0.3 + 0.3 * std::sin(t * 5.3 + 1) + noise(rng), 0.0, 1.0));
    }
    for (double tolerance : {1e-3, 2e-5, 0.0}) {
        for (FitMode mode : {FitMode::Linear, FitMode::None, FitMode::Hermite}) {
            INFO(tolerance << " " << fitModeName(mode));
            auto fit = fitClipStored("take", times, curves, mode, tolerance, 60, true);
            REQUIRE(fit.ok());
            Clip stored = fit.value().clip;
            std::vector<float> out = stored.values;
            if (mode == FitMode::Hermite)
                for (auto* v : {&stored.inTangents, &stored.outTangents}) out.insert(out.end(), v->begin(), v->end());
            const WeightStorage s = stored.floatOutputs ? WeightStorage{} : chooseWeightStorage(out);
            for (auto* v : {&stored.values, &stored.inTangents, &stored.outTangents})
                for (float& x : *v) x = storedWeight(x, s);
            size_t wt = 0;
            double at = 0;
            const double e = clipError(stored, times, curves, wt, at);
            // Within the tolerance, or (tolerance 0) within what the float keys themselves keep.
            auto plain = fitClip("take", times, curves, mode, tolerance, 60);
            REQUIRE(plain.ok());
            CHECK(e <= std::max(tolerance, plain.value().report.maxError) + 1e-12);
            CHECK(fit.value().report.maxError == Approx(e).margin(1e-9));
            CHECK(fit.value().report.tolerance == tolerance);
            if (tolerance == 1e-3 && mode != FitMode::Hermite) CHECK(s.normalized());  // room to spare
            if (tolerance == 0.0) CHECK(!s.normalized());  // no room: float
        }
    }
}
