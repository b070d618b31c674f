// Capture takes (docs/capture.md): the three readers, the name mapping, the fit's error bound and key
// counts, and every malformed take refused with its file, line (row) and column.
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace morphkit;

namespace {

// Live Link Face's CSV column order (JawRight before JawLeft, MouthRight before MouthLeft).
const std::vector<std::string> kArkit{
    "EyeBlinkLeft", "EyeLookDownLeft", "EyeLookInLeft", "EyeLookOutLeft", "EyeLookUpLeft", "EyeSquintLeft",
    "EyeWideLeft", "EyeBlinkRight", "EyeLookDownRight", "EyeLookInRight", "EyeLookOutRight", "EyeLookUpRight",
    "EyeSquintRight", "EyeWideRight", "JawForward", "JawRight", "JawLeft", "JawOpen", "MouthClose", "MouthFunnel",
    "MouthPucker", "MouthRight", "MouthLeft", "MouthSmileLeft", "MouthSmileRight", "MouthFrownLeft",
    "MouthFrownRight", "MouthDimpleLeft", "MouthDimpleRight", "MouthStretchLeft", "MouthStretchRight",
    "MouthRollLower", "MouthRollUpper", "MouthShrugLower", "MouthShrugUpper", "MouthPressLeft", "MouthPressRight",
    "MouthLowerDownLeft", "MouthLowerDownRight", "MouthUpperUpLeft", "MouthUpperUpRight", "BrowDownLeft",
    "BrowDownRight", "BrowInnerUp", "BrowOuterUpLeft", "BrowOuterUpRight", "CheekPuff", "CheekSquintLeft",
    "CheekSquintRight", "NoseSneerLeft", "NoseSneerRight", "TongueOut"};
const std::vector<std::string> kRotations{"HeadYaw",    "HeadPitch",    "HeadRoll",    "LeftEyeYaw",  "LeftEyePitch",
                                          "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};

// A smooth, distinct curve per channel: c-th channel at t seconds.
double curve(size_t c, double t) { return 0.5 + 0.45 * std::sin(0.7 * t * (1 + 0.13 * double(c)) + double(c)); }

std::string g(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string timecode(size_t frame, int fps) {
    char buf[32];
    const size_t s = frame / size_t(fps);
    std::snprintf(buf, sizeof buf, "%02zu:%02zu:%02zu:%02zu.000", 10 + s / 3600, (s / 60) % 60, s % 60, frame % size_t(fps));
    return buf;
}

// `rows` rows of a 60 fps Live Link Face take.
std::string liveLinkCsv(size_t rows) {
    std::string text = "Timecode,BlendShapeCount";
    for (const auto& n : kArkit) text += "," + n;
    for (const auto& n : kRotations) text += "," + n;
    text += "\n";
    for (size_t k = 0; k < rows; ++k) {
        text += timecode(k, 60) + ",61";
        for (size_t c = 0; c < kArkit.size(); ++c) text += "," + g(curve(c, double(k) / 60));
        for (size_t r = 0; r < kRotations.size(); ++r) text += ",0.1";
        text += "\r\n";
    }
    return text;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

CaptureTake read(const std::string& text, const CaptureOptions& options = {}, const std::string& path = "take.csv") {
    Diagnostics diag;
    auto take = parseCapture(text, path, options, Limits{}, diag);
    if (!take) FAIL("parse failed: " << take.error().message);
    return take.value();
}

Error refused(const std::string& text, const CaptureOptions& options = {}, const std::string& path = "bad.csv") {
    Diagnostics diag;
    auto take = parseCapture(text, path, options, Limits{}, diag);
    REQUIRE_FALSE(take.ok());
    CHECK(take.error().file == path);
    return take.error();
}

const CaptureChannel& channel(const CaptureTake& take, const std::string& name) {
    for (const auto& c : take.channels)
        if (c.name == name) return c;
    FAIL("no channel " << name);
    return take.channels[0];
}

// Captured rows of a smooth curve sampled at `fps` for `seconds`.
void smooth(double fps, double seconds, size_t channels, std::vector<double>& times,
            std::vector<std::vector<double>>& curves) {
    const size_t rows = size_t(std::lround(seconds * fps)) + 1;
    times.clear();
    curves.assign(channels, {});
    for (size_t k = 0; k < rows; ++k) {
        times.push_back(double(k) / fps);
        for (size_t c = 0; c < channels; ++c) curves[c].push_back(curve(c, times.back()));
    }
}

}  // namespace

TEST_CASE("Live Link Face CSV: channels by name, timecode at the timecode rate, rotations ignored with a warning",
          "[capture]") {
    Diagnostics diag;
    auto parsed = parseCapture(liveLinkCsv(5), "take.csv", {}, Limits{}, diag);
    REQUIRE(parsed.ok());
    const CaptureTake& take = parsed.value();
    CHECK(take.format == CaptureFormat::LiveLinkFace);
    CHECK(take.channels.size() == 52);
    CHECK(take.ignoredColumns == kRotations);
    REQUIRE(diag.warnings.size() == 1);
    CHECK(contains(diag.warnings[0].message, "HeadYaw"));
    REQUIRE(take.times.size() == 5);
    CHECK(take.times[3] == Approx(3.0 / 60).margin(1e-12));
    CHECK(take.startTime == Approx(36000.0).margin(1e-9));
    CHECK(take.fps == 60);
    CHECK(take.lines[0] == 2);
    // JawRight is column 18 and JawLeft column 19: each keeps its own curve.
    CHECK(channel(take, "JawRight").column == 18);
    CHECK(channel(take, "JawLeft").values[2] == Approx(curve(16, 2.0 / 60)).margin(1e-8));
    CHECK(channel(take, "JawRight").values[2] == Approx(curve(15, 2.0 / 60)).margin(1e-8));
    // Sub-frames and --timecode-fps: 00:00:01:15.5 at 30 fps is 1 + 15.5/30 s.
    CaptureOptions o;
    o.timecodeFps = 30;
    const CaptureTake sub = read("Timecode,BlendShapeCount,JawOpen\n00:00:01:00.000,1,0\n00:00:01:15.500,1,1\n", o);
    CHECK(sub.times[1] == Approx(15.5 / 30).margin(1e-12));
}

TEST_CASE("generic CSV: a time column or a frame column with --fps; Audio2Face JSON", "[capture]") {
    const CaptureTake t = read("jawOpen,time,eyeBlink_L\n0,0.5,1\n0.25,0.75,0.5\n0.5,1.0,0\n");
    CHECK(t.format == CaptureFormat::Csv);
    REQUIRE(t.channels.size() == 2);
    CHECK(t.channels[0].name == "jawOpen");
    CHECK(t.times == std::vector<double>{0, 0.25, 0.5});
    CHECK(t.startTime == 0.5);
    CHECK(t.fps == 4);
    CHECK(t.channels[1].values == std::vector<double>{1, 0.5, 0});
    CaptureOptions o;
    o.fps = 30;
    const CaptureTake f = read("frame,jawOpen\n10,0\n11,0.5\n13,1\n", o);
    CHECK(f.times[2] == Approx(3.0 / 30));
    CHECK(f.fps == 30);
    const CaptureTake a = read(R"({"exportFps": 30, "trackPath": "/World/audio", "numPoses": 2, "numFrames": 3,
        "facsNames": ["jawOpen", "browInnerUp"], "weightMat": [[0, 1], [0.5, 0.25], [1, -0.1]]})",
                               {}, "take.json");
    CHECK(a.format == CaptureFormat::Audio2Face);
    CHECK(a.fps == 30);
    CHECK(a.times[2] == Approx(2.0 / 30));
    CHECK(a.channels[1].values == std::vector<double>{1, 0.25, -0.1});  // overshoot kept, never clamped
}

TEST_CASE("trim keeps the rows in [start, end] and restarts the clip at 0", "[capture]") {
    const CaptureTake t = read("time,a\n0,0\n1,1\n2,2\n3,3\n");
    auto cut = trimCapture(t, 0.5, 2);
    REQUIRE(cut.ok());
    CHECK(cut.value().times == std::vector<double>{0, 1});
    CHECK(cut.value().channels[0].values == std::vector<double>{1, 2});
    CHECK(cut.value().startTime == 1);
    CHECK(cut.value().lines[0] == 3);
    auto none = trimCapture(t, 10, 20);
    REQUIRE_FALSE(none.ok());
    CHECK(none.error().kind == ErrorKind::Usage);
}

TEST_CASE("every malformed take is refused with its file, line and column", "[capture]") {
    struct Case {
        const char* text;
        int line;
        const char* column;
    };
    const std::vector<Case> cases{
        {"time,jawOpen\n0,0\n0.1,0.5,7\n", 3, "ragged row"},
        {"time,jawOpen\n0,0\n0.1\n", 3, "'jawOpen'"},
        {"time,jawOpen\n0,0\n0.1,abc\n", 3, "column 'jawOpen': 'abc'"},
        {"time,jawOpen\n0,0\n0.1,nan\n", 3, "column 'jawOpen': 'nan'"},
        {"time,jawOpen\n0,0\n0.1,inf\n", 3, "column 'jawOpen'"},
        {"time,jawOpen\n0,0\n0.1,\n", 3, "column 'jawOpen'"},
        {"time,jawOpen\n0,0\n0.1,1e39\n", 3, "column 'jawOpen'"},
        {"time,jawOpen\n0,0\n0.1,1\n0.1,1\n", 4, "column 'time'"},
        {"time,jawOpen\n0,0\n0.2,1\n0.1,1\n", 4, "column 'time'"},
        {"time,jawOpen\n0,0\nx,1\n", 3, "column 'time'"},
        {"time,jawOpen\n0,0\n1e39,1\n2e39,1\n", 3, "column 'time'"},  // beyond the float seconds glTF stores (it clamped to FLT_MAX)
        {"seconds,jawOpen\n0,0\n0.1,1\n", 1, "'time'"},
        {"time,jawOpen\n", 1, "no rows"},
        {"time,jawOpen\n0,1\n", 2, "single row"},
        {"time,jawOpen,jawOpen\n0,1,1\n1,1,1\n", 1, "column 'jawOpen' appears twice"},
        {"Timecode,BlendShapeCount,JawOpen\n00:00:00:00.000,1,0\n00:00:00:61.000,1,1\n", 3, "column 'Timecode'"},
        {"Timecode,BlendShapeCount,JawOpen\n00:00:00:01.000,1,0\n00:00:00:01.000,1,1\n", 3, "column 'Timecode'"},
    };
    for (const auto& c : cases) {
        INFO(c.text);
        const Error e = refused(c.text);
        CHECK(e.kind == ErrorKind::Input);
        CHECK(e.line == c.line);
        CHECK(contains(e.message, c.column));
    }
    const Error frames = refused("frame,jawOpen\n0,0\n1,1\n");
    CHECK(frames.kind == ErrorKind::Usage);
    CHECK(contains(frames.advice, "{fps}"));
    // Audio2Face: the pointer names the frame and the pose.
    const auto a2f = [](const std::string& mat) {
        return refused(R"({"exportFps": 30, "numFrames": 2, "facsNames": ["jawOpen", "browInnerUp"], "weightMat": )" +
                           mat + "}",
                       {}, "bad.json");
    };
    CHECK(contains(a2f("[[0, 1], [0.5]]").message, "/weightMat/1: frame 1 (ragged row)"));
    CHECK(contains(a2f("[[0, 1], [0.5, \"x\"]]").message, "frame 1, pose 'browInnerUp'"));
    CHECK(contains(a2f("[[0, 1]]").message, "numFrames"));
    CHECK(contains(refused(R"({"exportFps": 30})", {}, "bad.json").message, "numFrames"));
    CHECK(refused("{\"exportFps\": 30,", {}, "bad.json").line == 1);
}

TEST_CASE("automatic mapping: case, separators, prefixes and sides; one channel drives _L and _R", "[capture]") {
    CHECK(canonicalChannelName("EyeBlinkLeft") == canonicalChannelName("eyeBlink_L"));
    CHECK(canonicalChannelName("blendShape1.eyeBlinkLeft") == "eyeblink|l");
    CHECK(canonicalChannelName("face:mouthSmileR") == "mouthsmile|r");
    CHECK(canonicalChannelName("MouthRollUpper") == "mouthrollupper");  // its own last letter is no side
    CHECK(canonicalChannelName("JawLeft") != canonicalChannelName("JawRight"));
    const std::vector<std::string> targets{"browInnerUp_L", "browInnerUp_R", "eyeBlink_L", "jawLeft", "jawRight",
                                           "jawOpen", "cheekPuff"};
    const CaptureTake take = read("time,JawRight,JawLeft,BrowInnerUp,EyeBlinkLeft,EyeBlinkRight,blendShape1.JawOpen\n"
                                  "0,0.1,0.2,0.3,0.4,0.5,0.6\n1,0.1,0.2,0.3,0.4,0.5,0.6\n");
    Diagnostics diag;
    auto mapped = mapCapture(take, targets, nullptr, false, diag);
    REQUIRE(mapped.ok());
    const auto curves = targetCurves(take, mapped.value(), targets.size());
    CHECK(curves[0][0] == 0.3);  // browInnerUp_L <- BrowInnerUp
    CHECK(curves[1][0] == 0.3);  // browInnerUp_R <- BrowInnerUp
    CHECK(curves[2][0] == 0.4);
    CHECK(curves[3][0] == 0.2);  // jawLeft <- JawLeft, whatever the column order
    CHECK(curves[4][0] == 0.1);
    CHECK(curves[5][0] == 0.6);
    CHECK(mapped.value().unmappedChannels == std::vector<std::string>{"EyeBlinkRight"});
    CHECK(mapped.value().undrivenTargets == std::vector<std::string>{"cheekPuff"});
    REQUIRE(diag.warnings.size() == 2);
    CHECK(contains(diag.warnings[0].message, "EyeBlinkRight"));
    CHECK(contains(diag.warnings[1].message, "cheekPuff"));
    Diagnostics strictDiag;
    auto strict = mapCapture(take, targets, nullptr, true, strictDiag);
    REQUIRE_FALSE(strict.ok());
    CHECK(contains(strict.error().message, "EyeBlinkRight"));
    // Two channels that look alike to the rules: an error, not a silent pick.
    const CaptureTake twice = read("time,JawOpen,jaw_open\n0,1,1\n1,1,1\n");
    auto clash = mapCapture(twice, targets, nullptr, false, diag);
    REQUIRE_FALSE(clash.ok());
    CHECK(contains(clash.error().message, "both map to target 'jawOpen'"));
}

TEST_CASE("a map file: gains, ignore, auto off; unknown channels and targets are errors naming the map",
          "[capture]") {
    const std::vector<std::string> targets{"browInnerUp_L", "browInnerUp_R", "jawOpen", "mouthClose"};
    const CaptureTake take = read("time,BrowInnerUp,JawOpen,MouthClose,TongueOut\n0,0.5,0.2,0.1,1\n1,0.5,0.2,0.1,1\n");
    auto map = parseCaptureMap(R"({"channels": {"BrowInnerUp": [{"target": "browInnerUp_L", "gain": 2},
                                   "browInnerUp_R"], "MouthClose": {"target": "jawOpen", "gain": -1}},
                                   "ignore": ["TongueOut"]})",
                               "map.json");
    REQUIRE(map.ok());
    Diagnostics diag;
    auto mapped = mapCapture(take, targets, &map.value(), false, diag);
    REQUIRE(mapped.ok());
    const auto curves = targetCurves(take, mapped.value(), targets.size());
    CHECK(curves[0][0] == 1.0);
    CHECK(curves[1][0] == 0.5);
    CHECK(curves[2][0] == Approx(-0.1));  // the map drives jawOpen; JawOpen's automatic match yields to it
    CHECK(curves[3][0] == 0.0);
    CHECK(mapped.value().ignoredChannels == std::vector<std::string>{"TongueOut"});
    CHECK(mapped.value().unmappedChannels == std::vector<std::string>{"JawOpen"});
    auto noAuto = parseCaptureMap(R"({"auto": false, "channels": {"JawOpen": "jawOpen"}})", "map.json");
    REQUIRE(noAuto.ok());
    auto only = mapCapture(take, targets, &noAuto.value(), false, diag);
    REQUIRE(only.ok());
    CHECK(only.value().drives.size() == 1);
    for (const char* bad : {R"({"channels": {"Nope": "jawOpen"}})", R"({"channels": {"JawOpen": "nope"}})",
                            R"({"ignore": ["Nope"]})"}) {
        auto m = parseCaptureMap(bad, "map.json");
        REQUIRE(m.ok());
        auto r = mapCapture(take, targets, &m.value(), false, diag);
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().file == "map.json");
        CHECK(contains(r.error().message, "unknown"));
    }
    auto schema = parseCaptureMap(R"({"channels": {"JawOpen": {"gain": 2}}})", "map.json");
    REQUIRE_FALSE(schema.ok());
    CHECK(contains(schema.error().message, "/channels/JawOpen"));
    CHECK_FALSE(parseCaptureMap(R"({"chanels": {}})", "map.json").ok());
}

