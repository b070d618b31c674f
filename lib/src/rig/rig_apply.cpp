// The rig stage of a build: the file targets' deltas -> the exported targets' (split, mirror,
// corrective), and the clips over the animated targets -> clips over the exported ones (in-between
// and corrective weights), exact where the mathematics allows and fitted within tolerance elsewhere.
#include "rig/rig_ops.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include "mesh/mesh.hpp"

namespace morphkit::rig {

Dense denseOf(const Target& target, const Mesh& mesh) {
    Dense d;
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const auto pos = expandDeltas(target.positionDeltas[p]);
        d.positions.insert(d.positions.end(), pos.begin(), pos.end());
        if (target.normalDeltas.empty()) continue;
        const auto nrm = expandDeltas(target.normalDeltas[p]);
        d.normals.insert(d.normals.end(), nrm.begin(), nrm.end());
    }
    return d;
}

Target targetOf(const std::string& name, const std::string& sourceFile, const Dense& dense, const Mesh& mesh) {
    Target t;
    t.name = name;
    t.sourceFile = sourceFile;
    size_t offset = 0;
    for (const auto& prim : mesh.primitives) {
        const size_t n = prim.positions.size();
        t.positionDeltas.push_back(compactDeltas({dense.positions.begin() + long(offset),
                                                  dense.positions.begin() + long(offset + n)}));
        if (!dense.normals.empty())
            t.normalDeltas.push_back(compactDeltas({dense.normals.begin() + long(offset),
                                                    dense.normals.begin() + long(offset + n)}));
        offset += n;
    }
    return t;
}

Dense combineDense(const std::vector<std::pair<const Dense*, double>>& terms, size_t vertices, bool normals) {
    Dense out;
    out.positions.assign(vertices, glm::vec3(0));
    if (normals) out.normals.assign(vertices, glm::vec3(0));
    for (size_t v = 0; v < vertices; ++v) {
        glm::dvec3 p(0), n(0);  // in double, rounded once: the order of the terms does not matter
        for (const auto& [d, w] : terms) {
            p += w * glm::dvec3(d->positions[v]);
            if (normals && !d->normals.empty()) n += w * glm::dvec3(d->normals[v]);
        }
        out.positions[v] = glm::vec3(p);
        if (normals) out.normals[v] = glm::vec3(n);
    }
    return out;
}

namespace {

RigOpReport& reportFor(std::vector<RigOpReport>& reports, const std::string& op, const std::string& source) {
    for (auto& r : reports)
        if (r.op == op && r.source == source) return r;
    reports.push_back(RigOpReport{op, source, {}, 0, 0, false, 0});
    return reports.back();
}

std::string joined(const std::vector<std::string>& names, const char* sep) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : sep) + n;
    return out;
}

TargetOrigin makeOrigin(std::string op, std::vector<std::string> from, std::string detail) {
    TargetOrigin o;
    o.op = std::move(op), o.from = std::move(from), o.detail = std::move(detail);
    return o;
}

