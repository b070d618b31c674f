// --quiet, --verbose, --warnings-as-errors, and the message helpers that honour them.
#include "output_options.hpp"

#include "cli.hpp"
#include "table_options.hpp"

#include <cstdarg>
#include <cstdio>

namespace morphkit::cli {

OutputState& output() {
    static OutputState state;
    return state;
}

void addOutputOptions(CLI::App& app) {
    auto add = [](CLI::App* cmd) {
        const char* group = "Output (for scripts and CI)";
        OutputState& s = output();
        cmd->add_flag("-q,--quiet", s.quiet, "Print no summaries or progress; warnings, errors and data output stay")
            ->group(group);
        cmd->add_flag("-v,--verbose", s.verbose, "Also print timings and what each step did (stderr)")->group(group);
        cmd->add_flag("--warnings-as-errors", s.warningsAsErrors,
                      "Exit with code 5 when any warning was printed (outputs are still written, so they can be "
                      "looked at)")
            ->group(group);
    };
    add(&app);
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) add(sub);
}

void note(const char* format, ...) {
    if (output().quiet) return;
    va_list args;
    va_start(args, format);
    std::vprintf(format, args);
    va_end(args);
}

void detail(const char* format, ...) {
    if (!output().verbose) return;
    va_list args;
    va_start(args, format);
    std::vfprintf(stderr, format, args);
    va_end(args);
}

void warn(const Warning& warning) {
    const Warning w = spelledWarning(warning, cliSpelling);  // the option's key as its flag
    std::string where;
    if (!w.file.empty()) where = w.line > 0 ? w.file + ":" + std::to_string(w.line) + ": " : w.file + ": ";
    std::fprintf(stderr, "morphkit: warning: %s%s\n", where.c_str(), w.message.c_str());
    output().warnings.push_back(w);
}

int resultingExitCode(int code) {
    const OutputState& s = output();
    return code == kOk && s.warningsAsErrors && !s.warnings.empty() ? int(kWarnings) : code;
}

int finalExitCode(int code) {
    const OutputState& s = output();
    if (code != kOk || !s.warningsAsErrors || s.warnings.empty()) return code;
    std::fprintf(stderr, "morphkit: error: %zu warning%s with --warnings-as-errors (exit code %d)\n",
                 s.warnings.size(), s.warnings.size() == 1 ? "" : "s", int(kWarnings));
    return kWarnings;
}

}  // namespace morphkit::cli
