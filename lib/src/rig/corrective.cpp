// "corrective": the delta a combination sculpt adds on top of its drivers.
#include "rig/rig_ops.hpp"

namespace morphkit::rig {
namespace {
void subtract(const std::vector<glm::vec3>& sculpt, const std::vector<const std::vector<glm::vec3>*>& drivers,
              std::vector<glm::vec3>& out) {
    out.assign(sculpt.size(), glm::vec3(0));
    for (size_t v = 0; v < sculpt.size(); ++v) {
        glm::dvec3 d(sculpt[v]);  // in double, rounded once: the order of the drivers does not matter
        for (const auto* driver : drivers) d -= glm::dvec3((*driver)[v]);
        out[v] = glm::vec3(d);
    }
}
}  // namespace

Dense correctiveDense(const Dense& sculpt, const std::vector<const Dense*>& drivers) {
    Dense out;
    std::vector<const std::vector<glm::vec3>*> p, n;
    for (const Dense* d : drivers) p.push_back(&d->positions), n.push_back(&d->normals);
    subtract(sculpt.positions, p, out.positions);
    if (!sculpt.normals.empty()) subtract(sculpt.normals, n, out.normals);
    return out;
}

}  // namespace morphkit::rig
