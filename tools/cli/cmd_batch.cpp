// `morphkit batch MANIFEST.jsonl`: every line of a manifest a request (build, extract, animate,
// targets), run in parallel child processes, skipped when up to date (docs/batch.md). The library
// plans and runs; this file prints the bad lines, the progress line, the summary and the report.
#include "cli.hpp"
#include "output_options.hpp"

#include "morphkit/batch.hpp"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <thread>
#include <unistd.h>

namespace morphkit::cli {
namespace {

struct BatchArgs {
    std::string manifest;
    unsigned jobs = 0;          // 0: one per core
    double jobTimeout = 0;      // s
    uint64_t jobMemoryMiB = 0;  // MiB of address space per job
    std::string report;
    bool progress = false;
    bool force = false;
    std::vector<int> lines;     // --line N (repeatable): a Slurm array task's line
};

void printProgress(const BatchProgress& p) {
    const double rate = p.seconds > 0 ? double(p.done) / p.seconds : 0.0;
    std::fprintf(stderr, "\rmorphkit: batch %zu/%zu done, %zu failed, %zu skipped, %.1f jobs/s   ", p.done, p.total,
                 p.failed, p.skipped, rate);
    std::fflush(stderr);
}

std::string placeOf(const JobResult& r) {
    if (!r.error) return {};
    const Error& e = *r.error;
    return e.file.empty() ? "" : e.file + (e.line > 0 ? ":" + std::to_string(e.line) : "") + ": ";
}

// The failed jobs, one line each, and the counts; the exit code: 0, or the first failed job's.
int summarize(const BatchPlan& plan, const std::vector<JobResult>& results, double seconds) {
    size_t ok = 0, skipped = 0, failed = 0;
    int code = kOk;
    std::string failedLines;
    for (const auto& r : results) {
        if (r.status == JobStatus::Ok) ++ok;
        if (r.status == JobStatus::Skipped) ++skipped;
        if (r.status != JobStatus::Failed) continue;
        ++failed;
        if (code == kOk) code = r.exitCode ? r.exitCode : int(kInternal);
        failedLines += (failedLines.empty() ? "" : ", ") + std::to_string(r.line);
        if (r.command.empty()) continue;  // a bad line: printed before the run
        const Error& e = *r.error;
        std::fprintf(stderr, "morphkit: error: %s:%d: %s %s: %s%s\n", plan.manifest.c_str(), r.line,
                     r.command.c_str(), r.output.c_str(), placeOf(r).c_str(), e.message.c_str());
        if (!e.advice.empty()) std::fprintf(stderr, "morphkit: hint: %s\n", e.advice.c_str());
    }
    const double rate = seconds > 0 ? double(results.size()) / seconds : 0.0;
    if (!output().quiet)
        std::fprintf(stderr, "morphkit: batch %s: %zu ok, %zu skipped, %zu failed%s%s%s in %.2f s (%.1f jobs/s)\n",
                     plan.manifest.c_str(), ok, skipped, failed, failed == 1 ? " (line " : failed ? " (lines " : "",
                     failedLines.c_str(), failed ? ")" : "", seconds, rate);
    return code;
}

int runBatchCommand(const BatchArgs& args) {
    auto plan = planBatch(args.manifest);
    if (!plan) return reportError(plan.error());
    for (const auto& e : plan.value().invalid)  // with --line, only the lines asked for
        if (args.lines.empty() || std::find(args.lines.begin(), args.lines.end(), e.line) != args.lines.end())
            reportError(e);
    // The numbers checked by the library, as for Python's batch(): --job-timeout nan or inf, a --line
    // that holds no request.
    BatchRunNumbers numbers{double(args.jobs), 0, args.jobTimeout, double(args.jobMemoryMiB) * double(1 << 20), {}};
    for (const int line : args.lines) numbers.lines.push_back(line);
    auto checked = batchRunOptions(plan.value(), numbers);
    if (!checked) return reportError(checked.error());
    if (plan.value().jobs.empty()) {
        std::fprintf(stderr, "morphkit: error: %s: no valid line (%s)\n", args.manifest.c_str(),
                     counted(plan.value().lines, "line").c_str());
        return kUsage;
    }
    if (!args.report.empty()) {
        std::vector<std::string> outputs{args.report};
        for (const auto& j : plan.value().jobs) outputs.insert(outputs.end(), j.outputs.begin(), j.outputs.end());
        if (auto ok = checkOutputsDistinct(outputs); !ok) return reportError(ok.error());
        std::vector<std::string> inputs{args.manifest};
        for (const auto& j : plan.value().jobs) inputs.insert(inputs.end(), j.inputs.begin(), j.inputs.end());
        if (auto ok = checkOutputsNotInputs({args.report}, inputs); !ok) return reportError(ok.error());
    }
    BatchRunOptions options = checked.value();
    options.force = args.force;
    const bool showProgress = args.progress && !output().quiet;
    if (showProgress) options.progress = printProgress;
    std::fflush(stdout), std::fflush(stderr);  // nothing buffered is copied into the children
    const auto start = std::chrono::steady_clock::now();
    const auto results = runBatch(plan.value(), options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (showProgress) std::fprintf(stderr, "\n");
    for (const auto& r : results)
        for (const auto& w : r.warnings)  // through warn(): --warnings-as-errors counts them
            warn(Warning{plan.value().manifest, r.line, w.message});
    int code = summarize(plan.value(), results, seconds);
    if (!args.report.empty()) {
        std::string text;
        for (const auto& r : results) text += jobReportJson(r) + "\n";
        if (auto ok = writeFilesAtomically({EncodedFile{args.report, std::vector<uint8_t>(text.begin(), text.end())}}); !ok) {
            const int failed = reportError(ok.error());
            if (code == kOk) code = failed;
        }
    }
    return code;
}

}  // namespace

void addBatchCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<BatchArgs>();
    CLI::App* cmd = app.add_subcommand(
        "batch", "Run a manifest of requests (one JSON object a line: build, extract, animate, targets) in "
                 "parallel, skipping outputs that are up to date (docs/batch.md)");
    cmd->add_option("manifest", args->manifest, "The manifest (.jsonl); its paths are relative to it")->required();
    cmd->add_option("-j,--jobs", args->jobs, "Jobs at a time (default: one per core); each gets cores/N threads")
        ->check(CLI::Range(1u, 1024u));
    cmd->add_option("--job-timeout", args->jobTimeout, "Seconds a job may run before it is killed and failed (default: none)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--job-memory", args->jobMemoryMiB, "MiB of address space a job may use (default: no limit)")
        ->check(CLI::Range(uint64_t(16), uint64_t(1) << 30));
    cmd->add_option("--report", args->report, "Write one JSON line per job to FILE.jsonl (schema/batch-report-line.schema.json)");
    cmd->add_flag("--progress", args->progress, "Show jobs done, failed, skipped and jobs/s on one stderr line");
    cmd->add_flag("--force", args->force, "Run every job, even those whose outputs are up to date");
    cmd->add_option("--line", args->lines,
                    "Run only this manifest line (repeatable; e.g. --line $SLURM_ARRAY_TASK_ID)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->check(CLI::PositiveNumber);
    cmd->footer("Examples:\n"
                "  morphkit batch cast.jsonl --jobs 4 --report cast-report.jsonl --progress\n"
                "  morphkit batch cast.jsonl --line $SLURM_ARRAY_TASK_ID --jobs 1   # one line per array task\n"
                "Exit codes: 0 when every job is ok or up to date, 2 when no line is valid, else the first failed "
                "job's code (2 usage, 3 input, 4 output, 1 crash or limit).");
    cmd->callback([args, &exitCode]() { exitCode = runBatchCommand(*args); });
}

}  // namespace morphkit::cli
