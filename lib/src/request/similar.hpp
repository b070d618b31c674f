// "Did you mean": how far apart two names are, for the option table's suggestions and the batch
// manifest's member names (internal).
#pragma once

#include <cstddef>
#include <string>

namespace morphkit {

// Levenshtein distance (insertions, deletions, substitutions), in characters.
size_t editDistance(const std::string& a, const std::string& b);

}  // namespace morphkit
