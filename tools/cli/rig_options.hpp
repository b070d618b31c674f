// `morphkit build --rig RIG.json` and `--write-rig RIG.json` (docs/rig.md), and the rig report.
#pragma once

#include "morphkit/build.hpp"

#include <CLI/CLI.hpp>

namespace morphkit::cli {

struct RigArgs {
    std::string file;       // --rig: the whole build from a rig file
    std::string writePath;  // --write-rig: the rig file for this build, written after it succeeds
    // The operations on the command line (a rig file's "operations"; docs/rig.md).
    bool inbetweens = false;               // --inbetweens: targets named NAME@W are in-betweens
    std::vector<std::string> splits;       // --split FROM=LEFT,RIGHT[,FALLOFF[,AXIS]]
    std::vector<std::string> mirrors;      // --mirror FROM=TO[,AXIS[,TOLERANCE[,zero]]]
    std::vector<std::string> correctives;  // --corrective SHAPE=A+B[+C...][,min]
    std::vector<std::string> combines;     // --combine NAME=W1*A+W2*B[...]
    std::vector<std::string> addVisemes;   // --add-visemes oculus
};

void addRigOptions(CLI::App* cmd, RigArgs& args);
// The arguments given that a rig file holds (the neutral, targets, name, operations): refused with
// --rig. The table's options are refused by the library (rigBuildRequest).
std::vector<std::string> rigFileHolds(const CLI::App& cmd);
// The command line's rig operations into build.rig (none given: nothing changes).
Result<Unit> addCommandLineRig(const RigArgs& args, BuildFileOptions& build);
// --write-rig names no input of the build nor its output (checked before the build).
Result<Unit> checkWriteRig(const RigArgs& args, const BuildFileOptions& build);
// --write-rig after a successful build: the rig file, written atomically (nothing on error).
Result<Unit> writeRig(const RigArgs& args, const BuildFileOptions& build);
// One line per rig operation: what it made, keys, the largest weight error.
void printRigReport(const std::vector<RigOpReport>& reports);

}  // namespace morphkit::cli
