// Face-capture takes in (docs/capture.md): readers for Live Link Face / ARKit CSV, generic CSV and
// Audio2Face JSON (capture_read.cpp), channel -> target mapping (capture_map.cpp), and the fit of the
// mapped weight curves to the fewest shared glTF keys within a tolerance (capture_fit.cpp).
// Plain data in and out; errors as values, warnings into the caller's Diagnostics.
#pragma once

#include "morphkit/types.hpp"

#include <map>

namespace morphkit {

enum class CaptureFormat { Auto, LiveLinkFace, Csv, Audio2Face };
enum class FitMode {
    Hermite,  // fewest CUBICSPLINE keys, tangents per second
    Linear,   // fewest LINEAR keys
    None,     // every row a LINEAR key (exact up to float rounding)
};

// "auto", "livelinkface", "csv", "a2f"; nullopt for anything else.
MORPHKIT_API std::optional<CaptureFormat> captureFormatFromName(const std::string& name);
MORPHKIT_API const char* captureFormatName(CaptureFormat format);
// "hermite", "linear", "none".
MORPHKIT_API std::optional<FitMode> fitModeFromName(const std::string& name);
MORPHKIT_API const char* fitModeName(FitMode mode);

// Every capture switch of `morphkit build` (and of a timeline capture clip) and its default, once.
struct CaptureOptions {
    CaptureFormat format = CaptureFormat::Auto;
    double timecodeFps = 60.0;  // Live Link Face: frames per second of the timecode's FF field
    double fps = 0;             // generic CSV with a `frame` column: frames per second (0 = not given)
    bool trim = false;          // keep only rows with trimStart <= t <= trimEnd ...
    double trimStart = 0;       // ... seconds from the take's first row
    double trimEnd = 0;
    std::string mapPath;        // --capture-map MAP.json; empty: the automatic rules alone
    bool strict = false;        // unmapped channels and undriven targets are errors, not warnings
    FitMode fit = FitMode::Hermite;
    double tolerance = 0.001;   // weight: the largest error allowed at any captured sample
    // Fit each driven target on its own (a ClipChannel each, the same tolerance), for
    // AnimationChannels::Pointer; set from AnimationOptions::channels by planClips.
    bool perTarget = false;
    // The keys will be stored as normalized integers (BuildOptions::weightOutputs): fit within the
    // tolerance less 16-bit rounding, and keep the clip float where the stored keys would still
    // leave the tolerance at some row. Set from AnimationOptions::normalizedWeights by planClips.
    bool normalizedOutputs = false;
};

// ---------------------------------------------------------------------------------------------
// Reading (capture_read.cpp)

struct CaptureChannel {
    std::string name;            // as written in the file
    int column = 0;              // 1-based CSV column, or 1-based index in Audio2Face facsNames
    std::vector<double> values;  // one per row, weight as captured (never clamped)
};

struct CaptureTake {
    std::string file;
    CaptureFormat format = CaptureFormat::Csv;  // the format read (never Auto)
    double fps = 0;                // rows per second: given (exportFps, --fps) or estimated from the times
    double startTime = 0;          // seconds of the first row on the file's own clock (the clip starts at 0)
    std::vector<double> times;     // per row: seconds from the first row, strictly increasing (also as float)
    std::vector<int> lines;        // per row: 1-based line in the file (0 for JSON)
    std::vector<CaptureChannel> channels;
    std::vector<std::string> ignoredColumns;  // read but not channels (Live Link Face head/eye rotations)
};

// Parses a take from memory; `path` names it in errors. Every error names the file, the line (row)
// and the column. Warnings (ignored columns) go to `diag`.
MORPHKIT_API Result<CaptureTake> parseCapture(const std::string& text, const std::string& path,
                                              const CaptureOptions& options, const Limits& limits, Diagnostics& diag);
// Reads through readInputText (a regular file of at most limits.maxSideFileBytes), then parses
// and trims (options.trim).
MORPHKIT_API Result<CaptureTake> loadCapture(const std::string& path, const CaptureOptions& options,
                                             const Limits& limits, Diagnostics& diag);
// The rows with start <= t <= end, times shifted so the first kept row is at 0. Fewer than 2 rows
// left is a usage error.
MORPHKIT_API Result<CaptureTake> trimCapture(const CaptureTake& take, double start, double end);

// ---------------------------------------------------------------------------------------------
// Mapping capture channels to the rig's targets (capture_map.cpp)

struct CaptureMapEntry {
    std::string target;
    double gain = 1.0;
};

// An explicit map file (schema/capture-map.schema.json).
struct CaptureMap {
    std::string file;
    std::map<std::string, std::vector<CaptureMapEntry>> channels;  // channel name -> targets
    std::vector<std::string> ignore;                               // channels dropped on purpose
    bool automatic = true;  // the automatic rules map the channels the file does not name
};

struct ChannelDrive {
    size_t channel = 0;  // index into CaptureTake::channels
    size_t target = 0;   // index into the target names
    double gain = 1.0;   // target weight += gain x channel value
    bool fromMap = false;
};

struct CaptureMapping {
    std::vector<ChannelDrive> drives;            // channel order, then target order
    std::vector<std::string> unmappedChannels;   // reached no target
    std::vector<std::string> undrivenTargets;    // no channel drives them (they stay 0)
    std::vector<std::string> ignoredChannels;    // named in the map's "ignore"
};

// The automatic rule's key for a name: prefix up to the last '.' or ':' dropped, separators and
// case dropped, a side suffix (Left/Right, _L/_R, camelCase L/R) turned into "|l" / "|r".
MORPHKIT_API std::string canonicalChannelName(const std::string& name);
MORPHKIT_API const char* captureMapSchemaText();
MORPHKIT_API Result<CaptureMap> parseCaptureMap(const std::string& text, const std::string& path,
                                                const Limits& limits = Limits{});
MORPHKIT_API Result<CaptureMap> loadCaptureMap(const std::string& path, const Limits& limits = Limits{});
// Applies the map (if any) then the automatic rules. A map naming a channel the take lacks or an
// unknown target is an input error naming the map; with `strict` so is an unmapped channel or an
// undriven target (otherwise one warning lists each kind).
MORPHKIT_API Result<CaptureMapping> mapCapture(const CaptureTake& take, const std::vector<std::string>& targetNames,
                                               const CaptureMap* map, bool strict, Diagnostics& diag);
// Per target, one weight per row: the sum of gain x channel over the drives (0 when undriven).
MORPHKIT_API std::vector<std::vector<double>> targetCurves(const CaptureTake& take, const CaptureMapping& mapping,
                                                           size_t targetCount);

// ---------------------------------------------------------------------------------------------
// Fitting (capture_fit.cpp)

struct FitReport {
    FitMode mode = FitMode::Hermite;
    double tolerance = 0;
    size_t rows = 0;          // captured samples per target (keys before)
    size_t keys = 0;          // keys after, shared by every target
    double maxError = 0;      // largest |glTF-evaluated weight - captured weight| over every row and target
    size_t worstTarget = 0;   // where maxError is
    double worstTime = 0;     // seconds
    double seconds = 0;       // wall-clock time the fit took (for reports and benchmarks; not in the file)
};

struct FittedClip {
    Clip clip;
    FitReport report;
};

// The fewest keys (greedy, each segment extended as far as the tolerance allows) such that the clip,
// evaluated per glTF 2.0 from the float data it stores, is within `tolerance` of curves[target][row]
// at times[row] for every row and target. Hermite: independent in/out tangents per key, fitted by
// least squares per segment. `times` strictly increasing and distinct as float seconds.
MORPHKIT_API Result<FittedClip> fitClip(const std::string& name, const std::vector<double>& times,
                                        const std::vector<std::vector<double>>& curves, FitMode mode,
                                        double tolerance, double fps);

// fitClip for a clip whose outputs the build stores as normalized integers (`normalized`, from
// CaptureOptions::normalizedOutputs; weight_storage.hpp): the keys as stored, rounded, must stay
// within `tolerance` at every row. Fitted at `tolerance` first; where the rounded keys leave it,
// fitted again at `tolerance` less 16-bit rounding (1.5e-5); where even those leave it, the first
// fit is kept with Clip::floatOutputs. The report's maxError is that of the keys as stored.
MORPHKIT_API Result<FittedClip> fitClipStored(const std::string& name, const std::vector<double>& times,
                                              const std::vector<std::vector<double>>& curves, FitMode mode,
                                              double tolerance, double fps, bool normalized);
// Largest |clip(times[row]) - curves[target][row]|, the clip evaluated by evaluateSampler (the
// evaluator `morphkit sample` uses); fills worst target and time.
MORPHKIT_API double clipError(const Clip& clip, const std::vector<double>& times,
                              const std::vector<std::vector<double>>& curves, size_t& worstTarget, double& worstTime);

// ---------------------------------------------------------------------------------------------
// A take, mapped and fitted: one clip (capture_clip.cpp)

struct CaptureClip {
    FittedClip fitted;
    CaptureMapping mapping;
    std::string file;      // the take
    CaptureFormat format = CaptureFormat::Csv;
};

MORPHKIT_API Result<Unit> checkCaptureOptions(const CaptureOptions& options);
// Reads `path`, the map (options.mapPath), maps onto `targetNames`, fits. `clipName` empty: the
// take's file stem.
MORPHKIT_API Result<CaptureClip> loadCaptureClip(const std::string& path, const std::string& clipName,
                                                 const std::vector<std::string>& targetNames,
                                                 const CaptureOptions& options, const Limits& limits,
                                                 Diagnostics& diag);

}  // namespace morphkit
