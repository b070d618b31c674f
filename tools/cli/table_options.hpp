// The option table (morphkit/options.hpp) as CLI11 flags: every flag, its --help text, default and
// placeholder come from the table; values are parsed and checked by the library as they are read.
#pragma once

#include "morphkit/options.hpp"

#include <CLI/CLI.hpp>

#include <memory>

namespace morphkit::cli {

// How the command line spells an option: --position-bits.
std::string cliSpelling(const OptionSpec& spec);

// The table options a command line gave, checked, in the order CLI11 read them.
struct GivenOptions {
    std::vector<std::pair<std::string, OptionValue>> values;
    std::optional<OptionValue> get(const std::string& key) const;  // the last value given
};

// A flag per table row that `which` selects; a bad value is a usage error (exit 2) naming the flag.
void addTableOptions(CLI::App* cmd, const std::shared_ptr<GivenOptions>& given,
                     const std::function<bool(const OptionSpec&)>& which);

}  // namespace morphkit::cli
