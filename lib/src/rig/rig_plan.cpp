// The rig's names: which exported target comes from what, which names the timeline animates, and
// every mistake in that graph (an unknown or duplicate name, an in-between weight outside (0, 1),
// a corrective with fewer than two drivers, a cycle) as an error with the JSON pointer.
#include "rig/rig_ops.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace morphkit::rig {

std::string pointerToken(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
}

namespace {

const char* const kSeeDocs = "see docs/rig.md";
// How many operations a derived target may be from its target file (a split of a mirror of a split
// is 3). Real rigs use 1 to 4; the bound keeps the graph walk's recursion shallow (docs/limits.md).
constexpr size_t kMaxDerivationDepth = 64;

// What defines a name: a file target, or an operation's output.
struct Definition {
    enum { File, Split, Mirror, Combine } by = File;
    size_t index = 0;  // target, split or mirror index
    int side = 0;      // split: 0 into[0], 1 into[1]
    std::string from;  // split/mirror: the source name
    std::vector<std::string> froms;  // combine: the source names
    std::string pointer;    // of the name's definition
    std::string opPointer;  // split/mirror: of the operation
};

struct Planner {
    const std::vector<TargetInput>& targets;
    const RigOperations& ops;
    std::map<std::string, Definition> defs;
    std::map<std::string, std::vector<std::pair<double, std::string>>> inbetweens;  // base -> (weight, shape)
    std::set<std::string> hidden, correctiveShapes, inbetweenShapes;
    Plan plan;
    std::map<std::string, int> state;  // cycle check: 1 in progress, 2 done
    std::map<std::string, size_t> depth;  // operations between a name and its target files (0: a file)
    std::set<std::string> emitted;
    std::map<std::string, size_t> columnOf;
    // Each name's operations, looked up once per name: planning stays linear in the operations.
    std::map<std::string, std::vector<size_t>> splitsOf, mirrorsOf;
    std::map<std::string, size_t> correctiveOf;

    Error problem(const std::string& pointer, const std::string& what, const std::string& advice = kSeeDocs) const {
        // A rig file's mistake is an input error (exit 3); the command line's (--split ...) a usage one.
        return Error{ops.file.empty() ? ErrorKind::Usage : ErrorKind::Input, ops.file, 0,
                     (pointer.empty() ? "/" : pointer) + ": " + what, advice};
    }
    std::string targetPointer(size_t i) const {
        if (i < ops.targetPointers.size()) return ops.targetPointers[i];
        return ops.file.empty() ? "target '" + targets[i].name + "'" : "/targets/" + std::to_string(i);
    }

    Result<Unit> define(const std::string& name, Definition d) {
        // Every name an operation makes passes here; a NUL would reach the glTF JSON's targetNames.
        if (name.empty() || name.find('\0') != std::string::npos)
            return problem(d.pointer, name.empty() ? "the name is empty" : "the name holds a NUL byte",
                           "give every target and operation output a name without one");
        const auto it = defs.find(name);
        if (it != defs.end())
            return problem(d.pointer, "target '" + name + "' is already defined (at " +
                                          (it->second.pointer.empty() ? "/" : it->second.pointer) + ")",
                           "give every target and operation output a unique name");
        defs[name] = std::move(d);
        return Unit{};
    }

    Result<Unit> readTargets() {
        for (size_t i = 0; i < targets.size(); ++i) {
            const std::string& name = targets[i].name;
            plan.fileTarget[name] = i;
            const size_t at = name.rfind('@');
            if (at != std::string::npos) {
                const std::string base = name.substr(0, at), text = name.substr(at + 1);
                char* end = nullptr;
                const double w = std::strtod(text.c_str(), &end);
                if (base.empty() || text.empty() || *end != '\0' || !std::isfinite(w))
                    return problem(targetPointer(i), "'" + name + "' is not NAME@WEIGHT",
                                   "an in-between is named after its target and driver weight, e.g. smile@0.5");
                if (!(w > 0 && w < 1))
                    return problem(targetPointer(i), "in-between '" + name + "': weight " + text +
                                                         " is not inside (0, 1)",
                                   "in-betweens sit strictly between neutral (0) and the full shape (1)");
                for (const auto& [other, shape] : inbetweens[base])
                    if (other == w)
                        return problem(targetPointer(i), "in-between '" + name + "' duplicates '" + shape +
                                                             "' (the same weight of '" + base + "')",
                                       "give each in-between of a target a different weight");
                inbetweens[base].emplace_back(w, name);
                inbetweenShapes.insert(name);
            }
            Definition d;
            d.index = i, d.pointer = targetPointer(i);
            if (auto ok = define(name, d); !ok) return ok;
        }
        return Unit{};
    }

