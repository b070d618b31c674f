// `morphkit validate FILE...`: the Khronos glTF-Validator pinned in package.json (npm gltf-validator),
// run by node through tools/js/validate.mjs, its verdicts turned into morphkit's messages and exit codes.
#include "cli.hpp"
#include "output_options.hpp"

#include <nlohmann/json.hpp>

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

// Runs argv with stdout captured (stderr passes through); no shell, so no quoting.
Run runCaptured(std::vector<std::string> args) {
    Run run;
    int fds[2];
    if (::pipe(fds) != 0) return run.failure = std::strerror(errno), run;
    int report[2];  // the child writes errno here when exec fails
    if (::pipe(report) != 0) return run.failure = std::strerror(errno), run;
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = ::fork();
    if (pid < 0) return run.failure = std::strerror(errno), run;
    if (pid == 0) {
        ::dup2(fds[1], 1);
        ::close(fds[0]);
        ::close(report[0]);
        ::fcntl(report[1], F_SETFD, FD_CLOEXEC);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execvp(argv[0], argv.data());
        const int err = errno;
        (void)!::write(report[1], &err, sizeof err);
        ::_exit(127);
    }
    ::close(fds[1]);
    ::close(report[1]);
    char buf[65536];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) break;
        run.stdoutText.append(buf, size_t(n));
    }
    ::close(fds[0]);
    int err = 0;
    const bool execFailed = ::read(report[0], &err, sizeof err) == ssize_t(sizeof err);
    ::close(report[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (execFailed) return run.failure = std::strerror(err), run;
    run.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return run;
}

int missing(const std::string& what, const std::string& hint) {
    std::fprintf(stderr, "morphkit: error: validate needs %s\nmorphkit: hint: %s\n", what.c_str(), hint.c_str());
    return kMissingTool;
}

// One file's report (the validator's JSON): errors as morphkit errors, warnings as morphkit warnings
// (so --warnings-as-errors applies), infos and hints counted (listed with --verbose). True: no errors.
bool printReport(const nlohmann::json& report) {
    const std::string file = report.value("uri", std::string());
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
        // BASISU_* messages come from tools/js/basisu_check.mjs, not from the validator.
        const bool ours = m.value("code", std::string()).rfind("BASISU_", 0) == 0;
        const char* source = ours ? "KHR_texture_basisu check: " : "glTF-Validator: ";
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
    return errors == 0;
}

int runValidate(const std::vector<std::string>& files) {
    for (const auto& f : files)
        if (!isFile(f)) {
            std::fprintf(stderr, "morphkit: error: %s: %s\nmorphkit: hint: give .glb or .gltf files\n", f.c_str(),
                         ::access(f.c_str(), F_OK) == 0 ? "not a regular file" : "no such file");
            return kInput;
        }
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
    const char* nodeEnv = std::getenv("MORPHKIT_NODE");
    std::vector<std::string> args{nodeEnv && *nodeEnv ? nodeEnv : "node", script, "--json"};
    args.insert(args.end(), files.begin(), files.end());
    const Run run = runCaptured(args);
    if (run.status < 0)
        return missing("Node.js: cannot run '" + args[0] + "': " + run.failure,
                       "install Node.js 20 (tools/setup.sh), or set MORPHKIT_NODE to its path");
    const auto reports = nlohmann::json::parse(run.stdoutText, nullptr, false);
    if (!reports.is_array() || reports.size() != files.size()) {
        std::fprintf(stderr, "morphkit: error: %s exited with status %d without a report\n", script.c_str(), run.status);
        return kMissingTool;
    }
    bool ok = true;
    for (const auto& r : reports) ok = printReport(r) && ok;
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
                "Exit codes: 0 valid, 3 a file has errors or cannot be read, 5 warnings with --warnings-as-errors, "
                "6 Node.js or the validator module missing.");
    cmd->callback([files, &exitCode] { exitCode = runValidate(*files); });
}

}  // namespace morphkit::cli
