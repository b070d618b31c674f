// "split": one target cut into two along a plane with a smooth falloff; the halves sum to it exactly.
#include "rig/rig_ops.hpp"

#include <algorithm>

namespace morphkit::rig {

double splitWeight(double d, double falloff) {
    if (!(falloff > 0)) return d > 0 ? 1.0 : d < 0 ? 0.0 : 0.5;
    const double t = std::clamp(d / falloff + 0.5, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);  // smoothstep: flat at both ends of the band
}

void splitValue(float d, double share, float& a, float& b) {
    // The part that is at least half of d is rounded from the product; the other is d minus it,
    // which Sterbenz's lemma (d/2 <= x <= d) makes exact in float, so a + b == d with no rounding.
    if (share >= 0.5) {
        a = float(double(d) * share);
        b = d - a;
    } else {
        b = float(double(d) * (1.0 - share));
        a = d - b;
    }
}

namespace {
void splitVec(const glm::vec3& d, double share, glm::vec3& a, glm::vec3& b) {
    for (int c = 0; c < 3; ++c) splitValue(d[c], share, a[c], b[c]);
}
}  // namespace

void splitDense(const std::vector<glm::vec3>& positions, const Dense& from, const SplitOp& op, Dense& left,
                Dense& right) {
    const size_t n = from.positions.size();
    left.positions.assign(n, glm::vec3(0)), right.positions.assign(n, glm::vec3(0));
    left.normals.assign(from.normals.size(), glm::vec3(0)), right.normals.assign(from.normals.size(), glm::vec3(0));
    for (size_t v = 0; v < n; ++v) {
        const double share = splitWeight(double(positions[v][op.axis]) - op.center, op.falloff);
        splitVec(from.positions[v], share, left.positions[v], right.positions[v]);
        if (!from.normals.empty()) splitVec(from.normals[v], share, left.normals[v], right.normals[v]);
    }
}

}  // namespace morphkit::rig
