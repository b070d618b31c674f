// `validate` in the library: the files and everything they name read through the input checks
// (readGltfBundle), handed to node running tools/js/validate.mjs on its stdin, and its JSON answer
// turned into a ValidateReport. The front ends print it (CLI) or return it (Python).
#include "morphkit/inspect.hpp"

#include <nlohmann/json.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#ifndef MORPHKIT_SOURCE_DIR
#define MORPHKIT_SOURCE_DIR "."
#endif

namespace morphkit {
namespace {

bool isRegularFile(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string fromEnv(const char* name, const std::string& otherwise) {
    const char* env = std::getenv(name);
    return env && *env ? std::string(env) : otherwise;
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
// `sent` is called once the whole input is written, before the child's answer is awaited (the
// caller frees the bytes then, while the validator works).
Run runCaptured(std::vector<std::string> args, const std::vector<Chunk>& input, const std::function<void()>& sent) {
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
            sent();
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

Error missingTool(const std::string& what, const std::string& advice) {
    return Error{ErrorKind::MissingTool, "", 0, "validate needs " + what, advice};
}

Error toolFailed(const std::string& script, const Run& run) {
    return Error{ErrorKind::ToolFailed, "", 0,
                 "the validator failed: " + script + " exited with status " + std::to_string(run.status) +
                     " without a complete report",
                 "its messages are above; run 'node " + script + " --json FILE' to see them alone"};
}

ValidateMessage messageOf(const nlohmann::json& m) {
    ValidateMessage out;
    out.severity = m.value("severity", 0);
    out.code = m.value("code", std::string());
    out.message = m.value("message", std::string());
    // JSON issues carry a JSON pointer, GLB/binary issues a byte offset.
    if (m.contains("pointer") && m["pointer"].is_string()) out.where = m["pointer"].get<std::string>();
    else if (m.contains("offset") && m["offset"].is_number())
        out.where = "byte " + std::to_string(m["offset"].get<long long>());
    // BASISU_* messages come from tools/js/basisu_check.mjs, POINTER_* from pointer_check.mjs.
    out.source = out.code.rfind("BASISU_", 0) == 0    ? "KHR_texture_basisu check"
                 : out.code.rfind("POINTER_", 0) == 0 ? "KHR_animation_pointer check"
                                                      : "glTF-Validator";
    return out;
}

// One file's answer (the validator's JSON report); false when it is not one.
bool readFileReport(const nlohmann::json& report, ValidateFile& out) {
    if (!report.is_object() || !report.contains("issues") || !report["issues"].is_object()) return false;
    const nlohmann::json& issues = report["issues"];
    out.errors = issues.value("numErrors", 0), out.warnings = issues.value("numWarnings", 0);
    out.infos = issues.value("numInfos", 0), out.hints = issues.value("numHints", 0);
    if (report.contains("rejected") && report["rejected"].is_string()) out.rejected = report["rejected"].get<std::string>();
    for (const auto& m : issues.value("messages", nlohmann::json::array())) out.messages.push_back(messageOf(m));
    for (const auto& m : report.value("replacedByBasisuCheck", nlohmann::json::array()))
        out.replaced.push_back(messageOf(m));
    if (report.contains("pointerCheck") && report["pointerCheck"].is_object()) {
        const auto& p = report["pointerCheck"];
        out.pointerChannels = p.value("channels", 0), out.pointerWeightChannels = p.value("weightChannels", 0);
        out.pointerErrors = p.value("errors", 0);
        for (const auto& other : p.value("otherPointers", nlohmann::json::array()))
            if (other.is_string()) out.otherPointers.push_back(other.get<std::string>());
    }
    return true;
}

std::string packageVersion(const std::string& moduleJson) {
    std::ifstream in(moduleJson);
    const auto pkg = nlohmann::json::parse(in, nullptr, false);
    return pkg.is_object() ? pkg.value("version", std::string("?")) : std::string("?");
}

}  // namespace

namespace {

struct Validator {
    std::string node, script;
};

uint64_t bundleBytes(const GltfBundle& b) {
    uint64_t n = b.bytes.size();
    for (const auto& r : b.resources) n += r.bytes.size();
    return n;
}

// One run of the validator over `bundles`, whose bytes are freed once sent: a report per file.
Result<Unit> validateGroup(const Validator& v, std::vector<GltfBundle>& bundles, const std::vector<std::string>& files,
                           ValidateReport& report) {
    const std::string header = bundleHeader(bundles);
    std::vector<Chunk> input{{reinterpret_cast<const uint8_t*>(header.data()), header.size()}};
    for (const auto& b : bundles) {
        input.push_back({b.bytes.data(), b.bytes.size()});
        for (const auto& r : b.resources) input.push_back({r.bytes.data(), r.bytes.size()});
    }
    const Run run = runCaptured({v.node, v.script, "--json", "--stdin"}, input, [&bundles] {
        for (auto& b : bundles) {
            std::vector<uint8_t>().swap(b.bytes);
            for (auto& r : b.resources) std::vector<uint8_t>().swap(r.bytes);
        }
    });
    if (run.status < 0)
        return missingTool("Node.js: cannot run '" + v.node + "': " + run.failure,
                           "install Node.js 20 (tools/setup.sh), or set MORPHKIT_NODE to its path");
    const auto answers = nlohmann::json::parse(run.stdoutText, nullptr, false);
    if (!answers.is_array() || answers.size() != bundles.size() || run.status > 1) return toolFailed(v.script, run);
    for (size_t i = 0; i < bundles.size(); ++i) {
        ValidateFile file;
        file.file = files[i];
        // A URI the checks refused reached the validator as a resource it could not load: an error
        // of the file, with the reason, whatever the validator made of it.
        for (const auto& r : bundles[i].resources)
            if (r.refused) file.refused.push_back(*r.refused);
        if (!readFileReport(answers[i], file)) return toolFailed(v.script, run);
        report.files.push_back(std::move(file));
    }
    return Unit{};
}

}  // namespace

Result<ValidateReport> runValidate(const ValidateRequest& request, Diagnostics& diag) {
    if (request.files.empty()) return Error{ErrorKind::Usage, "", 0, "validate needs at least one file", ""};
    ValidateReport report;
    Validator v;
    v.script = !request.validatorScript.empty()
                   ? request.validatorScript
                   : fromEnv("MORPHKIT_VALIDATOR", std::string(MORPHKIT_SOURCE_DIR) + "/tools/js/validate.mjs");
    if (!isRegularFile(v.script))
        return missingTool("tools/js/validate.mjs (looked at " + v.script + ")",
                           "run it from a morphkit checkout, or set MORPHKIT_VALIDATOR to its tools/js/validate.mjs");
    const std::string module = v.script.substr(0, v.script.rfind('/')) + "/../../node_modules/gltf-validator/package.json";
    if (!isRegularFile(module))
        return missingTool("the npm module gltf-validator (looked for " + module + ")",
                           "run 'npm ci' in the morphkit checkout (tools/setup.sh does)");
    report.validatorVersion = packageVersion(module);
    report.validatorModule = module;
    v.node = !request.node.empty() ? request.node : fromEnv("MORPHKIT_NODE", "node");
    // Files go to the validator in groups of at most maxValidateBytes, each group one node run, so
    // memory follows the limit, not the number of files (each file is within it by itself).
    const uint64_t budget = request.limits.maxValidateBytes;
    std::vector<GltfBundle> group;
    std::vector<std::string> names;
    uint64_t groupBytes = 0;
    for (size_t i = 0; i <= request.files.size(); ++i) {
        std::optional<GltfBundle> next;
        if (i < request.files.size()) {
            auto b = readGltfBundle(request.files[i], request.limits, diag, budget);
            if (!b) return b.error();
            next = std::move(b.value());
        }
        const uint64_t size = next ? bundleBytes(*next) : 0;
        if (!group.empty() && (!next || groupBytes + size > budget)) {
            if (auto ok = validateGroup(v, group, names, report); !ok) return ok.error();
            group.clear(), names.clear(), groupBytes = 0;
        }
        if (!next) break;
        group.push_back(std::move(*next)), names.push_back(request.files[i]), groupBytes += size;
    }
    return report;
}

}  // namespace morphkit
