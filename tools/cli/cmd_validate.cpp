// `morphkit validate FILE...`: the Khronos glTF-Validator pinned in package.json (npm gltf-validator),
// run by node through tools/js/validate.mjs, its verdicts turned into morphkit's messages and exit codes.
#include "cli.hpp"
#include "output_options.hpp"

#include <nlohmann/json.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#ifndef MORPHKIT_SOURCE_DIR
#define MORPHKIT_SOURCE_DIR "."
#endif

namespace morphkit::cli {
namespace {


// MORPHKIT_VALIDATOR (validate.mjs) overrides the source tree's; the npm module sits in the
// checkout's node_modules (tools/setup.sh: npm ci).
std::string validatorScript() {
    if (const char* env = std::getenv("MORPHKIT_VALIDATOR"); env && *env) return env;
    return std::string(MORPHKIT_SOURCE_DIR) + "/tools/js/validate.mjs";
}

std::string moduleJson(const std::string& script) {
    const std::string tools = script.substr(0, script.rfind('/'));  // .../tools/js
    return tools + "/../../node_modules/gltf-validator/package.json";
}

struct Run {
    int status = -1;     // exit status; -1: could not start
    std::string stdoutText;
    std::string failure;  // why it could not start
};

// One block of bytes to the child's stdin.
struct Chunk {
    const uint8_t* data;
    size_t size;
};

// Writes what it can of `input` to the non-blocking fd; false once the reader is gone (EPIPE) or
// everything is written.
bool feed(int fd, const std::vector<Chunk>& input, size_t& chunk, size_t& at) {
    while (chunk < input.size()) {
        if (at == input[chunk].size) {
            ++chunk, at = 0;
            continue;
        }
        const ssize_t n = ::write(fd, input[chunk].data + at, input[chunk].size - at);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
        if (n < 0) return false;  // EPIPE: the child stopped reading; its status says why
        at += size_t(n);
    }
    return false;
}

// Runs argv with `input` on its stdin and stdout captured whole, any size (stderr passes through);
// no shell, so no quoting. stdin is written while stdout is read (poll), so neither pipe's 64 KiB
// buffer can stall the other; SIGPIPE is ignored meanwhile, so a child that exits early is its
// status, not our death.
Run runCaptured(std::vector<std::string> args, const std::vector<Chunk>& input) {
    Run run;
    int out[2], in[2], report[2];  // report: the child writes errno here when exec fails
    if (::pipe2(out, O_CLOEXEC) != 0) return run.failure = std::strerror(errno), run;
    if (::pipe2(in, O_CLOEXEC) != 0) return run.failure = std::strerror(errno), run;
    if (::pipe2(report, O_CLOEXEC) != 0) return run.failure = std::strerror(errno), run;
    std::fflush(stdout);
    std::fflush(stderr);
    struct sigaction ignore {}, previous {};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ignore, &previous);
    const pid_t pid = ::fork();
    if (pid < 0) return run.failure = std::strerror(errno), run;
    if (pid == 0) {
        ::sigaction(SIGPIPE, &previous, nullptr);
        ::dup2(out[1], 1);  // dup2 clears O_CLOEXEC on 0 and 1 only
        ::dup2(in[0], 0);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execvp(argv[0], argv.data());
        const int err = errno;
        (void)!::write(report[1], &err, sizeof err);
        ::_exit(127);
    }
    ::close(out[1]);
    ::close(in[0]);
    ::close(report[1]);
    ::fcntl(in[1], F_SETFL, O_NONBLOCK);
    size_t chunk = 0, at = 0;
    int writeFd = in[1];
    char buf[65536];
    for (;;) {
        pollfd fds[2] = {{out[0], POLLIN, 0}, {writeFd, POLLOUT, 0}};
        if (::poll(fds, writeFd >= 0 ? 2 : 1, -1) < 0) {
            if (errno == EINTR) continue;
            break;
        }
        if (writeFd >= 0 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP)) && !feed(writeFd, input, chunk, at)) {
            ::close(writeFd);  // all written (or the child is gone): its end of file
            writeFd = -1;
        }
        if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
            const ssize_t n = ::read(out[0], buf, sizeof buf);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;
            run.stdoutText.append(buf, size_t(n));
        }
    }
    if (writeFd >= 0) ::close(writeFd);
    ::close(out[0]);
    int err = 0;
    const bool execFailed = ::read(report[0], &err, sizeof err) == ssize_t(sizeof err);
    ::close(report[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    ::sigaction(SIGPIPE, &previous, nullptr);
    if (execFailed) return run.failure = std::strerror(err), run;
    run.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return run;
}

// validate.mjs --stdin reads: one JSON line {"files": [{"uri", "size", "resources": [{"uri", "size"}
// or {"uri", "refused"}]}]}, then the bytes of each file and of its resources, in that order.
// Paths that are not UTF-8 are written with U+FFFD (the reports are matched by position, not name).
std::string bundleHeader(const std::vector<GltfBundle>& bundles) {
    using json = nlohmann::json;
    const char* const kRefused = "not read by morphkit (its error says why)";  // the validator's IO_ERROR
    json files = json::array();
    for (const auto& b : bundles) {
        json resources = json::array();
        for (const auto& r : b.resources)
            resources.push_back(r.refused ? json{{"uri", r.uri}, {"refused", kRefused}}
                                          : json{{"uri", r.uri}, {"size", r.bytes.size()}});
        files.push_back({{"uri", b.path}, {"size", b.bytes.size()}, {"resources", resources}});
    }
    return json{{"files", files}}.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

int missing(const std::string& what, const std::string& hint) {
    std::fprintf(stderr, "morphkit: error: validate needs %s\nmorphkit: hint: %s\n", what.c_str(), hint.c_str());
    return kMissingTool;
}

// One file's report (the validator's JSON): errors as morphkit errors, warnings as morphkit warnings
// (so --warnings-as-errors applies), infos and hints counted (listed with --verbose). True: no errors.
bool printReport(const nlohmann::json& report, const std::string& file) {
    const nlohmann::json& issues = report.at("issues");
    const int errors = issues.value("numErrors", 0), warnings = issues.value("numWarnings", 0);
    note("morphkit: validate %s: %d errors, %d warnings, %d infos, %d hints\n", file.c_str(), errors, warnings,
         issues.value("numInfos", 0), issues.value("numHints", 0));
    if (report.contains("rejected"))
        std::fprintf(stderr, "morphkit: error: %s: the validator rejected the file: %s\n", file.c_str(),
                     report["rejected"].get<std::string>().c_str());
    for (const auto& m : issues.value("messages", nlohmann::json::array())) {
        const int severity = m.value("severity", 0);
        // JSON issues carry a JSON pointer, GLB/binary issues a byte offset.
        std::string where = m.contains("pointer") ? m["pointer"].get<std::string>()
                            : m.contains("offset") ? "byte " + std::to_string(m["offset"].get<long long>())
                                                   : std::string();
        const std::string text = (where.empty() ? "" : where + ": ") + m.value("code", std::string()) + ": " +
                                 m.value("message", std::string());
        // BASISU_* messages come from tools/js/basisu_check.mjs, POINTER_* from pointer_check.mjs.
        const std::string code = m.value("code", std::string());
        const bool basisu = code.rfind("BASISU_", 0) == 0, pointer = code.rfind("POINTER_", 0) == 0;
        const bool ours = basisu || pointer;
        const char* source = basisu ? "KHR_texture_basisu check: " : pointer ? "KHR_animation_pointer check: " : "glTF-Validator: ";
        if (severity == 0)  // the validator's own errors keep the form they always had (no source)
            std::fprintf(stderr, "morphkit: error: %s: %s%s\n", file.c_str(), ours ? source : "", text.c_str());
        else if (severity == 1) warn({file, 0, source + text});
        else detail("morphkit: %s: %s: %s\n", severity == 2 ? "info" : "hint", file.c_str(), text.c_str());
    }
    // The validator's messages on KTX2 images that basisu_check.mjs answers for (validate.mjs):
    // out of the counts, said here so they are not lost.
    const auto replaced = report.value("replacedByBasisuCheck", nlohmann::json::array());
    if (!replaced.empty())
        note("morphkit: validate %s: %zu glTF-Validator message(s) on KTX2 images answered by the KHR_texture_basisu "
             "check (the validator does not know the extension; --verbose lists them)\n",
             file.c_str(), replaced.size());
    for (const auto& m : replaced)
        detail("morphkit: replaced: %s: %s %s: %s\n", file.c_str(), m.value("code", std::string()).c_str(),
               m.value("pointer", std::string()).c_str(), m.value("message", std::string()).c_str());
    // KHR_animation_pointer (tools/js/pointer_check.mjs): what the pinned validator cannot check.
    if (report.contains("pointerCheck")) {
        const auto& p = report["pointerCheck"];
        note("morphkit: validate %s: %d KHR_animation_pointer channels (%d on morph weights): the glTF-Validator "
             "checks only each target's node and path; pointer syntax, node and target indices, SCALAR float "
             "outputs and no target (or array and element) animated twice in one animation were checked by "
             "tools/js/pointer_check.mjs: %d errors (docs/pointer.md)\n",
             file.c_str(), p.value("channels", 0), p.value("weightChannels", 0), p.value("errors", 0));
        for (const auto& other : p.value("otherPointers", nlohmann::json::array()))
            detail("morphkit: %s: pointer %s: not a morph weight, not checked\n", file.c_str(),
                   other.get<std::string>().c_str());
    }
    return errors == 0;
}

int failed(const std::string& script, const Run& run) {
    std::fprintf(stderr,
                 "morphkit: error: the validator failed: %s exited with status %d without a complete report\n"
                 "morphkit: hint: its messages are above; run 'node %s --json FILE' to see them alone\n",
                 script.c_str(), run.status, script.c_str());
    return kToolFailed;
}

int runValidate(const std::vector<std::string>& files) {
    for (const auto& f : files)
        if (!isFile(f)) {
            std::fprintf(stderr, "morphkit: error: %s: %s\nmorphkit: hint: give .glb or .gltf files\n", f.c_str(),
                         ::access(f.c_str(), F_OK) == 0 ? "not a regular file" : "no such file");
            return kInput;
        }
    // Every byte the validator sees is read here, through the checks every input gets (path
    // policy, regular files, size limits): node reads no file of the input (docs/limits.md).
    const Limits limits;  // validate has no limit options: the defaults
    Diagnostics diag;
    std::vector<GltfBundle> bundles;
    for (const auto& f : files) {
        auto b = readGltfBundle(f, limits, diag);
        if (!b) {
            reportWarnings(diag);
            return reportError(b.error());
        }
        bundles.push_back(std::move(b.value()));
    }
    reportWarnings(diag);
    const std::string script = validatorScript();
    if (!isFile(script))
        return missing("tools/js/validate.mjs (looked at " + script + ")",
                       "run it from a morphkit checkout, or set MORPHKIT_VALIDATOR to its tools/js/validate.mjs");
    const std::string module = moduleJson(script);
    if (!isFile(module))
        return missing("the npm module gltf-validator (looked for " + module + ")",
                       "run 'npm ci' in the morphkit checkout (tools/setup.sh does)");
    if (output().verbose) {
        std::ifstream in(module);
        const auto pkg = nlohmann::json::parse(in, nullptr, false);
        detail("morphkit: glTF-Validator %s (%s)\n",
               pkg.is_object() ? pkg.value("version", std::string("?")).c_str() : "?", module.c_str());
    }
    const std::string header = bundleHeader(bundles);
    std::vector<Chunk> input{{reinterpret_cast<const uint8_t*>(header.data()), header.size()}};
    for (const auto& b : bundles) {
        input.push_back({b.bytes.data(), b.bytes.size()});
        for (const auto& r : b.resources) input.push_back({r.bytes.data(), r.bytes.size()});
    }
    const char* nodeEnv = std::getenv("MORPHKIT_NODE");
    std::vector<std::string> args{nodeEnv && *nodeEnv ? nodeEnv : "node", script, "--json", "--stdin"};
    const Run run = runCaptured(args, input);
    if (run.status < 0)
        return missing("Node.js: cannot run '" + args[0] + "': " + run.failure,
                       "install Node.js 20 (tools/setup.sh), or set MORPHKIT_NODE to its path");
    const auto reports = nlohmann::json::parse(run.stdoutText, nullptr, false);
    if (!reports.is_array() || reports.size() != files.size() || run.status > 1) return failed(script, run);
    bool ok = true;
    for (size_t i = 0; i < files.size(); ++i) {
        // A URI the checks refused reached the validator as a resource it could not load: said here
        // with the reason, and an error of the file whatever the validator made of it.
        for (const auto& r : bundles[i].resources)
            if (r.refused) reportError(*r.refused), ok = false;
        if (!reports[i].is_object() || !reports[i].contains("issues")) return failed(script, run);
        ok = printReport(reports[i], files[i]) && ok;
    }
    return ok ? kOk : kInput;
}

}  // namespace

void addValidateCommand(CLI::App& app, int& exitCode) {
    auto files = std::make_shared<std::vector<std::string>>();
    CLI::App* cmd = app.add_subcommand(
        "validate", "Check glTF files with the Khronos glTF-Validator pinned in package.json (needs Node.js and "
                    "'npm ci'): exit 3 when a file has errors; its warnings are morphkit warnings "
                    "(--warnings-as-errors: exit 5)");
    cmd->add_option("files", *files, "The .glb / .gltf files (a .gltf's .bin and images are read beside it)")
        ->required();
    cmd->footer("Examples:\n"
                "  morphkit validate head.glb\n"
                "  morphkit validate --warnings-as-errors out/*.glb   # CI: fail on any warning too\n"
                "Exit codes: 0 valid, 3 a file has errors or cannot be read (or names a file outside its folder, not a "
                "regular file, or too large: docs/limits.md), 5 warnings with --warnings-as-errors, 6 Node.js or the "
                "validator module missing, 7 the validator failed.");
    cmd->callback([files, &exitCode] { exitCode = runValidate(*files); });
}

}  // namespace morphkit::cli
