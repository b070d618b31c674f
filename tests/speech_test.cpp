// Speech in (docs/speech.md): the readers on files built from each format's documented layout, the
// viseme -> target tables and map overrides, coarticulation (midpoints, closures, silence, rate),
// the fitted clip's error, and every malformed file refused with its file and line or JSON pointer.
#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace morphkit;

namespace {

std::string g(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

Result<SpeechTrack> parse(const std::string& text, SpeechFormat format = SpeechFormat::Auto) {
    Diagnostics diag;
    return parseSpeech(text, "line.txt", format, Limits{}, diag);
}

// Rhubarb's three outputs of one recording: X, D, C, B, X cues, the sound ending at 0.47 s.
const char* const kRhubarbTsv = "0.00\tX\n0.05\tD\n0.27\tC\n0.31\tB\n0.43\tX\n0.47\tX\n";
const char* const kRhubarbJson = R"({
  "metadata": { "soundFile": "hello.wav", "duration": 0.47 },
  "mouthCues": [
    { "start": 0.00, "end": 0.05, "value": "X" },
    { "start": 0.05, "end": 0.27, "value": "D" },
    { "start": 0.27, "end": 0.31, "value": "C" },
    { "start": 0.31, "end": 0.43, "value": "B" },
    { "start": 0.43, "end": 0.47, "value": "X" }
  ]
})";
const char* const kRhubarbXml = R"(<?xml version="1.0" encoding="utf-8"?>
<rhubarbResult>
  <metadata>
    <soundFile>hello.wav</soundFile>
    <duration>0.47</duration>
  </metadata>
  <mouthCues>
    <mouthCue start="0.00" end="0.05">X</mouthCue>
    <mouthCue start="0.05" end="0.27">D</mouthCue>
    <mouthCue start="0.27" end="0.31">C</mouthCue>
    <mouthCue start="0.31" end="0.43">B</mouthCue>
    <mouthCue start="0.43" end="0.47">X</mouthCue>
  </mouthCues>
</rhubarbResult>
)";

// Polly's speech marks for "Mary had": sentence, word and ssml lines between the visemes.
const char* const kPolly =
    "{\"time\":0,\"type\":\"sentence\",\"start\":0,\"end\":8,\"value\":\"Mary had\"}\n"
    "{\"time\":6,\"type\":\"word\",\"start\":0,\"end\":4,\"value\":\"Mary\"}\n"
    "{\"time\":6,\"type\":\"viseme\",\"value\":\"p\"}\n"
    "{\"time\":73,\"type\":\"viseme\",\"value\":\"E\"}\n"
    "{\"time\":180,\"type\":\"viseme\",\"value\":\"r\"}\n"
    "{\"time\":292,\"type\":\"viseme\",\"value\":\"i\"}\n"
    "{\"time\":340,\"type\":\"ssml\",\"start\":10,\"end\":25,\"value\":\"here\"}\n"
    "{\"time\":373,\"type\":\"word\",\"start\":5,\"end\":8,\"value\":\"had\"}\n"
    "{\"time\":373,\"type\":\"viseme\",\"value\":\"k\"}\n"
    "{\"time\":460,\"type\":\"viseme\",\"value\":\"a\"}\n"
    "{\"time\":545,\"type\":\"viseme\",\"value\":\"t\"}\n"
    "{\"time\":610,\"type\":\"viseme\",\"value\":\"sil\"}\n";

// An Azure blend-shape frame: 55 values (52 ARKit shapes, then the three rolls); jawOpen (17) at `jaw`.
std::string azureFrame(double jaw) {
    std::string f = "[";
    for (int i = 0; i < 55; ++i) f += (i ? "," : "") + g(i == 17 ? jaw : i >= 52 ? 0.3 : 0.01);
    return f + "]";
}

// The Animation member as the SDK delivers it: a JSON string.
std::string animation(int frameIndex, const std::vector<std::string>& frames) {
    std::string shapes;
    for (const auto& f : frames) shapes += (shapes.empty() ? "" : ",") + f;
    std::string inner = "{\"FrameIndex\":" + std::to_string(frameIndex) + ",\"BlendShapes\":[" + shapes + "]}";
    std::string quoted;
    for (char c : inner) quoted += c == '"' ? std::string("\\\"") : std::string(1, c);
    return "\"" + quoted + "\"";
}

