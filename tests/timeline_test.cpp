// Timeline files: what parses, and that every malformed file is refused with its JSON pointer and value.
#include "morphkit/morphkit.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kEkman{"anger", "disgust", "fear", "happiness", "sadness", "surprise"};
const fs::path kRoot = fixtures::kSourceDir;  // the repository

std::string readAll(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// The error of a timeline that must be refused.
Error refused(const std::string& json) {
    auto t = parseTimeline(json, "bad.json", kEkman);
    REQUIRE_FALSE(t.ok());
    CHECK(t.error().file == "bad.json");
    CHECK(t.error().kind == ErrorKind::Input);
    return t.error();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const char* const kTwoKeys = R"("keys": [{"frame": 0, "weights": {}}, {"frame": 12, "weights": {"anger": 1}}])";

}  // namespace

TEST_CASE("the issue's example timeline parses into keys in seconds with full poses") {
    auto t = parseTimeline(R"({"fps": 24, "clips": [
        {"name": "smile", "interpolation": "hermite",
         "keys": [{"frame": 0, "weights": {}}, {"frame": 24, "weights": {"happiness": 1}}]},
        {"name": "tour", "interpolation": "hermite",
         "sequence": [{"to": "happiness", "frames": 12, "hold": 12}, {"to": "surprise", "frames": 12, "hold": 12},
                      {"to": {}, "frames": 12}]}]})",
                           "t.json", kEkman);
    REQUIRE(t.ok());
    const auto& clips = t.value().clips;
    REQUIRE(clips.size() == 2);
    CHECK(clips[0].curve == Curve::Hermite);
    CHECK(clips[0].keys[1].time == 1.0);
    CHECK(clips[0].keys[1].weights == std::vector<double>{0, 0, 0, 1, 0, 0});
    // neutral@0, happiness@12, @24 (hold), surprise@36, @48 (hold), neutral@60
    const auto& tour = clips[1].keys;
    REQUIRE(tour.size() == 6);
    const double frames[] = {0, 12, 24, 36, 48, 60};
    for (size_t k = 0; k < 6; ++k) CHECK(tour[k].frame == frames[k]);
    CHECK(tour[2].weights == tour[1].weights);
    CHECK(tour[4].weights == std::vector<double>{0, 0, 0, 0, 0, 1});
    CHECK(tour[5].weights == std::vector<double>(6, 0.0));
}

TEST_CASE("keys take time in seconds, fps defaults to 24, sequences take from and start") {
    auto t = parseTimeline(R"({"clips": [
        {"name": "a", "interpolation": "linear", "keys": [{"time": 0.5, "weights": {"fear": 0.25}}, {"frame": 36, "weights": {}}]},
        {"name": "b", "interpolation": "step", "from": {"anger": 0.5}, "start": 6, "sequence": [{"to": "fear", "frames": 6}]}]})",
                           "t.json", kEkman);
    REQUIRE(t.ok());
    CHECK(t.value().fps == 24.0);
    CHECK(t.value().clips[0].keys[0].frame == 12.0);
    CHECK(t.value().clips[0].keys[0].weights[2] == 0.25);
    const auto& b = t.value().clips[1].keys;
    CHECK(b[0].time == 0.25);
    CHECK(b[0].weights[0] == 0.5);
    CHECK(b[1].frame == 12.0);
}

TEST_CASE("bad JSON: the file, line and column") {
    const Error e = refused("{\n  \"clips\": [\n    {\"name\": \"a\" \"interpolation\": \"linear\"}\n  ]\n}");
    CHECK(e.line == 3);
    CHECK(contains(e.message, "column"));
    CHECK(contains(e.message, "not valid JSON"));
}

TEST_CASE("schema violations name the JSON pointer and the offending value") {
    Error e = refused(R"({"clips": [{"name": "a", "interpolation": "smooth", )" + std::string(kTwoKeys) + "}]}");
    CHECK(contains(e.message, "/clips/0/interpolation"));
    CHECK(contains(e.message, "\"smooth\""));
    e = refused(R"({"clips": [{"name": "a", "interpolation": "linear", "keys": [{"frame": 0, "weights": {}}, {"frame": -2, "weights": {}}]}]})");
    CHECK(contains(e.message, "/clips/0/keys/1/frame"));
    CHECK(contains(e.message, "-2"));
    e = refused(R"({"clips": [{"name": "a", "interpolation": "linear", "keys": [{"frame": 0, "weights": {}}, {"frame": 2, "weights": {"anger": "lots"}}]}]})");
    CHECK(contains(e.message, "/clips/0/keys/1/weights/anger"));
    CHECK(contains(e.message, "\"lots\""));
    e = refused(R"({"fps": 24, "clips": [{"name": "a", "interpolation": "linear", "sequence": [{"to": "anger", "frames": 0}]}]})");
    CHECK(contains(e.message, "/clips/0/sequence/0/frames"));
}

