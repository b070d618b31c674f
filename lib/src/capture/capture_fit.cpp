// Fitting captured weight curves to the fewest keys shared by every target of a clip (one glTF sampler).
// Keys sit on captured rows and keep their captured values; a segment between two keys is extended
// as far as the tolerance allows (galloping, then bisection), each candidate checked at every row it
// covers, for every target, from the float data the file will hold and with the spec's evaluation
// (glTF 2.0 Appendix C). Hermite segments are independent: key a's out-tangent and key b's in-tangent
// are a per-target least-squares fit of the rows between them, in weight per second (the spec
// multiplies them by the key interval td). Between rows a Hermite segment must also stay within the
// two neighbouring rows' range widened by the tolerance (no overshoot: a player at any rate shows no
// value the performer never made); where the target's rows are monotone and the least-squares
// tangents overshoot, they are limited as Fritsch and Carlson do (monotone cubic). A final pass
// through evaluateSampler, the evaluator of `morphkit sample`, measures the largest error that goes
// in the report.
#include "morphkit/morphkit.hpp"
#include "io/name_table.hpp"
#include "anim/weight_storage.hpp"

#include <algorithm>
#include <array>
#include <cfloat>
#include <chrono>
#include <cmath>

namespace morphkit {
namespace {

constexpr std::array<std::pair<FitMode, const char*>, 3> kFitNames{{
    {FitMode::Hermite, "hermite"},
    {FitMode::Linear, "linear"},
    {FitMode::None, "none"},
}};

// A tangent beyond float range (a jump of 1e38 in one row) is written as 0: glTF needs finite floats.
float finiteOrZero(float v) { return std::isfinite(v) ? v : 0.0f; }

struct Segment {
    std::vector<float> out;  // per target: out-tangent of the first key (hermite only)
    std::vector<float> in;   // per target: in-tangent of the second key
};

// The Hermite basis at rows a .. b-1 of one candidate segment, computed once per candidate and shared
// by every target (the per-target loops were most of the fit's time). Each value is the expression
// the loops used to compute inline, in the same order, so the keys come out bit for bit the same.
struct Basis {
    double d = 0;                        // td(a, b), seconds
    std::vector<double> s, h00, h01, p, q;  // per row a + k: s, (2s^3 - 3s^2 + 1), (-2s^3 + 3s^2), d(s^3 - 2s^2 + s), d(s^3 - s^2)
    double pp = 0, pq = 0, qq = 0;       // the normal equations of the inner rows a+1 .. b-1
};

struct Fitter {
    const std::vector<double>& times;
    const std::vector<std::vector<double>>& curves;  // [target][row]
    FitMode mode;
    double tolerance;
    std::vector<float> keyTimes;                     // keyTime(times[j]) per row
    std::vector<std::vector<float>> stored;          // [target][row]: the float values a key would hold

    double td(size_t a, size_t b) const { return double(keyTimes[b]) - double(keyTimes[a]); }
    double sOf(size_t a, size_t b, size_t j) const { return (times[j] - double(keyTimes[a])) / td(a, b); }

    Basis basis(size_t a, size_t b) const {
        Basis B;
        B.d = td(a, b);
        const size_t rows = b - a;
        B.s.resize(rows), B.h00.resize(rows), B.h01.resize(rows), B.p.resize(rows), B.q.resize(rows);
        for (size_t k = 0; k < rows; ++k) {
            const double s = sOf(a, b, a + k), s2 = s * s, s3 = s2 * s;
            B.s[k] = s, B.h00[k] = 2 * s3 - 3 * s2 + 1, B.h01[k] = -2 * s3 + 3 * s2;
            B.p[k] = B.d * (s3 - 2 * s2 + s), B.q[k] = B.d * (s3 - s2);
            if (k > 0) B.pp += B.p[k] * B.p[k], B.pq += B.p[k] * B.q[k], B.qq += B.q[k] * B.q[k];
        }
        return B;
    }

