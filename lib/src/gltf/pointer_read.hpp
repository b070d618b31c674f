// Internal: reading KHR_animation_pointer channels (docs/pointer.md). A pointer channel's target
// has no node; the pointer says what it animates. Morph weights are /nodes/{n}/weights/{k} (one
// float) or /nodes/{n}/weights (the whole array, as a `weights` channel); anything else is another
// property, kept by the editing commands and listed by inspect.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace morphkit {

struct WeightPointer {
    size_t node = 0;
    std::optional<size_t> target;  // none: the whole weights array
};

// The pointer string of a channel target (`"path": "pointer"`), or nullopt when it is not one.
std::optional<std::string> channelPointer(const nlohmann::json& target);
// "/nodes/3/weights/7" -> {3, 7}; "/nodes/3/weights" -> {3, none}; nullopt for other properties.
// Indices are plain decimal (no sign, no leading zero but "0"), as RFC 6901 array indices are.
std::optional<WeightPointer> parseWeightPointer(const std::string& pointer);

}  // namespace morphkit