    // Positions are floats: a plane or tolerance beyond the float range (or NaN) cannot match any
    // vertex, and a `center` near the double limit overflowed the reflection (2 * center) to infinity.
    static std::string shortNumber(double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return buf;
    }
    Result<Unit> checkMirrorNumbers(const MirrorOp& op) const {
        // A rig file's member by its pointer; the command line's (--mirror A=B,x,TOL) by the option.
        auto member = [&](const char* key) { return op.pointer + (ops.file.empty() ? " " : "/") + key; };
        if (!std::isfinite(op.center) || std::fabs(op.center) > FLT_MAX)
            return problem(member("center"), "center " + shortNumber(op.center) +
                                                       " is not a finite number within the float range (3.4e38)",
                           "give the plane's coordinate in output units, e.g. 0");
        if (!std::isfinite(op.tolerance) || op.tolerance < 0 || op.tolerance > FLT_MAX)
            return problem(member("tolerance"), "tolerance " + shortNumber(op.tolerance) +
                                                          " is not a number in [0, 3.4e38]",
                           "give a distance in output units, or 0 for 1e-5 of the mesh's largest extent");
        return Unit{};
    }

    Result<Unit> readOperations() {
        for (size_t s = 0; s < ops.splits.size(); ++s)
            for (int side = 0; side < 2; ++side) {
                const SplitOp& op = ops.splits[s];
                Definition d{Definition::Split, s, side, op.from, {}, op.pointer + "/into/" + std::to_string(side), op.pointer};
                if (auto ok = define(op.into[side], d); !ok) return ok;
                hidden.insert(op.from);
            }
        for (size_t m = 0; m < ops.mirrors.size(); ++m) {
            const MirrorOp& op = ops.mirrors[m];
            if (auto ok = checkMirrorNumbers(op); !ok) return ok;
            if (auto ok = define(op.to, Definition{Definition::Mirror, m, 0, op.from, {}, op.pointer + "/to", op.pointer}); !ok)
                return ok;
        }
        if (auto ok = readCombines(); !ok) return ok;
        for (const CorrectiveOp& op : ops.correctives) {
            const auto it = defs.find(op.shape);
            if (it == defs.end() || it->second.by != Definition::File || inbetweenShapes.count(op.shape))
                return problem(op.pointer + "/shape", "corrective shape '" + op.shape + "' is not a target file",
                               "list its sculpt under \"targets\" with that name");
            if (!correctiveShapes.insert(op.shape).second)
                return problem(op.pointer + "/shape", "'" + op.shape + "' is already a corrective", kSeeDocs);
        }
        return Unit{};
    }

    // Recipe terms name ARKit shapes: matched to the rig's targets by the capture name rules; those
    // the rig lacks are dropped (one note per combine). Explicit terms are checked as sources.
    Result<Unit> readCombines() {
        std::map<std::string, std::vector<std::string>> byCanon;
        for (const auto& t : targets) byCanon[canonicalChannelName(t.name)].push_back(t.name);
        for (size_t c = 0; c < ops.combines.size(); ++c) {
            CombineOp op = ops.combines[c];
            if (op.byRule) {
                std::vector<std::pair<std::string, double>> kept;
                std::string dropped;
                for (const auto& [name, w] : op.terms) {
                    const auto it = byCanon.find(canonicalChannelName(name));
                    if (it != byCanon.end() && it->second.size() == 1) kept.emplace_back(it->second[0], w);
                    else dropped += (dropped.empty() ? "" : ", ") + name;
                }
                if (!dropped.empty())
                    plan.notes.push_back(Warning{ops.file, 0, op.pointer + ": the rig has no " + dropped +
                                                                  " (dropped from '" + op.name + "')"});
                op.terms = std::move(kept);
            } else if (op.terms.empty()) {
                return problem(op.pointer, "combine '" + op.name + "' has no terms", "NAME=W1*A+W2*B");
            }
            Definition d{Definition::Combine, c, 0, "", {}, op.pointer + "/name", op.pointer};
            std::set<std::string> seen;
            for (const auto& [name, w] : op.terms) {
                if (!std::isfinite(w)) return problem(op.pointer, "weight of '" + name + "' is not finite");
                if (!seen.insert(name).second) return problem(op.pointer, "'" + name + "' is named twice", kSeeDocs);
                d.froms.push_back(name);
            }
            if (auto ok = define(op.name, d); !ok) return ok;
            plan.combines.push_back(std::move(op));
        }
        return Unit{};
    }

