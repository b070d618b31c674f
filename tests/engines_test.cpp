// Engine presets (lib/src/gltf/engines.cpp): what each preset sets, what it refuses, and what
// inspect's warnings name, on options and reports built in code. The engines themselves are
// measured by tests/e2e/engines.test.mjs.
#include "gltf/target_names.hpp"
#include "morphkit/engines.hpp"
#include "morphkit/morphkit.hpp"

#include <cmath>

#include <catch2/catch.hpp>

using namespace morphkit;

TEST_CASE("engine names round-trip", "[engines]") {
    for (const auto& name : engineNames()) REQUIRE(engineName(*engineFromName(name)) == name);
    CHECK_FALSE(engineFromName("unity"));
}

TEST_CASE("blender and assimp presets bake authored clips and fit takes linearly; web changes nothing", "[engines]") {
    BuildOptions build;
    ClipInputs clips;
    clips.animation.frames = 12;
    clips.captures = {"take.csv"};
    auto web = applyEnginePreset(Engine::Web, build, clips);
    REQUIRE(web.ok());
    CHECK(web.value().empty());
    CHECK(clips.animation.bakeFps == 0);
    for (Engine e : {Engine::Blender, Engine::Assimp}) {
        ClipInputs c = clips;
        auto set = applyEnginePreset(e, build, c);
        REQUIRE(set.ok());
        CHECK(set.value().size() == (e == Engine::Assimp ? 3 : 2));
        CHECK(c.animation.bakeFps == kPresetBakeFps);
        CHECK(c.capture.fit == FitMode::Linear);
        CHECK(c.animation.stepHolds == (e == Engine::Assimp));  // assimp's keys have no STEP
    }
    // A --bake the caller chose stays; without authored clips nothing is baked (--bake would be refused).
    ClipInputs chosen;
    chosen.timelineFile = "t.json";
    chosen.animation.bakeFps = 30;
    REQUIRE(applyEnginePreset(Engine::Blender, build, chosen).ok());
    CHECK(chosen.animation.bakeFps == 30);
    ClipInputs none;
    REQUIRE(applyEnginePreset(Engine::Assimp, build, none).ok());
    CHECK(none.animation.bakeFps == 0);
}

TEST_CASE("a preset refuses the options its engine misreads, naming both", "[engines]") {
    ClipInputs clips;
    BuildOptions meshopt;
    meshopt.compress = Compression::Meshopt;
    auto blender = applyEnginePreset(Engine::Blender, meshopt, clips);
    REQUIRE_FALSE(blender.ok());
    CHECK(blender.error().kind == ErrorKind::Usage);
    CHECK(blender.error().message.find("{compress} meshopt is misread by Blender 3.4.1") != std::string::npos);
    BuildOptions quantized;
    quantized.quantize = true;
    CHECK(applyEnginePreset(Engine::Blender, quantized, clips).ok());
    auto assimp = applyEnginePreset(Engine::Assimp, quantized, clips);
    REQUIRE_FALSE(assimp.ok());
    CHECK(assimp.error().message.find("KHR_mesh_quantization") != std::string::npos);
    CHECK(applyEnginePreset(Engine::Web, meshopt, clips).ok());
    // Debian's assimp reads Draco (libassimp5 links libdraco); Blender 3.4's build does not.
    BuildOptions draco;
    draco.compress = Compression::Draco;
    CHECK(applyEnginePreset(Engine::Assimp, draco, clips).ok());
    CHECK_FALSE(applyEnginePreset(Engine::Blender, draco, clips).ok());
}

TEST_CASE("a STEP clip as LINEAR holds: each value kept until one float step before the next key", "[engines][bake]") {
    Clip step;
    step.interpolation = Interpolation::Step;
    step.times = {0.0f, 0.25f, 0.375f};
    step.values = {0, 0, 1, 0.5f, 0, 0};  // 2 targets
    const Clip held = stepAsLinearHolds(step);
    CHECK(held.interpolation == Interpolation::Linear);
    REQUIRE(held.times.size() == 5);
    CHECK(held.times[1] == std::nextafter(0.25f, 0.0f));
    CHECK(held.times[2] == 0.25f);
    CHECK(held.values == std::vector<float>{0, 0, 0, 0, 1, 0.5f, 1, 0.5f, 0, 0});
    const std::vector<float> output = held.values;
    for (double t : {0.0, 0.1, 0.2499, 0.25, 0.3, 0.375, 1.0})
        for (size_t i = 0; i < 2; ++i)
            CHECK(evaluateSampler(held.times, output, SamplerMode::Linear, 2, i, t) ==
                  Approx(evaluateSampler(step.times, step.values, SamplerMode::Step, 2, i, t)).margin(1e-12));
}