    // Target i's least-squares tangents of the rows strictly between a and b, with a faint pull
    // toward the chord slope so that a segment with fewer than two inner rows is still determined.
    void tangent(size_t i, size_t a, size_t b, const Basis& B, Segment& seg) const {
        const double lambda = 1e-9 * (B.pp + B.qq) + 1e-300;
        const double det = (B.pp + lambda) * (B.qq + lambda) - B.pq * B.pq;
        const double va = stored[i][a], vb = stored[i][b], chord = (vb - va) / B.d;
        double pr = lambda * chord, qr = lambda * chord;
        const double* c = curves[i].data() + a;
        for (size_t k = 1; k < b - a; ++k) {
            const double r = c[k] - B.h00[k] * va - B.h01[k] * vb;
            pr += B.p[k] * r, qr += B.q[k] * r;
        }
        seg.out[i] = finiteOrZero(float(((B.qq + lambda) * pr - B.pq * qr) / det));
        seg.in[i] = finiteOrZero(float(((B.pp + lambda) * qr - B.pq * pr) / det));
    }

    // Whether target i's segment a -> b reproduces rows a .. b-1 within the tolerance (row b belongs
    // to the next segment). Evaluated as evaluateSampler does, from the float values and tangents.
    bool rowsWithin(size_t i, size_t a, size_t b, const Basis& B, const Segment* seg) const {
        const double va = stored[i][a], vb = stored[i][b];
        const double* c = curves[i].data() + a;
        if (!seg) {
            for (size_t k = 0; k < b - a; ++k)
                if (!(std::abs(va * (1 - B.s[k]) + vb * B.s[k] - c[k]) <= tolerance)) return false;
            return true;
        }
        const double out = double(seg->out[i]), in = double(seg->in[i]);
        for (size_t k = 0; k < b - a; ++k) {
            const double v = B.h00[k] * va + B.p[k] * out + B.h01[k] * vb + B.q[k] * in;
            if (!(std::abs(v - c[k]) <= tolerance)) return false;
        }
        return true;
    }

    // Whether target i's Hermite segment a -> b stays, between each pair of rows it spans, within
    // the two rows' captured range widened by the tolerance. A cubic's extremes on an interval are
    // its ends or the roots of its derivative; the ends are rows (rowsWithin checks them), so only
    // the turning points inside the segment need a look. Exact, not sampled.
    bool staysBetween(size_t i, size_t a, size_t b, const Segment& seg) const {
        // The segment as c0 + c1 s + c2 s^2 + c3 s^3 in s = (t - t_a) / td, weights.
        const double d = td(a, b), va = stored[i][a], vb = stored[i][b];
        const double m0 = d * double(seg.out[i]), m1 = d * double(seg.in[i]);
        const double c1 = m0, c2 = -3 * va - 2 * m0 + 3 * vb - m1, c3 = 2 * va + m0 - 2 * vb + m1;
        const double A = 3 * c3, B = 2 * c2, C = c1;  // derivative A s^2 + B s + C
        std::array<double, 2> roots{-1, -1};
        if (A == 0) {
            if (B != 0) roots[0] = -C / B;
        } else {
            const double disc = B * B - 4 * A * C;
            if (disc < 0) return true;  // no turning point: monotone over the segment
            const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));  // the stable quadratic formula
            roots[0] = q / A;
            if (q != 0) roots[1] = C / q;
        }
        for (double s : roots) {
            if (!(s > 0 && s < 1)) continue;
            // The rows j, j + 1 around the turning point's time.
            const double t = double(keyTimes[a]) + s * d;
            const auto after = std::upper_bound(times.begin() + long(a) + 1, times.begin() + long(b), t);
            const size_t j = size_t(after - times.begin()) - 1;
            const double v = va + s * (c1 + s * (c2 + s * c3));
            const double lo = std::min(curves[i][j], curves[i][j + 1]), hi = std::max(curves[i][j], curves[i][j + 1]);
            if (!(v >= lo - tolerance && v <= hi + tolerance)) return false;
        }
        return true;
    }

    // Whether target i's rows a .. b never change direction (plateaus allowed).
    bool monotone(size_t i, size_t a, size_t b) const {
        bool up = false, down = false;
        for (size_t j = a; j < b; ++j) up = up || curves[i][j + 1] > curves[i][j], down = down || curves[i][j + 1] < curves[i][j];
        return !(up && down);
    }

