// `morphkit build` options for capture takes (docs/capture.md) and the fit report.
#include "capture_options.hpp"
#include "output_options.hpp"

#include <cstdio>
#include <set>

namespace morphkit::cli {
namespace {

Error usage(const std::string& what, const std::string& advice) { return Error{ErrorKind::Usage, "", 0, what, advice}; }

std::optional<std::pair<double, double>> parseTrim(const std::string& spec) {
    const size_t colon = spec.find(':');
    if (colon == std::string::npos) return std::nullopt;
    try {
        size_t used = 0;
        const std::string a = spec.substr(0, colon), b = spec.substr(colon + 1);
        const double start = std::stod(a, &used);
        if (used != a.size()) return std::nullopt;
        const double end = std::stod(b, &used);
        if (used != b.size()) return std::nullopt;
        return std::make_pair(start, end);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

}  // namespace

void addCaptureOptions(CLI::App* cmd, CaptureArgs& args) {
    const CaptureOptions defaults;
    cmd->add_option("--capture", args.takes,
                    "A face-capture take (Live Link Face / ARKit CSV, generic CSV, Audio2Face JSON) as one clip "
                    "named after the file stem, fitted to keys (docs/capture.md); repeatable")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->type_name("TAKE");
    cmd->add_option("--capture-map", args.options.mapPath,
                    "Which capture channels drive which targets, with gains and ignores "
                    "(schema/capture-map.schema.json); the automatic rules map the rest")
        ->type_name("MAP.json");
    cmd->add_option_function<std::string>(
           "--capture-format", [&args](const std::string& v) { args.options.format = *captureFormatFromName(v); },
           "auto (from the header or keys), livelinkface, csv (a time or frame column) or a2f (Audio2Face JSON)")
        ->check(CLI::IsMember({"auto", "livelinkface", "csv", "a2f"}))
        ->default_str(captureFormatName(defaults.format));
    cmd->add_option("--clip-name", args.clipName, "Name of the --capture clip (one take only; default: the file stem)");
    cmd->add_option_function<std::string>(
           "--fit", [&args](const std::string& v) { args.options.fit = *fitModeFromName(v); },
           "hermite: fewest CUBICSPLINE keys; linear: fewest LINEAR keys; none: every row a LINEAR key")
        ->check(CLI::IsMember({"hermite", "linear", "none"}))
        ->default_str(fitModeName(defaults.fit));
    cmd->add_option("--fit-tolerance", args.options.tolerance,
                    "Largest weight error the fitted curve may have at any captured row, every target")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("--trim", args.trim, "Keep the take's rows from START to END seconds (from its first row)")
        ->type_name("START:END");
    cmd->add_option("--timecode-fps", args.options.timecodeFps,
                    "Frames per second of a Live Link Face timecode's frame field")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_flag("--strict", args.options.strict,
                  "Capture channels that reach no target and targets no channel drives are errors, not warnings");
}

Result<Unit> checkCaptureArgs(const CLI::App& cmd, CaptureArgs& args, double fps) {
    const bool any = !args.takes.empty();
    for (const char* name : {"--capture-map", "--capture-format", "--clip-name", "--fit", "--fit-tolerance", "--trim",
                             "--timecode-fps", "--strict"})
        if (cmd.count(name) > 0 && !any)
            return usage(std::string(name) + " applies to --capture takes only",
                         "add --capture TAKE (a timeline's capture clip carries its own fields)");
    if (!args.clipName.empty() && args.takes.size() > 1)
        return usage("--clip-name names one clip; " + std::to_string(args.takes.size()) + " --capture takes given",
                     "leave it out: each take's clip is named after its file stem");
    if (!args.trim.empty()) {
        const auto t = parseTrim(args.trim);
        if (!t) return usage("--trim '" + args.trim + "' is not START:END in seconds", "for example --trim 1.5:12");
        args.options.trim = true, args.options.trimStart = t->first, args.options.trimEnd = t->second;
    }
    if (cmd.count("--fps") > 0) args.options.fps = fps;
    return checkCaptureOptions(args.options);
}

void printCaptureReport(const std::vector<CaptureSummary>& summaries) {
    for (const auto& s : summaries)
        note("morphkit: capture %s -> clip '%s' (%s, %zu channels -> %zu targets): fit %s, %zu rows -> %zu keys, "
             "max error %.3g (tolerance %g) at %.4g s on %s; fitted in %.3f s\n",
             s.file.c_str(), s.clip.c_str(), captureFormatName(s.format), s.channels, s.targets,
             fitModeName(s.fit.mode), s.fit.rows, s.fit.keys, s.fit.maxError, s.fit.tolerance, s.fit.worstTime,
             s.worstTarget.empty() ? "-" : s.worstTarget.c_str(), s.fit.seconds);
}

}  // namespace morphkit::cli
