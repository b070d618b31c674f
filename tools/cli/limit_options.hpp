// CLI options for the limits on untrusted input (docs/limits.md), of inspect, sample, validate, extract and
// targets (build and animate take them as table options).
// The defaults shown in --help are Limits{}'s: the struct in types.hpp is the one source of truth.
#pragma once

#include "morphkit/morphkit.hpp"
#include "morphkit/options.hpp"

#include <CLI/CLI.hpp>

namespace morphkit::cli {

// Binds the limit rows that name `command` (an OptionCommand bit: the table says which limits bound
// which command) to `limits`, which must outlive the parse, in a "Limits" group.
void addLimitOptions(CLI::App* cmd, Limits& limits, OptionCommand command);

}  // namespace morphkit::cli
