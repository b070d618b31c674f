// The build report JSON. Its format is schema/build-report.schema.json (README "Output for scripts and CI"); the e2e test
// validates every report it makes against that schema.
#include "build_report.hpp"

#include "cli.hpp"
#include "output_options.hpp"

#include "morphkit/reports.hpp"
#include "table_options.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace morphkit::cli {

void addBuildReportOption(CLI::App* cmd, std::string& reportFile) {
    cmd->add_option("--report", reportFile,
                    "Also write a JSON report of the build to FILE (counts, bytes by category, warnings, timings in "
                    "seconds, quantization error; schema/build-report.schema.json), on failure too")
        ->type_name("FILE.json")
        ->group("Output (for scripts and CI)");
}

Result<Unit> writeBuildReport(const std::string& reportFile, const std::string& outputPath,
                              const BuildFileOptions* request, const BuildReport* report, const Error* error,
                              double totalSeconds, int exitCode) {
    BuildReportInput in;
    in.output = outputPath;
    in.request = request;
    in.report = report;
    std::optional<Error> spelled;
    if (error) spelled = spelledError(*error, cliSpelling), in.error = &*spelled;
    in.warnings = output().warnings;
    in.totalSeconds = totalSeconds;
    in.exitCode = resultingExitCode(exitCode);
    const std::string text = buildReportJson(in);
    // Written next to its final name and renamed, so a reader never sees half a report.
    const std::string tmp = reportFile + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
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
