// The morphkit command line: messages, exit codes and progress belong here, not in the library.
#pragma once

#include "morphkit/morphkit.hpp"

#include <CLI/CLI.hpp>

namespace morphkit::cli {

// Documented in README.md ("Exit codes"); never renumber.
enum ExitCode : int {
    kOk = 0,
    kInternal = 1,  // a bug: please report it
    kUsage = 2,     // bad command line or option values
    kInput = 3,     // an input file is missing, unreadable, malformed or does not correspond
    kOutput = 4,    // the output could not be written
    kWarnings = 5,  // --warnings-as-errors and at least one warning was printed
    kMissingTool = 6,  // a tool the command runs is not installed (validate: Node.js, the npm validator)
    kToolFailed = 7,   // a tool the command runs failed (validate: node ended without a complete report)
};

int exitCodeFor(const Error& e);
// `morphkit: error: FILE:LINE: message`, then the advice, on stderr. Returns the exit code.
int reportError(const Error& e);
// When stdout/stderr is a terminal, control characters in what is printed become \x1b-style
// escapes (names from files cannot drive the terminal; terminal.cpp). Called first thing in main.
void escapeTerminalControls();
void reportWarnings(const Diagnostics& diag);
// What a path names now (stat, following links): for the commands that look for scripts and files.
bool isFile(const std::string& path);
bool isDirectory(const std::string& path);
// "1 clip", "3 clips": a count and its noun in the number it needs (`many` defaults to one + "s").
std::string counted(size_t n, const std::string& one, const std::string& many = "");

// huge_pages.cpp: for build and sample, re-executes the process once with glibc's huge-page tunable.
void useHugePages(int argc, char** argv);
void addBuildCommand(CLI::App& app, int& exitCode);
void addInspectCommand(CLI::App& app, int& exitCode);
void addSampleCommand(CLI::App& app, int& exitCode);
void addViewCommand(CLI::App& app, int& exitCode);
// The editing commands (docs/editing.md): cmd_extract.cpp, cmd_animate.cpp, cmd_targets.cpp.
void addExtractCommand(CLI::App& app, int& exitCode);
void addAnimateCommand(CLI::App& app, int& exitCode);
void addTargetsCommand(CLI::App& app, int& exitCode);
// cmd_validate.cpp: the pinned Khronos glTF-Validator (npm gltf-validator) run by node.
void addValidateCommand(CLI::App& app, int& exitCode);
// cmd_options.cpp: the option table as JSON.
void addOptionsCommand(CLI::App& app, int& exitCode);
// cmd_batch.cpp: a manifest of requests (docs/batch.md).
void addBatchCommand(CLI::App& app, int& exitCode);

}  // namespace morphkit::cli
