// Speech in (docs/speech.md): viseme events from TTS engines and lip-sync tools -> weight clips.
// Readers for Azure TTS viseme events (IDs and blend-shape frames), Amazon Polly speech marks and
// Rhubarb Lip Sync (TSV, JSON, XML) (speech_read.cpp); built-in viseme -> target tables onto a rig's
// Oculus viseme targets or ARKit mixes, with a map file overriding entries (speech_map.cpp);
// coarticulated weight curves fitted with the capture fitter (speech_clip.cpp).
// Speech is capture with different inputs: the name rules, limits and fitter are the capture ones.
#pragma once

#include "morphkit/capture.hpp"

#include <map>

namespace morphkit {

enum class SpeechFormat { Auto, Azure, Polly, RhubarbTsv, RhubarbJson, RhubarbXml };
// The viseme alphabet a file speaks: Azure IDs 0-21, Polly values, Rhubarb shapes A-H and X, and the
// 15 Oculus visemes (the tables' common middle, and what a speech map's "oculus" section names).
enum class VisemeSet { Azure, Polly, Rhubarb, Oculus };

// "auto", "azure", "polly", "rhubarb-tsv", "rhubarb-json", "rhubarb-xml"; nullopt for anything else.
MORPHKIT_API std::optional<SpeechFormat> speechFormatFromName(const std::string& name);
MORPHKIT_API const char* speechFormatName(SpeechFormat format);
MORPHKIT_API const char* visemeSetName(VisemeSet set);

// Every speech switch (--speech-format, --speech-map, --speech-attack, --speech-release) and its
// default, once. The fit (--fit, --fit-tolerance, --strict) is CaptureOptions'.
struct SpeechOptions {
    SpeechFormat format = SpeechFormat::Auto;
    std::string mapPath;   // --speech-map MAP.json (schema/speech-map.schema.json); empty: the built-in tables
    double attack = 0.07;  // seconds a viseme takes to reach its weight (centred on the cue's start)
    double release = 0.08; // seconds a viseme takes to relax into silence (centred on the cue's end)
};

// ---------------------------------------------------------------------------------------------
// Reading (speech_read.cpp)

struct SpeechCue {
    double start = 0;   // seconds on the audio's clock (never shifted: the clip plays with the audio)
    double end = 0;     // seconds, > start
    std::string value;  // the viseme in the file's set: Azure "0".."21", Polly "p", Rhubarb "A"
    int line = 0;       // 1-based line in the file (0 for a JSON array element: see pointer)
    std::string pointer;  // JSON pointer of the event ("" for line formats)
};

struct SpeechTrack {
    std::string file;
    SpeechFormat format = SpeechFormat::Polly;  // the format read (never Auto)
    VisemeSet set = VisemeSet::Polly;
    std::vector<SpeechCue> cues;                // in time order, contiguous or with gaps of rest
    // Azure with FacialExpression: the blend-shape frames as a take of 52 ARKit channels at 60 fps
    // (times from FrameIndex, on the audio's clock); they drive the targets instead of the IDs.
    std::optional<CaptureTake> frames;
    size_t skippedMarks = 0;                    // Polly sentence/word/ssml lines
};

// Parses from memory; `path` names the file in errors, each naming the line, row or JSON pointer.
MORPHKIT_API Result<SpeechTrack> parseSpeech(const std::string& text, const std::string& path, SpeechFormat format,
                                             const Limits& limits, Diagnostics& diag);
// Reads through readInputText (at most limits.maxSideFileBytes), then parses.
MORPHKIT_API Result<SpeechTrack> loadSpeech(const std::string& path, SpeechFormat format, const Limits& limits,
                                            Diagnostics& diag);
// The values a set defines, in table order (Azure "0".."21", ..., Oculus "sil".."U").
MORPHKIT_API std::vector<std::string> visemeValues(VisemeSet set);

// ---------------------------------------------------------------------------------------------
// Mapping visemes to targets (speech_map.cpp)

struct SpeechWeight {
    std::string target;
    double weight = 1.0;
};

// The built-in tables: a set's value -> Oculus visemes with weights; an Oculus viseme -> ARKit
// targets with weights (names in ARKit's camelCase; matched by the capture name rules).
MORPHKIT_API std::vector<SpeechWeight> builtinOculusMix(VisemeSet set, const std::string& value);
MORPHKIT_API std::vector<SpeechWeight> builtinArkitMix(const std::string& oculusViseme);

// A map file (schema/speech-map.schema.json): per set ("azure", "polly", "rhubarb") a value -> its
// pose, replacing the built-in chain; "oculus": an Oculus viseme -> its pose on this rig.
struct SpeechMap {
    std::string file;
    std::map<std::string, std::map<std::string, std::vector<SpeechWeight>>> sections;  // section -> value -> pose
};

// One viseme's pose on the rig: (target index, weight), target order.
using SpeechPose = std::vector<std::pair<size_t, double>>;

struct SpeechMapping {
    std::map<std::string, SpeechPose> poses;  // per value of the track's set that it uses
    std::vector<size_t> driven;               // targets some pose names, ascending
    std::vector<std::string> visemeTargets;   // Oculus visemes played by the rig's own viseme_* targets
    std::vector<std::string> missingTargets;  // ARKit names a built-in mix wanted and the rig lacks
};

MORPHKIT_API const char* speechMapSchemaText();
MORPHKIT_API Result<SpeechMap> parseSpeechMap(const std::string& text, const std::string& path,
                                              const Limits& limits = Limits{});
MORPHKIT_API Result<SpeechMap> loadSpeechMap(const std::string& path, const Limits& limits = Limits{});
// The pose of every value the track uses: the map's entry for it, else the built-in Oculus mix,
// each Oculus viseme played by the rig's viseme_* target of that name (capture name rules) or the
// map's / built-in ARKit mix. A map naming a target the rig lacks: a warning (that weight dropped),
// an error with `strict`. A track whose poses name no target of the rig is an error.
MORPHKIT_API Result<SpeechMapping> mapSpeech(const SpeechTrack& track, const std::vector<std::string>& targetNames,
                                             const SpeechMap* map, bool strict, Diagnostics& diag);

// ---------------------------------------------------------------------------------------------
// Coarticulation and fit (speech_clip.cpp)

// Per cue, the crossfade widths (seconds) at its start and end: attack into a sounding viseme,
// release into silence or rest, both cut to a closure's (PP, FF, Rhubarb A) length so it reaches
// its full weight at its midpoint.
struct CueRamps {
    double in = 0, out = 0;
};
MORPHKIT_API std::vector<CueRamps> cueRamps(const SpeechTrack& track, const SpeechOptions& options);
// The weight rows the clip is fitted to: times (seconds, 0 to the last cue's end plus half a
// release, at kSpeechRowsPerSecond plus every ramp's start and end) and per target one weight per row.
constexpr double kSpeechRowsPerSecond = 120;
struct SpeechCurves {
    std::vector<double> times;
    std::vector<std::vector<double>> curves;
};
MORPHKIT_API SpeechCurves speechCurves(const SpeechTrack& track, const SpeechMapping& mapping, size_t targetCount,
                                       const SpeechOptions& options);
// Whether the value is a closure of its set (reaches full weight however short).
MORPHKIT_API bool isClosure(VisemeSet set, const std::string& value);
MORPHKIT_API bool isSilence(VisemeSet set, const std::string& value);

struct SpeechClip {
    FittedClip fitted;
    std::string file;
    SpeechFormat format = SpeechFormat::Polly;
    size_t cues = 0;                  // cues read (Azure frames: frames read)
    size_t values = 0;                // distinct viseme values used (Azure frames: channels driving a target)
    std::vector<size_t> driven;       // targets the clip drives (the others stay 0)
};

MORPHKIT_API Result<Unit> checkSpeechOptions(const SpeechOptions& options);
// Reads `path` and the map (options.mapPath), maps onto `targetNames`, coarticulates and fits with
// fit.fit / fit.tolerance (fit.strict for the map). `clipName` empty: the file stem. With `over`
// (a clip on the same targets), the targets the speech does not drive play `over`'s weights (its
// keys become rows of the fit too): a talking face that blinks and frowns in one clip.
MORPHKIT_API Result<SpeechClip> loadSpeechClip(const std::string& path, const std::string& clipName,
                                               const std::vector<std::string>& targetNames,
                                               const SpeechOptions& options, const CaptureOptions& fit,
                                               const Limits& limits, Diagnostics& diag,
                                               const Clip* over = nullptr);

}  // namespace morphkit