    // Fritsch-Carlson limiting: tangents of the chord's sign whose ratios to the chord slope
    // (alpha, beta) lie within the circle of radius 3 make the cubic monotone between the keys.
    void limitMonotone(size_t i, size_t a, size_t b, Segment& seg) const {
        const double chord = (double(stored[i][b]) - double(stored[i][a])) / td(a, b);
        if (chord == 0) {
            seg.out[i] = seg.in[i] = 0.0f;
            return;
        }
        double alpha = std::max(0.0, double(seg.out[i]) / chord), beta = std::max(0.0, double(seg.in[i]) / chord);
        const double r2 = alpha * alpha + beta * beta;
        if (r2 > 9) alpha *= 3 / std::sqrt(r2), beta *= 3 / std::sqrt(r2);
        seg.out[i] = finiteOrZero(float(alpha * chord)), seg.in[i] = finiteOrZero(float(beta * chord));
    }

    bool pieceFits(size_t i, size_t a, size_t b, const Basis& B, const Segment& seg) const {
        return rowsWithin(i, a, b, B, &seg) && staysBetween(i, a, b, seg);
    }

    // Target i's largest error over the inner rows with tangents (out, in), in double.
    double innerError(size_t i, size_t a, size_t b, double out, double in, std::vector<double>* errors) const {
        const double d = td(a, b), va = stored[i][a], vb = stored[i][b];
        double worst = 0;
        for (size_t j = a + 1; j < b; ++j) {
            const double s = sOf(a, b, j), s2 = s * s, s3 = s2 * s;
            const double v = (2 * s3 - 3 * s2 + 1) * va + d * (s3 - 2 * s2 + s) * out + (-2 * s3 + 3 * s2) * vb +
                             d * (s3 - s2) * in;
            const double e = std::abs(v - curves[i][j]);
            if (errors) (*errors)[j - a - 1] = e;
            worst = std::max(worst, e);
        }
        return worst;
    }

    // Least squares spreads the error; the tolerance bounds the largest. For a target whose
    // least-squares tangents miss it, a few Lawson iterations (weights follow the errors) move
    // toward the minimax tangents, so segments reach further.
    void refine(size_t i, size_t a, size_t b, Segment& seg) const {
        const size_t inner = b - a - 1;
        if (inner < 3) return;
        const double d = td(a, b), va = stored[i][a], vb = stored[i][b], chord = (vb - va) / d;
        std::vector<double> w(inner, 1.0), e(inner);
        double out = seg.out[i], in = seg.in[i];
        for (int it = 0; it < 6; ++it) {
            if (innerError(i, a, b, out, in, &e) <= tolerance) break;
            double total = 0;
            for (size_t j = 0; j < inner; ++j) total += w[j] * e[j];
            if (!(total > 0)) break;
            double pp = 0, pq = 0, qq = 0, pr = 0, qr = 0;
            for (size_t j = 0; j < inner; ++j) {
                w[j] = w[j] * e[j] / total;
                const double s = sOf(a, b, a + 1 + j), s2 = s * s, s3 = s2 * s;
                const double p = d * (s3 - 2 * s2 + s), q = d * (s3 - s2);
                const double r = curves[i][a + 1 + j] - (2 * s3 - 3 * s2 + 1) * va - (-2 * s3 + 3 * s2) * vb;
                pp += w[j] * p * p, pq += w[j] * p * q, qq += w[j] * q * q, pr += w[j] * p * r, qr += w[j] * q * r;
            }
            const double lambda = 1e-9 * (pp + qq) + 1e-300;
            pr += lambda * chord, qr += lambda * chord;
            const double det = (pp + lambda) * (qq + lambda) - pq * pq;
            out = ((qq + lambda) * pr - pq * qr) / det;
            in = ((pp + lambda) * qr - pq * pr) / det;
        }
        if (innerError(i, a, b, out, in, nullptr) < innerError(i, a, b, seg.out[i], seg.in[i], nullptr))
            seg.out[i] = finiteOrZero(float(out)), seg.in[i] = finiteOrZero(float(in));
    }

