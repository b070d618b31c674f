// `morphkit build`'s summary lines: sizes, quantization error, capture fits.
#include "build_summary.hpp"

#include "output_options.hpp"

#include <cstdio>

namespace morphkit::cli {

void printSizeReport(const BuildReport& report) {
    note("morphkit: size: input %zu bytes, output %zu bytes", report.inputBytes, report.outputBytes);
    if (!report.bytesByCategory.empty()) {  // a .glb's (buildFile reads them from its JSON chunk)
        note(":");
        for (const char* k : {"geometry", "targets", "animation", "images", "other"}) {
            auto it = report.bytesByCategory.find(k);
            const size_t n = it == report.bytesByCategory.end() ? 0 : it->second;
            if (n > 0 || std::string(k) != "other") note(" %s %zu", k, n);
        }
    }
    note("\n");
    // The error the build measured against the float data, as recorded in the file (one computation).
    if (const auto& q = report.quantization)
        note("morphkit: quantization: step %.3g, max position error %.3g (base), %.3g (morphed, weight 1)\n",
                    q->step, q->maxBaseError, q->maxMorphedError);
}

void printCaptureReport(const std::vector<CaptureSummary>& summaries) {
    for (const auto& s : summaries) {
        if (!s.speechFormat.empty()) {
            note("morphkit: speech %s -> clip '%s' (%s, %zu cues -> %zu targets): fit %s, %zu rows -> %zu keys, "
                 "max error %.3g (tolerance %g) at %.4g s on %s; fitted in %.3f s\n",
                 s.file.c_str(), s.clip.c_str(), s.speechFormat.c_str(), s.cues, s.targets, fitModeName(s.fit.mode),
                 s.fit.rows, s.fit.keys, s.fit.maxError, s.fit.tolerance, s.fit.worstTime,
                 s.worstTarget.empty() ? "-" : s.worstTarget.c_str(), s.fit.seconds);
            continue;
        }
        note("morphkit: capture %s -> clip '%s' (%s, %zu channels -> %zu targets): fit %s, %zu rows -> %zu keys, "
             "max error %.3g (tolerance %g) at %.4g s on %s; fitted in %.3f s\n",
             s.file.c_str(), s.clip.c_str(), captureFormatName(s.format), s.channels, s.targets,
             fitModeName(s.fit.mode), s.fit.rows, s.fit.keys, s.fit.maxError, s.fit.tolerance, s.fit.worstTime,
             s.worstTarget.empty() ? "-" : s.worstTarget.c_str(), s.fit.seconds);
    }
}

}  // namespace morphkit::cli
