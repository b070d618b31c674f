// `build --report FILE.json`: what the build did, machine-readable (schema/build-report.schema.json).
#pragma once

#include "morphkit/build.hpp"
#include "morphkit/morphkit.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace morphkit::cli {

void addBuildReportOption(CLI::App* cmd, std::string& reportFile);
// (Before any work, morphkit::checkReportPath: the report's folder exists, it is no folder and not
// the glTF output.)
// Written whether the build succeeded or not (`error` set), replacing the file atomically, by the
// library's writer (buildReportJson); `totalSeconds` is the wall time of the whole command so far,
// `exitCode` the process's result before --warnings-as-errors. Warnings: output().warnings.
Result<Unit> writeBuildReport(const std::string& reportFile, const std::string& output, const BuildFileOptions* request,
                              const BuildReport* report, const Error* error, double totalSeconds, int exitCode);

}  // namespace morphkit::cli