TEST_CASE("fit: the error bound holds at every row, and a smooth 60 fps take needs far fewer keys", "[capture]") {
    std::vector<double> times;
    std::vector<std::vector<double>> curves;
    smooth(60, 10, 8, times, curves);
    for (FitMode mode : {FitMode::Hermite, FitMode::Linear}) {
        for (double tol : {1e-2, 1e-3, 1e-4}) {
            INFO(fitModeName(mode) << " " << tol);
            auto fit = fitClip("c", times, curves, mode, tol, 60);
            REQUIRE(fit.ok());
            const FitReport& r = fit.value().report;
            CHECK(r.rows == times.size());
            CHECK(r.maxError <= tol);
            CHECK(r.keys < r.rows / (mode == FitMode::Linear && tol < 1e-3 ? 1 : 3));
            size_t wt;
            double wtime;
            CHECK(clipError(fit.value().clip, times, curves, wt, wtime) == r.maxError);
        }
    }
    auto hermite = fitClip("c", times, curves, FitMode::Hermite, 1e-3, 60);
    auto linear = fitClip("c", times, curves, FitMode::Linear, 1e-3, 60);
    CHECK(hermite.value().report.keys * 2 < linear.value().report.keys);  // cubic pays for its tangents
    CHECK(hermite.value().clip.interpolation == Interpolation::CubicSpline);
    CHECK(hermite.value().clip.inTangents.size() == hermite.value().report.keys * 8);
    CHECK(hermite.value().clip.inTangents[0] == 0.0f);
    CHECK(hermite.value().clip.outTangents.back() == 0.0f);
}

