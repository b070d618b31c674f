// The switches every command takes for scripts and CI: --quiet, --verbose, --warnings-as-errors
// (README "Output for scripts and CI"). One process-wide state, set by the parse, read by the commands.
#pragma once

#include "morphkit/morphkit.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace morphkit::cli {

struct OutputState {
    bool quiet = false;             // no summaries or progress on stdout/stderr; warnings and errors still
    bool verbose = false;           // also timings and what each step did
    bool warningsAsErrors = false;  // any warning makes the exit code kWarnings (5)
    std::vector<Warning> warnings;  // every warning printed, in order (build --report lists them)
};
OutputState& output();

// Adds the three switches to `app` and to each subcommand it has (call after adding them), so they
// work before or after the command name: `morphkit --quiet build ...`, `morphkit build ... --quiet`.
void addOutputOptions(CLI::App& app);
// printf to stdout unless --quiet: the summary lines ("morphkit: wrote ..."), never data output.
void note(const char* format, ...) __attribute__((format(printf, 1, 2)));
// printf to stderr with --verbose only.
void detail(const char* format, ...) __attribute__((format(printf, 1, 2)));
// `morphkit: warning: FILE:LINE: message` on stderr, recorded in output().warnings.
void warn(const Warning& w);
// `code`, or kWarnings when it is kOk, --warnings-as-errors is on and a warning was printed.
int finalExitCode(int code);
// The same code without printing: kWarnings when --warnings-as-errors turns a success into a failure.
int resultingExitCode(int code);

}  // namespace morphkit::cli
