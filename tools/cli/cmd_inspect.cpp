// `morphkit inspect`: what a glTF file holds, as text or JSON.
#include "cli.hpp"
#include "engine_options.hpp"
#include "limit_options.hpp"

#include "morphkit/reports.hpp"

#include <algorithm>
#include <cstdio>

namespace morphkit::cli {
namespace {

std::string join(const std::vector<std::string>& v, const char* sep) {
    std::string out;
    for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
    return out;
}

std::string shortNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

void printText(const InspectReport& r) {
    std::printf("%s: %zu bytes, generator '%s'\n", r.file.c_str(), r.fileBytes, r.generator.c_str());
    if (!r.extensionsUsed.empty()) std::printf("extensions: %s\n", join(r.extensionsUsed, ", ").c_str());
    if (!r.extensionsRequired.empty()) std::printf("required: %s\n", join(r.extensionsRequired, ", ").c_str());
    if (r.quantization)
        std::printf("quantization: step %.3g; largest per-axis error against the float data, measured by morphkit "
                    "build: %.3g (base), %.3g (morphed, weight 1)\n",
                    r.quantization->step, r.quantization->maxBaseError, r.quantization->maxMorphedError);
    else if (std::find(r.extensionsUsed.begin(), r.extensionsUsed.end(), "KHR_mesh_quantization") !=
             r.extensionsUsed.end())
        std::printf("quantization: KHR_mesh_quantization without morphkit's error record (another tool?): "
                    "measure it against a float file with tools/bench/position_error.mjs\n");
    for (size_t i = 0; i < r.meshes.size(); ++i) {
        const auto& m = r.meshes[i];
        size_t v = 0, t = 0;
        for (const auto& p : m.primitives) v += p.vertices, t += p.triangles;
        std::printf("mesh %zu '%s': %s, %s, %s, %s\n", i, m.name.c_str(), counted(m.primitives.size(), "primitive").c_str(),
                    counted(v, "vertex", "vertices").c_str(), counted(t, "triangle").c_str(),
                    counted(m.targets.size(), "target").c_str());
        if (!m.targets.empty())
            std::printf("  max displacement: %s\n",
                        m.scaleNode < 0 ? "POSITION deltas in the mesh's own units (no node scale)"
                                        : ("POSITION deltas times node " + std::to_string(m.scaleNode) + "'s scale (" +
                                           shortNumber(m.scale[0]) + ", " + shortNumber(m.scale[1]) + ", " +
                                           shortNumber(m.scale[2]) + ")")
                                              .c_str());
        for (size_t p = 0; p < m.primitives.size(); ++p) {
            const auto& pr = m.primitives[p];
            std::printf("  primitive %zu: material '%s', %zu vertices, %zu triangles, %s%s%s\n", p, pr.material.c_str(),
                        pr.vertices, pr.triangles, join(pr.attributes, " ").c_str(),
                        pr.compression.empty() ? "" : ", ", join(pr.compression, " ").c_str());
        }
        for (size_t k = 0; k < m.targets.size(); ++k) {
            const auto& tg = m.targets[k];
            std::string derived;  // a rig's derived target (docs/rig.md)
            if (tg.origin)
                derived = "; " + tg.origin->op + " of " + join(tg.origin->from, "+") +
                          (tg.origin->detail.empty() ? "" : " (" + tg.origin->detail + ")");
            if (tg.origin && tg.origin->maxWeightError) {
                char buf[80];
                std::snprintf(buf, sizeof buf, ", %s curves, max weight error %.3g", tg.origin->fitted ? "fitted" : "exact",
                              *tg.origin->maxWeightError);
                derived += buf;
            }
            std::printf("  target %zu '%s': max displacement %.6g%s%s\n", k, tg.name.c_str(), tg.maxDisplacement,
                        tg.sparse ? " (sparse)" : "", derived.c_str());
        }
    }
    for (size_t i = 0; i < r.animations.size(); ++i) {
        const auto& a = r.animations[i];
        std::printf("animation %zu '%s': %.4g s, %zu keys, %s", i, a.name.c_str(), a.duration, a.keys,
                    join(a.interpolations, "+").c_str());
        if (!a.curve.empty()) std::printf(" (%s", a.curve.c_str());
        if (a.fps > 0) std::printf("%s%.4g fps", a.curve.empty() ? " (" : ", ", a.fps);
        if (!a.curve.empty() || a.fps > 0) std::printf(")");
        if (a.pointerChannels) std::printf(", %zu KHR_animation_pointer weight channels", a.pointerChannels);
        std::printf("\n");
        for (const auto& p : a.otherPointers) std::printf("  pointer %s: another property, kept, not sampled\n", p.c_str());
    }
    std::printf("buffer bytes:");
    for (const char* k : {"geometry", "targets", "animation", "images", "other"}) {
        auto it = r.bytesByCategory.find(k);
        std::printf(" %s %zu", k, it == r.bytesByCategory.end() ? size_t(0) : it->second);
    }
    std::printf("\n");
}

}  // namespace

void addInspectCommand(CLI::App& app, int& exitCode) {
    auto file = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    auto limits = std::make_shared<Limits>();
    auto engine = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("inspect", "Describe a glTF file: meshes, targets, animations, sizes");
    cmd->add_option("file", *file, "A .glb or .gltf file (from any tool)")->required();
    cmd->add_flag("--json", *json, "Print JSON instead of text");
    addEngineOption(cmd, *engine,
                    "Also warn about each feature of the file this engine misreads (docs/engines.md); with "
                    "--warnings-as-errors, exit 5 when there is one");
    addLimitOptions(cmd, *limits, kInspectCommand);
    cmd->callback([file, json, limits, engine, &exitCode]() {
        Diagnostics diag;
        auto report = inspectFile(*file, diag, *limits);
        if (report) addEngineWarnings(*engine, report.value(), diag);
        reportWarnings(diag);
        if (!report) {
            exitCode = reportError(report.error());
            return;
        }
        if (*json) std::printf("%s\n", inspectReportJson(report.value()).c_str());
        else printText(report.value());
        exitCode = kOk;
    });
}

}  // namespace morphkit::cli
