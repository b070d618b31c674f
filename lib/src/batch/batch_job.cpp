// One batch job in this process: skipped when its sidecar holds the inputs' hash, otherwise the
// command's request run (the same library calls as `morphkit COMMAND`), then the sidecar written.
#include "batch_internal.hpp"

#include "morphkit/reports.hpp"
#include "morphkit/version.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

uint64_t sizeOf(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        uint64_t total = 0;
        for (const auto& e : fs::recursive_directory_iterator(path, ec))
            if (e.is_regular_file(ec)) total += e.file_size(ec);
        return total;
    }
    const auto n = fs::file_size(path, ec);
    return ec ? 0 : n;
}

// The hash the sidecar records, or "" when there is none or it does not parse.
std::string recordedHash(const std::string& sidecar) {
    auto text = readInputText(sidecar, 1 << 16);
    if (!text) return {};
    const auto doc = nlohmann::json::parse(text.value(), nullptr, false);
    if (!doc.is_object() || !doc.contains("hash") || !doc["hash"].is_string()) return {};
    return doc["hash"].get<std::string>();
}

bool upToDate(const BatchJob& job, const std::string& hash) {
    if (recordedHash(job.sidecar) != hash) return false;
    std::error_code ec;
    for (const auto& o : job.outputs)
        if (!fs::exists(o, ec)) return false;
    return true;
}

// The command's request, run; the files it wrote (absolute).
Result<std::vector<std::string>> runCommand(const BatchJob& job, unsigned threads, Diagnostics& diag) {
    std::vector<std::string> written;
    auto paths = [&](const std::vector<EncodedFile>& files) {
        for (const auto& f : files) written.push_back(f.path);
    };
    switch (job.command) {
        case BatchCommand::Build: {
            BuildFileOptions build = job.build.build;
            if (!job.threadsGiven) build.build.threads = threads;
            auto r = buildFile(build, diag);
            if (!r) return r.error();
            written = r.value().files;
            break;
        }
        case BatchCommand::Extract: {
            auto r = runExtract(job.extract, diag);
            if (!r) return r.error();
            paths(r.value().files);
            break;
        }
        case BatchCommand::Animate: {
            auto r = runAnimate(job.animate, diag);
            if (!r) return r.error();
            paths(r.value().report.files);
            break;
        }
        case BatchCommand::Targets: {
            auto r = runTargets(job.targets, diag);
            if (!r) return r.error();
            paths(r.value().files);
            break;
        }
    }
    return written;
}

Error relative(Error e, const std::string& root) {
    e.file = batch::relativeTo(e.file, root);
    return e;
}

}  // namespace

unsigned threadsPerJob(unsigned jobs, unsigned cores) {
    if (jobs == 0) jobs = 1;
    return std::max(1u, cores / jobs);
}

JobResult runBatchJob(const BatchJob& job, unsigned threads, bool force) {
    const auto start = std::chrono::steady_clock::now();
    JobResult r;
    r.line = job.line;
    r.command = batchCommandName(job.command);
    r.output = batch::relativeTo(job.outputs.front(), job.root);
    r.threads = job.threadsGiven ? job.build.build.build.threads : threads;
    auto finish = [&](JobStatus status) {
        r.status = status;
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return r;
    };
    auto fail = [&](const Error& e) {
        r.error = relative(e, job.root);
        r.exitCode = exitCodeOf(e.kind);
        return finish(JobStatus::Failed);
    };
    auto hash = jobHash(job);
    if (!hash) return fail(hash.error());
    r.hash = hash.value();
    if (!force && upToDate(job, r.hash)) {
        for (const auto& o : job.outputs) r.files.push_back({batch::relativeTo(o, job.root), sizeOf(o)});
        return finish(JobStatus::Skipped);
    }
    std::error_code ec;  // the output's folder, made when missing (the plan checked it is inside the manifest's)
    fs::create_directories(fs::path(job.outputs.front()).parent_path(), ec);
    if (ec)
        return fail(Error{ErrorKind::Output, job.outputs.front(), 0, "cannot make the output's folder: " + ec.message(),
                          "check the folder's permissions"});
    Diagnostics diag;
    auto written = runCommand(job, threads, diag);
    for (auto w : diag.warnings) {
        w.file = batch::relativeTo(w.file, job.root);
        r.warnings.push_back(w);
    }
    if (!written) return fail(written.error());
    const nlohmann::json record{{"hash", r.hash}, {"morphkit", kVersion}};
    const std::string text = record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    if (auto ok = writeFilesAtomically({EncodedFile{job.sidecar, std::vector<uint8_t>(text.begin(), text.end())}}); !ok)
        return fail(ok.error());
    written.value().push_back(job.sidecar);
    for (const auto& f : written.value()) r.files.push_back({batch::relativeTo(f, job.root), sizeOf(f)});
    return finish(JobStatus::Ok);
}

}  // namespace morphkit
