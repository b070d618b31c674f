// One request per editing command (docs/design.md, "Requests"): a front end fills the request, the
// library checks it whole (paths, option values, inputs versus outputs) before any work, runs the
// stages and writes the outputs atomically, or, with an empty output, writes nothing and returns the
// files' bytes in the report. `morphkit extract|animate|targets` and Python's extract(), animate()
// and targets() are thin front ends over these. (build's request is options.hpp's BuildRequest.)
#pragma once

#include "morphkit/build.hpp"
#include "morphkit/edit.hpp"
#include "morphkit/options.hpp"

namespace morphkit {

struct ExtractRequest {
    std::string input;      // a .glb or .gltf (any tool's)
    std::string outputDir;  // the folder to write into (created when missing); empty: nothing written
    ExtractOptions options;
};
// The files are in report.files either way; with an output folder they are also written.
MORPHKIT_API Result<ExtractReport> runExtract(const ExtractRequest& request, Diagnostics& diag);

struct AnimateRequest {
    std::string input;
    std::string output;  // .glb or .gltf; empty: nothing written, report.files holds a .glb's bytes
    MeshSelector select;
    ClipMerge merge = ClipMerge::Keep;
    // The clip options, by the option table's key (rows with kAnimateCommand: timeline, frames, fps,
    // interpolation, bake, captures and their switches, the limits).
    std::vector<std::pair<std::string, OptionValue>> options;
};
struct AnimateResult {
    AnimateReport report;
    std::vector<CaptureSummary> captures;  // what each capture take became
};
MORPHKIT_API Result<AnimateResult> runAnimate(const AnimateRequest& request, Diagnostics& diag);

struct TargetsRequest {
    std::string input;
    std::string output;  // as AnimateRequest::output
    MeshSelector select;
    std::vector<std::string> add, replace;  // NAME=SHAPE.obj
    std::vector<std::string> remove;        // NAME
    std::vector<std::string> rename;        // OLD=NEW
    std::vector<std::string> renameMaps;    // JSON files {"old": "new", ...}
    std::string reorder;                    // N1,N2,...: every target's name in the new order; empty: none
    std::vector<std::string> combine;       // NAME=W1*A+W2*B[...] (docs/rig.md)
    std::vector<std::string> addVisemes;    // a viseme recipe: oculus (docs/speech.md)
    float scale = 1.0f;                     // the scale the shape OBJs were extracted with
    Limits limits;
};
MORPHKIT_API Result<TargetsReport> runTargets(const TargetsRequest& request, Diagnostics& diag);

}  // namespace morphkit
