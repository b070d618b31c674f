// The build report JSON. Its format is schema/build-report.schema.json (README "Output for scripts and CI"); the e2e test
// validates every report it makes against that schema.
#include "build_report.hpp"

#include "cli.hpp"
#include "output_options.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace morphkit::cli {
namespace {

// Format version of the report: raise it when a member changes meaning or is removed.
constexpr int kReportVersion = 1;

nlohmann::json warningsJson() {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& w : output().warnings) out.push_back({{"file", w.file}, {"line", w.line}, {"message", w.message}});
    return out;
}

nlohmann::json resultJson(const BuildReport& r) {
    nlohmann::json j;
    j["files"] = r.files;
    j["counts"] = {{"vertices", r.vertices}, {"triangles", r.triangles}, {"primitives", r.primitives},
                   {"targets", r.targets}, {"clips", r.clips}};
    j["bytes"] = {{"input", r.inputBytes}, {"output", r.outputBytes}, {"byCategory", r.bytesByCategory}};
    j["quantization"] = nullptr;
    if (r.quantization)
        j["quantization"] = {{"step", r.quantization->step}, {"maxBaseError", r.quantization->maxBaseError},
                             {"maxMorphedError", r.quantization->maxMorphedError}};
    j["timings"] = {{"read", r.readSeconds}, {"encode", r.encodeSeconds}, {"write", r.writeSeconds}};
    return j;
}

}  // namespace

void addBuildReportOption(CLI::App* cmd, std::string& reportFile) {
    cmd->add_option("--report", reportFile,
                    "Also write a JSON report of the build to FILE (counts, bytes by category, warnings, timings in "
                    "seconds, quantization error; schema/build-report.schema.json), on failure too")
        ->type_name("FILE.json")
        ->group("Output (for scripts and CI)");
}

Result<Unit> checkReportPath(const std::string& reportFile, const std::string& output) {
    if (reportFile.empty()) return Unit{};
    std::error_code ec;
    const fs::path dir = fs::path(reportFile).parent_path();
    if (!dir.empty() && !fs::is_directory(dir, ec))
        return Error{ErrorKind::Output, reportFile, 0, "--report: the folder " + dir.string() + " does not exist",
                     "create it first, or write the report elsewhere"};
    for (const auto& planned : plannedOutputs(output))
        if (fs::weakly_canonical(planned, ec) == fs::weakly_canonical(reportFile, ec))
            return Error{ErrorKind::Usage, reportFile, 0, "--report names a file the build writes",
                         "give the report its own name, such as build-report.json"};
    return Unit{};
}

Result<Unit> writeBuildReport(const std::string& reportFile, const std::string& output, const BuildReport* report,
                              const Error* error, double totalSeconds) {
    nlohmann::json j{{"reportVersion", kReportVersion}, {"morphkit", kVersion}, {"output", output},
                     {"ok", error == nullptr}};
    if (report) j.update(resultJson(*report));
    if (error)
        j["error"] = {{"file", error->file}, {"line", error->line}, {"message", error->message},
                      {"advice", error->advice}, {"exitCode", exitCodeFor(*error)}};
    j["warnings"] = warningsJson();
    if (!j.contains("timings")) j["timings"] = nlohmann::json::object();
    j["timings"]["total"] = totalSeconds;
    // Written next to its final name and renamed, so a reader never sees half a report.
    const std::string tmp = reportFile + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << j.dump(2) << "\n";
        if (!out.flush()) {
            std::error_code ec;
            fs::remove(tmp, ec);
            return Error{ErrorKind::Output, reportFile, 0, "cannot write the build report", "check the folder's permissions and free space"};
        }
    }
    std::error_code ec;
    fs::rename(tmp, reportFile, ec);
    if (ec) {
        fs::remove(tmp, ec);
        return Error{ErrorKind::Output, reportFile, 0, "cannot write the build report: " + ec.message(), "check the folder's permissions"};
    }
    return Unit{};
}

}  // namespace morphkit::cli
