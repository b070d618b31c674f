// One-line rig operation specs (morphkit/rig.hpp, addRigSpecs): the command line's --split,
// --mirror and --corrective, and Python's keywords of the same names.
#include "morphkit/build.hpp"
#include "morphkit/rig.hpp"
#include "morphkit/speech.hpp"

#include <cmath>
#include <cstdlib>

namespace morphkit {
namespace {

std::vector<std::string> splitOn(const std::string& s, char sep) {
    std::vector<std::string> out(1);
    for (char c : s) {
        if (c == sep) out.emplace_back();
        else out.back().push_back(c);
    }
    return out;
}

Error badSpec(const char* option, const std::string& spec, const char* form) {
    Error e{ErrorKind::Usage, "", 0, "'" + spec + "' is not " + form, "see docs/rig.md"};
    e.option = option;
    return e;
}

// "x", "y" or "z" -> 0..2; -1 otherwise.
int axisOf(const std::string& a) { return a == "x" ? 0 : a == "y" ? 1 : a == "z" ? 2 : -1; }

bool numberOf(const std::string& text, double& out) {
    char* end = nullptr;
    out = std::strtod(text.c_str(), &end);
    return !text.empty() && *end == '\0' && std::isfinite(out);
}

// FROM and the comma-separated parts after '=' (parts empty when there is no '=' or nothing before it).
std::pair<std::string, std::vector<std::string>> fromAndParts(const std::string& spec) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) return {"", {}};
    return {spec.substr(0, eq), splitOn(spec.substr(eq + 1), ',')};
}

// NAME=W1*A+W2*B: each term W*SOURCE or SOURCE (weight 1).
bool parseCombine(const std::string& spec, CombineOp& op) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) return false;
    op.name = spec.substr(0, eq);
    for (const auto& term : splitOn(spec.substr(eq + 1), '+')) {
        const size_t star = term.find('*');
        double w = 1;
        const std::string source = star == std::string::npos ? term : term.substr(star + 1);
        if (source.empty() || (star != std::string::npos && !numberOf(term.substr(0, star), w))) return false;
        op.terms.emplace_back(source, w);
    }
    return true;
}

}  // namespace

std::optional<std::vector<CombineOp>> visemeRecipe(const std::string& name) {
    if (name != "oculus") return std::nullopt;
    std::vector<CombineOp> ops;
    for (const auto& viseme : visemeValues(VisemeSet::Oculus)) {
        CombineOp op;
        op.name = "viseme_" + viseme;
        op.byRule = true;
        for (const auto& w : builtinArkitMix(viseme)) op.terms.emplace_back(w.target, w.weight);
        ops.push_back(std::move(op));
    }
    return ops;
}

Result<Unit> addRigSpecs(const RigSpecs& specs, const std::function<std::string(const std::string&)>& spell,
                         RigOperations& rig) {
    if (specs.empty()) return Unit{};
    rig.enabled = true;
    for (const auto& spec : specs.splits) {
        const auto [from, parts] = fromAndParts(spec);
        SplitOp op;
        op.pointer = spell("split") + " " + spec;
        if (from.empty() || parts.size() < 2 || parts.size() > 4 || parts[0].empty() || parts[1].empty() ||
            (parts.size() > 2 && !(numberOf(parts[2], op.falloff) && op.falloff >= 0)) ||
            (parts.size() > 3 && (op.axis = axisOf(parts[3])) < 0))
            return badSpec("split", spec, "FROM=LEFT,RIGHT[,FALLOFF[,AXIS]]");
        op.from = from, op.into[0] = parts[0], op.into[1] = parts[1];
        rig.splits.push_back(op);
    }
    for (const auto& spec : specs.mirrors) {
        const auto [from, parts] = fromAndParts(spec);
        MirrorOp op;
        op.pointer = spell("mirror") + " " + spec;
        if (from.empty() || parts.empty() || parts.size() > 4 || parts[0].empty() ||
            (parts.size() > 1 && (op.axis = axisOf(parts[1])) < 0) ||
            (parts.size() > 2 && !(numberOf(parts[2], op.tolerance) && op.tolerance > 0)) ||
            (parts.size() > 3 && parts[3] != "zero"))
            return badSpec("mirror", spec, "FROM=TO[,AXIS[,TOLERANCE[,zero]]]");
        op.from = from, op.to = parts[0], op.zeroUnmatched = parts.size() > 3;
        rig.mirrors.push_back(op);
    }
    for (const auto& spec : specs.correctives) {
        const auto [shape, parts] = fromAndParts(spec);
        CorrectiveOp op;
        op.pointer = spell("corrective") + " " + spec;
        if (shape.empty() || parts.empty() || parts.size() > 2 || (parts.size() == 2 && parts[1] != "min"))
            return badSpec("corrective", spec, "SHAPE=A+B[+C...][,min]");
        op.shape = shape, op.drivers = splitOn(parts[0], '+'), op.useMin = parts.size() == 2;
        for (const auto& d : op.drivers)
            if (d.empty()) return badSpec("corrective", spec, "SHAPE=A+B[+C...][,min]");
        rig.correctives.push_back(op);
    }
    for (const auto& spec : specs.combines) {
        CombineOp op;
        op.pointer = spell("combine") + " " + spec;
        if (!parseCombine(spec, op)) return badSpec("combine", spec, "NAME=W1*A+W2*B[+...] (a term without W* has weight 1)");
        rig.combines.push_back(op);
    }
    for (const auto& recipe : specs.addVisemes) {
        auto ops = visemeRecipe(recipe);
        if (!ops) return badSpec("addVisemes", recipe, "a viseme recipe (oculus)");
        for (auto& op : *ops) {
            op.pointer = spell("addVisemes") + " " + recipe + " (" + op.name + ")";
            rig.combines.push_back(std::move(op));
        }
    }
    return Unit{};
}

}  // namespace morphkit