    bool isControl(const std::string& name) const {
        return defs.count(name) && !hidden.count(name) && !correctiveShapes.count(name) &&
               !inbetweenShapes.count(name);
    }

    // A source an operation reads: defined, and a whole shape (not an in-between or a corrective).
    Result<Unit> checkSource(const std::string& name, const std::string& pointer) const {
        if (!defs.count(name)) return problem(pointer, "unknown target '" + name + "'", targetList());
        if (inbetweenShapes.count(name) || correctiveShapes.count(name))
            return problem(pointer, "'" + name + "' is an in-between or corrective shape, which operations cannot use",
                           kSeeDocs);
        return Unit{};
    }

    std::string targetList() const {
        std::string out;
        for (const auto& t : targets) out += (out.empty() ? "" : ", ") + t.name;
        return "the targets are: " + out;
    }

    Result<Unit> visit(const std::string& name, std::vector<std::string>& chain) {
        if (state[name] == 2) return Unit{};
        const Definition& d = defs.at(name);
        if (state[name] == 1) {
            std::string cycle;
            for (auto it = std::find(chain.begin(), chain.end(), name); it != chain.end(); ++it) cycle += *it + " <- ";
            return problem(d.pointer, "cycle of derived targets: " + cycle + name,
                           "every derived target must come, through its sources, from a target file");
        }
        if (chain.size() >= kMaxDerivationDepth)
            return problem(defs.at(chain.front()).pointer, "target '" + chain.front() + "' is made through more than " +
                                                               std::to_string(kMaxDerivationDepth) + " chained operations",
                           "a rig chains a few operations (split, mirror, combine); this limit is docs/limits.md's");
        state[name] = 1;
        chain.push_back(name);
        size_t deepest = 0;
        if (d.by == Definition::Combine) {
            for (const auto& from : d.froms) {
                if (auto ok = checkSource(from, d.opPointer); !ok) return ok;
                if (auto ok = visit(from, chain); !ok) return ok;
                deepest = std::max(deepest, depth[from] + 1);
            }
            plan.derivedOrder.push_back(name);
        } else if (d.by != Definition::File) {
            if (auto ok = checkSource(d.from, d.opPointer + "/from"); !ok) return ok;
            if (auto ok = visit(d.from, chain); !ok) return ok;
            deepest = depth[d.from] + 1;
            plan.derivedOrder.push_back(name);
        }
        // The walk's own depth bounds the recursion; this bounds the chains it reached through names
        // already walked.
        if (deepest > kMaxDerivationDepth)
            return problem(d.pointer, "target '" + name + "' is made through more than " +
                                          std::to_string(kMaxDerivationDepth) + " chained operations",
                           "a rig chains a few operations (split, mirror, combine); this limit is docs/limits.md's");
        depth[name] = deepest;
        chain.pop_back();
        state[name] = 2;
        return Unit{};
    }

    void output(const std::string& name, Kind kind, size_t column = 0, std::vector<double> nodes = {}, size_t node = 0) {
        Output o;
        o.name = name, o.kind = kind, o.column = column, o.nodes = std::move(nodes), o.node = node;
        plan.outputs.push_back(std::move(o));
    }

    size_t control(const std::string& name) {
        columnOf[name] = plan.controls.size();
        plan.controls.push_back(name);
        return columnOf[name];
    }

