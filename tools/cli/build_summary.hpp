// The summary lines `morphkit build` prints after a build (silent with --quiet).
#pragma once

#include "morphkit/build.hpp"

namespace morphkit::cli {

// Input bytes, output bytes by category, and (with quantize) the largest position error against the
// float data, as the build recorded it in the file. Input bytes: the neutral and target OBJs and the
// embedded textures.
void printSizeReport(const BuildReport& report);
// One line per capture clip: rows -> keys, the largest error and where it is.
void printCaptureReport(const std::vector<CaptureSummary>& summaries);

}  // namespace morphkit::cli