std::string g(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// --- targets -----------------------------------------------------------------------------------

struct TargetStage {
    const Mesh& mesh;
    const Plan& plan;
    const RigOperations& ops;
    Diagnostics& diag;
    std::vector<RigOpReport>& reports;
    std::vector<Target>& files;
    std::vector<glm::vec3> positions, normals;  // flattened over the primitives
    std::map<std::string, Dense> dense;
    // The operation that makes each derived name: one lookup per name, not a scan of every operation.
    std::map<std::string, size_t> splitMaking, mirrorMaking, combineMaking;
    std::map<std::string, int> splitSide;

    const Dense& get(const std::string& name) {
        auto it = dense.find(name);
        if (it != dense.end()) return it->second;
        return dense[name] = denseOf(files[plan.fileTarget.at(name)], mesh);
    }

    double largestExtent() const {
        glm::vec3 lo(FLT_MAX), hi(-FLT_MAX);
        for (const auto& p : positions)
            for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
        return positions.empty() ? 0.0 : double(std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}));
    }

    Result<Unit> mirror(const MirrorOp& op) {
        double tolerance = op.tolerance > 0 ? op.tolerance : 1e-5 * largestExtent();
        if (!(tolerance > 0)) tolerance = 1e-9;
        const MirrorMap map = mirrorPartners(positions, normals, op.axis, op.center, tolerance);
        if (!map.unmatched.empty()) {
            std::string first;
            for (size_t k = 0; k < map.unmatched.size() && k < 5; ++k) {
                const glm::vec3& p = positions[map.unmatched[k]];
                first += (k ? "; " : "") + std::string("vertex ") + std::to_string(map.unmatched[k]) + " at (" + g(p.x) +
                         ", " + g(p.y) + ", " + g(p.z) + ")";
            }
            const std::string what = op.pointer + ": mirror '" + op.from + "' -> '" + op.to + "': " +
                                     std::to_string(map.unmatched.size()) + " of " + std::to_string(positions.size()) +
                                     " vertices have no mirror vertex within " + g(tolerance) + " (first: " + first + ")";
            if (!op.zeroUnmatched)
                return Error{ErrorKind::Input, ops.file, 0, what,
                             "the mesh is not symmetric across the plane: raise \"tolerance\", fix \"center\", or set "
                             "\"unmatched\": \"zero\" to give those vertices no delta"};
            diag.warnings.push_back(Warning{ops.file, 0, what + "; they get no delta (\"unmatched\": \"zero\")"});
        }
        dense[op.to] = mirrorDense(get(op.from), map, op.axis);
        auto& r = reportFor(reports, "mirror", op.from);
        r.targets = {op.to};
        r.unmatched = map.unmatched.size();
        return Unit{};
    }

    void combine(const CombineOp& op) {
        std::vector<std::pair<const Dense*, double>> terms;
        std::string mix;
        for (const auto& [name, w] : op.terms) terms.emplace_back(&get(name), w), mix += (mix.empty() ? "" : " + ") + g(w) + "*" + name;
        // Normal deltas as the sources have them (a term-less combine: as the mesh has normals).
        bool withNormals = terms.empty() && !normals.empty();
        for (const auto& t : terms) withNormals = withNormals || !t.first->normals.empty();
        dense[op.name] = combineDense(terms, positions.size(), withNormals);
        reports.push_back(RigOpReport{"combine", mix.empty() ? "0 (no terms)" : mix, {op.name}, 0, 0, false, 0});
    }

    void split(const SplitOp& op) {
        Dense left, right;
        splitDense(positions, get(op.from), op, left, right);
        dense[op.into[0]] = std::move(left);
        dense[op.into[1]] = std::move(right);
        reportFor(reports, "split", op.from).targets = {op.into[0], op.into[1]};
    }

    // What extras.derivedTargets records for an exported target; none for a plain target file.
    std::optional<TargetOrigin> originOf(const Output& o) const {
        const char* const axes[] = {"x", "y", "z"};
        switch (o.kind) {
            case Kind::Plain: return std::nullopt;
            case Kind::Inbetween:
            case Kind::Full: {
                std::string nodes;
                for (size_t j = 1; j + 1 < o.nodes.size(); ++j) nodes += (nodes.empty() ? "" : ", ") + g(o.nodes[j]);
                return makeOrigin("inbetween", {plan.controls[o.column]},
                                    "driver weight " + g(o.nodes[o.node]) + "; in-betweens at " + nodes);
            }
            case Kind::SplitPart: {
                const auto it = splitMaking.find(o.name);
                if (it == splitMaking.end()) return std::nullopt;
                const SplitOp& op = ops.splits[it->second];
                return makeOrigin("split", {op.from}, std::string(axes[op.axis]) + (splitSide.at(o.name) ? " < " : " > ") +
                                                          g(op.center) + ", falloff " + g(op.falloff));
            }
            case Kind::Mirrored: {
                const auto it = mirrorMaking.find(o.name);
                if (it == mirrorMaking.end()) return std::nullopt;
                const MirrorOp& op = ops.mirrors[it->second];
                return makeOrigin("mirror", {op.from}, std::string("across ") + axes[op.axis] + " = " + g(op.center));
            }
            case Kind::Corrective: {
                const CorrectiveOp& op = ops.correctives[o.corrective];
                return makeOrigin("corrective", op.drivers, op.useMin ? "min" : "product");
            }
            case Kind::Combined: {
                const CombineOp& op = plan.combines[o.combine];
                std::vector<std::string> from;
                std::string mix;
                for (const auto& [name, w] : op.terms) {
                    from.push_back(name);
                    mix += (mix.empty() ? "" : " + ") + g(w) + "*" + name;
                }
                return makeOrigin("combine", from, mix.empty() ? "no terms: zero deltas" : mix);
            }
        }
        return std::nullopt;
    }

    Result<std::vector<Target>> run() {
        for (const auto& w : plan.notes) diag.warnings.push_back(w);
        for (const auto& prim : mesh.primitives) {
            positions.insert(positions.end(), prim.positions.begin(), prim.positions.end());
            normals.insert(normals.end(), prim.normals.begin(), prim.normals.end());
        }
        for (size_t s = 0; s < ops.splits.size(); ++s)
            for (int side = 0; side < 2; ++side) splitMaking[ops.splits[s].into[side]] = s, splitSide[ops.splits[s].into[side]] = side;
        for (size_t m = 0; m < ops.mirrors.size(); ++m) mirrorMaking[ops.mirrors[m].to] = m;
        for (size_t c = 0; c < plan.combines.size(); ++c) combineMaking[plan.combines[c].name] = c;
        // Each name is defined once (the plan checked), so at most one of these makes it.
        for (const std::string& name : plan.derivedOrder) {
            if (dense.count(name)) continue;  // the other half of a split made before
            if (const auto s = splitMaking.find(name); s != splitMaking.end()) split(ops.splits[s->second]);
            if (const auto m = mirrorMaking.find(name); m != mirrorMaking.end())
                if (auto ok = mirror(ops.mirrors[m->second]); !ok) return ok.error();
            if (const auto c = combineMaking.find(name); c != combineMaking.end()) combine(plan.combines[c->second]);
        }
        std::vector<Target> out;
        for (const Output& o : plan.outputs) {
            const auto file = plan.fileTarget.find(o.name);
            if (o.kind == Kind::Corrective) {
                const CorrectiveOp& op = ops.correctives[o.corrective];
                std::vector<const Dense*> drivers;
                for (const auto& d : op.drivers) drivers.push_back(&get(d));
                out.push_back(targetOf(o.name, files[file->second].sourceFile,
                                       correctiveDense(get(o.name), drivers), mesh));
                reportFor(reports, "corrective", joined(op.drivers, "+")).targets = {o.name};
            } else if (file != plan.fileTarget.end()) {
                out.push_back(files[file->second]);  // its own deltas, as computed from its file
            } else {
                out.push_back(targetOf(o.name, "", dense.at(o.name), mesh));
            }
            if (o.kind == Kind::Inbetween || o.kind == Kind::Full)
                reportFor(reports, "inbetween", plan.controls[o.column]).targets.push_back(o.name);
            out.back().origin = originOf(o);
            // The clips were mapped first: their measured error goes into the file's extras too.
            if (out.back().origin && (o.kind == Kind::Inbetween || o.kind == Kind::Full || o.kind == Kind::Corrective)) {
                const RigOpReport& r = o.kind == Kind::Corrective
                                           ? reportFor(reports, "corrective", joined(ops.correctives[o.corrective].drivers, "+"))
                                           : reportFor(reports, "inbetween", plan.controls[o.column]);
                if (r.keys > 0) out.back().origin->maxWeightError = r.maxError, out.back().origin->fitted = r.fitted;
            }
        }
        return out;
    }
};

