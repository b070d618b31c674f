// libFuzzer target: rig files (parseRigText: JSON, schema, members), the rig's plan (names,
// in-between weights, cycles) and, on success, the in-between and corrective curves of a seed run
// over its animated targets (key insertion at crossings, exact splits, fits).
#include "morphkit/morphkit.hpp"
#include "rig/rig_ops.hpp"

using namespace morphkit;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto options = parseRigText(text, "fuzz/rig.json");
    if (!options) return 0;
    auto plan = rig::makePlan(options.value().targets, options.value().rig);
    if (!plan || plan.value().controls.size() > 64) return 0;
    AnimationOptions animation;
    animation.frames = 6;
    animation.interpolation = size % 2 ? Curve::Hermite : Curve::Linear;
    auto clips = exportClips(seedTimeline(plan.value().controls, animation), animation);
    if (!clips) return 0;
    std::vector<RigOpReport> reports;
    (void)rig::applyToClips(std::move(clips.value()), plan.value(), options.value().rig, reports);
    return 0;
}
