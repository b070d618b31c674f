// `morphkit validate FILE...`: the library's runValidate (the Khronos glTF-Validator pinned in
// package.json, run by node over bytes morphkit read), its verdicts printed as morphkit's messages,
// or its report as JSON (--json); exit codes from the result.
#include "cli.hpp"
#include "limit_options.hpp"
#include "output_options.hpp"

#include "morphkit/reports.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

namespace morphkit::cli {
namespace {

struct ValidateArgs {
    std::vector<std::string> files;
    bool json = false;
    Limits limits;  // --max-input-bytes, --max-json-depth, --allow-outside-paths (what the glTF reader uses)
};

std::string located(const ValidateMessage& m) {
    return (m.where.empty() ? "" : m.where + ": ") + m.code + ": " + m.message;
}

// One file's verdict: errors as morphkit errors, warnings as morphkit warnings (so
// --warnings-as-errors applies), infos and hints counted (listed with --verbose).
// With --json, stdout is the report alone: the summary lines go to stderr.
void printFile(const ValidateFile& f, bool json) {
    for (const auto& e : f.refused) reportError(e);
    if (json) {
        if (!output().quiet)
            std::fprintf(stderr, "morphkit: validate %s: %d errors, %d warnings, %d infos, %d hints\n", f.file.c_str(),
                         f.errors, f.warnings, f.infos, f.hints);
    } else
        note("morphkit: validate %s: %d errors, %d warnings, %d infos, %d hints\n", f.file.c_str(), f.errors, f.warnings,
         f.infos, f.hints);
    if (!f.rejected.empty())
        std::fprintf(stderr, "morphkit: error: %s: the validator rejected the file: %s\n", f.file.c_str(),
                     f.rejected.c_str());
    for (const auto& m : f.messages) {
        const bool ours = m.source != "glTF-Validator";
        const std::string source = m.source + ": ";
        if (m.severity == 0)  // the validator's own errors keep the form they always had (no source)
            std::fprintf(stderr, "morphkit: error: %s: %s%s\n", f.file.c_str(), ours ? source.c_str() : "",
                         located(m).c_str());
        else if (m.severity == 1) warn({f.file, 0, source + located(m)});
        else detail("morphkit: %s: %s: %s\n", m.severity == 2 ? "info" : "hint", f.file.c_str(), located(m).c_str());
    }
    if (!f.replaced.empty() && !json)
        note("morphkit: validate %s: %zu glTF-Validator message(s) on KTX2 images answered by the KHR_texture_basisu "
             "check (the validator does not know the extension; --verbose lists them)\n",
             f.file.c_str(), f.replaced.size());
    for (const auto& m : f.replaced)
        detail("morphkit: replaced: %s: %s %s: %s\n", f.file.c_str(), m.code.c_str(), m.where.c_str(),
               m.message.c_str());
    // KHR_animation_pointer (tools/js/pointer_check.mjs): what the pinned validator cannot check.
    if (f.pointerChannels > 0 && !json)
        note("morphkit: validate %s: %d KHR_animation_pointer channels (%d on morph weights): the glTF-Validator "
             "checks only each target's node and path; pointer syntax, node and target indices, SCALAR float "
             "outputs and no target (or array and element) animated twice in one animation were checked by "
             "tools/js/pointer_check.mjs: %d errors (docs/pointer.md)\n",
             f.file.c_str(), f.pointerChannels, f.pointerWeightChannels, f.pointerErrors);
    for (const auto& other : f.otherPointers)
        detail("morphkit: %s: pointer %s: not a morph weight, not checked\n", f.file.c_str(), other.c_str());
}

int run(const ValidateArgs& args) {
    for (const auto& f : args.files)
        if (!isFile(f)) {
            std::fprintf(stderr, "morphkit: error: %s: %s\nmorphkit: hint: give .glb or .gltf files\n", f.c_str(),
                         ::access(f.c_str(), F_OK) == 0 ? "not a regular file" : "no such file");
            return kInput;
        }
    ValidateRequest request;
    request.files = args.files;
    request.limits = args.limits;
    Diagnostics diag;
    auto report = runValidate(request, diag);
    reportWarnings(diag);
    if (!report) return reportError(report.error());
    detail("morphkit: glTF-Validator %s (%s)\n", report.value().validatorVersion.c_str(),
           report.value().validatorModule.c_str());
    for (const auto& f : report.value().files) printFile(f, args.json);
    // the process result as main() will make it (--warnings-as-errors counts every warning shown)
    const int code = resultingExitCode(report.value().ok() ? kOk : kInput);
    if (args.json) std::fputs(validateReportJson(report.value(), code).c_str(), stdout);
    return code;
}

}  // namespace

void addValidateCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<ValidateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "validate", "Check glTF files with the Khronos glTF-Validator pinned in package.json (needs Node.js and "
                    "'npm ci'): exit 3 when a file has errors; its warnings are morphkit warnings "
                    "(--warnings-as-errors: exit 5)");
    cmd->add_option("files", args->files, "The .glb / .gltf files (a .gltf's .bin and images are read beside it)")
        ->required();
    cmd->add_flag("--json", args->json,
                  "Also print the report as JSON on stdout (schema/validate-report.schema.json; the messages stay on "
                  "stderr)");
    addLimitOptions(cmd, args->limits, kValidateCommand);
    cmd->footer("Examples:\n"
                "  morphkit validate head.glb\n"
                "  morphkit validate --warnings-as-errors out/*.glb   # CI: fail on any warning too\n"
                "Exit codes: 0 valid, 3 a file has errors or cannot be read (or names a file outside its folder, not a "
                "regular file, or too large: docs/limits.md), 5 warnings with --warnings-as-errors, 6 Node.js or the "
                "validator module missing, 7 the validator failed.");
    cmd->callback([args, &exitCode] { exitCode = run(*args); });
}

}  // namespace morphkit::cli
