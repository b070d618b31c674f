// Reading KHR_animation_pointer pointers (docs/pointer.md): which channels animate morph weights.
#include "gltf/pointer_read.hpp"

namespace morphkit {
namespace {

// An RFC 6901 array index: "0" or digits without a leading zero, within 9 digits (glTF arrays
// are far shorter; more is no index we could have).
std::optional<size_t> arrayIndex(const std::string& s) {
    if (s.empty() || s.size() > 9 || (s.size() > 1 && s[0] == '0')) return std::nullopt;
    size_t v = 0;
    for (char c : s) {
        if (c < '0' || c > '9') return std::nullopt;
        v = v * 10 + size_t(c - '0');
    }
    return v;
}

}  // namespace

std::optional<std::string> channelPointer(const nlohmann::json& target) {
    if (!target.is_object() || target.value("path", "") != "pointer") return std::nullopt;
    const auto ext = target.find("extensions");
    if (ext == target.end() || !ext->is_object()) return std::nullopt;
    const auto kap = ext->find("KHR_animation_pointer");
    if (kap == ext->end() || !kap->is_object()) return std::nullopt;
    const auto p = kap->find("pointer");
    if (p == kap->end() || !p->is_string()) return std::nullopt;
    return p->get<std::string>();
}

std::optional<WeightPointer> parseWeightPointer(const std::string& pointer) {
    const std::string prefix = "/nodes/";
    if (pointer.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    const size_t slash = pointer.find('/', prefix.size());
    if (slash == std::string::npos) return std::nullopt;
    const auto node = arrayIndex(pointer.substr(prefix.size(), slash - prefix.size()));
    if (!node) return std::nullopt;
    const std::string rest = pointer.substr(slash);
    if (rest == "/weights") return WeightPointer{*node, std::nullopt};
    const std::string weights = "/weights/";
    if (rest.compare(0, weights.size(), weights) != 0) return std::nullopt;
    const auto target = arrayIndex(rest.substr(weights.size()));
    if (!target) return std::nullopt;
    return WeightPointer{*node, *target};
}

}  // namespace morphkit
