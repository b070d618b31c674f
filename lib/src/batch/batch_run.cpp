// Running a batch: up to `jobs` child processes at a time, each running one job (runBatchJob) and
// sending its result line back through a pipe. A child that crashes, is killed for its time limit
// or runs out of its address space (RLIMIT_AS) sends nothing complete: its job is failed with what
// happened, and the parent goes on. Results are kept in manifest order whatever order jobs end in.
#include "batch_internal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace morphkit {
namespace {

using Clock = std::chrono::steady_clock;

struct Child {
    pid_t pid = -1;
    int fd = -1;                  // read end of its result pipe
    size_t job = 0;               // index into the jobs being run
    std::string data;             // what it has sent so far
    Clock::time_point start;
    bool timedOut = false;
};

JobResult failedJob(const BatchJob& job, const std::string& message, const std::string& advice, unsigned threads = 0) {
    JobResult r;
    r.threads = job.threadsGiven ? job.build.build.build.threads : threads;
    r.line = job.line;
    r.command = batchCommandName(job.command);
    r.output = batch::relativeTo(job.outputs.front(), job.root);
    r.exitCode = 1;
    r.error = Error{ErrorKind::Input, "", 0, message, advice};
    return r;
}

// In the child: limits, the job, its result line to `fd`; never returns.
[[noreturn]] void childMain(const BatchJob& job, unsigned threads, const BatchRunOptions& options, int fd) {
    rlimit limit{};
    ::getrlimit(RLIMIT_AS, &limit);
    const rlim_t hard = limit.rlim_max;
    if (options.jobMemory > 0) {  // the soft limit only: raised back below to send the result
        limit.rlim_cur = rlim_t(options.jobMemory);
        ::setrlimit(RLIMIT_AS, &limit);
    }
    const std::string memory = std::to_string(options.jobMemory >> 20) + " MiB";
    std::string line;
    try {
        line = jobReportJson(runBatchJob(job, threads, options.force));
    } catch (const std::exception& e) {
        // bad_alloc, or a worker thread that could not get its stack: the job's memory limit.
        limit.rlim_cur = hard;
        ::setrlimit(RLIMIT_AS, &limit);
        const bool outOfMemory = options.jobMemory > 0 || dynamic_cast<const std::bad_alloc*>(&e);
        line = jobReportJson(outOfMemory ? failedJob(job, "ran out of memory under the job's limit of " + memory + " (" +
                                                              e.what() + ")",
                                                     "raise --job-memory, or split the job", threads)
                                         : failedJob(job, std::string("internal error: ") + e.what(), "please report this",
                                                     threads));
    }
    line += "\n";
    for (size_t at = 0; at < line.size();) {
        const ssize_t n = ::write(fd, line.data() + at, line.size() - at);
        if (n <= 0) break;
        at += size_t(n);
    }
    ::_exit(0);  // no atexit handlers, no flush of stdio buffers the parent owns
}

// The child's result, or why there is none.
JobResult reap(const BatchJob& job, Child& c, const BatchRunOptions& options, unsigned threads) {
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(c.fd);
    const double seconds = std::chrono::duration<double>(Clock::now() - c.start).count();
    JobResult r;
    auto parsed = jobResultFromJson(c.data);
    if (c.timedOut) {
        char limit[32];
        std::snprintf(limit, sizeof limit, "%g", options.jobTimeout);
        r = failedJob(job, std::string("took longer than the job's time limit of ") + limit + " s and was killed",
                      "raise --job-timeout, or split the job", threads);
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && parsed) {
        r = parsed.value();
    } else if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        r = failedJob(job, "the job's process ended on signal " + std::to_string(sig) + " (" + strsignal(sig) + ")",
                      sig == SIGSEGV || sig == SIGABRT ? "a crash: please report it with this manifest line"
                                                       : "the job's memory limit (--job-memory) or another process killed it",
                      threads);
    } else {
        r = failedJob(job, "the job's process ended without a result", "please report this", threads);
    }
    r.seconds = seconds;
    return r;
}

JobResult invalidLine(const Error& e) {
    JobResult r;
    r.line = e.line;
    r.exitCode = 2;
    r.error = e;
    return r;
}

bool wanted(const BatchRunOptions& options, int line) {
    return options.onlyLines.empty() ||
           std::find(options.onlyLines.begin(), options.onlyLines.end(), line) != options.onlyLines.end();
}

