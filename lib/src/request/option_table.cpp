// The option table's rows (morphkit/options.hpp): one per option of `morphkit build`, in --help order,
// which is also the order a rig file's members are written in. Each row binds its value to the field
// of BuildFileOptions that the stages read; the default is whatever that field's initialiser says, so
// it lives once, in the struct.
#include "morphkit/options.hpp"
#include "morphkit/pointer.hpp"
#include "morphkit/speech.hpp"

#include "morphkit/engines.hpp"

#include <cfloat>
#include <cstdint>

namespace morphkit {
namespace {

using B = BuildFileOptions;
using V = OptionValue;

constexpr double kFloatMax = FLT_MAX;      // the largest value a float field holds
constexpr double kInt64Max = 9.2e18;       // below INT64_MAX, exact enough for byte limits
constexpr double kMaxFps = 1e6;            // frames per second: beyond any capture or playback rate
constexpr double kMinFps = 1e-3;           // one frame in 1000 s: slower keeps key times meaningless

// Row builders: the binding is a pair of lambdas over the field.
template <class Get, class Set>
OptionSpec row(std::string key, OptionType type, unsigned scopes, std::string section, std::string help, Get get,
               Set set) {
    OptionSpec s;
    s.key = std::move(key);
    s.type = type;
    s.scopes = scopes;
    s.rigSection = std::move(section);
    s.help = std::move(help);
    s.get = get;
    s.set = set;
    return s;
}

OptionSpec range(OptionSpec s, double min, double max, bool minExclusive = false) {
    s.min = min, s.max = max, s.minExclusive = minExclusive;
    return s;
}

OptionSpec choices(OptionSpec s, std::vector<std::string> names) {
    s.choices = std::move(names);
    return s;
}

OptionSpec needs(OptionSpec s, std::string key, bool isError) {
    s.needs = std::move(key), s.needsIsError = isError;
    return s;
}

OptionSpec grouped(OptionSpec s, std::string group, std::string typeName = "") {
    s.group = std::move(group), s.typeName = std::move(typeName);
    return s;
}

double num(const V& v) { return std::get<double>(v); }
int64_t whole(const V& v) { return std::get<int64_t>(v); }
const std::string& text(const V& v) { return std::get<std::string>(v); }
bool flag(const V& v) { return std::get<bool>(v); }

const char* const kMesh = "Mesh";
const char* const kCompress = "Compact output (docs/compression.md)";
const char* const kAnimation = "Animation (docs/timeline.md)";
const char* const kCapture = "Face capture (docs/capture.md)";
const char* const kSpeech = "Speech (docs/speech.md)";
const char* const kLimits = "Limits on input (docs/limits.md)";
const char* const kRun = "Running";

std::vector<OptionSpec> meshRows() {
    const unsigned all = kEveryFrontEnd;
    OptionSpec scale = grouped(range(row("scale", OptionType::Number, all, "options",
                                         "Multiply positions and deltas (0.01: centimetres to metres)",
                                         [](const B& o) -> V { return double(o.build.scale); },
                                         [](B& o, const V& v) { o.build.scale = float(num(v)); }),
                                     0, kFloatMax, true),
                               kMesh);
    scale.advice = "for centimetres to metres use {scale} 0.01";
    return {
        scale,
        grouped(choices(row("normals", OptionType::Choice, all, "options",
                            "auto: the neutral's normals, or smooth ones computed for neutral and targets; none: no "
                            "normals",
                            [](const B& o) -> V { return std::string(normalsModeName(o.build.normals)); },
                            [](B& o, const V& v) { o.build.normals = *normalsModeFromName(text(v)); }),
                        {"auto", "none"}),
                kMesh),
        grouped(choices(row("sparse", OptionType::Choice, all, "options",
                            "Sparse target accessors: auto (when smaller), always, never",
                            [](const B& o) -> V { return std::string(sparseModeName(o.build.sparse)); },
                            [](B& o, const V& v) { o.build.sparse = *sparseModeFromName(text(v)); }),
                        {"auto", "always", "never"}),
                kMesh),
        grouped(row("materials", OptionType::Path, all, "options",
                    "Set a material's base colour, alpha mode, double-sidedness or texture by its MTL name "
                    "(schema/materials.schema.json, docs/materials.md); a name the mesh lacks is a warning "
                    "({strict}: an error)",
                    [](const B& o) -> V { return o.build.materialsFile; },
                    [](B& o, const V& v) { o.build.materialsFile = text(v); }),
                kMesh, "FILE.json"),
        grouped(range(row("deltaEpsilon", OptionType::Number, all, "options",
                          "Delta components with magnitude below this (output units) count as zero",
                          [](const B& o) -> V { return double(o.build.deltaEpsilon); },
                          [](B& o, const V& v) { o.build.deltaEpsilon = float(num(v)); }),
                      0, kFloatMax),
                kMesh),
    };
}

std::vector<OptionSpec> runRows() {
    OptionSpec threads = grouped(
        range(row("threads", OptionType::Integer, kEveryFrontEnd, "options",
                  "Worker threads for reading targets and encoding (0: one per core); the output is the same "
                  "whatever the count",
                  [](const B& o) -> V { return int64_t(o.build.threads); },
                  [](B& o, const V& v) { o.build.threads = unsigned(whole(v)); }),
              0, 1024),
        kRun);
    threads.rigOverride = true;
    return {threads};
}

std::vector<OptionSpec> compressRows() {
    const unsigned all = kEveryFrontEnd;
    OptionSpec error = grouped(
        needs(range(row("positionError", OptionType::Number, all, "options",
                        "With {quantize}, instead of {positionBits}: the largest per-axis error wanted for base and "
                        "morphed positions alike, in output units (after {scale}; 2e-5 = 20 um in metres). The grid "
                        "step is that ({morphRounding} delta) or twice it (position); with {morphRounding} bounded "
                        "the largest 3D error instead, step 2/sqrt(3) times it",
                        [](const B& o) -> V { return o.build.positionError; },
                        [](B& o, const V& v) { o.build.positionError = num(v); }),
                    0, kFloatMax, true),
              "quantize", false),
        kCompress);
    error.excludes = "positionBits";
    return {
        grouped(row("quantize", OptionType::Flag, all, "options",
                    "KHR_mesh_quantization: positions as 16-bit integers on a grid of {positionBits} (node scale = "
                    "one step; error <= half a step per axis, morphed one step, or half with {morphRounding} "
                    "position), their deltas on the same grid as 8-bit when they fit in +-127 steps (else 16-bit), "
                    "normals and normal deltas as 8-bit, texcoords in [0,1] as 16-bit",
                    [](const B& o) -> V { return o.build.quantize; },
                    [](B& o, const V& v) { o.build.quantize = flag(v); }),
                kCompress),
        grouped(needs(range(row("positionBits", OptionType::Integer, all, "options",
                                "With {quantize}: grid of 2^N - 1 steps across the largest extent for positions "
                                "and their deltas (int16 storage; 16 = finest)",
                                [](const B& o) -> V { return int64_t(o.build.positionBits); },
                                [](B& o, const V& v) { o.build.positionBits = int(whole(v)); }),
                            8, 16),
                      "quantize", false),
                kCompress, "N"),
        error,
        grouped(needs(choices(row("morphRounding", OptionType::Choice, all, "options",
                                  "With {quantize}: delta (each delta rounded to whole steps: morphed positions "
                                  "within one step, smallest files at a given step) or position (the target "
                                  "position rounded: morphed within half a step; ~5% larger at the same step, "
                                  "smaller at the same {positionError}) or bounded (delta rounding, a step moved where "
                                  "base + delta would leave a 3D bound: every base and morphed position within "
                                  "{positionError}, Euclidean; the smallest files at a given largest error)",
                                  [](const B& o) -> V { return std::string(morphRoundingName(o.build.morphRounding)); },
                                  [](B& o, const V& v) { o.build.morphRounding = *morphRoundingFromName(text(v)); }),
                              {"delta", "position", "bounded"}),
                      "quantize", false),
                kCompress),
        grouped(needs(choices(row("normalDeltas", OptionType::Choice, all, "options",
                                  "With {quantize}: clamp (snorm8, components clamped to [-1, 1]) or float (float "
                                  "for a target whose normal deltas leave [-1, 1])",
                                  [](const B& o) -> V { return std::string(o.build.clampNormalDeltas ? "clamp" : "float"); },
                                  [](B& o, const V& v) { o.build.clampNormalDeltas = text(v) == "clamp"; }),
                              {"clamp", "float"}),
                      "quantize", false),
                kCompress),
        grouped(needs(range(row("normalDeltaError", OptionType::Number, all, "options",
                                "With {quantize}: normal deltas may move one step from their rounding where each "
                                "morphed normal stays within this many degrees of its float direction (or the "
                                "rounding's own error, if larger), chosen for the fewest bits between consecutive "
                                "vertices (smaller with {compress} meshopt); 0 = rounded",
                                [](const B& o) -> V { return o.build.normalDeltaError; },
                                [](B& o, const V& v) { o.build.normalDeltaError = num(v); }),
                            0, 45),
                      "quantize", false),
                kCompress, "DEG"),
        grouped(choices(row("compress", OptionType::Choice, all, "options",
                            "none; meshopt: EXT_meshopt_compression (targets are written dense); draco: "
                            "KHR_draco_mesh_compression of the base mesh only, vertex order kept, targets stay plain "
                            "(not with {quantize})",
                            [](const B& o) -> V { return std::string(compressionName(o.build.compress)); },
                            [](B& o, const V& v) { o.build.compress = *compressionFromName(text(v)); }),
                        {"none", "meshopt", "draco"}),
                kCompress),
        // The first option added through the table (issue 26): this row, its name pair
        // (option_values.cpp) and the code that reads BuildOptions::meshoptExtension.
        grouped(needs(choices(row("meshoptExtension", OptionType::Choice, all, "options",
                                  "With {compress} meshopt: ext (EXT_meshopt_compression, vertex codec 0) or khr "
                                  "(KHR_meshopt_compression, vertex codec 1: smaller; needs a meshoptimizer 1.x "
                                  "decoder, docs/compression.md)",
                                  [](const B& o) -> V { return std::string(meshoptExtensionName(o.build.meshoptExtension)); },
                                  [](B& o, const V& v) { o.build.meshoptExtension = *meshoptExtensionFromName(text(v)); }),
                              {"ext", "khr"}),
                      "compress", false),
                kCompress),
        // Compact animation (issue 26): this row, its name pair (option_values.cpp), weight_storage.cpp.
        grouped(choices(row("weightOutputs", OptionType::Choice, all, "options",
                            "float, or normalized: weights animation outputs as normalized 16-bit integers where a "
                            "clip's values and tangents allow (unsigned in [0, 1], signed in [-1, 1]; within "
                            "7.7e-6 / 1.6e-5 weight), 8-bit where that rounds no worse, else float; fitted takes "
                            "leave room for the rounding within {fitTolerance} (docs/compression.md)",
                            [](const B& o) -> V { return std::string(weightOutputsName(o.build.weightOutputs)); },
                            [](B& o, const V& v) { o.build.weightOutputs = *weightOutputsFromName(text(v)); }),
                        {"float", "normalized"}),
                kCompress),
        grouped(row("dropUnusedTexcoords", OptionType::Flag, all, "options",
                    "Drop TEXCOORD_0 from primitives whose material has no texture and weld the vertices that then "
                    "coincide (a warning says what was dropped; gltfpack does this by default)",
                    [](const B& o) -> V { return o.build.dropUnusedTexcoords; },
                    [](B& o, const V& v) { o.build.dropUnusedTexcoords = flag(v); }),
                kCompress),
        grouped(row("mergeMaterials", OptionType::Flag, all, "options",
                    "One primitive for all OBJ materials that would be written the same but for their name (colour, "
                    "texture): fewer draw calls, shared vertices welded; the other names go to "
                    "material.extras.mergedFrom and a warning lists the merges",
                    [](const B& o) -> V { return o.build.mergeMaterials; },
                    [](B& o, const V& v) { o.build.mergeMaterials = flag(v); }),
                kCompress),
    };
}

OptionSpec fsyncRow() {
    OptionSpec s = grouped(row("fsync", OptionType::Flag, kEveryFrontEnd, "options",
                               "Flush each output to disk (fsync) before renaming it into place, so it also survives "
                               "a power loss; a kill never leaves a partial file either way (docs/limits.md)",
                               [](const B& o) -> V { return o.fsync; }, [](B& o, const V& v) { o.fsync = flag(v); }),
                           kRun);
    s.rigOverride = true;
    return s;
}

std::vector<OptionSpec> animationRows() {
    const unsigned all = kEveryFrontEnd;
    OptionSpec frames = grouped(
        range(row("frames", OptionType::Integer, all, "animation",
                  "Without a timeline: one clip per target, named after it, from neutral at frame 0 to the target "
                  "at weight 1 at frame N",
                  [](const B& o) -> V { return int64_t(o.clips.animation.frames); },
                  [](B& o, const V& v) { o.clips.animation.frames = int(whole(v)); }),
              1, 1000000),
        kAnimation, "N");
    frames.excludes = "timeline";
    return {
        grouped(row("timeline", OptionType::Path, all, "animation", "Animation clips from a timeline JSON file (docs/timeline.md)",
                    [](const B& o) -> V { return o.clips.timelineFile; },
                    [](B& o, const V& v) { o.clips.timelineFile = text(v); }),
                kAnimation, "FILE.json"),
        frames,
        grouped(range(row("fps", OptionType::Number, all, "animation",
                          "Frames per second of the {frames} clips (default 24), and of a {captures} CSV's frame column (no default there: "
                          "give it, since a wrong rate would stretch the take)",
                          [](const B& o) -> V { return o.clips.animation.fps; },
                          [](B& o, const V& v) { o.clips.animation.fps = num(v); }),
                      kMinFps, kMaxFps),
                kAnimation),
        grouped(needs(choices(row("interpolation", OptionType::Choice, all, "animation",
                                  "Curve of the {frames} clips: linear (w = t) or hermite (w = -2t^3 + 3t^2)",
                                  [](const B& o) -> V { return std::string(curveName(o.clips.animation.interpolation)); },
                                  [](B& o, const V& v) { o.clips.animation.interpolation = *curveFromName(text(v)); }),
                              {"linear", "hermite"}),
                      "frames", true),
                kAnimation),
        grouped(range(row("bake", OptionType::Number, all, "animation",
                          "Export every clip as LINEAR keys sampled at FPS, dropping keys that linear interpolation "
                          "reproduces within 0.0001 weight (step clips stay STEP)",
                          [](const B& o) -> V { return o.clips.animation.bakeFps; },
                          [](B& o, const V& v) { o.clips.animation.bakeFps = num(v); }),
                      // No upper bound of its own: --max-frames bounds the samples, naming the clip.
                      0, kFloatMax, true),
                kAnimation, "FPS"),
        // KHR_animation_pointer clips (docs/pointer.md); build and animate, as every animation row.
        grouped(choices(row("animationChannels", OptionType::Choice, all, "animation",
                            "weights: one channel per clip holding every target (every engine); pointer: "
                            "KHR_animation_pointer, one channel per target a clip owns, so clips layer "
                            "(docs/pointer.md)",
                            [](const B& o) -> V { return std::string(animationChannelsName(o.clips.animation.channels)); },
                            [](B& o, const V& v) { o.clips.animation.channels = *animationChannelsFromName(text(v)); }),
                        {"weights", "pointer"}),
                kAnimation),
    };
}

std::vector<OptionSpec> captureRows() {
    const unsigned all = kEveryFrontEnd, notRig = kCommandLine | kPython;
    OptionSpec captures = grouped(
        row("captures", OptionType::PathList, all, "animation",
            "A face-capture take (Live Link Face / ARKit CSV, generic CSV, Audio2Face JSON) as one clip named after "
            "the file stem, fitted to keys (docs/capture.md); repeatable",
            [](const B& o) -> V { return o.clips.captures; },
            [](B& o, const V& v) { o.clips.captures = std::get<std::vector<std::string>>(v); }),
        kCapture, "TAKE");
    captures.flag = "capture";
    return {
        captures,
        grouped(needs(row("captureMap", OptionType::Path, all, "animation",
                          "Which capture channels drive which targets, with gains and ignores "
                          "(schema/capture-map.schema.json); the automatic rules map the rest",
                          [](const B& o) -> V { return o.clips.capture.mapPath; },
                          [](B& o, const V& v) { o.clips.capture.mapPath = text(v); }),
                      "captures", true),
                kCapture, "MAP.json"),
        grouped(needs(choices(row("fit", OptionType::Choice, all, "animation",
                                  "hermite: fewest CUBICSPLINE keys; linear: fewest LINEAR keys; none: every row a "
                                  "LINEAR key",
                                  [](const B& o) -> V { return std::string(fitModeName(o.clips.capture.fit)); },
                                  [](B& o, const V& v) { o.clips.capture.fit = *fitModeFromName(text(v)); }),
                              {"hermite", "linear", "none"}),
                      "captures", true),
                kCapture),
        grouped(needs(range(row("fitTolerance", OptionType::Number, all, "animation",
                                "Largest weight error the fitted curve may have at any captured row, every target",
                                [](const B& o) -> V { return o.clips.capture.tolerance; },
                                [](B& o, const V& v) { o.clips.capture.tolerance = num(v); }),
                            0, kFloatMax),
                      "captures", true),
                kCapture),
        grouped(needs(row("clipName", OptionType::Text, all, "animation",
                          "Name of the {captures} clip (one take only; default: the file stem)",
                          [](const B& o) -> V { return o.clips.clipName; },
                          [](B& o, const V& v) { o.clips.clipName = text(v); }),
                      "captures", true),
                kCapture),
        grouped(needs(choices(row("captureFormat", OptionType::Choice, notRig, "",
                                  "auto (from the header or keys), livelinkface, csv (a time or frame column) or a2f "
                                  "(Audio2Face JSON)",
                                  [](const B& o) -> V { return std::string(captureFormatName(o.clips.capture.format)); },
                                  [](B& o, const V& v) { o.clips.capture.format = *captureFormatFromName(text(v)); }),
                              {"auto", "livelinkface", "csv", "a2f"}),
                      "captures", true),
                kCapture),
        grouped(needs(row("trim", OptionType::Interval, notRig, "",
                          "Keep the take's rows from START to END seconds (from its first row)",
                          [](const B& o) -> V {
                              if (!o.clips.capture.trim) return std::vector<double>{};
                              return std::vector<double>{o.clips.capture.trimStart, o.clips.capture.trimEnd};
                          },
                          [](B& o, const V& v) {
                              const auto& t = std::get<std::vector<double>>(v);
                              o.clips.capture.trim = t.size() == 2;
                              if (t.size() == 2) o.clips.capture.trimStart = t[0], o.clips.capture.trimEnd = t[1];
                          }),
                      "captures", true),
                kCapture, "START:END"),
        grouped(needs(range(row("timecodeFps", OptionType::Number, notRig, "",
                                "Frames per second of a Live Link Face timecode's frame field",
                                [](const B& o) -> V { return o.clips.capture.timecodeFps; },
                                [](B& o, const V& v) { o.clips.capture.timecodeFps = num(v); }),
                            kMinFps, kMaxFps),
                      "captures", true),
                kCapture),
        grouped(row("strict", OptionType::Flag, notRig, "",
                    "Names that match nothing are errors, not warnings: capture and speech channels that reach no "
                    "target, targets no channel drives, {materials} entries for materials the mesh lacks",
                    [](const B& o) -> V { return o.clips.capture.strict; },
                    [](B& o, const V& v) { o.clips.capture.strict = o.build.strictMaterials = flag(v); }),
                kCapture),
    };
}

// Speech in (docs/speech.md): fitted with the capture rows' {fit}, {fitTolerance} and {strict}.
std::vector<OptionSpec> speechRows() {
    const unsigned all = kEveryFrontEnd, notRig = kCommandLine | kPython;
    auto seconds = [&](const char* key, const char* help, double SpeechOptions::*field) {
        return grouped(needs(range(row(key, OptionType::Number, all, "animation", help,
                                       [field](const B& o) -> V { return o.clips.speechOptions.*field; },
                                       [field](B& o, const V& v) { o.clips.speechOptions.*field = num(v); }),
                                   0, 10),
                             "speech", true),
                       kSpeech, "SECONDS");
    };
    return {
        grouped(row("speech", OptionType::Path, all, "animation",
                    "Viseme cues as one clip named after the file stem (Azure TTS viseme events, Amazon Polly speech "
                    "marks, Rhubarb Lip Sync TSV/JSON/XML), coarticulated and fitted to keys (docs/speech.md)",
                    [](const B& o) -> V { return o.clips.speech; },
                    [](B& o, const V& v) { o.clips.speech = text(v); }),
                kSpeech, "FILE"),
        grouped(needs(choices(row("speechFormat", OptionType::Choice, notRig, "",
                                  "auto (from the content), azure, polly, rhubarb-tsv, rhubarb-json or rhubarb-xml",
                                  [](const B& o) -> V { return std::string(speechFormatName(o.clips.speechOptions.format)); },
                                  [](B& o, const V& v) { o.clips.speechOptions.format = *speechFormatFromName(text(v)); }),
                              {"auto", "azure", "polly", "rhubarb-tsv", "rhubarb-json", "rhubarb-xml"}),
                      "speech", true),
                kSpeech),
        grouped(needs(row("speechMap", OptionType::Path, all, "animation",
                          "Which targets each viseme drives, replacing entries of the built-in tables "
                          "(schema/speech-map.schema.json)",
                          [](const B& o) -> V { return o.clips.speechOptions.mapPath; },
                          [](B& o, const V& v) { o.clips.speechOptions.mapPath = text(v); }),
                      "speech", true),
                kSpeech, "MAP.json"),
        seconds("speechAttack", "Seconds a viseme takes to reach its weight (a crossfade centred on the cue's start)",
                &SpeechOptions::attack),
        seconds("speechRelease", "Seconds a viseme takes to relax into silence (centred on the cue's end)",
                &SpeechOptions::release),
    };
}

OptionSpec engineRow() {
    std::vector<std::string> names = engineNames();
    return grouped(choices(row("targetEngine", OptionType::Choice, kCommandLine | kPython, "",
                               "Write only what this engine reads correctly (docs/engines.md): blender and assimp get "
                               "LINEAR keys ({bake} 60 unless {bake} is given, capture takes {fit} linear); an option "
                               "the engine misreads is refused (blender: {compress}; assimp: {quantize}, {compress})",
                               [](const B& o) -> V { return o.targetEngine; },
                               [](B& o, const V& v) { o.targetEngine = text(v); }),
                           names),
                   kRun);
}

// The limits (types.hpp's Limits). Each row names the commands it bounds: build and animate take
// all but validate's; inspect, sample, validate, extract and targets the ones their readers use.
std::vector<OptionSpec> limitRows() {
    const unsigned scopes = kCommandLine | kPython;
    const unsigned building = kBuildCommand | kAnimateCommand;
    const unsigned everyReader = building | kInspectCommand | kSampleCommand | kValidateCommand | kExtractCommand |
                                 kTargetsCommand;
    auto bounds = [](OptionSpec r, unsigned commands) {
        r.commands = commands;
        return r;
    };
    auto bytes = [&](const char* key, const char* help, uint64_t Limits::*field, unsigned commands) {
        return bounds(grouped(range(row(key, OptionType::Integer, scopes, "", help,
                                        [field](const B& o) -> V { return int64_t(o.build.limits.*field); },
                                        [field](B& o, const V& v) { o.build.limits.*field = uint64_t(whole(v)); }),
                                    1, kInt64Max),
                              kLimits),
                      commands);
    };
    std::vector<OptionSpec> rows{
        bytes("maxInputBytes", "Largest mesh or glTF input file (OBJ, .glb, .gltf, .bin), in bytes",
              &Limits::maxInputBytes, everyReader),
        bytes("maxSideFileBytes", "Largest .mtl, texture image, timeline, capture take or map, speech file or map, in bytes",
              &Limits::maxSideFileBytes, building | kExtractCommand | kTargetsCommand),
        bounds(grouped(range(row("maxJsonDepth", OptionType::Integer, scopes, "",
                                 "Deepest nesting of arrays/objects in a JSON input (timeline, glTF)",
                                 [](const B& o) -> V { return int64_t(o.build.limits.maxJsonDepth); },
                                 [](B& o, const V& v) { o.build.limits.maxJsonDepth = int(whole(v)); }),
                             1, 10000),
                       kLimits),
               everyReader),
        bounds(grouped(range(row("maxCoordinate", OptionType::Number, scopes, "",
                                 "Largest |coordinate| accepted in an OBJ (non-finite ones never are)",
                                 [](const B& o) -> V { return o.build.limits.maxCoordinate; },
                                 [](B& o, const V& v) { o.build.limits.maxCoordinate = num(v); }),
                             0, DBL_MAX, true),
                       kLimits),
               kBuildCommand | kTargetsCommand),  // the OBJ readers: build's meshes, targets' shapes
        bytes("maxFrames", "Most frames per clip that sample prints or {bake} samples", &Limits::maxFrames,
              building | kSampleCommand),
        bytes("maxKeys", "Most keys in one clip (timeline or glTF sampler)", &Limits::maxKeys, building | kSampleCommand),
        bytes("maxSampleValues", "Most numbers sample makes and reads for one file: frames x weights over its clips",
              &Limits::maxSampleValues, building | kSampleCommand),
        bytes("maxCaptureColumns", "Most columns in a capture take (CSV header or Audio2Face facsNames)",
              &Limits::maxCaptureColumns, building),
        bytes("maxValidateBytes",
              "Most bytes validate hands the validator at once: a file and the files it names, in bytes (the "
              "validator holds about three copies; docs/limits.md)",
              &Limits::maxValidateBytes, kValidateCommand),
        bounds(grouped(row("allowOutsidePaths", OptionType::Flag, scopes, "",
                           "Let mtllib, map_Kd and glTF URIs name files outside the input's folder tree (symlinks "
                           "resolved); off: such files are refused",
                           [](const B& o) -> V { return o.build.limits.allowOutsidePaths; },
                           [](B& o, const V& v) { o.build.limits.allowOutsidePaths = flag(v); }),
                       kLimits),
               everyReader),
    };
    for (auto& r : rows) r.rigOverride = (r.commands & kBuildCommand) != 0;  // build --rig takes build's limits
    return rows;
}

std::vector<OptionSpec> makeTable() {
    std::vector<OptionSpec> all;
    auto add = [&](std::vector<OptionSpec> rows) {
        for (auto& r : rows) all.push_back(std::move(r));
    };
    add(meshRows());
    add(runRows());
    add(compressRows());
    add({fsyncRow()});
    add(animationRows());
    add(captureRows());
    add(speechRows());
    add({engineRow()});
    add(limitRows());
    for (auto& r : all) {
        // The clips and the limits are animate's options too (it adds clips as build makes them).
        if (r.group == kAnimation || r.group == kCapture || r.group == kSpeech) r.commands |= kAnimateCommand;
        if (!r.flag.empty()) continue;
        for (char c : r.key) {
            if (c >= 'A' && c <= 'Z') r.flag += '-', r.flag += char(c - 'A' + 'a');
            else r.flag += c;
        }
    }
    return all;
}

}  // namespace

std::vector<std::string> optionCommandNames(unsigned commands) {
    static const char* const kNames[] = {"build", "animate", "inspect", "sample", "validate", "extract", "targets"};
    std::vector<std::string> out;
    for (unsigned i = 0; i < sizeof kNames / sizeof *kNames; ++i)
        if (commands & (1u << i)) out.push_back(kNames[i]);
    return out;
}

const std::vector<OptionSpec>& buildOptionTable() {
    static const std::vector<OptionSpec> table = makeTable();
    return table;
}

}  // namespace morphkit
