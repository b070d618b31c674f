// One JSON writer per report (docs/design.md): the CLI prints these bytes (--report, inspect --json)
// and Python parses the same bytes, so both front ends see the same keys. Each report's format is a
// JSON Schema under schema/ (build-report, inspect-report), checked by the tests on every report
// they make.
#pragma once

#include "morphkit/build.hpp"
#include "morphkit/inspect.hpp"
#include "morphkit/options.hpp"

namespace morphkit {

// What a build report says: the request, the result or the error, and how the process ends.
struct BuildReportInput {
    std::string output;                    // the output path as given
    const BuildFileOptions* request = nullptr;  // echoed as "options" (the table's keys); may be null
    const BuildReport* report = nullptr;   // on success
    const Error* error = nullptr;          // on failure (already spelled by the front end)
    std::vector<Warning> warnings;         // every warning the front end showed, spelled
    double totalSeconds = 0;               // the whole command up to the report
    int exitCode = 0;                      // the process result: "ok" is exitCode == 0
};
// schema/build-report.schema.json, 2-space indented, with a final newline.
MORPHKIT_API std::string buildReportJson(const BuildReportInput& input);

// schema/inspect-report.schema.json (what `inspect --json` prints), 2-space indented, no newline;
// tests/e2e/options.test.mjs checks it on our files and on other tools'.
MORPHKIT_API std::string inspectReportJson(const InspectReport& report);

// schema/sample-report.schema.json (what `sample --format json` prints): every clip's target names,
// frame times and weights, 1-space indented, no newline.
MORPHKIT_API std::string sampleReportJson(const SampleReport& report);

// schema/validate-report.schema.json (what `validate --json` prints and Python's validate()
// returns): each file's counts and messages, and "ok"/"exitCode" the process result (which
// --warnings-as-errors changes). 2-space indented, with a final newline.
MORPHKIT_API std::string validateReportJson(const ValidateReport& report, int exitCode);

// The exit code a front end gives an error of this kind (README, "Exit codes"): 2 usage, 3 input,
// 4 output.
MORPHKIT_API int exitCodeOf(ErrorKind kind);
// An error kind's name in the reports and in Python's error dicts ("usage", "input", "output",
// "missing_tool", "tool_failed"), and back (an unknown name is Input).
MORPHKIT_API const char* errorKindName(ErrorKind kind);
MORPHKIT_API ErrorKind errorKindFromName(const std::string& name);

}  // namespace morphkit