TEST_CASE("fps <= 0, no clips and a clip with both or neither of keys / sequence are refused") {
    CHECK(contains(refused(R"({"fps": 0, "clips": [{"name": "a", "interpolation": "linear", )" + std::string(kTwoKeys) + "}]}").message, "/fps"));
    CHECK(contains(refused(R"({"fps": -24, "clips": [{"name": "a", "interpolation": "linear", )" + std::string(kTwoKeys) + "}]}").message, "-24"));
    CHECK(contains(refused(R"({"clips": []})").message, "/clips"));
    CHECK(contains(refused(R"({"clips": [{"name": "a", "interpolation": "linear"}]})").message, "/clips/0"));
    CHECK(contains(refused(R"({"clips": [{"name": "a", "interpolation": "linear", "keys": [{"frame": 0, "weights": {}}]}]})").message, "/clips/0/keys"));
}

TEST_CASE("unknown target names are refused wherever they appear") {
    Error e = refused(R"({"clips": [{"name": "a", "interpolation": "linear", "keys": [{"frame": 0, "weights": {}}, {"frame": 2, "weights": {"hapiness": 1}}]}]})");
    CHECK(contains(e.message, "/clips/0/keys/1/weights/hapiness"));
    CHECK(contains(e.message, "hapiness"));
    CHECK(contains(e.advice, "happiness"));
    e = refused(R"({"clips": [{"name": "a", "interpolation": "hermite", "sequence": [{"to": "joy", "frames": 12}]}]})");
    CHECK(contains(e.message, "/clips/0/sequence/0/to"));
    CHECK(contains(e.message, "\"joy\""));
    e = refused(R"({"clips": [{"name": "a", "interpolation": "hermite", "from": {"joy": 1}, "sequence": [{"to": "fear", "frames": 12}]}]})");
    CHECK(contains(e.message, "/clips/0/from/joy"));
    e = refused(R"({"clips": [{"name": "a", "interpolation": "cubic", "keys": [{"frame": 0, "weights": {}, "out": {"joy": 1}}, {"frame": 2, "weights": {}}]}]})");
    CHECK(contains(e.message, "/clips/0/keys/0/out/joy"));
}

TEST_CASE("keys that are not strictly increasing are refused at the offending key") {
    Error e = refused(R"({"clips": [{"name": "a", "interpolation": "linear", "keys": [{"frame": 0, "weights": {}}, {"frame": 12, "weights": {}}, {"frame": 12, "weights": {}}]}]})");
    CHECK(contains(e.message, "/clips/0/keys/2/frame"));
    CHECK(contains(e.message, "strictly increasing"));
    e = refused(R"({"clips": [{"name": "a", "interpolation": "linear", "keys": [{"frame": 24, "weights": {}}, {"time": 0.5, "weights": {}}]}]})");
    CHECK(contains(e.message, "/clips/0/keys/1/time"));
    CHECK(contains(e.message, "0.5"));
}

TEST_CASE("duplicate clip names, and tangents or from on clips that cannot use them, are refused") {
    const std::string clip = R"({"name": "a", "interpolation": "linear", )" + std::string(kTwoKeys) + "}";
    CHECK(contains(refused(R"({"clips": [)" + clip + ", " + clip + "]}").message, "/clips/1/name"));
    CHECK(contains(refused(R"({"clips": [{"name": "a", "interpolation": "hermite", "keys": [{"frame": 0, "weights": {}, "slope": {"anger": 1}}, {"frame": 2, "weights": {}}]}]})").message,
                   "/clips/0/keys/0/slope"));
    CHECK(contains(refused(R"({"clips": [{"name": "a", "interpolation": "linear", "from": "anger", )" + std::string(kTwoKeys) + "}]}").message,
                   "/clips/0/from"));
}

TEST_CASE("the embedded schema is schema/timeline.schema.json, byte for byte") {
    CHECK(std::string(timelineSchemaText()) == readAll(kRoot / "schema" / "timeline.schema.json"));
}

TEST_CASE("every timeline in samples/timelines/ passes the schema and resolves against the six Ekman targets") {
    size_t checked = 0;
    for (const auto& entry : fs::directory_iterator(kRoot / "samples" / "timelines")) {
        if (entry.path().extension() != ".json") continue;
        const std::string text = readAll(entry.path());
        INFO(entry.path().string());
        auto schema = checkTimelineSchema(text, entry.path().string());
        CHECK(schema.ok());
        if (!schema) FAIL_CHECK(schema.error().message);
        auto timeline = parseTimeline(text, entry.path().string(), kEkman);
        CHECK(timeline.ok());
        ++checked;
    }
    CHECK(checked >= 7);  // seed runs (24/12/6 x linear/hermite) and the tour
}

TEST_CASE("the tour sample visits every expression with 12-frame blends and 12-frame holds") {
    for (const char* name : {"tour-linear.json", "tour-hermite.json"}) {
        auto t = loadTimeline((kRoot / "samples" / "timelines" / name).string(), kEkman);
        REQUIRE(t.ok());
        const auto& keys = t.value().clips.at(0).keys;
        REQUIRE(keys.size() == 1 + 2 * kEkman.size() + 1);
        for (size_t i = 0; i < kEkman.size(); ++i) {
            CHECK(keys[1 + 2 * i].frame == 24.0 * double(i) + 12);
            CHECK(keys[2 + 2 * i].frame == 24.0 * double(i) + 24);
            CHECK(keys[1 + 2 * i].weights[i] == 1.0);
        }
    }
}
