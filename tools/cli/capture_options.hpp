// `morphkit build` options for capture takes (docs/capture.md): --capture and its switches, the
// capture clips of a timeline, and the fit report printed after a build.
#pragma once

#include "morphkit/build.hpp"

#include <CLI/CLI.hpp>

namespace morphkit::cli {

struct CaptureArgs {
    std::vector<std::string> takes;  // --capture, repeatable: one clip each
    std::string clipName;            // --clip-name, one take only
    std::string trim;                // --trim START:END
    CaptureOptions options;          // the rest, defaults from CaptureOptions
};

// --capture, --capture-map, --capture-format, --clip-name, --fit, --fit-tolerance, --trim,
// --timecode-fps, --strict. `fps` is build's --fps, read for a generic CSV's frame column too.
void addCaptureOptions(CLI::App* cmd, CaptureArgs& args);
// Checks the switches (a usage error names the option); fills args.options.trim*.
Result<Unit> checkCaptureArgs(const CLI::App& cmd, CaptureArgs& args, double fps);
// One line per capture clip: rows -> keys, the largest error and where it is.
void printCaptureReport(const std::vector<CaptureSummary>& summaries);

}  // namespace morphkit::cli
