// Batches (docs/batch.md): a manifest of JSON lines, each one request of build, extract, animate
// or targets, with paths relative to the manifest. planBatch checks every line before any runs (a
// bad line is reported with its number; the others still run); runBatch runs the jobs in parallel,
// each in a child process of its own, so a crash or a job over its time or memory limit is a failed
// job, not a lost batch. Each output records a hash of its inputs, its request and the morphkit
// version in a sidecar OUTPUT.morphkit-hash, and a job whose outputs are up to date is skipped.
// Nothing here prints: the CLI (`morphkit batch`) and Python (`morphkit.batch`) do.
#pragma once

#include "morphkit/commands.hpp"
#include "morphkit/options.hpp"

#include <functional>

namespace morphkit {

enum class BatchCommand { Build, Extract, Animate, Targets };
MORPHKIT_API const char* batchCommandName(BatchCommand command);

// One valid manifest line, its request checked and its paths resolved (absolute, inside `root`).
struct BatchJob {
    int line = 0;                          // 1-based line of the manifest
    BatchCommand command = BatchCommand::Build;
    std::string root;                      // the manifest's folder, resolved: messages name paths relative to it
    BuildRequest build;                    // Build: finished (finishBuildRequest ran)
    ExtractRequest extract;
    AnimateRequest animate;
    TargetsRequest targets;
    std::vector<std::string> inputs;       // every file the request names (the hash reads them)
    std::vector<std::string> outputs;      // every file it writes, the primary output first (a folder for extract)
    std::string sidecar;                   // outputs[0] + ".morphkit-hash"
    std::string requestKey;                // the line's JSON, keys sorted: the request's part of the hash
    bool threadsGiven = false;             // the line sets {threads} itself (runBatch then leaves it)
};

struct BatchPlan {
    std::string manifest;                  // as given (messages name it)
    std::string root;                      // its folder, resolved: no line may read or write outside it
    size_t lines = 0;                      // lines that are not blank
    std::vector<BatchJob> jobs;            // the valid lines, in manifest order
    std::vector<Error> invalid;            // one per bad line: file = the manifest, line = its number
};

// Reads the manifest (within limits.maxSideFileBytes) and checks every line; errors only when the
// manifest itself cannot be read.
MORPHKIT_API Result<BatchPlan> planBatch(const std::string& manifestPath, const Limits& limits = Limits{});
// The same from text (Python's list of requests): `manifestName` in messages, paths relative to `root`.
MORPHKIT_API BatchPlan planBatchText(const std::string& text, const std::string& manifestName, const std::string& root);

enum class JobStatus { Ok, Failed, Skipped };
MORPHKIT_API const char* jobStatusName(JobStatus status);

struct JobFile {
    std::string path;                      // relative to the manifest's folder
    uint64_t bytes = 0;                    // a folder: the files in it
};
struct JobResult {
    int line = 0;
    std::string command;                   // "build", ...; "" for a line that did not parse
    JobStatus status = JobStatus::Failed;
    int exitCode = 0;                      // what `morphkit COMMAND` alone would exit with: 2 usage, 3 input, 4 output, 1 crash/limits
    std::optional<Error> error;            // when failed; file relative to the manifest's folder
    std::string output;                    // the primary output, relative to the manifest's folder
    std::string hash;                      // sha256 of inputs, request and version (ok and skipped)
    std::vector<JobFile> files;            // written (ok) or found up to date (skipped), sidecar last
    std::vector<Warning> warnings;
    double seconds = 0;                    // wall time of the job (its child process included)
    unsigned threads = 0;                  // the job's {threads}
};

struct BatchProgress {
    size_t done = 0, failed = 0, skipped = 0, total = 0;  // done counts ok, failed and skipped
    double seconds = 0;                    // since the batch started
};

struct BatchRunOptions {
    unsigned jobs = 0;                     // jobs at a time; 0: one per core
    unsigned cores = 0;                    // 0: the hardware's; jobs x threads stays within it
    double jobTimeout = 0;                 // seconds of wall time per job; 0: none. Over it: killed, failed
    uint64_t jobMemory = 0;                // bytes of address space per job (RLIMIT_AS); 0: none
    bool force = false;                    // rebuild jobs that are up to date
    bool isolate = true;                   // each job in a forked child (false: in this process)
    std::vector<int> onlyLines;            // run only these manifest lines (a Slurm array task's); empty: all
    // Called after each job, in the calling thread.
    std::function<void(const BatchProgress&)> progress;
};

// A run's numbers as a front end holds them (the CLI's flags, Python's ints and floats, all as
// doubles), checked against the ranges `morphkit batch` takes, each a usage error naming its argument
// (option keys jobs, cores, jobTimeout, jobMemory, line): jobs and cores 0..1024 (0: one per core, the
// machine's), jobTimeout finite seconds >= 0 (0: none), jobMemory 0 (none) or 16 MiB..2^50 bytes,
// every line a whole number naming a line of `plan` that holds a request (valid or not).
struct BatchRunNumbers {
    double jobs = 0, cores = 0, jobTimeout = 0, jobMemory = 0;
    std::vector<double> lines;
};
MORPHKIT_API Result<BatchRunOptions> batchRunOptions(const BatchPlan& plan, const BatchRunNumbers& numbers);

// The {threads} each of `jobs` parallel jobs gets so that jobs x threads <= cores (at least 1).
MORPHKIT_API unsigned threadsPerJob(unsigned jobs, unsigned cores);
// The inputs' hash as the sidecar records it, or an error naming the input that cannot be read.
MORPHKIT_API Result<std::string> jobHash(const BatchJob& job);
// One job in this process: skipped when its sidecar holds jobHash and every output exists (unless
// `force`); otherwise run, then the sidecar written.
MORPHKIT_API JobResult runBatchJob(const BatchJob& job, unsigned threads, bool force);
// Every job of the plan (or of options.onlyLines) and every invalid line, in manifest order.
MORPHKIT_API std::vector<JobResult> runBatch(const BatchPlan& plan, const BatchRunOptions& options);

// One line of the batch report (schema/batch-report-line.schema.json), without a newline.
MORPHKIT_API std::string jobReportJson(const JobResult& result);
// The same line read back (what a child process sends its parent).
MORPHKIT_API Result<JobResult> jobResultFromJson(const std::string& text);

}  // namespace morphkit