TEST_CASE("engine warnings name each misread feature of a file", "[engines]") {
    InspectReport r;
    r.file = "face.glb";
    r.extensionsUsed = {"KHR_mesh_quantization", "EXT_meshopt_compression"};
    InspectAnimation cubic;
    cubic.name = "wince";
    cubic.interpolations = {"CUBICSPLINE"};
    cubic.cubicTangents = true;
    cubic.minWeight = -0.25;
    cubic.maxWeight = 1.5;
    r.animations = {cubic};
    CHECK(engineWarnings(r, Engine::Web).empty());
    const auto blender = engineWarnings(r, Engine::Blender);
    CHECK(blender.size() == 4);  // CUBICSPLINE, below 0, above 1, meshopt (quantization it reads)
    const auto assimp = engineWarnings(r, Engine::Assimp);
    CHECK(assimp.size() == 4);   // CUBICSPLINE, below 0, quantization, meshopt (above 1 it reads)
    for (const auto& w : assimp) CHECK(w.file == "face.glb");
    // Zero tangents (--interpolation hermite): Blender plays them right where every middle key is a
    // peak, a trough or beside a plateau; a key between its neighbours gets a sloped handle.
    r.animations[0].cubicTangents = false;
    CHECK(engineWarnings(r, Engine::Blender).size() == 3);
    CHECK(engineWarnings(r, Engine::Assimp).size() == 4);
    r.animations[0].cubicSlopedKeys = true;
    const auto sloped = engineWarnings(r, Engine::Blender);
    REQUIRE(sloped.size() == 4);
    CHECK(sloped[0].message.find("animation 'wince' is CUBICSPLINE with keys between their neighbours") != std::string::npos);
    r.animations[0].cubicSlopedKeys = false;
    // Float rounding is no weight outside [0, 1].
    r.animations[0].minWeight = -1e-8;
    r.animations[0].maxWeight = 1.0000001;
    CHECK(engineWarnings(r, Engine::Blender).size() == 1);  // meshopt only
    r.animations[0].minWeight = -0.25;
    r.animations[0].maxWeight = 1.5;
    // STEP: assimp's keys have no interpolation mode; Blender and three.js play it.
    r.animations[0].interpolations = {"STEP"};
    const auto step = engineWarnings(r, Engine::Assimp);
    CHECK(step.size() == 4);  // STEP, below 0, quantization, meshopt
    CHECK(step[0].message.find("animation 'wince' is STEP") != std::string::npos);
    CHECK(engineWarnings(r, Engine::Blender).size() == 3);
    r.animations[0].interpolations = {"LINEAR"};
    r.animations[0].minWeight = 0;
    r.animations[0].maxWeight = 1;
    r.extensionsUsed = {"KHR_mesh_quantization"};
    CHECK(engineWarnings(r, Engine::Blender).empty());
    // KTX2 textures: only a file that requires the extension (no PNG/JPEG fallback) is misread.
    r.extensionsUsed = {"KHR_texture_basisu"};
    CHECK(engineWarnings(r, Engine::Blender).empty());
    r.extensionsRequired = {"KHR_texture_basisu"};
    CHECK(engineWarnings(r, Engine::Web).empty());
    const auto ktx2 = engineWarnings(r, Engine::Blender);
    REQUIRE(ktx2.size() == 1);
    CHECK(ktx2[0].message.find("a file that requires KHR_texture_basisu is refused") != std::string::npos);
    CHECK(engineWarnings(r, Engine::Assimp).size() == 1);
}

TEST_CASE("unnamed targets are target0, target1, ...", "[engines][names]") {
    CHECK(unnamedTargetName(0) == "target0");
    CHECK(unnamedTargetName(12) == "target12");
}
