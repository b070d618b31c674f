// morphkit's embedding API (docs/library.md): one call does what `morphkit build` does, from OBJ
// files (buildFile) or from arrays in memory (buildFromArrays), and returns what it did. Both run the
// same stages as the CLI (which calls buildFile), so the same inputs give the same bytes, and every
// mistake is an Error value: nothing prints, nothing exits, nothing throws.
#pragma once

#include "morphkit/animation.hpp"
#include "morphkit/import.hpp"
#include "morphkit/inspect.hpp"
#include "morphkit/rig.hpp"

namespace morphkit {

// Where the clips come from; the same for both entry points. A timeline (file or struct) or
// animation.frames, plus any capture takes. No clips when all are empty.
struct ClipInputs {
    std::string timelineFile;          // --timeline FILE (docs/timeline.md)
    // ... or the same in memory: weights per target in the targets' order. Not with timelineFile.
    // Its `captures` (takes fitted at build time) are read like a timeline file's.
    std::optional<Timeline> timeline;
    AnimationOptions animation;        // --frames (without a timeline), --fps, --interpolation, --bake
    std::vector<std::string> captures; // --capture TAKE, repeatable: one clip each (docs/capture.md)
    CaptureOptions capture;            // their switches (--capture-map, --fit, --trim, ...)
    std::string clipName;              // --clip-name: the clip of a single take; empty: its file stem
    std::string speech;                // --speech FILE: viseme cues as one clip (docs/speech.md), fitted with `capture`'s fit
    SpeechOptions speechOptions;       // --speech-format, --speech-map, --speech-attack, --speech-release
};

// `morphkit build` as one struct; every default is the CLI's.
struct BuildFileOptions {
    std::string neutral;               // the neutral OBJ
    std::vector<TargetInput> targets;  // in order; names unique (targetsInDir lists a folder)
    // .glb, or .gltf (plus a .bin beside it), written atomically. Empty: nothing is written and the
    // .glb's bytes are returned in BuildReport::glb.
    std::string output;
    std::string name;                  // of the glTF mesh and node; empty: the output's stem, else "mesh"
    BuildOptions build;
    ClipInputs clips;
    bool fsync = false;                // --fsync
    ImportHooks hooks;                 // progress while targets are read (called from worker threads)
    // --rig (docs/rig.md): in-betweens (targets named NAME@W), splits, mirrors, correctives. The
    // timeline then animates the rig's targets; the file gets the derived ones.
    RigOperations rig;
    // --target-engine (engines.hpp): the preset applied to these options before the build, by
    // finishBuildRequest (options.hpp) or by buildFile itself; empty for none.
    std::string targetEngine;
};

// What one capture take became.
struct CaptureSummary {
    std::string file;
    std::string clip;
    CaptureFormat format = CaptureFormat::Csv;
    size_t channels = 0;   // capture channels that drive a target
    size_t targets = 0;    // targets driven
    FitReport fit;
    std::string worstTarget;
    std::string speechFormat;  // a speech file (docs/speech.md): its format name; empty for a capture take
    size_t cues = 0;           // a speech file: the cues (Azure blend shapes: the frames) read
};

struct BuildReport {
    std::vector<std::string> files;  // written: the output (a .gltf: then its .bin); empty without an output
    std::vector<uint8_t> glb;        // without an output: the .glb file's bytes
    size_t vertices = 0;             // glTF vertices over all primitives
    size_t triangles = 0;
    size_t primitives = 0;
    size_t targets = 0;
    size_t clips = 0;
    size_t inputBytes = 0;           // neutral and target OBJ files (arrays: their bytes), embedded textures
    size_t outputBytes = 0;          // every file written (or glb.size())
    std::map<std::string, size_t> bytesByCategory;   // .glb only: geometry, targets, animation, images, other
    std::optional<InspectQuantization> quantization; // with build.quantize: step and largest errors
    std::vector<CaptureSummary> captures;
    std::vector<RigOpReport> rig;    // what each rig operation made (docs/rig.md)
    std::vector<Warning> warnings;   // everything this build warned about, in order
    double readSeconds = 0, encodeSeconds = 0, writeSeconds = 0;  // wall time of the stages
};

// The clips `in` asks for, against a mesh's target names (what `build` and `animate` export), and
// the timeline they came from (its capture clips' files are inputs too); each capture take's
// summary is appended to `captures`.
MORPHKIT_API Result<std::vector<Clip>> planClips(const ClipInputs& in, const std::vector<std::string>& targetNames,
                                                 const Limits& limits, Timeline& timeline, Diagnostics& diag,
                                                 std::vector<CaptureSummary>& captures);
// The files the takes and maps are read from (inputs an output may not overwrite): those of `in`,
// and those of `timeline`'s capture clips when given.
MORPHKIT_API std::vector<std::string> captureInputs(const ClipInputs& in, const Timeline* timeline);

// The files an output path will write: it, and for .gltf (any case) the .bin beside it
// (gltf_write.cpp's name); none for an empty path. What the input-as-output check compares.
MORPHKIT_API std::vector<std::string> plannedOutputs(const std::string& output);

// `output` ends in .glb or .gltf (any case) and its folder exists.
MORPHKIT_API Result<Unit> checkOutputPath(const std::string& output);
// A build report's path (the CLI's --report, Python's report=), before any work: its folder exists
// (else an output error), it is no folder (output error) and none of the files `output` writes (usage
// error); the errors' option is "report". Empty: no report, nothing to check.
MORPHKIT_API Result<Unit> checkReportPath(const std::string& report, const std::string& output);
// The whole build. Warnings also go to `diag` as they happen, so a caller sees them when the build
// fails too; errors name the file and line as the CLI's do.
MORPHKIT_API Result<BuildReport> buildFile(const BuildFileOptions& options, Diagnostics& diag);
MORPHKIT_API Result<BuildReport> buildFile(const BuildFileOptions& options);

// ---------------------------------------------------------------------------------------------
// In memory: the neutral and targets as arrays, as a DCC tool or an editor holds them.

struct MaterialArrays {
    std::string name;
    glm::vec4 baseColor{1.0f, 1.0f, 1.0f, 1.0f};  // linear RGBA, as an MTL's Kd and d
    // A PNG or JPEG file to embed; relative to the working directory, which it must not leave
    // unless build.limits.allowOutsidePaths (the policy map_Kd has). Empty: none.
    std::string texture;
};

// One mesh as OBJ holds it: attribute arrays and faces of any size. Indices are 0-based.
struct MeshArrays {
    std::vector<float> positions;          // x y z per position
    std::vector<float> normals;            // x y z per normal; empty: none (build.normals decides)
    std::vector<float> texcoords;          // u v per texcoord, OBJ convention (v up); empty: none
    std::vector<uint32_t> faceSizes;       // corners per face, each >= 3 (a triangle list: all 3)
    std::vector<uint32_t> indices;         // per corner, face after face: its position
    std::vector<uint32_t> normalIndices;   // per corner: its normal; empty: the position index
    std::vector<uint32_t> texcoordIndices; // per corner: its texcoord; empty: the position index
    std::vector<int32_t> faceMaterials;    // per face: index into `materials`, -1 none; empty: all -1
    std::vector<MaterialArrays> materials;
};

// A target: dense positions, or sparse offsets from the neutral; optional normals.
struct TargetArrays {
    std::string name;                  // unique
    std::vector<float> positions;      // x y z per neutral position; empty when sparse
    std::vector<uint32_t> indices;     // sparse: the positions that move, each once ...
    std::vector<float> deltas;         // ... and x y z offsets from the neutral per index (input units)
    std::vector<float> normals;        // x y z per neutral normal, same normal indices; empty: none
};

struct BuildArraysOptions {
    MeshArrays neutral;
    std::vector<TargetArrays> targets;
    std::string output;                // as in BuildFileOptions: empty returns the .glb bytes
    std::string name;                  // empty: the output's stem, else "mesh"
    BuildOptions build;
    ClipInputs clips;
    bool fsync = false;
};

// The arrays are checked as the OBJ reader checks a file (lengths, index ranges, finite coordinates
// within limits.maxCoordinate) and then take the same path: a wrong length or index is an Input
// error, never a crash. Errors and warnings name "<neutral>" or "<target NAME>" as their file and
// the 1-based face (or position) as their line. Sparse deltas are added to the neutral in double and
// rounded once to float, as a target OBJ's text would be read.
MORPHKIT_API Result<BuildReport> buildFromArrays(const BuildArraysOptions& options, Diagnostics& diag);
MORPHKIT_API Result<BuildReport> buildFromArrays(const BuildArraysOptions& options);

}  // namespace morphkit
