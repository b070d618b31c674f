// CLI options for the limits on untrusted input (docs/limits.md), shared by build, inspect and sample.
// The defaults shown in --help are Limits{}'s: the struct in types.hpp is the one source of truth.
#pragma once

#include "morphkit/morphkit.hpp"

#include <CLI/CLI.hpp>

namespace morphkit::cli {

// Which of the limit options a command has (each only where it applies).
enum LimitOption : unsigned {
    kMaxInputBytes = 1u << 0,     // --max-input-bytes
    kMaxSideFileBytes = 1u << 1,  // --max-side-file-bytes
    kMaxJsonDepth = 1u << 2,      // --max-json-depth
    kMaxCoordinate = 1u << 3,     // --max-coordinate
    kMaxFrames = 1u << 4,         // --max-frames
    kMaxKeys = 1u << 5,           // --max-keys
    kAllowOutsidePaths = 1u << 6, // --allow-outside-paths
    kMaxCaptureColumns = 1u << 7, // --max-capture-columns
    kMaxSampleValues = 1u << 8,   // --max-sample-values
    kAllLimits = (1u << 9) - 1,
};

// Binds the chosen options to `limits` (which must outlive the parse), in a "Limits" group.
void addLimitOptions(CLI::App* cmd, Limits& limits, unsigned which);

}  // namespace morphkit::cli