    // Whether a -> b can be one segment for every target. A LINEAR segment lies between its rows'
    // values by construction; a Hermite one tries least squares, then Lawson's refinement where a
    // row is missed, then Fritsch-Carlson limiting where the rows are monotone and it overshoots.
    // Each target's tangents are made just before its check, so a candidate that fails on an early
    // target costs no work for the later ones. `complete`: on failure, the later targets still get
    // their least-squares tangents (the segment a -> a + 1 is kept even when it fails).
    bool fits(size_t a, size_t b, Segment& seg, bool complete = false) const {
        const Basis B = basis(a, b);
        if (mode == FitMode::Linear) {
            for (size_t i = 0; i < curves.size(); ++i)
                if (!rowsWithin(i, a, b, B, nullptr)) return false;
            return true;
        }
        seg.out.assign(curves.size(), 0.0f), seg.in.assign(curves.size(), 0.0f);
        auto fail = [&](size_t i) {
            if (complete)
                for (size_t later = i + 1; later < curves.size(); ++later) tangent(later, a, b, B, seg);
            return false;
        };
        for (size_t i = 0; i < curves.size(); ++i) {
            tangent(i, a, b, B, seg);
            if (pieceFits(i, a, b, B, seg)) continue;
            if (innerError(i, a, b, seg.out[i], seg.in[i], nullptr) > tolerance) refine(i, a, b, seg);
            if (pieceFits(i, a, b, B, seg)) continue;
            if (!monotone(i, a, b)) return fail(i);
            limitMonotone(i, a, b, seg);
            if (!pieceFits(i, a, b, B, seg)) return fail(i);
        }
        return true;
    }

    // The furthest key b after a that fits: doubling the reach until it fails, then bisecting.
    // b = a + 1 is taken even if float rounding alone breaks a zero tolerance.
    size_t nextKey(size_t a, Segment& best) const {
        const size_t last = times.size() - 1;
        size_t good = a + 1, bad = 0;
        Segment seg;
        fits(a, good, best, true);
        for (size_t reach = 2; good < last; reach *= 2) {
            const size_t b = std::min(last, a + reach);
            if (!fits(a, b, seg)) {
                bad = b;
                break;
            }
            good = b, best = seg;
        }
        while (bad > good + 1) {
            const size_t mid = good + (bad - good) / 2;
            if (fits(a, mid, seg)) good = mid, best = seg;
            else bad = mid;
        }
        return good;
    }
};

// The CUBICSPLINE output array (per key: n in-tangents, n values, n out-tangents), or the values.
std::vector<float> samplerOutput(const Clip& clip, size_t n) {
    if (clip.interpolation != Interpolation::CubicSpline) return clip.values;
    std::vector<float> out;
    for (size_t k = 0; k < clip.times.size(); ++k) {
        out.insert(out.end(), clip.inTangents.begin() + long(k * n), clip.inTangents.begin() + long((k + 1) * n));
        out.insert(out.end(), clip.values.begin() + long(k * n), clip.values.begin() + long((k + 1) * n));
        out.insert(out.end(), clip.outTangents.begin() + long(k * n), clip.outTangents.begin() + long((k + 1) * n));
    }
    return out;
}

}  // namespace

std::optional<FitMode> fitModeFromName(const std::string& name) { return valueOfName(kFitNames, name); }

const char* fitModeName(FitMode mode) { return nameOfValue(kFitNames, mode, "hermite"); }

double clipError(const Clip& clip, const std::vector<double>& times, const std::vector<std::vector<double>>& curves,
                 size_t& worstTarget, double& worstTime) {
    const size_t n = curves.size();
    const std::vector<float> output = samplerOutput(clip, n);
    const SamplerMode mode = clip.interpolation == Interpolation::CubicSpline ? SamplerMode::CubicSpline
                             : clip.interpolation == Interpolation::Step   ? SamplerMode::Step
                                                                           : SamplerMode::Linear;
    double worst = 0;
    worstTarget = 0, worstTime = 0;
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < times.size(); ++j) {
            const double e = std::abs(evaluateSampler(clip.times, output, mode, n, i, times[j]) - curves[i][j]);
            if (e > worst || std::isnan(e)) worst = e, worstTarget = i, worstTime = times[j];
        }
    return worst;
}

