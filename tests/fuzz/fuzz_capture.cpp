// libFuzzer target: the capture readers (parseCapture, format detected from the bytes: Live Link
// Face / generic CSV / Audio2Face JSON), the automatic mapping onto ARKit-style target names, and
// the fits `build --capture` runs, whose error bound is checked on every input that parses.
#include "morphkit/morphkit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

using namespace morphkit;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    static const std::vector<std::string> names = {"browInnerUp_L", "browInnerUp_R", "eyeBlink_L", "eyeBlink_R",
                                                   "jawOpen", "jawLeft", "mouthSmile_L", "time"};
    Diagnostics diag;
    CaptureOptions options;
    options.fps = 30;  // a frame column parses too
    auto take = parseCapture(text, "fuzz.csv", options, Limits{}, diag);
    if (!take) return 0;
    auto mapping = mapCapture(take.value(), names, nullptr, false, diag);
    if (!mapping) return 0;
    const auto curves = targetCurves(take.value(), mapping.value(), names.size());
    for (FitMode mode : {FitMode::Hermite, FitMode::Linear, FitMode::None}) {
        auto fit = fitClip("fuzz", take.value().times, curves, mode, 1e-3, take.value().fps);
        if (!fit) continue;
        // Finite curves: the bound must hold, up to float rounding of huge weights and times.
        double scale = 1;
        for (const auto& c : curves)
            for (double v : c) scale = std::max(scale, std::abs(v));
        if (!(fit.value().report.maxError <= 1e-3 + 1e-6 * scale * (1 + take.value().times.back())) &&
            mode != FitMode::None)
            std::abort();
    }
    return 0;
}
