// Per-target clips through KHR_animation_pointer (docs/pointer.md): each clip animates only the
// targets it owns, one channel per target on /nodes/{n}/weights/{k}, so clips layer in an engine's
// mixer without holding each other's targets. Written by build and animate with
// AnimationOptions::channels = Pointer; read by sample, inspect, extract, animate and targets.
#pragma once

#include "morphkit/animation.hpp"
#include "morphkit/capture.hpp"

namespace morphkit {

// "weights", "pointer"; nullopt for anything else.
MORPHKIT_API const char* animationChannelsName(AnimationChannels channels);
MORPHKIT_API std::optional<AnimationChannels> animationChannelsFromName(const std::string& name);

// The JSON pointer of target `target`'s weight on node `node`: "/nodes/{node}/weights/{target}".
MORPHKIT_API std::string weightPointer(size_t node, size_t target);

// The targets `clip` owns, ascending: TimelineClip::targets, else those with a non-zero weight at a key.
MORPHKIT_API std::vector<size_t> ownedTargets(const TimelineClip& clip);

// A timeline clip as a per-target clip (AnimationOptions::channels = Pointer): its owned targets,
// baked per channel with options.bakeFps, else exported and split. A clip that owns no target is
// a usage error naming it.
MORPHKIT_API Result<Clip> pointerClip(const TimelineClip& clip, const AnimationOptions& options);

// A clip with shared keys (times x every target) as one channel per target in `owned`, each
// keeping only the keys it needs: STEP drops keys that repeat the held value, LINEAR keys on the
// straight line through their kept neighbours (within 1e-7 weight, below a float's precision at
// 1), CUBICSPLINE inner keys of a flat run with zero tangents. The first and last keys stay, so a
// flat channel has two keys and every channel spans the clip. Every channel evaluates as the
// shared clip's column did, at every instant.
MORPHKIT_API Clip splitClipChannels(const Clip& shared, const std::vector<size_t>& owned);

// bakeClip with the kept samples chosen per channel (each within `tolerance` of the clip on its
// own), for the targets in `owned`. Step clips are split as exported.
MORPHKIT_API Clip bakeClipChannels(const TimelineClip& clip, double fps, double tolerance,
                                   const std::vector<size_t>& owned);

// fitClip for each target in `targets` on its own curve (the same mode and tolerance): one channel
// each. The report: rows per target, keys summed over the channels, the largest error of any.
MORPHKIT_API Result<FittedClip> fitClipChannels(const std::string& name, const std::vector<double>& times,
                                                const std::vector<std::vector<double>>& curves,
                                                const std::vector<size_t>& targets, FitMode mode, double tolerance,
                                                double fps);

}  // namespace morphkit
