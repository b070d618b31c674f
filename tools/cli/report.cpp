#include "cli.hpp"
#include "output_options.hpp"
#include "table_options.hpp"

#include "morphkit/reports.hpp"

#include <cstdio>

#include <sys/stat.h>

namespace morphkit::cli {
namespace {

std::string where(const std::string& file, int line) {
    if (file.empty()) return {};
    return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
}

}  // namespace

int exitCodeFor(const Error& e) { return exitCodeOf(e.kind); }

int reportError(const Error& error) {
    const Error e = spelledError(error, cliSpelling);  // the option's key as its flag
    std::fprintf(stderr, "morphkit: error: %s%s\n", where(e.file, e.line).c_str(), e.message.c_str());
    if (!e.advice.empty()) std::fprintf(stderr, "morphkit: hint: %s\n", e.advice.c_str());
    return exitCodeFor(e);
}

void reportWarnings(const Diagnostics& diag) {
    for (const auto& w : diag.warnings) warn(w);
}

std::string counted(size_t n, const std::string& one, const std::string& many) {
    return std::to_string(n) + " " + (n == 1 ? one : many.empty() ? one + "s" : many);
}

bool isFile(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool isDirectory(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace morphkit::cli