Result<FittedClip> fitClip(const std::string& name, const std::vector<double>& times,
                           const std::vector<std::vector<double>>& curves, FitMode mode, double tolerance, double fps) {
    if (!(tolerance >= 0) || !std::isfinite(tolerance))
        return Error{ErrorKind::Usage, "", 0, "{fitTolerance} must be zero or a positive weight", "for example 0.001"};
    if (times.size() < 2) return Error{ErrorKind::Usage, "", 0, "clip '" + name + "' needs at least 2 rows", ""};
    for (size_t i = 0; i < curves.size(); ++i) {
        if (curves[i].size() != times.size()) return Error{ErrorKind::Usage, "", 0, "clip '" + name + "': ragged curves", ""};
        for (size_t j = 0; j < times.size(); ++j)
            if (!(std::abs(curves[i][j]) <= FLT_MAX))  // a map gain can push a weight beyond float
                return Error{ErrorKind::Input, "", 0,
                             "clip '" + name + "': target " + std::to_string(i) + "'s weight at row " +
                                 std::to_string(j + 1) + " is beyond float range (glTF stores float weights)",
                             "check the gains of the capture map"};
    }

    const auto start = std::chrono::steady_clock::now();
    Fitter f{times, curves, mode, tolerance, {}, {}};
    for (double t : times) f.keyTimes.push_back(keyTime(t));
    for (const auto& c : curves) f.stored.emplace_back(c.begin(), c.end());
    const size_t n = curves.size(), last = times.size() - 1;
    FittedClip out;
    Clip& clip = out.clip;
    clip.name = name;
    clip.fps = fps > 0 ? fps : 24.0;
    clip.interpolation = mode == FitMode::Hermite ? Interpolation::CubicSpline : Interpolation::Linear;
    clip.curve = mode == FitMode::Hermite ? "capture-hermite" : mode == FitMode::Linear ? "capture-linear" : "capture";
    std::vector<size_t> keys{0};
    std::vector<Segment> segments;
    while (keys.back() < last) {
        Segment seg;
        const size_t b = mode == FitMode::None ? keys.back() + 1 : f.nextKey(keys.back(), seg);
        keys.push_back(b);
        segments.push_back(std::move(seg));
    }
    for (size_t k = 0; k < keys.size(); ++k) {
        clip.times.push_back(f.keyTimes[keys[k]]);
        for (size_t i = 0; i < n; ++i) clip.values.push_back(f.stored[i][keys[k]]);
        if (mode != FitMode::Hermite) continue;
        // The first in-tangent and the last out-tangent never take part: zero, as the spec recommends.
        for (size_t i = 0; i < n; ++i) clip.inTangents.push_back(k > 0 ? segments[k - 1].in[i] : 0.0f);
        for (size_t i = 0; i < n; ++i) clip.outTangents.push_back(k + 1 < keys.size() ? segments[k].out[i] : 0.0f);
    }
    FitReport& r = out.report;
    r.mode = mode, r.tolerance = tolerance, r.rows = times.size(), r.keys = keys.size();
    r.maxError = clipError(clip, times, curves, r.worstTarget, r.worstTime);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

namespace {

// The clip as a reader decodes it when stored normalized: values and tangents rounded as
// gltf_build.cpp stores them (one storage for the whole sampler output).
bool roundAsStored(Clip& clip, size_t n) {
    const WeightStorage storage = chooseWeightStorage(samplerOutput(clip, n));
    if (!storage.normalized()) return false;
    for (auto* v : {&clip.values, &clip.inTangents, &clip.outTangents})
        for (float& x : *v) x = storedWeight(x, storage);
    return true;
}

}  // namespace

Result<FittedClip> fitClipStored(const std::string& name, const std::vector<double>& times,
                                 const std::vector<std::vector<double>>& curves, FitMode mode, double tolerance,
                                 double fps, bool normalized) {
    auto first = fitClip(name, times, curves, mode, tolerance, fps);
    if (!first || !normalized) return first;
    const size_t n = curves.size();
    // Whether `f`'s keys, as stored, stay within the tolerance; if so its report says what they do.
    auto storedWithin = [&](FittedClip& f) {
        Clip stored = f.clip;
        if (!roundAsStored(stored, n)) return true;  // stays float: nothing rounds
        size_t worstTarget = 0;
        double worstTime = 0;
        const double e = clipError(stored, times, curves, worstTarget, worstTime);
        if (!(e <= tolerance)) return false;
        f.report.maxError = e, f.report.worstTarget = worstTarget, f.report.worstTime = worstTime;
        return true;
    };
    if (storedWithin(first.value())) return first;
    const double room = std::min(tolerance, kSnorm16Rounding);
    auto second = fitClip(name, times, curves, mode, tolerance - room, fps);
    if (second && storedWithin(second.value())) {
        second.value().report.tolerance = tolerance;
        second.value().report.seconds += first.value().report.seconds;
        return second;
    }
    first.value().clip.floatOutputs = true;
    return first;
}

}  // namespace morphkit