// --- clips -------------------------------------------------------------------------------------

// Column i at t (clamped to the keys), from segmentAt.
double valueAt(const Clip& c, size_t n, size_t i, double t, double* slope = nullptr) {
    const auto it = std::upper_bound(c.times.begin(), c.times.end(), float(t));
    size_t k = it == c.times.begin() ? 0 : size_t(it - c.times.begin()) - 1;
    double v, m;
    if (t <= c.times.front()) k = 0, t = c.times.front();
    if (k + 1 >= c.times.size()) k = c.times.size() - 1, t = c.times.back();
    segmentAt(c, n, k, i, t, v, m);
    if (slope) *slope = m;
    return v;
}

double combine(const CorrectiveOp& op, const std::vector<double>& w) {
    double out = op.useMin ? INFINITY : 1.0;
    for (double x : w) out = op.useMin ? std::min(out, x) : out * x;
    return out;
}

// Whether the product of the drivers is a curve of the clip's own family on every segment: at most
// one driver changes on it (the others are constants that scale it).
bool productIsExact(const Clip& c, size_t n, const std::vector<size_t>& drivers) {
    if (c.interpolation == Interpolation::Step) return true;
    for (size_t k = 0; k + 1 < c.times.size(); ++k) {
        size_t changing = 0;
        for (size_t d : drivers) {
            bool constant = c.values[k * n + d] == c.values[(k + 1) * n + d];
            if (c.interpolation == Interpolation::CubicSpline)
                constant = constant && c.outTangents[k * n + d] == 0 && c.inTangents[(k + 1) * n + d] == 0;
            changing += constant ? 0 : 1;
        }
        if (changing > 1) return false;
    }
    return true;
}

