// Rig authoring (docs/rig.md): in-between and corrective shapes, left/right splits and mirrors,
// baked into plain glTF targets and weight curves; and the rig file that holds a whole build.
#pragma once

#include <functional>

#include "morphkit/types.hpp"

#include <string>
#include <vector>

namespace morphkit {

struct BuildFileOptions;

// "split": one target cut in two along a plane: into[0] gets the delta times a smoothstep of the
// signed distance to the plane (positive side), into[1] the rest, so the two sum to the source exactly.
struct SplitOp {
    std::string from;          // a target (consumed: not exported itself)
    std::string into[2];       // [0]: the positive side of the axis (the character's left for +x)
    int axis = 0;              // 0 x, 1 y, 2 z
    double center = 0;         // the plane's coordinate, output units
    double falloff = 0;        // width of the blend across the plane, output units; 0: a hard cut
    std::string pointer;       // JSON pointer of the operation in the rig file, for messages
};

// "mirror": `to` made from `from` across the plane: each vertex takes its mirror vertex's delta
// with the axis component negated. Mirror vertices are found by position within `tolerance`.
struct MirrorOp {
    std::string from, to;
    int axis = 0;
    double center = 0;
    double tolerance = 0;       // output units; 0: 1e-5 of the mesh's largest extent
    bool zeroUnmatched = false; // "unmatched": "zero": vertices without a partner get no delta (a warning)
    std::string pointer;
};

// "corrective": `shape` (a target read from its sculpt) becomes sculpt - (neutral + sum of the
// drivers' deltas), weighted by the product (or minimum) of the drivers' weights.
struct CorrectiveOp {
    std::string shape;
    std::vector<std::string> drivers;  // at least 2, animated targets
    bool useMin = false;               // "combine": "min"; default "product" (Maya's)
    double tolerance = 1e-4;           // weight: largest error of a fitted (not exact) curve
    std::string pointer;
};

// "combine": a new animated target `name` whose deltas (positions and normals) are the weighted sum
// of existing targets', summed in double and rounded once. `byRule`: the sources are ARKit names
// matched by the capture name rules (the --add-visemes recipe); those the rig lacks are dropped
// with a warning (an explicit combine names targets exactly, and a missing one is an error).
struct CombineOp {
    std::string name;
    std::vector<std::pair<std::string, double>> terms;  // source target, weight
    bool byRule = false;
    std::string pointer;
};

// The operations of a rig. With `enabled`, a target named NAME@W (0 < W < 1) is an in-between of
// NAME at driver weight W (Maya's semantics; docs/rig.md).
struct RigOperations {
    bool enabled = false;
    std::string file;                       // the rig file (messages name it); empty: none
    std::vector<std::string> targetPointers; // per BuildFileOptions::targets entry: its JSON pointer
    std::vector<SplitOp> splits;
    std::vector<MirrorOp> mirrors;
    std::vector<CorrectiveOp> correctives;
    std::vector<CombineOp> combines;
};

// What one operation made, for the build summary and the file's extras.
struct RigOpReport {
    std::string op;                    // "inbetween", "split", "mirror", "corrective"
    std::string source;                // what it was made from (a target, or drivers joined by '+')
    std::vector<std::string> targets;  // the exported targets it made
    size_t keys = 0;                   // keys of the clips' samplers after it (0: no clips)
    double maxError = 0;               // largest weight error of its curves against the rig formula
    bool fitted = false;               // a curve had to be fitted (not exact)
    size_t unmatched = 0;              // mirror: vertices without a partner (given no delta)
};

// The rig file's JSON Schema (schema/rig.schema.json, embedded at build time).
MORPHKIT_API const char* rigSchemaText();
// Reads a rig file: schema, then meaning (names, weights, cycles are checked by the build).
// Paths are relative to the rig file's folder. Errors name the file and the JSON pointer.
MORPHKIT_API Result<BuildFileOptions> loadRigFile(const std::string& path, const Limits& limits = Limits{});
MORPHKIT_API Result<BuildFileOptions> parseRigText(const std::string& text, const std::string& path,
                                                   const Limits& limits = Limits{});
// The rig file for a build (paths written relative to `rigPath`'s folder). Options a rig file
// cannot hold are a usage error naming them (never dropped).
MORPHKIT_API Result<std::string> rigFileText(const BuildFileOptions& options, const std::string& rigPath);

// Rig operations written as one-line specs (the CLI's --split/--mirror/--corrective, Python's
// split=/mirror=/corrective=; docs/rig.md): FROM=LEFT,RIGHT[,FALLOFF[,AXIS]],
// FROM=TO[,AXIS[,TOLERANCE[,zero]]], SHAPE=A+B[+C...][,min] and NAME=W1*A+W2*B[...] (--combine);
// addVisemes: a recipe name ("oculus": the 15 Oculus visemes from ARKit targets, docs/speech.md).
struct RigSpecs {
    bool inbetweens = false;  // targets named NAME@W are in-betweens
    std::vector<std::string> splits, mirrors, correctives, combines, addVisemes;
    bool empty() const {
        return !inbetweens && splits.empty() && mirrors.empty() && correctives.empty() && combines.empty() &&
               addVisemes.empty();
    }
};
// The --add-visemes recipe `name` as combine operations (byRule); nullopt for an unknown recipe.
MORPHKIT_API std::optional<std::vector<CombineOp>> visemeRecipe(const std::string& name);
// Parses the specs into `rig` (enabling it when any is given). A spec that does not parse is a usage
// error whose Error::option is "split", "mirror" or "corrective"; `spell` names those in the
// operations' pointers (what later messages about them start with).
MORPHKIT_API Result<Unit> addRigSpecs(const RigSpecs& specs, const std::function<std::string(const std::string&)>& spell,
                                      RigOperations& rig);

}  // namespace morphkit