TEST_CASE("fit none keeps every row exactly; overshoot and steps are never clamped", "[capture]") {
    std::vector<double> times{0, 0.1, 0.2, 0.3, 0.4, 0.5};
    std::vector<std::vector<double>> curves{{0, 1.2, -0.3, 0.5, 0.5, 1}, {0, 0, 1, 1, 0, 0}};
    auto none = fitClip("c", times, curves, FitMode::None, 1e-3, 10);
    REQUIRE(none.ok());
    CHECK(none.value().report.keys == 6);
    CHECK(none.value().clip.interpolation == Interpolation::Linear);
    CHECK(none.value().report.maxError < 1e-6);  // float values, key times rounded toward 0
    CHECK(none.value().clip.values[2] == 1.2f);
    for (FitMode mode : {FitMode::Hermite, FitMode::Linear}) {
        auto fit = fitClip("c", times, curves, mode, 1e-3, 10);
        REQUIRE(fit.ok());
        CHECK(fit.value().report.maxError <= 1e-3);
    }
    CHECK_FALSE(fitClip("c", times, curves, FitMode::Hermite, -1, 10).ok());
    curves[1][3] = 1e39;  // a map gain of 1e30 on a weight of 1e9
    auto huge = fitClip("c", times, curves, FitMode::Hermite, 1e-3, 10);
    REQUIRE_FALSE(huge.ok());
    CHECK(contains(huge.error().message, "row 4 is beyond float range"));
}