std::vector<std::string> arkitRig() {
    return {"jawOpen",       "mouthFunnel",   "mouthPucker",      "mouthSmile_L",       "mouthSmile_R",
            "mouthStretch_L", "mouthStretch_R", "mouthLowerDown_L", "mouthLowerDown_R",    "mouthPress_L",
            "mouthPress_R",   "mouthRollLower", "mouthRollUpper",   "eyeBlink_L",          "eyeBlink_R"};
}

size_t indexOf(const std::vector<std::string>& names, const std::string& n) {
    return size_t(std::find(names.begin(), names.end(), n) - names.begin());
}

std::string writeTemp(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / "morphkit_speech_test";
    std::filesystem::create_directories(dir);
    const auto path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

double weightAt(const SpeechCurves& c, size_t target, double t) {
    const size_t j = size_t(std::lower_bound(c.times.begin(), c.times.end(), t - 1e-9) - c.times.begin());
    return c.curves[target][j];
}

}  // namespace

TEST_CASE("Rhubarb TSV, JSON and XML give the same cues; the TSV's last line marks the end", "[speech]") {
    auto tsv = parse(kRhubarbTsv), json = parse(kRhubarbJson), xml = parse(kRhubarbXml);
    REQUIRE(tsv);
    REQUIRE(json);
    REQUIRE(xml);
    CHECK(tsv.value().format == SpeechFormat::RhubarbTsv);
    CHECK(json.value().format == SpeechFormat::RhubarbJson);
    CHECK(xml.value().format == SpeechFormat::RhubarbXml);
    for (const auto* t : {&tsv.value(), &json.value(), &xml.value()}) {
        REQUIRE(t->cues.size() == 5);  // six TSV lines: the last one only ends the fifth cue
        CHECK(t->set == VisemeSet::Rhubarb);
        CHECK(t->cues[1].value == "D");
        CHECK(t->cues[1].start == Approx(0.05));
        CHECK(t->cues[1].end == Approx(0.27));
        CHECK(t->cues.back().value == "X");
        CHECK(t->cues.back().end == Approx(0.47));
    }
    CHECK(tsv.value().cues[2].line == 3);
    CHECK(xml.value().cues[2].line == 10);
    CHECK(json.value().cues[2].pointer == "/mouthCues/2");
}

TEST_CASE("Polly speech marks: viseme lines only, milliseconds to seconds, each until the next", "[speech]") {
    auto track = parse(kPolly);
    REQUIRE(track);
    const SpeechTrack& t = track.value();
    CHECK(t.format == SpeechFormat::Polly);
    CHECK(t.skippedMarks == 4);  // sentence, two words, ssml
    REQUIRE(t.cues.size() == 8);
    CHECK(t.cues[0].value == "p");
    CHECK(t.cues[0].start == Approx(0.006));
    CHECK(t.cues[0].end == Approx(0.073));
    CHECK(t.cues[0].line == 3);
    CHECK(t.cues[4].line == 9);
    CHECK(t.cues.back().value == "sil");
    CHECK(t.cues.back().end == Approx(0.71));  // the last mark lasts 0.1 s
}

TEST_CASE("Azure viseme IDs: AudioOffset in 100-ns ticks", "[speech]") {
    auto track = parse(R"([{"AudioOffset": 500000, "VisemeId": 0}, {"AudioOffset": 1000000, "VisemeId": 21},
                           {"audioOffset": 1875000, "visemeId": 2}, {"AudioOffset": 3250000, "VisemeId": 0}])");
    REQUIRE(track);
    const SpeechTrack& t = track.value();
    CHECK(t.format == SpeechFormat::Azure);
    CHECK_FALSE(t.frames);
    REQUIRE(t.cues.size() == 4);
    CHECK(t.cues[0].start == Approx(0.05));
    CHECK(t.cues[1].value == "21");
    CHECK(t.cues[1].start == Approx(0.1));
    CHECK(t.cues[1].end == Approx(0.1875));
    CHECK(t.cues[2].pointer == "/2");
    CHECK(t.cues[3].end == Approx(0.425));
}