// Sample instants for a fit or a check: the keys and `per` evenly spaced ones inside each segment,
// as distinct float key times.
std::vector<double> sampleTimes(const Clip& c, size_t per) {
    std::vector<double> times;
    for (size_t k = 0; k + 1 < c.times.size(); ++k)
        for (size_t s = 0; s < per; ++s)
            times.push_back(double(keyTime(c.times[k] + (double(c.times[k + 1]) - c.times[k]) * double(s) / double(per))));
    times.push_back(c.times.back());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    return times;
}

// The corrective's weight as a curve of the clip's family: fitted with the fewest keys (fitClip,
// the capture fitter) such that a check at four times the fit's density stays within tolerance.
Result<FittedClip> fitProduct(const Clip& c, size_t n, const CorrectiveOp& op, const std::vector<size_t>& drivers) {
    const FitMode mode = c.interpolation == Interpolation::CubicSpline ? FitMode::Hermite : FitMode::Linear;
    auto curveAt = [&](const std::vector<double>& times) {
        std::vector<std::vector<double>> curves(1);
        for (double t : times) {
            std::vector<double> w;
            for (size_t d : drivers) w.push_back(valueAt(c, n, d, t));
            curves[0].push_back(combine(op, w));
        }
        return curves;
    };
    double tolerance = op.tolerance;
    for (size_t per = 32;; per *= 2, tolerance *= 0.5) {
        const std::vector<double> rows = sampleTimes(c, per), check = sampleTimes(c, per * 4);
        auto fit = fitClip(c.name, rows, curveAt(rows), mode, tolerance, c.fps);
        if (!fit) return fit;
        size_t worstTarget;
        double worstTime;
        fit.value().report.maxError = clipError(fit.value().clip, check, curveAt(check), worstTarget, worstTime);
        if (fit.value().report.maxError <= op.tolerance || per >= 1024) return fit;
    }
}

struct ClipStage {
    const Plan& plan;
    const RigOperations& ops;
    std::vector<RigOpReport>& reports;