// The fitted clip's largest excursion, at `between` points strictly between each pair of rows,
// outside the two rows' range (0 when the played curve stays within every pair of neighbours).
double betweenRowsExcess(const Clip& clip, const std::vector<double>& times,
                         const std::vector<std::vector<double>>& curves, int between) {
    const size_t n = curves.size();
    std::vector<float> output;
    for (size_t k = 0; k < clip.times.size(); ++k) {
        output.insert(output.end(), clip.inTangents.begin() + long(k * n), clip.inTangents.begin() + long((k + 1) * n));
        output.insert(output.end(), clip.values.begin() + long(k * n), clip.values.begin() + long((k + 1) * n));
        output.insert(output.end(), clip.outTangents.begin() + long(k * n), clip.outTangents.begin() + long((k + 1) * n));
    }
    double worst = 0;
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j + 1 < times.size(); ++j)
            for (int m = 1; m < between; ++m) {
                const double t = times[j] + (times[j + 1] - times[j]) * m / between;
                const double v = evaluateSampler(clip.times, output, SamplerMode::CubicSpline, n, i, t);
                const double lo = std::min(curves[i][j], curves[i][j + 1]), hi = std::max(curves[i][j], curves[i][j + 1]);
                worst = std::max({worst, lo - v, v - hi});
            }
    return worst;
}

