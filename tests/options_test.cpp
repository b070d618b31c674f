// The option table (morphkit/options.hpp): rows, values, rules between options, spellings.
#include "morphkit/options.hpp"

#include <catch2/catch.hpp>

using namespace morphkit;

namespace {
std::string cli(const OptionSpec& s) { return optionFlag(s); }
std::string py(const OptionSpec& s) { return optionPythonName(s); }
}  // namespace

TEST_CASE("options: every row's default is its field's initialiser and survives a text round trip", "[options]") {
    for (const auto& spec : buildOptionTable()) {
        INFO(spec.key);
        BuildFileOptions o;
        const OptionValue def = optionDefault(spec);
        spec.set(o, def);  // writing the default changes nothing
        CHECK(spec.get(o) == def);
        CHECK(findBuildOption(spec.key) == &spec);
        if (spec.type == OptionType::Integer || spec.type == OptionType::Number || spec.type == OptionType::Choice) {
            if (!checkOptionValue(spec, def)) continue;  // 0 for "off" is not a value one gives
            auto parsed = parseOptionText(spec, optionValueText(def));
            REQUIRE(parsed);
            CHECK(optionValueText(parsed.value()) == optionValueText(def));
        }
    }
    CHECK(checkOptionRanges(BuildFileOptions{}));
}

TEST_CASE("options: values are checked by type, range and name, errors carry the key", "[options]") {
    BuildRequest r;
    auto bad = setBuildOption(r, "positionBits", int64_t(20));
    REQUIRE_FALSE(bad);
    CHECK(bad.error().option == "positionBits");
    CHECK(bad.error().message == "must be 8..16, not 20");
    CHECK(spelledError(bad.error(), cli).message == "--position-bits must be 8..16, not 20");
    CHECK(spelledError(bad.error(), py).message == "position_bits must be 8..16, not 20");
    CHECK_FALSE(setBuildOption(r, "positionBits", 12.5));
    CHECK(setBuildOption(r, "positionBits", 12.0));  // a whole double (JSON, Python) is an integer
    CHECK(r.build.build.positionBits == 12);
    CHECK_FALSE(setBuildOption(r, "quantize", std::string("yes")));
    CHECK_FALSE(setBuildOption(r, "compress", std::string("zip")));
    CHECK_FALSE(setBuildOption(r, "scale", 0.0));
    CHECK_FALSE(setBuildOption(r, "scale", 1e39));  // beyond float: refused, not stored as inf
    CHECK_FALSE(setBuildOption(r, "timeline", std::string("a\0b", 3)));
    CHECK_FALSE(setBuildOption(r, "noSuchOption", true));
    auto fps = parseOptionText(*findBuildOption("fps"), "1e-300");
    CHECK_FALSE(fps);
    CHECK(parseOptionText(*findBuildOption("trim"), "1.5:12"));
    CHECK_FALSE(parseOptionText(*findBuildOption("trim"), "1.5"));
}

TEST_CASE("options: rules between options, once every option is set", "[options]") {
    Diagnostics diag;
    BuildRequest ignored;
    REQUIRE(setBuildOption(ignored, "positionBits", int64_t(12)));
    REQUIRE(finishBuildRequest(ignored, diag));
    REQUIRE(diag.warnings.size() == 1);
    CHECK(spelledWarning(diag.warnings[0], cli).message == "--position-bits ignored: it only applies with --quantize");

    BuildRequest both;
    REQUIRE(setBuildOption(both, "timeline", std::string("t.json")));
    REQUIRE(setBuildOption(both, "frames", int64_t(3)));
    auto e = finishBuildRequest(both, diag);
    REQUIRE_FALSE(e);
    CHECK(spelledError(e.error(), py).message == "frames cannot be given with timeline");

    BuildRequest fit;
    REQUIRE(setBuildOption(fit, "fit", std::string("linear")));
    CHECK_FALSE(finishBuildRequest(fit, diag));

    BuildRequest engine;
    REQUIRE(setBuildOption(engine, "frames", int64_t(4)));
    REQUIRE(setBuildOption(engine, "targetEngine", std::string("blender")));
    REQUIRE(finishBuildRequest(engine, diag));
    CHECK(engine.build.clips.animation.bakeFps == 60);
    CHECK(engine.build.targetEngine.empty());
    CHECK_FALSE(engine.engineChanges.empty());
}

TEST_CASE("options: did you mean, and the commands' own arguments spelled like keys", "[options]") {
    auto near = similarOptionKeys("capture", kPython, py);
    REQUIRE_FALSE(near.empty());
    CHECK(near.front() == "captures");
    CHECK(similarOptionKeys("--quantise", kCommandLine, cli).front() == "quantize");
    CHECK(spellOptions("give {targetsDir} or {maxKeys}", cli) == "give --targets-dir or --max-keys");
    CHECK(spellOptions("a JSON {\"x\": 1} stays", cli) == "a JSON {\"x\": 1} stays");
}

TEST_CASE("options: a rig file request takes only the overrides a rig file cannot hold", "[options]") {
    auto r = rigBuildRequest("no-such.rig.json", {{"scale", 2.0}});
    REQUIRE_FALSE(r);
    CHECK(r.error().option == "scale");
    auto missing = rigBuildRequest("no-such.rig.json", {{"threads", int64_t(2)}});
    REQUIRE_FALSE(missing);
    CHECK(missing.error().kind == ErrorKind::Input);  // got as far as reading the file
}
