// The batch report's one writer (schema/batch-report-line.schema.json): one JSON line per job. The
// CLI writes these lines to --report, Python parses them into dicts, and a child process sends its
// parent the same line (jobResultFromJson reads it back).
#include "batch_internal.hpp"
#include "morphkit/reports.hpp"

#include <nlohmann/json.hpp>

namespace morphkit {
namespace {

using ojson = nlohmann::ordered_json;


// "FILE:LINE: message": the place first, as the CLI prints errors. Option keys as "key".
std::string placed(const std::string& file, int line, const std::string& option, const std::string& message) {
    std::string s;
    if (!file.empty()) s = file + (line > 0 ? ":" + std::to_string(line) : "") + ": ";
    if (!option.empty()) s += "\"" + option + "\" ";
    return s + spellOptions(message, [](const OptionSpec& spec) { return "\"" + spec.key + "\""; });
}

}  // namespace

const char* jobStatusName(JobStatus status) {
    switch (status) {
        case JobStatus::Ok: return "ok";
        case JobStatus::Failed: return "failed";
        case JobStatus::Skipped: return "skipped";
    }
    return "failed";
}

std::string jobReportJson(const JobResult& r) {
    ojson j;
    j["line"] = r.line;
    j["command"] = r.command;
    j["status"] = jobStatusName(r.status);
    j["exitCode"] = r.exitCode;
    j["output"] = r.output;
    if (r.error) {
        const Error& e = *r.error;
        j["message"] = placed(e.file, e.line, e.option, e.message);
        j["error"] = ojson{{"kind", errorKindName(e.kind)}, {"file", e.file},   {"line", e.line},
                           {"option", e.option},       {"message", e.message}, {"advice", e.advice}};
    }
    j["hash"] = r.hash;
    j["files"] = ojson::array();
    uint64_t bytes = 0;
    for (const auto& f : r.files) {
        j["files"].push_back(ojson{{"path", f.path}, {"bytes", f.bytes}});
        bytes += f.bytes;
    }
    j["outputBytes"] = bytes;
    j["warnings"] = ojson::array();
    for (const auto& w : r.warnings) j["warnings"].push_back(placed(w.file, w.line, w.option, w.message));
    j["seconds"] = r.seconds;
    j["threads"] = r.threads;
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // paths need not be UTF-8
}

Result<JobResult> jobResultFromJson(const std::string& text) {
    const auto j = ojson::parse(text, nullptr, false);
    auto bad = [] { return Error{ErrorKind::Input, "", 0, "not a batch report line", ""}; };
    if (!j.is_object() || !j.contains("line") || !j.contains("status")) return bad();
    try {
        JobResult r;
        r.line = j["line"].get<int>();
        r.command = j["command"].get<std::string>();
        const std::string status = j["status"].get<std::string>();
        r.status = status == "ok" ? JobStatus::Ok : status == "skipped" ? JobStatus::Skipped : JobStatus::Failed;
        r.exitCode = j["exitCode"].get<int>();
        r.output = j["output"].get<std::string>();
        if (j.contains("error")) {
            const auto& e = j["error"];
            Error err{errorKindFromName(e["kind"].get<std::string>()), e["file"].get<std::string>(), e["line"].get<int>(),
                      e["message"].get<std::string>(), e["advice"].get<std::string>()};
            err.option = e["option"].get<std::string>();
            r.error = err;
        }
        r.hash = j["hash"].get<std::string>();
        for (const auto& f : j["files"]) r.files.push_back({f["path"].get<std::string>(), f["bytes"].get<uint64_t>()});
        // Warnings travel placed already: the message holds the file and line.
        for (const auto& w : j["warnings"]) r.warnings.push_back(Warning{"", 0, w.get<std::string>()});
        r.seconds = j["seconds"].get<double>();
        r.threads = j["threads"].get<unsigned>();
        return r;
    } catch (const nlohmann::json::exception&) {
        return bad();
    }
}

}  // namespace morphkit