// Runs `jobs` in children, `parallel` at a time; results[i] is jobs[i]'s.
void runIsolated(const std::vector<const BatchJob*>& jobs, unsigned parallel, unsigned threads,
                 const BatchRunOptions& options, std::vector<JobResult>& results,
                 const std::function<void(const JobResult&)>& ended) {
    std::vector<Child> running;
    size_t next = 0;
    while (next < jobs.size() || !running.empty()) {
        while (next < jobs.size() && running.size() < parallel) {
            int fds[2];
            if (::pipe2(fds, O_CLOEXEC) != 0) {
                results[next] = failedJob(*jobs[next], std::string("cannot make a pipe: ") + std::strerror(errno), "");
                ended(results[next++]);
                continue;
            }
            Child c;
            c.job = next;
            c.start = Clock::now();
            c.pid = ::fork();
            if (c.pid == 0) {
                ::close(fds[0]);
                childMain(*jobs[next], threads, options, fds[1]);
            }
            ::close(fds[1]);
            if (c.pid < 0) {
                ::close(fds[0]);
                results[next] = failedJob(*jobs[next], std::string("cannot start a process: ") + std::strerror(errno), "");
                ended(results[next++]);
                continue;
            }
            c.fd = fds[0];
            running.push_back(c);
            ++next;
        }
        std::vector<pollfd> fds;
        int wait = 1000;  // ms; until the nearest time limit, so a job is killed within a ms of it
        for (const auto& c : running) {
            fds.push_back({c.fd, POLLIN, 0});
            if (options.jobTimeout > 0 && !c.timedOut) {
                const double left = options.jobTimeout - std::chrono::duration<double>(Clock::now() - c.start).count();
                wait = std::min(wait, std::max(1, int(std::ceil(left * 1000))));
            }
        }
        ::poll(fds.data(), fds.size(), wait);
        for (size_t i = running.size(); i-- > 0;) {
            Child& c = running[i];
            bool done = false;
            if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) {
                char buf[65536];
                const ssize_t n = ::read(c.fd, buf, sizeof buf);
                if (n > 0) c.data.append(buf, size_t(n));
                else if (n == 0 || errno != EINTR) done = true;
            }
            const double age = std::chrono::duration<double>(Clock::now() - c.start).count();
            // A job whose whole result line has arrived has ended in time; only one still running is killed.
            const bool complete = !c.data.empty() && c.data.back() == '\n';
            if (!done && !complete && !c.timedOut && options.jobTimeout > 0 && age > options.jobTimeout) {
                ::kill(c.pid, SIGKILL);
                c.timedOut = true;
            }
            if (!done) continue;
            results[c.job] = reap(*jobs[c.job], c, options, threads);
            ended(results[c.job]);
            running.erase(running.begin() + long(i));
        }
    }
}

}  // namespace

Result<BatchRunOptions> batchRunOptions(const BatchPlan& plan, const BatchRunNumbers& n) {
    auto bad = [](const char* key, std::string message, std::string advice = "") {
        Error e{ErrorKind::Usage, "", 0, std::move(message), std::move(advice)};
        e.option = key;
        return e;
    };
    auto text = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        return std::string(buf);
    };
    auto whole = [](double v, double max) { return std::isfinite(v) && v >= 0 && v <= max && v == std::floor(v); };
    if (!whole(n.jobs, 1024)) return bad("jobs", "must be 0..1024 (0: one per core), not " + text(n.jobs));
    if (!whole(n.cores, 1024)) return bad("cores", "must be 0..1024 (0: the machine's), not " + text(n.cores));
    if (!std::isfinite(n.jobTimeout) || n.jobTimeout < 0)
        return bad("jobTimeout", "must be zero (none) or a positive number of seconds, not " + text(n.jobTimeout));
    constexpr double kMinMemory = double(uint64_t(16) << 20), kMaxMemory = double(uint64_t(1) << 50);
    if (!whole(n.jobMemory, kMaxMemory) || (n.jobMemory > 0 && n.jobMemory < kMinMemory))
        return bad("jobMemory", "must be 0 (no limit) or 16 MiB..2^50 bytes, not " + text(n.jobMemory) + " bytes");
    BatchRunOptions options;
    options.jobs = unsigned(n.jobs), options.cores = unsigned(n.cores), options.jobTimeout = n.jobTimeout;
    options.jobMemory = uint64_t(n.jobMemory);
    for (const double line : n.lines) {
        if (!whole(line, 2147483647.0) || line < 1)
            return bad("line", "must be a manifest line number (1, 2, ...), not " + text(line));
        const int l = int(line);
        const bool job = std::any_of(plan.jobs.begin(), plan.jobs.end(), [&](const BatchJob& j) { return j.line == l; });
        const bool invalid = std::any_of(plan.invalid.begin(), plan.invalid.end(), [&](const Error& e) { return e.line == l; });
        if (!job && !invalid)
            return bad("line", text(line) + ": " + plan.manifest + " has no request on that line (" +
                                   std::to_string(plan.lines) + (plan.lines == 1 ? " non-blank line)" : " non-blank lines)"));
        options.onlyLines.push_back(l);
    }
    return options;
}

std::vector<JobResult> runBatch(const BatchPlan& plan, const BatchRunOptions& options) {
    const auto start = Clock::now();
    const unsigned cores = options.cores ? options.cores : std::max(1u, std::thread::hardware_concurrency());
    const unsigned parallel = options.jobs ? options.jobs : cores;
    const unsigned threads = threadsPerJob(parallel, cores);
    std::vector<const BatchJob*> jobs;
    for (const auto& j : plan.jobs)
        if (wanted(options, j.line)) jobs.push_back(&j);
    std::vector<JobResult> results(jobs.size());
    BatchProgress progress;
    progress.total = jobs.size();
    auto ended = [&](const JobResult& r) {
        ++progress.done;
        if (r.status == JobStatus::Failed) ++progress.failed;
        if (r.status == JobStatus::Skipped) ++progress.skipped;
        progress.seconds = std::chrono::duration<double>(Clock::now() - start).count();
        if (options.progress) options.progress(progress);
    };
    if (options.isolate) {
        runIsolated(jobs, parallel, threads, options, results, ended);
    } else {
        for (size_t i = 0; i < jobs.size(); ++i) ended(results[i] = runBatchJob(*jobs[i], threads, options.force));
    }
    for (const auto& e : plan.invalid)
        if (wanted(options, e.line)) results.push_back(invalidLine(e));
    std::stable_sort(results.begin(), results.end(), [](const JobResult& a, const JobResult& b) { return a.line < b.line; });
    return results;
}

}  // namespace morphkit