    void emit(const std::string& name) {
        if (!emitted.insert(name).second) return;
        const Definition& d = defs.at(name);
        if (hidden.count(name)) {
            for (size_t s : splitsOf[name]) emit(ops.splits[s].into[0]), emit(ops.splits[s].into[1]);
        } else if (correctiveShapes.count(name)) {
            output(name, Kind::Corrective);
            plan.outputs.back().corrective = correctiveOf.at(name);
        } else {
            const size_t column = control(name);
            const Kind kind = d.by == Definition::Split     ? Kind::SplitPart
                              : d.by == Definition::Mirror  ? Kind::Mirrored
                              : d.by == Definition::Combine ? Kind::Combined
                                                            : Kind::Plain;
            auto it = inbetweens.find(name);
            if (it == inbetweens.end()) {
                output(name, kind, column);
                if (kind == Kind::Combined) plan.outputs.back().combine = d.index;
            } else {
                auto shapes = it->second;
                std::sort(shapes.begin(), shapes.end());
                std::vector<double> nodes{0.0};
                for (const auto& s : shapes) nodes.push_back(s.first);
                nodes.push_back(1.0);
                for (size_t j = 0; j < shapes.size(); ++j)
                    output(shapes[j].second, Kind::Inbetween, column, nodes, j + 1);
                output(name, Kind::Full, column, nodes, shapes.size() + 1);
            }
        }
        for (size_t m : mirrorsOf[name]) emit(ops.mirrors[m].to);
    }

    Result<Plan> run() {
        for (size_t s = 0; s < ops.splits.size(); ++s) splitsOf[ops.splits[s].from].push_back(s);
        for (size_t m = 0; m < ops.mirrors.size(); ++m) mirrorsOf[ops.mirrors[m].from].push_back(m);
        for (size_t c = 0; c < ops.correctives.size(); ++c) correctiveOf.emplace(ops.correctives[c].shape, c);
        if (auto ok = readTargets(); !ok) return ok.error();
        if (auto ok = readOperations(); !ok) return ok.error();
        for (const auto& [name, d] : defs) {
            std::vector<std::string> chain;
            if (auto ok = visit(name, chain); !ok) return ok.error();
        }
        for (const auto& [base, shapes] : inbetweens)
            if (!isControl(base))
                return problem(targetPointer(plan.fileTarget.at(shapes.front().second)),
                               (defs.count(base) ? "'" + base + "' is not an animated target, so it cannot have in-betweens"
                                                 : "in-between '" + shapes.front().second + "' of unknown target '" +
                                                       base + "'"),
                               defs.count(base) ? kSeeDocs : targetList());
        for (const CorrectiveOp& op : ops.correctives) {
            if (op.drivers.size() < 2)
                return problem(op.pointer + "/drivers", "corrective '" + op.shape + "' names " +
                                                            std::to_string(op.drivers.size()) +
                                                            " driver(s); a combination shape needs at least 2",
                               "a shape driven by one target is an in-between or a plain target");
            std::set<std::string> seen;
            for (size_t k = 0; k < op.drivers.size(); ++k) {
                const std::string& name = op.drivers[k];
                const std::string pointer = op.pointer + "/drivers/" + std::to_string(k);
                if (!defs.count(name)) return problem(pointer, "unknown target '" + name + "'", targetList());
                if (!isControl(name))
                    return problem(pointer, "driver '" + name + "' is not an animated target (it is split, an "
                                            "in-between or a corrective)", kSeeDocs);
                if (!seen.insert(name).second) return problem(pointer, "driver '" + name + "' is named twice", kSeeDocs);
            }
        }
        for (const auto& t : targets)
            if (!inbetweenShapes.count(t.name)) emit(t.name);
        for (const CombineOp& op : plan.combines) emit(op.name);  // after their sources, in the order given
        for (Output& o : plan.outputs)
            if (o.kind == Kind::Corrective)
                for (const auto& d : ops.correctives[o.corrective].drivers) o.drivers.push_back(columnOf.at(d));
        plan.hidden.assign(hidden.begin(), hidden.end());
        return plan;
    }
};

}  // namespace

Result<Plan> makePlan(const std::vector<TargetInput>& targets, const RigOperations& ops) {
    Planner p{targets, ops, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
    return p.run();
}

}  // namespace morphkit::rig