TEST_CASE("Azure blend-shape frames: 60 fps from FrameIndex, rolls ignored with one warning, length mismatch warned",
          "[speech]") {
    const std::string text = "[{\"AudioOffset\": 0, \"VisemeId\": 0, \"Animation\": " +
                             animation(0, {azureFrame(0), azureFrame(0.2), azureFrame(0.5)}) +
                             "}, {\"AudioOffset\": 500000, \"VisemeId\": 2, \"Animation\": " +
                             animation(3, {azureFrame(0.6), azureFrame(0.4)}) +
                             "}, {\"AudioOffset\": 10000000, \"VisemeId\": 0, \"Animation\": \"\"}]";
    Diagnostics diag;
    auto track = parseSpeech(text, "azure.json", SpeechFormat::Auto, Limits{}, diag);
    REQUIRE(track);
    REQUIRE(track.value().frames);
    const CaptureTake& take = *track.value().frames;
    REQUIRE(take.times.size() == 5);
    CHECK(take.times[3] == Approx(3.0 / 60));
    REQUIRE(take.channels.size() == 52);
    CHECK(take.channels[17].name == "jawOpen");
    CHECK(take.channels[17].values[3] == Approx(0.6));
    // The events run to 1 s; the frames cover 5 / 60 s: a frame count not matching the audio length.
    size_t rolls = 0, lengths = 0;
    for (const auto& w : diag.warnings) {
        rolls += w.message.find("headRoll, leftEyeRoll, rightEyeRoll ignored") != std::string::npos;
        lengths += w.message.find("5 blend-shape frames last 0.0833") != std::string::npos;
    }
    CHECK(rolls == 1);
    CHECK(lengths == 1);

    // Through the capture mapping and fitter onto an ARKit rig: jawOpen follows the frames.
    const std::string path = writeTemp("azure.json", text);
    Diagnostics d2;
    CaptureOptions fit;
    auto clip = loadSpeechClip(path, "", arkitRig(), SpeechOptions{}, fit, Limits{}, d2);
    REQUIRE(clip);
    CHECK(clip.value().cues == 5);
    CHECK(clip.value().fitted.report.maxError <= fit.tolerance);
    CHECK(std::find(clip.value().driven.begin(), clip.value().driven.end(), 0) != clip.value().driven.end());
}

TEST_CASE("Speech readers refuse bad input naming the file and the line or JSON pointer", "[speech][errors]") {
    auto fails = [](const std::string& text, int line, const std::string& what) {
        auto r = parse(text);
        REQUIRE_FALSE(r);
        INFO(r.error().message);
        CHECK(r.error().kind == ErrorKind::Input);
        CHECK(r.error().file == "line.txt");
        CHECK(r.error().line == line);
        CHECK(r.error().message.find(what) != std::string::npos);
    };
    fails("0.00\tX\n0.10\tD\n0.20\tZ\n0.30\tX\n", 3, "unknown rhubarb viseme 'Z'");
    fails("0.00\tX\n0.10\tD\n0.20\tZ\n", 3, "unknown Rhubarb shape 'Z'");  // the end line's letter too
    fails("0.00\tX\n0.20\tD\n0.10\tC\n0.30\tX\n", 3, "times go backwards");
    fails("{\"time\":0,\"type\":\"viseme\",\"value\":\"p\"}\n{\"time\":50,\"type\":\"viseme\",\"value\":\"Q\"}\n", 2,
          "unknown polly viseme 'Q'");
    fails("{\"time\":90,\"type\":\"viseme\",\"value\":\"p\"}\n{\"time\":50,\"type\":\"viseme\",\"value\":\"a\"}\n", 2,
          "times go backwards");
    fails("{\"time\":0,\"type\":\"sentence\",\"value\":\"Hi\"}\n{\"time\":6,\"type\":\"word\",\"value\":\"Hi\"}\n", 1,
          "no viseme events");
    fails("[{\"AudioOffset\": 0, \"VisemeId\": 22}]", 0, "/0: unknown azure viseme '22'");
    fails("[{\"AudioOffset\": 900, \"VisemeId\": 1}, {\"AudioOffset\": 100, \"VisemeId\": 2}]", 0, "/1: viseme '2'");
    fails("[]", 1, "no viseme events");
    fails(R"({"mouthCues": [{"start": 0, "end": 0.2, "value": "A"}, {"start": 0.1, "end": 0.3, "value": "B"}]})", 0,
          "/mouthCues/1: cue 'B' starts at 0.1 s, before the previous cue ends");
    fails("<rhubarbResult><mouthCues>\n<mouthCue start=\"0\" end=\"0.1\">A</mouthCue>\n<mouthCue start=\"0.1\" "
          "end=\"0.2\">Q</mouthCue>\n</mouthCues></rhubarbResult>",
          3, "unknown rhubarb viseme 'Q'");
    const std::string shortFrame = "[{\"AudioOffset\": 0, \"VisemeId\": 0, \"Animation\": " +
                                   animation(0, {azureFrame(0), "[0.1, 0.2]"}) + "}]";
    fails(shortFrame, 0, "/0/Animation/BlendShapes/1: frame 1 has 2 values, not 55");
}

