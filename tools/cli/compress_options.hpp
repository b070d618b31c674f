// `morphkit build` options for compact output (docs/compression.md), and the size report.
#pragma once

#include "morphkit/build.hpp"

#include <CLI/CLI.hpp>

namespace morphkit::cli {

// --quantize and --compress, bound to `options` (defaults from BuildOptions).
void addCompressionOptions(CLI::App* cmd, BuildOptions& options);

// A warning for each grid option given without --quantize (it would change nothing).
void warnIgnoredQuantizeOptions(const CLI::App& cmd, const BuildOptions& options);

// After a build: input bytes, output bytes by category, and (with --quantize) the largest position
// error against the float data, as the build recorded it in the file. Input bytes: the neutral and target OBJs and the embedded textures.
void printSizeReport(const BuildReport& report);

}  // namespace morphkit::cli