TEST_CASE("fit hermite: between rows the curve stays within the neighbouring rows' range (blinks from rest)",
          "[capture]") {
    // A lid at rest (exactly 0), closing in 3 rows, held, opening in 10; and the same blink on a
    // raised base (monotone rises and falls between plateaus), 60 rows per second.
    std::vector<double> times;
    std::vector<std::vector<double>> curves(2);
    for (int k = 0; k <= 240; ++k) {
        const double t = k / 60.0;
        double v = 0;
        for (double b : {0.4, 1.3, 1.75, 2.9, 3.4}) {
            const double u = t - b;
            if (u > 0 && u < 0.05) v = 1 - std::cos(u / 0.05 * M_PI / 2);
            else if (u >= 0.05 && u < 0.1) v = 1;
            else if (u >= 0.1 && u < 0.27) v = std::pow(std::cos((u - 0.1) / 0.17 * M_PI / 2), 2);
        }
        times.push_back(t);
        curves[0].push_back(std::round(v * 1e4) / 1e4);
        curves[1].push_back(std::round((0.31 + 0.6 * v) * 1e4) / 1e4);
    }
    for (double tol : {1e-3, 1e-2}) {
        INFO("tolerance " << tol);
        auto fit = fitClip("c", times, curves, FitMode::Hermite, tol, 60);
        REQUIRE(fit.ok());
        CHECK(fit.value().report.maxError <= tol);
        CHECK(betweenRowsExcess(fit.value().clip, times, curves, 16) <= tol + 1e-6);
        CHECK(fit.value().report.keys < times.size() / 2);
    }
}