TEST_CASE("Viseme tables: a rig's own viseme targets first, else ARKit mixes; a map overrides", "[speech]") {
    auto track = parse(kRhubarbTsv);
    REQUIRE(track);
    Diagnostics diag;
    // Oculus viseme targets, named with a prefix and other case: the capture name rules find them.
    const std::vector<std::string> oculus{"Head.Viseme_aa", "viseme_E", "viseme_kk", "viseme_SS", "viseme_sil"};
    auto m = mapSpeech(track.value(), oculus, nullptr, false, diag);
    REQUIRE(m);
    CHECK(m.value().poses.at("D") == SpeechPose{{0, 1.0}});
    CHECK(m.value().poses.at("C") == SpeechPose{{1, 1.0}});
    CHECK(m.value().poses.at("B") == SpeechPose{{2, 0.5}, {3, 0.5}});
    CHECK(m.value().poses.at("X") == SpeechPose{{4, 1.0}});

    const auto rig = arkitRig();
    auto a = mapSpeech(track.value(), rig, nullptr, false, diag);
    REQUIRE(a);
    const SpeechPose& d = a.value().poses.at("D");  // D -> aa -> jawOpen 0.6, mouthFunnel 0.1, mouthLowerDown 0.15
    CHECK(d == SpeechPose{{indexOf(rig, "jawOpen"), 0.6},
                          {indexOf(rig, "mouthFunnel"), 0.1},
                          {indexOf(rig, "mouthLowerDown_L"), 0.15},
                          {indexOf(rig, "mouthLowerDown_R"), 0.15}});
    CHECK(a.value().poses.at("X").empty());
    // Eyes are never driven by visemes.
    CHECK(std::find(a.value().driven.begin(), a.value().driven.end(), indexOf(rig, "eyeBlink_L")) == a.value().driven.end());

    auto map = parseSpeechMap(R"({"rhubarb": {"D": {"jawOpen": 0.9}}, "oculus": {"E": "mouthSmile_L"}})", "map.json");
    REQUIRE(map);
    auto o = mapSpeech(track.value(), rig, &map.value(), false, diag);
    REQUIRE(o);
    CHECK(o.value().poses.at("D") == SpeechPose{{indexOf(rig, "jawOpen"), 0.9}});
    CHECK(o.value().poses.at("C") == SpeechPose{{indexOf(rig, "mouthSmile_L"), 1.0}});
}

TEST_CASE("Speech map: unknown target warns (error with strict); bad keys and no driven target are errors",
          "[speech][errors]") {
    auto track = parse(kRhubarbTsv);
    REQUIRE(track);
    auto map = parseSpeechMap(R"({"rhubarb": {"D": {"jawOpn": 0.9, "jawOpen": 0.5}}})", "map.json");
    REQUIRE(map);
    Diagnostics diag;
    auto lax = mapSpeech(track.value(), arkitRig(), &map.value(), false, diag);
    REQUIRE(lax);
    CHECK(lax.value().poses.at("D") == SpeechPose{{0, 0.5}});
    bool warned = false;
    for (const auto& w : diag.warnings)
        warned = warned || (w.file == "map.json" && w.message.find("/rhubarb/D: target 'jawOpn' is not in the rig") !=
                                                        std::string::npos);
    CHECK(warned);
    auto strict = mapSpeech(track.value(), arkitRig(), &map.value(), true, diag);
    REQUIRE_FALSE(strict);
    CHECK(strict.error().file == "map.json");
    CHECK(strict.error().message.find("{strict}: /rhubarb/D: target 'jawOpn'") != std::string::npos);

    auto badKey = parseSpeechMap(R"({"rhubarb": {"Q": "jawOpen"}})", "map.json");
    REQUIRE_FALSE(badKey);
    CHECK(badKey.error().message.find("/rhubarb/Q: 'Q' is not a rhubarb viseme") != std::string::npos);
    auto badSchema = parseSpeechMap(R"({"rhubarb": {"A": 3}})", "map.json");
    REQUIRE_FALSE(badSchema);
    CHECK(badSchema.error().message.find("/rhubarb/A") != std::string::npos);

    auto none = mapSpeech(track.value(), {"foo", "bar"}, nullptr, false, diag);
    REQUIRE_FALSE(none);
    CHECK(none.error().file == "line.txt");
    CHECK(none.error().line == 1);
    CHECK(none.error().message.find("drives no target") != std::string::npos);
}

