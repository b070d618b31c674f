// --target-engine NAME (docs/engines.md): build writes what that engine reads correctly; inspect
// warns about what in a file that engine misreads.
#pragma once

#include "morphkit/engines.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace morphkit::cli {

// `name` stays empty when the option is not given.
void addEngineOption(CLI::App* cmd, std::string& name, const char* help);
// build: what the engine still misreads in the file just written (the preset cannot change the
// clips themselves: assimp reads weights below 0 as 0), as warnings.
void warnAboutOutput(const std::string& name, const std::string& file, const Limits& limits);
// inspect: the engine's warnings about `report` into `diag`.
void addEngineWarnings(const std::string& name, const InspectReport& report, Diagnostics& diag);

}  // namespace morphkit::cli
