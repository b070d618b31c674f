// One naming rule for morph targets a file leaves unnamed, in every command that shows or writes
// target names (inspect, sample, extract, the editing commands): target0, target1, ...
#pragma once

#include <cstddef>
#include <string>

namespace morphkit {

// `target<i>`: no space, so the name is also a valid CSV column, file stem and NAME=PATH name.
inline std::string unnamedTargetName(size_t i) { return "target" + std::to_string(i); }

}  // namespace morphkit
