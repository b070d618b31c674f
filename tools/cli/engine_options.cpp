// --target-engine for build and inspect, over the library's engine table (lib/src/gltf/engines.cpp).
#include "engine_options.hpp"

#include "output_options.hpp"

namespace morphkit::cli {

void addEngineOption(CLI::App* cmd, std::string& name, const char* help) {
    std::string names;
    for (const auto& n : engineNames()) names += (names.empty() ? "" : "|") + n;
    cmd->add_option("--target-engine", name, help)->check(CLI::IsMember(engineNames()))->type_name(names);
}

void warnAboutOutput(const std::string& name, const std::string& file, const Limits& limits) {
    if (name.empty()) return;
    Diagnostics diag;
    auto report = inspectFile(file, diag, limits);
    if (!report) return;  // it was written a moment ago; the validator would say more than we can here
    for (const auto& w : engineWarnings(report.value(), *engineFromName(name))) warn(w);
}

void addEngineWarnings(const std::string& name, const InspectReport& report, Diagnostics& diag) {
    if (name.empty()) return;
    for (auto& w : engineWarnings(report, *engineFromName(name))) diag.warnings.push_back(std::move(w));
}

}  // namespace morphkit::cli