    // Output column o at key k: value, and the slopes of the segments before and after it.
    void key(const Clip& c, size_t n, const Output& o, size_t k, const std::vector<Clip>& fitted, float& value,
             float& in, float& out) const {
        const size_t keys = c.times.size();
        auto seg = [&](size_t s, size_t col, double& v, double& m) {  // segment s at its midpoint
            segmentAt(c, n, s, col, 0.5 * (double(c.times[s]) + double(c.times[s + 1])), v, m);
        };
        const size_t left = k > 0 ? k - 1 : 0, right = k + 1 < keys ? k : (keys >= 2 ? keys - 2 : 0);
        const bool cubic = c.interpolation == Interpolation::CubicSpline && keys >= 2;
        auto v = [&](size_t col) { return double(c.values[k * n + col]); };
        auto mi = [&](size_t col) { return cubic ? double(c.inTangents[k * n + col]) : 0.0; };
        auto mo = [&](size_t col) { return cubic ? double(c.outTangents[k * n + col]) : 0.0; };
        if (o.kind == Kind::Inbetween || o.kind == Kind::Full) {
            double wl = v(o.column), wr = wl, m;
            if (keys >= 2 && c.interpolation != Interpolation::Step) seg(left, o.column, wl, m), seg(right, o.column, wr, m);
            double al, bl, ar, br;
            pieceLine(o.nodes, o.node, pieceOf(o.nodes, wl), al, bl);
            pieceLine(o.nodes, o.node, pieceOf(o.nodes, wr), ar, br);
            const bool last = k + 1 == keys;
            value = float(last ? al + bl * v(o.column) : ar + br * v(o.column));
            in = float(bl * mi(o.column)), out = float(br * mo(o.column));
        } else if (o.kind == Kind::Corrective) {
            const CorrectiveOp& op = ops.correctives[o.corrective];
            if (!fitted[o.corrective].times.empty()) {
                const Clip& f = fitted[o.corrective];
                value = f.values[k], in = cubic ? f.inTangents[k] : 0.0f, out = cubic ? f.outTangents[k] : 0.0f;
                return;
            }
            std::vector<double> w;
            for (size_t d : o.drivers) w.push_back(v(d));
            value = float(combine(op, w));
            if (!cubic) return in = out = 0, void();
            if (op.useMin) {  // the slope of whichever driver is the minimum on each side
                auto minOn = [&](size_t s) {
                    size_t best = o.drivers[0];
                    double bv = INFINITY, m;
                    for (size_t d : o.drivers) {
                        double dv;
                        seg(s, d, dv, m);
                        if (dv < bv) bv = dv, best = d;
                    }
                    return best;
                };
                in = float(mi(minOn(left))), out = float(mo(minOn(right)));
                return;
            }
            double si = 0, so = 0;  // the product rule
            for (size_t a = 0; a < o.drivers.size(); ++a) {
                double rest = 1;
                for (size_t b = 0; b < o.drivers.size(); ++b)
                    if (b != a) rest *= w[b];
                si += mi(o.drivers[a]) * rest, so += mo(o.drivers[a]) * rest;
            }
            in = float(si), out = float(so);
        } else {
            value = float(v(o.column)), in = float(mi(o.column)), out = float(mo(o.column));
        }
    }

    // The rig formula for every output at t, from the authored clip.
    std::vector<double> formula(const Clip& authored, size_t n, double t) const {
        std::vector<double> out;
        for (const Output& o : plan.outputs) {
            if (o.kind == Kind::Inbetween || o.kind == Kind::Full) {
                out.push_back(inbetweenWeight(o.nodes, o.node, valueAt(authored, n, o.column, t)));
            } else if (o.kind == Kind::Corrective) {
                std::vector<double> w;
                for (size_t d : o.drivers) w.push_back(valueAt(authored, n, d, t));
                out.push_back(combine(ops.correctives[o.corrective], w));
            } else {
                out.push_back(valueAt(authored, n, o.column, t));
            }
        }
        return out;
    }