TEST_CASE("Coarticulation: full weight mid-cue, closures reach it however short, silence relaxes to 0, no pops",
          "[speech]") {
    // Rhubarb: rest, a long D, a 30 ms closure A (shorter than the attack), a long F, then silence.
    auto track = parse("0.00\tX\n0.20\tD\n0.50\tA\n0.53\tF\n0.90\tX\n1.30\tX\n");
    REQUIRE(track);
    const auto rig = arkitRig();
    Diagnostics diag;
    auto m = mapSpeech(track.value(), rig, nullptr, false, diag);
    REQUIRE(m);
    const SpeechOptions options;
    const SpeechCurves c = speechCurves(track.value(), m.value(), rig.size(), options);
    const size_t jaw = indexOf(rig, "jawOpen"), press = indexOf(rig, "mouthPress_L"), pucker = indexOf(rig, "mouthPucker");
    CHECK(weightAt(c, jaw, 0.35) == Approx(0.6));     // D's midpoint: aa's jawOpen
    CHECK(weightAt(c, press, 0.515) == Approx(0.6));  // the closure's midpoint: PP's full mouthPress
    CHECK(weightAt(c, pucker, 0.715) == Approx(0.8)); // F's midpoint: U's pucker
    CHECK(weightAt(c, jaw, 0.10) == 0.0);             // rest before
    CHECK(weightAt(c, jaw, 1.0) == 0.0);              // silence after the release
    CHECK(weightAt(c, pucker, 1.0) == 0.0);
    // Weights within [0, 1]; the fastest change is bounded by the narrowest crossfade (a smoothstep's
    // slope is at most 1.5 per width, times the largest weight change across it).
    const auto ramps = cueRamps(track.value(), options);
    double narrowest = 1e9;
    for (const auto& r : ramps) narrowest = std::min({narrowest, r.in, r.out});
    CHECK(narrowest == Approx(0.03));
    for (const auto& curve : c.curves)
        for (size_t j = 0; j < curve.size(); ++j) {
            CHECK(curve[j] >= 0.0);
            CHECK(curve[j] <= 1.0);
            if (j > 0) CHECK(std::abs(curve[j] - curve[j - 1]) <= 1.5 / narrowest * (c.times[j] - c.times[j - 1]) + 1e-9);
        }
}

TEST_CASE("A speech file fits to fewer keys than rows within the tolerance, on the audio's clock", "[speech]") {
    const std::string path = writeTemp("polly.marks", kPolly);
    Diagnostics diag;
    CaptureOptions fit;
    auto clip = loadSpeechClip(path, "", arkitRig(), SpeechOptions{}, fit, Limits{}, diag);
    REQUIRE(clip);
    const FitReport& r = clip.value().fitted.report;
    CHECK(clip.value().fitted.clip.name == "polly");
    CHECK(clip.value().cues == 8);
    CHECK(r.maxError <= fit.tolerance);
    CHECK(r.keys < r.rows);
    CHECK(clip.value().fitted.clip.times.front() == 0.0f);
    // This rig has every ARKit shape these visemes use; on a jaw-only rig one warning lists the rest.
    auto missing = [](const Diagnostics& d) {
        size_t n = 0;
        for (const auto& w : d.warnings) n += w.message.find("ARKit targets of the built-in viseme mixes") != std::string::npos;
        return n;
    };
    CHECK(missing(diag) == 0);
    Diagnostics jawOnly;
    REQUIRE(loadSpeechClip(path, "", {"jawOpen"}, SpeechOptions{}, fit, Limits{}, jawOnly));
    CHECK(missing(jawOnly) == 1);
    // Bad options are usage errors naming the option.
    SpeechOptions bad;
    bad.attack = -1;
    auto refused = loadSpeechClip(path, "", arkitRig(), bad, fit, Limits{}, diag);
    REQUIRE_FALSE(refused);
    CHECK(refused.error().option == "speechAttack");
}

