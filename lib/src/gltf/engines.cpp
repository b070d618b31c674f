// Engine presets: one table of what each engine misreads (docs/engines.md has the measurements and
// the tests that made them), used by both the build preset and inspect's warnings.
#include "morphkit/engines.hpp"

#include <algorithm>
#include <cstdio>

namespace morphkit {
namespace {

// The features an engine may misread, as they show in a file.
enum Feature : unsigned {
    kCubicWeights = 1u << 0,  // CUBICSPLINE weights samplers (--interpolation hermite, catmull-rom, cubic)
    kQuantized = 1u << 1,     // KHR_mesh_quantization (--quantize)
    kMeshopt = 1u << 2,       // EXT_ or KHR_meshopt_compression (--compress meshopt)
    kDraco = 1u << 3,         // KHR_draco_mesh_compression (--compress draco)
    kSparse = 1u << 4,        // sparse target accessors (--sparse auto/always)
    kNegativeWeights = 1u << 5,  // weights below 0 (Catmull-Rom and cubic clips undershoot; glTF allows them)
    kWeightsAboveOne = 1u << 6,  // weights above 1
    kCubicTangents = 1u << 7,    // CUBICSPLINE weights with non-zero tangents (Blender drops tangents)
    kKtx2Textures = 1u << 8,     // KTX2 / Basis Universal textures (KHR_texture_basisu)
    kCubicSlopedKeys = 1u << 9,  // CUBICSPLINE keys strictly between their neighbours (Blender: sloped auto handles)
    kStepWeights = 1u << 10,     // STEP weights samplers (assimp's keys carry no interpolation mode)
    kPointerWeights = 1u << 11,  // KHR_animation_pointer channels on weights (--animation-channels pointer)
    kNormalizedWeights = 1u << 12,  // weights outputs as normalized integers (--weight-outputs normalized)
};

// Weights computed in float (a sum of products) land within a few float steps of 1 or 0: a
// largest weight of 1.0000001 is 1 for every purpose a warning serves.
constexpr double kWeightSlack = 1e-6;

struct EngineInfo {
    Engine engine;
    const char* name;
    const char* label;
    unsigned misreads;
};

// Measured by tests/e2e/engines.test.mjs and blender.test.mjs (docs/engines.md).
constexpr EngineInfo kEngines[] = {
    // Neither plays a /nodes/{n}/weights/{k} channel (three.js even with @needle-tools/three-animation-pointer 1.0.7).
    {Engine::Web, "web", "three.js 0.187.0 / Babylon.js 9.33.1", kPointerWeights},
    {Engine::Blender, "blender", "Blender 3.4.1",
     kCubicTangents | kCubicSlopedKeys | kMeshopt | kDraco | kNegativeWeights | kWeightsAboveOne | kKtx2Textures |
         kPointerWeights},
    // Debian's libassimp5 links libdraco: its glTF importer reads KHR_draco_mesh_compression.
    {Engine::Assimp, "assimp", "assimp 5.2.5",
     kCubicWeights | kStepWeights | kQuantized | kMeshopt | kNegativeWeights | kKtx2Textures | kPointerWeights |
         kNormalizedWeights},
};

const EngineInfo& infoOf(Engine engine) {
    for (const auto& e : kEngines)
        if (e.engine == engine) return e;
    return kEngines[0];
}

// What goes wrong, in the words a user needs to decide.
const char* effectOf(Feature f, Engine engine) {
    switch (f) {
        case kCubicWeights: return "CUBICSPLINE weight curves drive the wrong targets";
        case kCubicTangents:
            return "CUBICSPLINE weight curves lose their tangents (the importer lets Blender compute automatic "
                   "handles): Catmull-Rom and cubic clips play off by up to 0.28 weight";
        case kCubicSlopedKeys:
            return "CUBICSPLINE keys lose their tangents and a key between its neighbours' values gets a sloped "
                   "automatic handle: Hermite keys 0, 0.5, 1 at frames 0, 12, 36 play 0.19 weight off";
        case kStepWeights:
            return "its morph keys carry no interpolation mode: an application interpolating them linearly ramps "
                   "between STEP keys (up to a whole jump off)";
        case kPointerWeights:
            return "KHR_animation_pointer channels on morph weights are not played: per-target clips do not move "
                   "(tests/e2e/pointer.test.mjs)";
        case kQuantized: return "KHR_mesh_quantization positions are read as garbage";
        case kNormalizedWeights:
            return "weights outputs stored as normalized integers are not read as weights (tests/e2e/engines.test.mjs)";
        case kMeshopt: return "EXT_meshopt_compression files are refused";
        case kDraco: return "KHR_draco_mesh_compression files are refused";
        case kSparse: return "sparse target accessors are misread";
        case kNegativeWeights:
            return engine == Engine::Blender ? "weights below 0 play as 0 (the importer leaves the shape key's "
                                               "slider range at [0, 1])"
                                             : "weights below 0 are read as 0";
        case kWeightsAboveOne:
            return "weights above 1 play as 1 (the importer leaves the shape key's slider range at [0, 1])";
        case kKtx2Textures:
            return engine == Engine::Blender ? "a file that requires KHR_texture_basisu is refused (\"Extension "
                                               "KHR_texture_basisu is not available on this addon version\")"
                                             : "KTX2 textures without a PNG or JPEG fallback are dropped (the materials "
                                               "load without them)";
    }
    return "";
}

Error conflict(Engine engine, Feature f, const char* option) {
    const EngineInfo& e = infoOf(engine);
    return Error{ErrorKind::Usage, "", 0,
                 std::string("{targetEngine} ") + e.name + ": " + option + " is misread by " + e.label + " (" +
                     effectOf(f, engine) + ")",
                 std::string("drop ") + option + ", or choose another {targetEngine} (docs/engines.md)"};
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

bool uses(const InspectReport& r, const char* extension) {
    return std::find(r.extensionsUsed.begin(), r.extensionsUsed.end(), extension) != r.extensionsUsed.end();
}
bool needs(const InspectReport& r, const char* extension) {
    return std::find(r.extensionsRequired.begin(), r.extensionsRequired.end(), extension) != r.extensionsRequired.end();
}

}  // namespace

std::optional<Engine> engineFromName(const std::string& name) {
    for (const auto& e : kEngines)
        if (name == e.name) return e.engine;
    return std::nullopt;
}

const char* engineName(Engine engine) { return infoOf(engine).name; }
const char* engineLabel(Engine engine) { return infoOf(engine).label; }

std::vector<std::string> engineNames() {
    std::vector<std::string> out;
    for (const auto& e : kEngines) out.push_back(e.name);
    return out;
}

Result<std::vector<std::string>> applyEnginePreset(Engine engine, BuildOptions& build, ClipInputs& clips) {
    const unsigned misreads = infoOf(engine).misreads;
    if ((misreads & kQuantized) && build.quantize) return conflict(engine, kQuantized, "{quantize}");
    if ((misreads & kMeshopt) && build.compress == Compression::Meshopt)
        return conflict(engine, kMeshopt, "{compress} meshopt");
    if ((misreads & kDraco) && build.compress == Compression::Draco) return conflict(engine, kDraco, "{compress} draco");
    if ((misreads & kSparse) && build.sparse == SparseMode::Always) return conflict(engine, kSparse, "{sparse} always");
    std::vector<std::string> set;
    if ((misreads & kSparse) && build.sparse != SparseMode::Never) {
        build.sparse = SparseMode::Never;
        set.push_back("{sparse} never");
    }
    if ((misreads & kPointerWeights) && clips.animation.channels == AnimationChannels::Pointer) {
        clips.animation.channels = AnimationChannels::Weights;
        set.push_back("{animationChannels} weights (the engine reads no KHR_animation_pointer channels)");
    }
    if ((misreads & kNormalizedWeights) && build.weightOutputs == WeightOutputs::Normalized) {
        build.weightOutputs = WeightOutputs::Float;
        set.push_back("{weightOutputs} float (the engine does not read normalized weight outputs)");
    }
    if ((misreads & kStepWeights) && !clips.animation.stepHolds) {
        clips.animation.stepHolds = true;
        set.push_back("STEP clips as LINEAR keys holding each value until the next key");
    }
    if (!(misreads & (kCubicWeights | kCubicTangents))) return set;
    // --bake without timeline or --frames clips is refused (planClips), so only when there are some.
    const bool authored = !clips.timelineFile.empty() || clips.timeline || clips.animation.frames > 0;
    if (authored && clips.animation.bakeFps == 0) {
        clips.animation.bakeFps = kPresetBakeFps;
        set.push_back(std::string("{bake} 60 (timeline and {frames} clips as LINEAR keys") +
                      (misreads & kStepWeights ? ")" : "; STEP clips stay STEP)"));
    }
    if (!clips.captures.empty() && clips.capture.fit == FitMode::Hermite) {
        clips.capture.fit = FitMode::Linear;  // --bake leaves fitted takes as they are
        set.push_back("{fit} linear (capture takes as LINEAR keys)");
    }
    return set;
}

std::vector<Warning> engineWarnings(const InspectReport& report, Engine engine) {
    const EngineInfo& e = infoOf(engine);
    std::vector<Warning> out;
    auto add = [&](Feature f, const std::string& where, const char* fix) {
        if (e.misreads & f)
            out.push_back({report.file, 0, where + ": " + e.label + " misreads it: " + effectOf(f, engine) + "; " + fix});
    };
    auto has = [](const InspectAnimation& a, const char* mode) {
        return std::find(a.interpolations.begin(), a.interpolations.end(), mode) != a.interpolations.end();
    };
    for (const auto& a : report.animations)
        if (has(a, "CUBICSPLINE")) {
            // assimp misreads any CUBICSPLINE; Blender drops the tangents and computes automatic
            // (clamped) handles, flat only at a key that is a peak, a trough or beside a plateau:
            // zero tangents with no key between its neighbours (--interpolation hermite) it plays right.
            const Feature f = (e.misreads & kCubicWeights) ? kCubicWeights
                              : a.cubicTangents            ? kCubicTangents
                              : a.cubicSlopedKeys          ? kCubicSlopedKeys
                                                           : kCubicWeights;
            add(f,
                "animation '" + a.name + "' is CUBICSPLINE" +
                    (a.cubicTangents ? " with tangents" : a.cubicSlopedKeys ? " with keys between their neighbours" : ""),
                "rebuild with {bake} FPS (or {targetEngine}), or bake it in the engine");
        }
    for (const auto& a : report.animations)
        if (a.pointerChannels > 0)
            add(kPointerWeights,
                "animation '" + a.name + "' has " + std::to_string(a.pointerChannels) +
                    " KHR_animation_pointer weight channels",
                "rebuild with {animationChannels} weights (or {targetEngine}), each clip then holding every target");
    for (const auto& a : report.animations)
        if (a.normalizedOutputs)
            add(kNormalizedWeights, "animation '" + a.name + "' stores its weights as normalized integers",
                "rebuild with {weightOutputs} float (or {targetEngine})");
    for (const auto& a : report.animations)
        if (has(a, "STEP"))
            add(kStepWeights, "animation '" + a.name + "' is STEP",
                "rebuild with {targetEngine} assimp (STEP clips as LINEAR holds), or play its keys as steps");
    for (const auto& a : report.animations)
        if (a.minWeight < -kWeightSlack)
            add(kNegativeWeights, "animation '" + a.name + "' keys weights down to " + number(a.minWeight),
                "author the clip within [0, 1] (linear and Hermite keys within [0, 1] stay within it)");
    for (const auto& a : report.animations)
        if (a.maxWeight > 1 + kWeightSlack)
            add(kWeightsAboveOne, "animation '" + a.name + "' keys weights up to " + number(a.maxWeight),
                "author the clip within [0, 1], or widen the shape key's slider range in the engine");
    if (uses(report, "KHR_mesh_quantization")) add(kQuantized, "KHR_mesh_quantization", "rebuild without {quantize}");
    if (uses(report, "EXT_meshopt_compression")) add(kMeshopt, "EXT_meshopt_compression", "rebuild without {compress}");
    if (uses(report, "KHR_meshopt_compression")) add(kMeshopt, "KHR_meshopt_compression", "rebuild without {compress}");
    if (uses(report, "KHR_draco_mesh_compression"))
        add(kDraco, "KHR_draco_mesh_compression", "rebuild without {compress}");
    // Required means some texture has no PNG/JPEG fallback (the extension's rule): with a fallback
    // both engines load the file and keep the fallback (measured, docs/engines.md).
    if (needs(report, "KHR_texture_basisu"))
        add(kKtx2Textures, "KHR_texture_basisu (KTX2 textures, required: no PNG or JPEG fallback)",
            "give each texture a PNG or JPEG fallback source and list the extension in extensionsUsed only");
    bool sparse = false;
    for (const auto& m : report.meshes)
        for (const auto& t : m.targets) sparse = sparse || t.sparse;
    if (sparse) add(kSparse, "sparse target accessors", "rebuild with {sparse} never");
    return out;
}

}  // namespace morphkit