    Result<Clip> run(const Clip& authored) {
        const size_t n = plan.controls.size();
        Clip c = authored;
        if (c.times.size() >= 2) {
            for (const Output& o : plan.outputs)
                if (o.kind == Kind::Full)
                    insertKeys(c, n, allCrossings(c, n, o.column, o.column, {o.nodes.begin() + 1, o.nodes.end() - 1}));
            for (const Output& o : plan.outputs)
                if (o.kind == Kind::Corrective && ops.correctives[o.corrective].useMin)
                    for (size_t a = 0; a < o.drivers.size(); ++a)
                        for (size_t b = a + 1; b < o.drivers.size(); ++b)
                            insertKeys(c, n, allCrossings(c, n, o.drivers[a], o.drivers[b], {0.0}));
        }
        std::vector<Clip> fitted(ops.correctives.size());
        if (c.times.size() >= 2)
            for (const Output& o : plan.outputs) {
                if (o.kind != Kind::Corrective) continue;
                const CorrectiveOp& op = ops.correctives[o.corrective];
                if (op.useMin || productIsExact(c, n, o.drivers)) continue;
                auto fit = fitProduct(c, n, op, o.drivers);
                if (!fit) return fit.error();
                fitted[o.corrective] = std::move(fit.value().clip);
                insertKeys(c, n, fitted[o.corrective].times);
                reportFor(reports, "corrective", joined(op.drivers, "+")).fitted = true;
            }
        for (Clip& f : fitted) {
            if (f.times.empty()) continue;
            insertKeys(f, 1, c.times);
            if (f.times != c.times)  // both hold the union of their keys by now
                return Error{ErrorKind::Input, ops.file, 0, "clip '" + c.name + "': a fitted corrective's keys do not "
                             "line up with the clip's (a bug: please report it)", ""};
        }
        Clip out = c;
        const size_t m = plan.outputs.size(), keys = c.times.size();
        const bool cubic = c.interpolation == Interpolation::CubicSpline;
        out.values.assign(keys * m, 0.0f);
        out.inTangents.assign(cubic ? keys * m : 0, 0.0f);
        out.outTangents.assign(cubic ? keys * m : 0, 0.0f);
        for (size_t k = 0; k < keys; ++k)
            for (size_t o = 0; o < m; ++o) {
                float v, in, ot;
                key(c, n, plan.outputs[o], k, fitted, v, in, ot);
                out.values[k * m + o] = v;
                if (cubic) out.inTangents[k * m + o] = in, out.outTangents[k * m + o] = ot;
            }
        measure(authored, n, out);
        return out;
    }

    // Each derived weight against the rig formula at 64 instants per authored segment, the exported
    // clip evaluated by clipError (evaluateSampler, the evaluator `morphkit sample` uses).
    void measure(const Clip& authored, size_t n, const Clip& out) {
        if (authored.times.size() < 2) return;
        const std::vector<double> times = sampleTimes(authored, 64);
        const size_t m = plan.outputs.size();
        std::vector<size_t> touched;  // indices: reportFor may grow the vector
        std::vector<std::vector<double>> curves(m);
        for (double t : times) {
            const auto row = formula(authored, n, t);
            for (size_t o = 0; o < m; ++o) curves[o].push_back(row[o]);
        }
        for (size_t o = 0; o < m; ++o) {
            const Output& out0 = plan.outputs[o];
            if (out0.kind != Kind::Inbetween && out0.kind != Kind::Full && out0.kind != Kind::Corrective) continue;
            Clip one = out;  // column o alone
            one.values.clear(), one.inTangents.clear(), one.outTangents.clear();
            for (size_t k = 0; k < out.times.size(); ++k) {
                one.values.push_back(out.values[k * m + o]);
                if (!out.inTangents.empty())
                    one.inTangents.push_back(out.inTangents[k * m + o]), one.outTangents.push_back(out.outTangents[k * m + o]);
            }
            size_t wt;
            double wtime;
            const double e = clipError(one, times, {curves[o]}, wt, wtime);
            RigOpReport& r = out0.kind == Kind::Corrective
                                 ? reportFor(reports, "corrective", joined(ops.correctives[out0.corrective].drivers, "+"))
                                 : reportFor(reports, "inbetween", plan.controls[out0.column]);
            r.maxError = std::max(r.maxError, e);
            const size_t index = size_t(&r - reports.data());
            if (std::find(touched.begin(), touched.end(), index) == touched.end()) touched.push_back(index);
        }
        for (size_t index : touched) reports[index].keys += out.times.size();
    }
};

}  // namespace

Result<std::vector<Target>> applyToTargets(std::vector<Target> fileTargets, const Mesh& mesh, const Plan& plan,
                                           const RigOperations& ops, Diagnostics& diag,
                                           std::vector<RigOpReport>& reports) {
    TargetStage stage{mesh, plan, ops, diag, reports, fileTargets, {}, {}, {}, {}, {}, {}, {}};
    return stage.run();
}

Result<std::vector<Clip>> applyToClips(std::vector<Clip> clips, const Plan& plan, const RigOperations& ops,
                                       std::vector<RigOpReport>& reports) {
    ClipStage stage{plan, ops, reports};
    for (Clip& clip : clips) {
        auto out = stage.run(clip);
        if (!out) return out.error();
        clip = std::move(out.value());
    }
    return clips;
}

}  // namespace morphkit::rig