TEST_CASE("A speech clip over another plays the other's weights on the targets it does not drive", "[speech]") {
    const std::string path = writeTemp("hello.tsv", kRhubarbTsv);
    const auto rig = arkitRig();
    const size_t blink = indexOf(rig, "eyeBlink_L"), jaw = indexOf(rig, "jawOpen");
    Clip blinkClip;  // LINEAR: eyeBlink_L 0 -> 1 over 0.4 s, jawOpen at 0.7 (speech wins there)
    blinkClip.name = "blink";
    blinkClip.times = {0.0f, 0.4f};
    blinkClip.values.assign(2 * rig.size(), 0.0f);
    blinkClip.values[rig.size() + blink] = 1.0f;
    blinkClip.values[jaw] = blinkClip.values[rig.size() + jaw] = 0.7f;
    Diagnostics diag;
    CaptureOptions fit;
    auto clip = loadSpeechClip(path, "talk", rig, SpeechOptions{}, fit, Limits{}, diag, &blinkClip);
    REQUIRE(clip);
    const Clip& c = clip.value().fitted.clip;
    auto at = [&](size_t target, double t) {
        std::vector<float> out;
        for (size_t k = 0; k < c.times.size(); ++k) {
            for (size_t i = 0; i < rig.size(); ++i) out.push_back(c.inTangents[k * rig.size() + i]);
            for (size_t i = 0; i < rig.size(); ++i) out.push_back(c.values[k * rig.size() + i]);
            for (size_t i = 0; i < rig.size(); ++i) out.push_back(c.outTangents[k * rig.size() + i]);
        }
        return evaluateSampler(c.times, out, SamplerMode::CubicSpline, rig.size(), target, t);
    };
    CHECK(at(blink, 0.2) == Approx(0.5).margin(fit.tolerance));
    CHECK(at(blink, 0.4) == Approx(1.0).margin(fit.tolerance));
    CHECK(at(jaw, 0.16) == Approx(0.6).margin(fit.tolerance));  // D's midpoint: the speech's jawOpen
}

#include "rig/rig_ops.hpp"

TEST_CASE("combine: the weighted sum of deltas, in double and rounded once; specs and the viseme recipe parse",
          "[speech][rig]") {
    rig::Dense a, b;
    a.positions = {{0.1f, -0.2f, 0.3f}, {1e-7f, 0, 5}};
    b.positions = {{0.7f, 0.25f, -0.3f}, {3, 2, 1}};
    a.normals = a.positions, b.normals = b.positions;
    const rig::Dense c = rig::combineDense({{&a, 0.6}, {&b, -0.25}}, 2, true);
    for (size_t v = 0; v < 2; ++v)
        for (int k = 0; k < 3; ++k) {
            CHECK(c.positions[v][k] == float(0.6 * double(a.positions[v][k]) + -0.25 * double(b.positions[v][k])));
            CHECK(c.normals[v][k] == c.positions[v][k]);
        }
    RigOperations ops;
    RigSpecs specs;
    specs.combines = {"mix=0.6*jawOpen+mouthSmile_L"};
    specs.addVisemes = {"oculus"};
    REQUIRE(addRigSpecs(specs, [](const std::string& k) { return "--" + k; }, ops));
    REQUIRE(ops.combines.size() == 16);
    CHECK(ops.combines[0].terms == std::vector<std::pair<std::string, double>>{{"jawOpen", 0.6}, {"mouthSmile_L", 1.0}});
    CHECK(ops.combines[11].name == "viseme_aa");
    CHECK(ops.combines[11].byRule);
    CHECK(ops.combines[11].terms.front() == std::pair<std::string, double>{"jawOpen", 0.6});
    RigSpecs bad;
    bad.combines = {"mix=x*jawOpen"};
    auto refused = addRigSpecs(bad, [](const std::string& k) { return "--" + k; }, ops);
    REQUIRE_FALSE(refused);
    CHECK(refused.error().option == "combine");
}
