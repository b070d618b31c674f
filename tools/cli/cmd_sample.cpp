// `morphkit sample`: the morph weights every frame of a glTF file's animations, as CSV or JSON.
#include "cli.hpp"
#include "limit_options.hpp"

#include "morphkit/reports.hpp"

#include <cstdio>

namespace morphkit::cli {
namespace {

struct SampleArgs {
    std::string file;
    std::string format = "csv";
    SampleOptions options;
    Limits limits;
};

// %.9g: enough digits to tell float weights apart, and the same text every run.
std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

// Quotes a CSV field only when it needs it (RFC 4180).
std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? "\"\"" : std::string(1, c);
    return out + "\"";
}

// One header row `clip,frame,time,<columns>`, repeated only when a clip's columns differ.
void printCsv(const SampleReport& report) {
    const std::vector<std::string>* header = nullptr;
    for (const auto& clip : report.clips) {
        if (!header || *header != clip.columns) {
            std::string line = "clip,frame,time";
            for (const auto& c : clip.columns) line += "," + csvField(c);
            std::printf("%s\n", line.c_str());
            header = &clip.columns;
        }
        for (size_t k = 0; k < clip.rows.size(); ++k) {
            std::string line = csvField(clip.name) + "," + std::to_string(k) + "," + number(clip.times[k]);
            for (double w : clip.rows[k]) line += "," + number(w);
            std::printf("%s\n", line.c_str());
        }
    }
}

}  // namespace

void addSampleCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<SampleArgs>();
    CLI::App* cmd = app.add_subcommand(
        "sample", "Print the morph weights of every frame of a glTF file's animations (any tool's file), "
                  "evaluated per the glTF spec: frame k at k/fps s, k = 0..round(duration*fps)");
    cmd->add_option("file", args->file, "A .glb or .gltf file")->required();
    cmd->add_option("--clip", args->options.clip, "Only the animation with this name (default: all)");
    cmd->add_option("--fps", args->options.fps,
                    "Frames per second (default: the animation's extras.fps, else 24)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--format", args->format, "csv (header row clip,frame,time,<targets>) or json")
        ->check(CLI::IsMember({"csv", "json"}))
        ->capture_default_str();
    cmd->footer("Examples:\n"
                "  morphkit sample face.glb                      # CSV, every clip\n"
                "  morphkit sample face.glb --clip smile --fps 60 --format json\n"
                "Unnamed targets are target0, target1, ... (as in inspect). A file without a weights animation "
                "is an error (exit 3).");
    addLimitOptions(cmd, args->limits, kSampleCommand);
    cmd->callback([args, &exitCode]() {
        Diagnostics diag;
        auto report = sampleFile(args->file, args->options, diag, args->limits);
        reportWarnings(diag);
        if (!report) {
            exitCode = reportError(report.error());
            return;
        }
        if (args->format == "json") std::printf("%s\n", sampleReportJson(report.value()).c_str());
        else printCsv(report.value());
        exitCode = kOk;
    });
}

}  // namespace morphkit::cli