TEST_CASE("fit speed: a minute of 60 fps, 52-channel capture well under a second (informative)", "[capture][speed]") {
    std::vector<double> times;
    std::vector<std::vector<double>> curves;
    smooth(60, 60, 52, times, curves);
    const auto start = std::chrono::steady_clock::now();
    auto fit = fitClip("c", times, curves, FitMode::Hermite, 1e-3, 60);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    REQUIRE(fit.ok());
    CHECK(fit.value().report.maxError <= 1e-3);
    WARN("hermite fit of 3601 rows x 52: " << fit.value().report.keys << " keys in " << seconds << " s");
}

TEST_CASE("loadCaptureClip: a take on disk to a fitted clip named after the file stem", "[capture]") {
    const auto dir = std::filesystem::temp_directory_path() / "morphkit-capture-test";
    std::filesystem::create_directories(dir);
    const auto file = dir / "smile_take.csv";
    std::ofstream(file) << liveLinkCsv(120);
    Diagnostics diag;
    std::vector<std::string> targets{"jawOpen", "jawLeft", "browInnerUp_L", "browInnerUp_R"};
    auto clip = loadCaptureClip(file.string(), "", targets, CaptureOptions{}, Limits{}, diag);
    REQUIRE(clip.ok());
    CHECK(clip.value().fitted.clip.name == "smile_take");
    CHECK(clip.value().fitted.report.maxError <= 1e-3);
    CHECK(clip.value().fitted.report.keys < 60);
    CHECK(clip.value().fitted.clip.fps == 60);
    CaptureOptions bad;
    bad.tolerance = -1;
    CHECK_FALSE(loadCaptureClip(file.string(), "", targets, bad, Limits{}, diag).ok());
    std::filesystem::remove_all(dir);
}

