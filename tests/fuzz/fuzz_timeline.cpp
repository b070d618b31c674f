// libFuzzer target: the timeline parser (parseTimeline: JSON, schema, resolution against target
// names) and, on success, the curve export and evaluation `build --timeline` does.
#include "morphkit/morphkit.hpp"

#include <cmath>

using namespace morphkit;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    // The sample head's targets (samples/head): the committed corpus names them.
    static const std::vector<std::string> names = {"anger", "disgust", "fear", "happiness", "sadness", "surprise"};
    auto timeline = parseTimeline(text, "fuzz.json", names);
    if (!timeline) return 0;
    AnimationOptions options;
    auto clips = exportClips(timeline.value(), options);
    if (!clips) return 0;
    for (const auto& clip : timeline.value().clips) {
        if (clip.keys.empty()) continue;
        const double start = clip.keys.front().time, end = clip.keys.back().time;
        if (!std::isfinite(start) || !std::isfinite(end)) continue;
        std::vector<double> times;
        for (int k = 0; k <= 8; ++k) times.push_back(start + (end - start) * k / 8.0);
        (void)sampleClip(clip, times);
        (void)evaluateClip(clip, end + 1.0);
    }
    return 0;
}
