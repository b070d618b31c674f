// Animation stages: timeline files, curves, baking, and the glTF spec evaluator behind `sample`.
// (Owned by the animation work; see docs/timeline.md.)
#pragma once

#include "morphkit/types.hpp"
#include "morphkit/capture.hpp"
#include "morphkit/speech.hpp"

namespace morphkit {

// ---------------------------------------------------------------------------------------------
// Curves and options

// The authored curve of a clip. All targets of a clip share it (one glTF sampler per node).
enum class Curve {
    Step,        // hold each key until the next           -> glTF STEP
    Linear,      // lerp between keys                       -> glTF LINEAR
    Hermite,     // cubic, zero tangents at every key (seed eq. 3-5)       -> CUBICSPLINE
    CatmullRom,  // cubic, m_k = (v_k+1 - v_k-1) / (t_k+1 - t_k-1), 0 at the ends -> CUBICSPLINE
    Cubic,       // cubic, tangents written on the keys     -> CUBICSPLINE
};

// How clips are written (docs/pointer.md): one `weights` channel holding every target's weight
// at shared key times (read by every engine), or KHR_animation_pointer channels, one per target
// a clip owns (/nodes/{n}/weights/{k}), so clips layer without holding each other's targets.
enum class AnimationChannels { Weights, Pointer };

// Every animation switch of `morphkit build` and its default, once. --help prints these.
struct AnimationOptions {
    int frames = 0;                        // --frames N: one clip per target, neutral -> target; 0 = none
    Curve interpolation = Curve::Linear;   // curve of the --frames clips (linear or hermite)
    double fps = 24.0;                     // frames per second of --frames clips (timelines carry their own)
    double bakeFps = 0.0;                  // --bake FPS: resample every clip as LINEAR keys; 0 = keep curves
    double bakeTolerance = 1e-4;           // weight: a baked key linear interpolation reproduces this well is dropped
    // STEP clips as LINEAR keys that hold each value until one float step before the next key: for
    // importers whose keys carry no interpolation mode (assimp 5.2, docs/engines.md). Set by
    // --target-engine assimp; false keeps STEP samplers.
    bool stepHolds = false;
    AnimationChannels channels = AnimationChannels::Weights;  // --animation-channels
    // The build writes weights outputs as normalized integers (BuildOptions::weightOutputs, copied
    // here by buildFile): capture and speech fits then leave room for their rounding.
    bool normalizedWeights = false;
};

// "step", "linear", "hermite", "catmull-rom", "cubic"; nullopt for anything else.
MORPHKIT_API std::optional<Curve> curveFromName(const std::string& name);
MORPHKIT_API const char* curveName(Curve curve);

// ---------------------------------------------------------------------------------------------
// Timeline: clips resolved to target indices and seconds (timeline.cpp)

struct TimelineKey {
    double time = 0;               // seconds, strictly increasing within a clip
    double frame = 0;              // the same instant in frames (time * fps), for messages
    std::vector<double> weights;   // one per target; targets a key does not name are 0
    std::vector<double> inSlope;   // one per target, weight per second; Curve::Cubic only (else empty)
    std::vector<double> outSlope;  // one per target, weight per second; Curve::Cubic only (else empty)
};

struct TimelineClip {
    std::string name;               // unique within a timeline
    Curve curve = Curve::Linear;
    double fps = 24.0;              // frames per second the keys were authored in
    std::vector<TimelineKey> keys;  // at least 2
    // The targets the clip owns: with AnimationChannels::Pointer, the ones it animates (the file's
    // "targets", else every target its keys name). Empty: the targets with a non-zero weight at a key.
    std::vector<size_t> targets;
};

// A clip with "capture": a take fitted at build time (docs/capture.md), not keys.
struct TimelineCapture {
    size_t position = 0;      // its index in the file's "clips" (the glTF animation order)
    std::string name;
    std::string path;         // the take, resolved against the timeline's folder
    CaptureOptions options;   // mapPath resolved the same way
    bool speech = false;      // "speech" instead of "capture": `path` is a speech file (docs/speech.md)
    SpeechOptions speechOptions;  // its mapPath resolved the same way
    std::string over;         // speech: the clip (authored or capture) whose other targets it plays over
};

struct Timeline {
    double fps = 24.0;
    std::vector<TimelineClip> clips;        // the authored clips, in file order
    std::vector<TimelineCapture> captures;  // the capture clips, in file order
};

// The JSON Schema (schema/timeline.schema.json, embedded at build time).
MORPHKIT_API const char* timelineSchemaText();
// Parses, checks against the schema, then semantically against `targetNames`. `path` names the
// file in errors; errors carry the JSON pointer and the offending value. `limits`: JSON depth
// (checked before parsing), keys per clip (docs/limits.md).
MORPHKIT_API Result<Timeline> parseTimeline(const std::string& text, const std::string& path,
                                            const std::vector<std::string>& targetNames,
                                            const Limits& limits = Limits{});
// Reads through readInputText (a regular file of at most limits.maxSideFileBytes), then parses.
MORPHKIT_API Result<Timeline> loadTimeline(const std::string& path, const std::vector<std::string>& targetNames,
                                           const Limits& limits = Limits{});
// Schema check only (no target names needed): for tools and tests that vet timeline files.
MORPHKIT_API Result<Unit> checkTimelineSchema(const std::string& text, const std::string& path,
                                              const Limits& limits = Limits{});

// ---------------------------------------------------------------------------------------------
// Curves (curves.cpp)

// The seed's run: one clip per target, named after it, weight 0 at frame 0 to 1 at frame N.
MORPHKIT_API Timeline seedTimeline(const std::vector<std::string>& targetNames, const AnimationOptions& options);
// Tangents of `clip` for every key and target, weight per second (zeros for step/linear/hermite).
MORPHKIT_API void clipTangents(const TimelineClip& clip, std::vector<std::vector<double>>& in,
                               std::vector<std::vector<double>>& out);
// The timeline's own evaluation: every target's weight at `seconds` (clamped outside the keys).
MORPHKIT_API std::vector<double> evaluateClip(const TimelineClip& clip, double seconds);
// The same at many instants (tangents computed once): one row of weights per time.
MORPHKIT_API std::vector<std::vector<double>> sampleClip(const TimelineClip& clip, const std::vector<double>& times);
// A glTF-ready clip: STEP, LINEAR or CUBICSPLINE with per-second tangents.
MORPHKIT_API Clip exportClip(const TimelineClip& clip);
// Checks the options, then exports every clip (baked when options.bakeFps > 0; a clip that would
// take more than limits.maxFrames samples is a usage error naming it, before any is taken).
MORPHKIT_API Result<std::vector<Clip>> exportClips(const Timeline& timeline, const AnimationOptions& options,
                                                   const Limits& limits = Limits{});
MORPHKIT_API Result<Unit> checkAnimationOptions(const AnimationOptions& options);
// Seconds as a glTF float key time, rounded toward zero so that a player evaluating at exactly
// frame / fps (in double) is at or after the key, never just before it (matters for STEP).
MORPHKIT_API float keyTime(double seconds);

// ---------------------------------------------------------------------------------------------
// Baking (bake.cpp)

// LINEAR keys at every multiple of 1/fps within the clip (plus its authored key times), minus
// those that linear interpolation of the kept keys reproduces within `tolerance` (weight) at every
// sampled instant. Step clips stay STEP: they are already plain keys, and a ramp could only approximate a jump.
MORPHKIT_API Clip bakeClip(const TimelineClip& clip, double fps, double tolerance);
// A STEP clip as LINEAR keys: each key, then its values again one float step before the next key's
// time, so linear interpolation holds every value until the jump (AnimationOptions::stepHolds).
// Any other clip is returned as it is.
MORPHKIT_API Clip stepAsLinearHolds(const Clip& clip);
// The number of grid instants bakeClip samples `clip` at (computed in double, so 1e9 fps or a
// 10^12 s clip is just a large number); checked against limits.maxFrames before baking.
MORPHKIT_API double bakeSampleCount(const TimelineClip& clip, double fps);
MORPHKIT_API Result<Unit> checkBakeFrames(const TimelineClip& clip, double fps, const Limits& limits);

// ---------------------------------------------------------------------------------------------
// Sampling any glTF file per the spec (sample.cpp); independent of the timeline code above.

struct SampleOptions {
    std::string clip;  // animation name; empty = every animation
    double fps = 0;    // frames per second to sample at; 0 = the animation's extras.fps, else 24
};

struct SampledClip {
    std::string name;
    double fps = 0;                          // the rate it was sampled at
    double duration = 0;                     // seconds: the largest input time of its samplers
    std::vector<std::string> columns;        // one per weight: target name (node.target with several nodes)
    std::vector<double> times;               // per frame k: k / fps, seconds
    std::vector<std::vector<double>> rows;   // per frame: one weight per column
};

struct SampleReport {
    std::string file;
    std::vector<SampledClip> clips;          // file order; animations without weights channels are skipped
};

// glTF sampler modes, as in the file.
enum class SamplerMode { Step, Linear, CubicSpline };
// Evaluates element `i` of a sampler with `n` weights per key at `t` seconds, per glTF 2.0
// (Animations, Appendix C): clamped outside the key range. `output` is as stored (CUBICSPLINE:
// in-tangents, values, out-tangents per key).
MORPHKIT_API double evaluateSampler(const std::vector<float>& input, const std::vector<float>& output,
                                    SamplerMode mode, size_t n, size_t i, double t);
// Frames are counted in double before any is evaluated: more than limits.maxFrames (or a sampler
// with more than limits.maxKeys keys) is an error naming the clip.
MORPHKIT_API Result<SampleReport> sampleFile(const std::string& path, const SampleOptions& options, Diagnostics& diag,
                                             const Limits& limits = Limits{});

}  // namespace morphkit