TEST_CASE("timeline capture clips: resolved next to the timeline, in file order; capture fields elsewhere refused",
          "[capture]") {
    const std::vector<std::string> targets{"jawOpen"};
    auto t = parseTimeline(R"({"clips": [
        {"name": "a", "interpolation": "linear", "keys": [{"frame": 0, "weights": {}}, {"frame": 1, "weights": {}}]},
        {"name": "b", "capture": "takes/b.csv", "fit": "linear", "fitTolerance": 0.01, "trim": [1, 2],
         "timecodeFps": 30, "fps": 25, "strict": true, "captureFormat": "csv", "captureMap": "map.json"}]})",
                           "/tmp/tl/timeline.json", targets);
    REQUIRE(t.ok());
    REQUIRE(t.value().clips.size() == 1);
    REQUIRE(t.value().captures.size() == 1);
    const TimelineCapture& c = t.value().captures[0];
    CHECK(c.position == 1);
    CHECK(c.name == "b");
    CHECK(c.path == "/tmp/tl/takes/b.csv");
    CHECK(c.options.mapPath == "/tmp/tl/map.json");
    CHECK(c.options.fit == FitMode::Linear);
    CHECK(c.options.tolerance == 0.01);
    CHECK(c.options.trim);
    CHECK(c.options.trimEnd == 2);
    CHECK(c.options.timecodeFps == 30);
    CHECK(c.options.fps == 25);
    CHECK(c.options.strict);
    CHECK(c.options.format == CaptureFormat::Csv);
    auto outside = parseTimeline(R"({"clips": [{"name": "b", "capture": "../b.csv"}]})", "/tmp/tl/timeline.json", targets);
    REQUIRE_FALSE(outside.ok());
    CHECK(contains(outside.error().message, "/clips/0/capture"));
    auto misplaced = parseTimeline(R"({"clips": [{"name": "a", "interpolation": "linear", "fit": "none",
        "keys": [{"frame": 0, "weights": {}}, {"frame": 1, "weights": {}}]}]})", "tl.json", targets);
    REQUIRE_FALSE(misplaced.ok());
    CHECK(contains(misplaced.error().message, "/clips/0/fit"));
    CHECK_FALSE(parseTimeline(R"({"clips": [{"name": "b", "capture": "b.csv", "interpolation": "linear"}]})", "tl.json",
                              targets).ok());
}

TEST_CASE("CSV details: byte order mark, quotes, blank lines, CR LF; rows bounded by limits.maxKeys", "[capture]") {
    const CaptureTake t = read("\xEF\xBB\xBFtime,\"jaw, open\",\"say \"\"hi\"\"\"\r\n\r\n0,1,2\r\n\r\n1,3,4\r\n");
    REQUIRE(t.channels.size() == 2);
    CHECK(t.channels[0].name == "jaw, open");
    CHECK(t.channels[1].name == "say \"hi\"");
    CHECK(t.channels[1].values == std::vector<double>{2, 4});
    CHECK(t.lines == std::vector<int>{3, 5});
    Limits small;
    small.maxKeys = 2;
    Diagnostics diag;
    auto many = parseCapture("time,a\n0,0\n1,1\n2,2\n", "big.csv", {}, small, diag);
    REQUIRE_FALSE(many.ok());
    CHECK(many.error().line == 4);
    CHECK(contains(many.error().message, "more than 2 rows"));
    Limits narrow;
    narrow.maxCaptureColumns = 3;
    auto wide = parseCapture("time,a,b,c\n0,0,0,0\n1,1,1,1\n", "wide.csv", {}, narrow, diag);
    REQUIRE_FALSE(wide.ok());
    CHECK(wide.error().line == 1);
    CHECK(contains(wide.error().message, "more than 3 columns"));
    CHECK(parseCapture("time,a,b\n0,0,0\n1,1,1\n", "ok.csv", {}, narrow, diag).ok());
    auto wideA2f = parseCapture(R"({"exportFps": 30, "numFrames": 0, "facsNames": ["a", "b", "c", "d"], "weightMat": []})",
                                "wide.json", {}, narrow, diag);
    REQUIRE_FALSE(wideA2f.ok());
    CHECK(contains(wideA2f.error().message, "4 poses, more than the limit of 3"));
    const Error extra = refused("time,a\n0,0\n1,1,2,3,4\n");
    CHECK(contains(extra.message, "ragged row: more than 2 fields, the header has 2"));
    auto frames = parseCapture(R"({"exportFps": 30, "numFrames": 3, "facsNames": ["a"], "weightMat": [[0], [1], [2]]})",
                               "big.json", {}, small, diag);
    REQUIRE_FALSE(frames.ok());
    CHECK(contains(frames.error().message, "3 frames, more than the limit"));
}
