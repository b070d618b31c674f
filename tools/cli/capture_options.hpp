// `morphkit build` options for capture takes (docs/capture.md): --capture and its switches, the
// capture clips of a timeline, and the fit report printed after a build.
#pragma once

#include "morphkit/morphkit.hpp"

#include <CLI/CLI.hpp>

namespace morphkit::cli {

struct CaptureArgs {
    std::vector<std::string> takes;  // --capture, repeatable: one clip each
    std::string clipName;            // --clip-name, one take only
    std::string trim;                // --trim START:END
    CaptureOptions options;          // the rest, defaults from CaptureOptions
};

// What one capture clip became, for the report.
struct CaptureSummary {
    std::string file;
    std::string clip;
    CaptureFormat format = CaptureFormat::Csv;
    size_t channels = 0;   // capture channels that drive a target
    size_t targets = 0;    // targets driven
    FitReport fit;
    std::string worstTarget;
};

// --capture, --capture-map, --capture-format, --clip-name, --fit, --fit-tolerance, --trim,
// --timecode-fps, --strict. `fps` is build's --fps, read for a generic CSV's frame column too.
void addCaptureOptions(CLI::App* cmd, CaptureArgs& args);
// Checks the switches (a usage error names the option); fills args.options.trim*.
Result<Unit> checkCaptureArgs(const CLI::App& cmd, CaptureArgs& args, double fps);
// `clips` (the authored clips, in timeline order) with the timeline's capture clips put back at
// their places and the --capture takes appended. Clip names must be unique across all of them.
Result<std::vector<Clip>> withCaptureClips(std::vector<Clip> clips, const Timeline& timeline, const CaptureArgs& args,
                                           const std::vector<std::string>& targetNames, const Limits& limits,
                                           bool baked, Diagnostics& diag, std::vector<CaptureSummary>& summaries);
// The files the takes and maps are read from (inputs an output may not overwrite).
std::vector<std::string> captureInputs(const CaptureArgs& args, const Timeline* timeline);
// One line per capture clip: rows -> keys, the largest error and where it is.
void printCaptureReport(const std::vector<CaptureSummary>& summaries);

}  // namespace morphkit::cli
