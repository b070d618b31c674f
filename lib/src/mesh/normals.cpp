// Smooth normals, computed the same way for the neutral and every target so that normal deltas
// follow the expression. Accumulated per OBJ position, so UV seams do not split the shading.
#include "morphkit/morphkit.hpp"

#include <glm/geometric.hpp>
#include "mesh/mesh.hpp"

namespace morphkit {

glm::vec3 unitOr(const glm::vec3& n, size_t& fixed) {
    const float len = glm::length(n);
    if (!(len > 1e-20f)) {  // also catches NaN
        ++fixed;
        return {0.0f, 0.0f, 1.0f};
    }
    return n / len;
}

std::vector<glm::vec3> smoothNormals(const std::vector<glm::vec3>& positions,
                                     const std::vector<uint32_t>& triangles, size_t& fixed) {
    // Double accumulation keeps the result independent of float rounding order effects at scale.
    std::vector<glm::dvec3> sum(positions.size(), glm::dvec3(0.0));
    std::vector<uint8_t> used(positions.size(), 0);  // positions no face uses get +Z, uncounted (bytes:
                                                       // a bit vector's read-modify-write is slower)
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
        const glm::dvec3 pa(positions[a]), pb(positions[b]), pc(positions[c]);
        const glm::dvec3 n = glm::cross(pb - pa, pc - pa);  // length = 2 x area: area weighting
        sum[a] += n;
        sum[b] += n;
        sum[c] += n;
        used[a] = used[b] = used[c] = 1;
    }
    std::vector<glm::vec3> out(positions.size());
    size_t unused = 0;
    for (size_t i = 0; i < sum.size(); ++i) out[i] = unitOr(glm::vec3(sum[i]), used[i] ? fixed : unused);
    return out;
}

}  // namespace morphkit
