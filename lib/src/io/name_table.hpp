// Internal: an enum's option names (curves, fit modes, capture formats) as one constexpr table,
// looked up both ways, so each enum's names are written once.
#pragma once

#include <array>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

namespace morphkit {

template <class E, size_t N>
std::optional<E> valueOfName(const std::array<std::pair<E, const char*>, N>& table, const std::string& name) {
    for (const auto& [value, text] : table)
        if (name == text) return value;
    return std::nullopt;
}

// `fallback` for a value missing from the table (there is none: every enumerator is listed).
template <class E, size_t N>
const char* nameOfValue(const std::array<std::pair<E, const char*>, N>& table, E value, const char* fallback) {
    for (const auto& [v, text] : table)
        if (v == value) return text;
    return fallback;
}

}  // namespace morphkit
