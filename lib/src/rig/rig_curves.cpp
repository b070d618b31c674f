// A clip seen as n columns of piecewise curves (glTF STEP, LINEAR or CUBICSPLINE, tangents in weight
// per second): exact evaluation, exact key insertion and the times a curve crosses a level. What the
// in-between and corrective curves are built from (docs/rig.md, "Curves").
#include "rig/rig_ops.hpp"

#include <algorithm>
#include <cmath>

namespace morphkit::rig {
namespace {

// Cubic Hermite on s in [0, 1], end slopes already multiplied by the interval (glTF Appendix C).
struct Hermite {
    double v0, m0, v1, m1;  // m in weight per unit s
    double at(double s) const {
        const double s2 = s * s, s3 = s2 * s;
        return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * m1;
    }
    double slope(double s) const {  // d/ds
        const double s2 = s * s;
        return (6 * s2 - 6 * s) * v0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * v1 + (3 * s2 - 2 * s) * m1;
    }
};

Hermite segmentCurve(const Clip& c, size_t n, size_t k, size_t i, size_t j) {
    const double td = double(c.times[k + 1]) - double(c.times[k]);
    auto v = [&](size_t key, size_t col) { return double(c.values[key * n + col]); };
    Hermite h{v(k, i), 0, v(k + 1, i), 0};
    if (c.interpolation == Interpolation::CubicSpline)
        h.m0 = td * c.outTangents[k * n + i], h.m1 = td * c.inTangents[(k + 1) * n + i];
    else if (c.interpolation == Interpolation::Linear)  // a line as a cubic: both end slopes the chord
        h.m0 = h.m1 = h.v1 - h.v0;
    if (j != i) {
        Hermite o = segmentCurve(c, n, k, j, j);
        h.v0 -= o.v0, h.m0 -= o.m0, h.v1 -= o.v1, h.m1 -= o.m1;
    }
    return h;
}

}  // namespace

void segmentAt(const Clip& c, size_t n, size_t k, size_t i, double t, double& value, double& slope) {
    if (c.interpolation == Interpolation::Step || k + 1 >= c.times.size()) {
        value = c.values[k * n + i], slope = 0;
        return;
    }
    const double t0 = c.times[k], td = double(c.times[k + 1]) - t0, s = (t - t0) / td;
    if (c.interpolation == Interpolation::Linear) {
        const double v0 = c.values[k * n + i], v1 = c.values[(k + 1) * n + i];
        value = v0 + (v1 - v0) * s, slope = (v1 - v0) / td;
        return;
    }
    const Hermite h = segmentCurve(c, n, k, i, i);
    value = h.at(s), slope = h.slope(s) / td;
}

void insertKeys(Clip& c, size_t n, std::vector<float> times) {
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    if (c.times.size() < 2 || times.empty()) return;
    const bool cubic = c.interpolation == Interpolation::CubicSpline;
    Clip out = c;
    out.times.clear(), out.values.clear(), out.inTangents.clear(), out.outTangents.clear();
    auto copyKey = [&](size_t k) {
        out.times.push_back(c.times[k]);
        out.values.insert(out.values.end(), c.values.begin() + long(k * n), c.values.begin() + long((k + 1) * n));
        if (!cubic) return;
        out.inTangents.insert(out.inTangents.end(), c.inTangents.begin() + long(k * n),
                              c.inTangents.begin() + long((k + 1) * n));
        out.outTangents.insert(out.outTangents.end(), c.outTangents.begin() + long(k * n),
                               c.outTangents.begin() + long((k + 1) * n));
    };
    size_t next = 0;
    for (size_t k = 0; k + 1 < c.times.size(); ++k) {
        copyKey(k);
        while (next < times.size() && times[next] <= c.times[k]) ++next;
        for (; next < times.size() && times[next] < c.times[k + 1]; ++next) {
            out.times.push_back(times[next]);
            for (size_t i = 0; i < n; ++i) {
                double v, m;
                segmentAt(c, n, k, i, times[next], v, m);
                out.values.push_back(float(v));
                // Both pieces of a split cubic have the derivative at the split as their end slope.
                if (cubic) out.inTangents.push_back(float(m)), out.outTangents.push_back(float(m));
            }
        }
    }
    copyKey(c.times.size() - 1);
    c = std::move(out);
}

std::vector<double> crossings(const Clip& c, size_t n, size_t k, size_t i, size_t j, double level) {
    std::vector<double> out;
    if (c.interpolation == Interpolation::Step) return out;
    const double t0 = c.times[k], td = double(c.times[k + 1]) - t0;
    const Hermite h = segmentCurve(c, n, k, i, j);
    // The derivative's roots cut [0, 1] into monotone pieces (a linear segment has none).
    std::vector<double> cuts{0.0};
    if (c.interpolation == Interpolation::CubicSpline) {
        // d/ds = A s^2 + B s + C
        const double A = 6 * h.v0 + 3 * h.m0 - 6 * h.v1 + 3 * h.m1, B = -6 * h.v0 - 4 * h.m0 + 6 * h.v1 - 2 * h.m1,
                     C = h.m0;
        std::vector<double> roots;
        if (std::abs(A) > 1e-300) {
            const double disc = B * B - 4 * A * C;
            if (disc >= 0) {
                const double r = std::sqrt(disc);
                roots = {(-B - r) / (2 * A), (-B + r) / (2 * A)};
            }
        } else if (std::abs(B) > 1e-300) {
            roots = {-C / B};
        }
        std::sort(roots.begin(), roots.end());
        for (double r : roots)
            if (r > 0 && r < 1) cuts.push_back(r);
    }
    cuts.push_back(1.0);
    for (size_t p = 0; p + 1 < cuts.size(); ++p) {
        double lo = cuts[p], hi = cuts[p + 1];
        double flo = h.at(lo) - level, fhi = h.at(hi) - level;
        if (!(flo * fhi < 0)) continue;  // no sign change: no crossing on this monotone piece
        for (int it = 0; it < 80 && hi - lo > 1e-15; ++it) {
            const double mid = 0.5 * (lo + hi), fm = h.at(mid) - level;
            if ((fm < 0) == (flo < 0)) lo = mid, flo = fm;
            else hi = mid;
        }
        const double s = 0.5 * (lo + hi);
        if (s > 0 && s < 1) out.push_back(t0 + s * td);
    }
    return out;
}

std::vector<float> allCrossings(const Clip& c, size_t n, size_t i, size_t j, const std::vector<double>& levels) {
    std::vector<float> out;
    for (size_t k = 0; k + 1 < c.times.size(); ++k)
        for (double level : levels)
            for (double t : crossings(c, n, k, i, j, level)) {
                const float f = keyTime(t);
                if (f > c.times[k] && f < c.times[k + 1]) out.push_back(f);
            }
    return out;
}

}  // namespace morphkit::rig
