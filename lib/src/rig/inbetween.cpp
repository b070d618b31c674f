// In-betweens (Maya's blendShape semantics): the shape along the driver weight w is the
// piecewise-linear blend neutral -> in-between shapes -> full shape, the end pieces extended below 0
// and above 1. Exported as one target per shape, each weighted by its hat function of w.
#include "rig/rig_ops.hpp"

namespace morphkit::rig {

size_t pieceOf(const std::vector<double>& nodes, double w) {
    size_t p = 0;
    while (p + 2 < nodes.size() && w >= nodes[p + 1]) ++p;
    return p;
}

void pieceLine(const std::vector<double>& nodes, size_t j, size_t p, double& a, double& b) {
    const double x0 = nodes[p], x1 = nodes[p + 1], width = x1 - x0;
    a = 0, b = 0;
    if (j == p + 1) b = 1 / width, a = -x0 / width;      // rising from x_p to x_j
    else if (j == p && p > 0) b = -1 / width, a = x1 / width;  // falling from x_j to x_p+1
}

double inbetweenWeight(const std::vector<double>& nodes, size_t j, double w) {
    double a, b;
    pieceLine(nodes, j, pieceOf(nodes, w), a, b);
    return a + b * w;
}

}  // namespace morphkit::rig
