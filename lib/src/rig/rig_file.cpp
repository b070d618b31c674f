// Rig files (docs/rig.md): JSON text -> schema check (schema/rig.schema.json compiled in) ->
// BuildFileOptions with the rig's operations; and the other way, a build's rig file. Paths are
// relative to the rig file's folder. Errors name the file and the JSON pointer, and show the value.
#include "rig/rig_ops.hpp"

#include "io/json_input.hpp"
#include "rig_schema.hpp"
#include "morphkit/options.hpp"

#include <filesystem>
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;
const char* const kSeeDocs = "see docs/rig.md (the schema is schema/rig.schema.json)";

const valijson::Schema& compiledSchema() {
    static const std::unique_ptr<valijson::Schema> schema = jsonin::compileSchema(kRigSchema);
    return *schema;
}

Error problem(const std::string& path, const std::string& pointer, const json& value, const std::string& what,
              const std::string& advice = kSeeDocs) {
    return Error{ErrorKind::Input, path, 0,
                 (pointer.empty() ? std::string("/") : pointer) + ": " + what + " (value: " + jsonin::shortDump(value) +
                     ")",
                 advice};
}

std::string rigSpelling(const OptionSpec& spec);

int axisOf(const json& op) {
    const std::string a = op.value("axis", "x");
    return a == "x" ? 0 : a == "y" ? 1 : 2;
}

struct Reader {
    const std::string& path;
    const json& doc;
    fs::path dir;
    BuildFileOptions out;

    std::string file(const json& v) const {
        const fs::path p = fs::u8path(v.get<std::string>());
        return (p.is_absolute() || dir.empty() ? p : dir / p).string();
    }

    Result<Unit> targets() {
        if (!doc.contains("targets")) return Unit{};
        const json& list = doc["targets"];
        for (size_t i = 0; i < list.size(); ++i) {
            const json& t = list[i];
            const std::string pointer = "/targets/" + std::to_string(i);
            if (t.is_string() || t.contains("path")) {
                const std::string p = file(t.is_string() ? t : t["path"]);
                out.targets.push_back({t.is_object() && t.contains("name") ? t["name"].get<std::string>()
                                                                           : fs::path(p).stem().string(),
                                       p});
                out.rig.targetPointers.push_back(pointer);
                continue;
            }
            std::vector<std::string> exclude;
            if (t.contains("exclude")) exclude = t["exclude"].get<std::vector<std::string>>();  // schema-checked
            auto listed = targetsInDir(file(t["dir"]), out.neutral, exclude);
            if (!listed) {
                Error e = listed.error();
                e.message = pointer + "/dir: " + e.message;
                return e;
            }
            for (auto& target : listed.value()) {
                out.targets.push_back(std::move(target));
                out.rig.targetPointers.push_back(pointer + "/dir");
            }
        }
        return Unit{};
    }

    // A table row's value as the rig file holds it (the schema has checked its JSON type); paths
    // resolved against the rig file's folder.
    OptionValue valueOf(const OptionSpec& spec, const json& v) const {
        switch (spec.type) {
            case OptionType::Flag: return v.get<bool>();
            case OptionType::Integer: return v.is_number_integer() ? v.get<int64_t>() : int64_t(v.get<double>());
            case OptionType::Number: return v.get<double>();
            case OptionType::Path: return file(v);
            case OptionType::PathList: {
                std::vector<std::string> list;
                for (const auto& p : v) list.push_back(file(p));
                return list;
            }
            default: return v.get<std::string>();
        }
    }

    // Every member of `options` and `animation`, through the option table.
    Result<Unit> tableOptions() {
        for (const auto& spec : buildOptionTable()) {
            if (!(spec.scopes & kRigFile) || !doc.contains(spec.rigSection)) continue;
            const json& section = doc[spec.rigSection];
            if (!section.contains(spec.key)) continue;
            const json& v = section[spec.key];
            auto checked = checkOptionValue(spec, valueOf(spec, v));
            if (!checked) {
                return problem(path, "/" + spec.rigSection + "/" + spec.key, v,
                               spellOptions(checked.error().message, rigSpelling));
            }
            spec.set(out, checked.value());
        }
        return Unit{};
    }

    Result<Unit> animation() {
        if (!doc.contains("animation")) return Unit{};
        const json& a = doc["animation"];
        if (a.contains("timeline") && a.contains("frames"))
            return problem(path, "/animation/frames", a["frames"], "\"frames\" makes its own clips: not with \"timeline\"",
                           "keep one of them");
        if (a.contains("interpolation") && !a.contains("frames"))
            return problem(path, "/animation/interpolation", a["interpolation"],
                           "\"interpolation\" is the curve of \"frames\" clips", "add \"frames\", or remove it");
        return Unit{};
    }

    void operations() {
        if (!doc.contains("operations")) return;
        const json& list = doc["operations"];
        for (size_t i = 0; i < list.size(); ++i) {
            const std::string base = "/operations/" + std::to_string(i);
            // Not items(): its proxy is a temporary, and a binding into it dangles (ASan: stack-use-after-scope).
            const std::string kind = list[i].begin().key();
            const json& op = list[i].begin().value();
            const std::string pointer = base + "/" + kind;
            if (kind == "split") {
                SplitOp s;
                s.from = op["from"], s.into[0] = op["into"][0], s.into[1] = op["into"][1];
                s.axis = axisOf(op), s.center = op.value("center", 0.0), s.falloff = op.value("falloff", 0.0);
                s.pointer = pointer;
                out.rig.splits.push_back(s);
            } else if (kind == "mirror") {
                MirrorOp m;
                m.from = op["from"], m.to = op["to"], m.axis = axisOf(op), m.center = op.value("center", 0.0);
                m.tolerance = op.value("tolerance", 0.0), m.zeroUnmatched = op.value("unmatched", "error") == "zero";
                m.pointer = pointer;
                out.rig.mirrors.push_back(m);
            } else if (kind == "combine") {
                CombineOp c;
                c.name = op["name"];
                for (const auto& [source, w] : op["mix"].items()) c.terms.emplace_back(source, w.get<double>());
                c.pointer = pointer;
                out.rig.combines.push_back(c);
            } else if (kind == "addVisemes") {
                const auto recipe = visemeRecipe(op.get<std::string>());  // the schema's enum: never nullopt
                for (auto c : *recipe) {  // (not *visemeRecipe(...) itself: the temporary would die first)
                    c.pointer = pointer + " (" + c.name + ")";
                    out.rig.combines.push_back(c);
                }
            } else {
                CorrectiveOp c;
                c.shape = op["shape"];
                for (const auto& d : op["drivers"]) c.drivers.push_back(d);
                c.useMin = op.value("combine", "product") == "min";
                c.tolerance = op.value("tolerance", c.tolerance);
                c.pointer = pointer;
                out.rig.correctives.push_back(c);
            }
        }
    }
};

// `p` as the rig file at `rigDir` writes it: relative to that folder when it can be.
std::string relativeTo(const std::string& p, const fs::path& rigDir) {
    std::error_code ec;
    const fs::path abs = fs::absolute(p, ec), base = fs::absolute(rigDir.empty() ? "." : rigDir, ec);
    const fs::path rel = abs.lexically_normal().lexically_relative(base.lexically_normal());
    return rel.empty() ? abs.string() : rel.generic_string();
}

// A rig file names an option by its member (the JSON pointer is added where the error is made).
std::string rigSpelling(const OptionSpec& spec) { return "\"" + spec.key + "\""; }

// A table value as the rig file writes it: paths relative to the rig file's folder.
ojson rigValue(const OptionValue& v, OptionType type, const fs::path& dir) {
    if (type == OptionType::Path) return relativeTo(std::get<std::string>(v), dir);
    if (type == OptionType::PathList) {
        ojson list = ojson::array();
        for (const auto& p : std::get<std::vector<std::string>>(v)) list.push_back(relativeTo(p, dir));
        return list;
    }
    return std::visit([](const auto& x) { return ojson(x); }, v);
}

const char* axisName(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

}  // namespace

const char* rigSchemaText() { return kRigSchema; }

Result<BuildFileOptions> parseRigText(const std::string& text, const std::string& path, const Limits& limits) {
    auto doc = jsonin::parseText(text, path, limits, kSeeDocs);
    if (!doc) return doc.error();
    jsonin::SchemaViolation v;
    if (jsonin::firstViolation(compiledSchema(), doc.value(), v)) {
        std::string what = v.description;
        if (!what.empty() && what.back() == '.') what.pop_back();
        return problem(path, v.pointer, v.value, "does not match the rig schema: " + what);
    }
    Reader r{path, doc.value(), fs::u8path(path).parent_path(), {}};
    r.out.neutral = r.file(doc.value()["neutral"]);
    r.out.name = doc.value().value("name", "");
    r.out.build.limits = limits;
    r.out.rig.enabled = true;
    r.out.rig.file = path;
    if (auto ok = r.targets(); !ok) return ok.error();
    if (auto ok = r.animation(); !ok) return ok.error();
    if (auto ok = r.tableOptions(); !ok) return ok.error();
    r.operations();
    return std::move(r.out);
}

Result<BuildFileOptions> loadRigFile(const std::string& path, const Limits& limits) {
    auto text = readInputText(path, limits.maxSideFileBytes);
    if (!text) return text.error();
    return parseRigText(text.value(), path, limits);
}

Result<std::string> rigFileText(const BuildFileOptions& options, const std::string& rigPath) {
    auto refuse = [](const std::string& what, const std::string& option = "") -> Result<std::string> {
        Error e{ErrorKind::Usage, "", 0, what,
                "leave it out, or put it in a timeline file's capture clip (docs/rig.md lists what a rig file holds)"};
        e.option = option;
        return e;
    };
    BuildFileOptions preset = options;  // the engine preset's changes are what the rig file records
    if (auto applied = applyTargetEngine(preset); !applied) return applied.error();
    const BuildFileOptions& o = preset;
    if (o.clips.timeline) return refuse("a rig file cannot hold an in-memory timeline");
    for (const auto& spec : buildOptionTable())
        if (!(spec.scopes & kRigFile) && !spec.rigOverride && !isOptionDefault(spec, o))
            return refuse("is set, and a rig file cannot hold it", spec.key);
    if (o.clips.capture.fps != CaptureOptions{}.fps)
        return refuse("a rig file cannot hold a capture CSV's frame rate ({fps} with {captures})");
    if (o.clips.animation.bakeTolerance != AnimationOptions{}.bakeTolerance)
        return refuse("a rig file cannot hold a bake tolerance");
    if (!o.rig.enabled)
        for (const auto& t : o.targets)
            if (t.name.find('@') != std::string::npos)
                return refuse("a rig file cannot hold the target name '" + t.name +
                              "' without in-betweens (in a rig file, NAME@W is an in-between)");
    const fs::path dir = fs::u8path(rigPath).parent_path();
    ojson doc = ojson::object();  // members in the order docs/rig.md lists them
    // No "$schema": the schema's $id is a name, not a page (issue 25); docs/rig.md points at
    // schema/rig.schema.json, which the samples name by relative path.
    doc["neutral"] = relativeTo(o.neutral, dir);
    if (!o.name.empty()) doc["name"] = o.name;
    ojson targets = ojson::array();
    for (const auto& t : o.targets) {
        const std::string p = relativeTo(t.path, dir);
        if (fs::path(t.path).stem().string() == t.name) targets.push_back(p);
        else targets.push_back({{"name", t.name}, {"path", p}});
    }
    if (!targets.empty()) doc["targets"] = targets;
    for (const char* section : {"options", "animation"}) {
        ojson members = ojson::object();
        for (const auto& spec : buildOptionTable()) {
            if (!(spec.scopes & kRigFile) || spec.rigSection != section || isOptionDefault(spec, o)) continue;
            // An option that applies with another only is not written without it (as it is not read).
            if (!spec.needs.empty() && isOptionDefault(*findBuildOption(spec.needs), o)) continue;
            members[spec.key] = rigValue(spec.get(o), spec.type, dir);
        }
        if (!members.empty()) doc[section] = members;
    }
    ojson ops = ojson::array();
    for (const auto& s : o.rig.splits)
        ops.push_back({{"split", {{"from", s.from}, {"into", {s.into[0], s.into[1]}}, {"axis", axisName(s.axis)},
                                  {"center", s.center}, {"falloff", s.falloff}}}});
    for (const auto& m : o.rig.mirrors) {
        ojson j = {{"from", m.from}, {"to", m.to}, {"axis", axisName(m.axis)}, {"center", m.center}};
        if (m.tolerance > 0) j["tolerance"] = m.tolerance;
        if (m.zeroUnmatched) j["unmatched"] = "zero";
        ops.push_back({{"mirror", j}});
    }
    for (const auto& k : o.rig.correctives)
        ops.push_back({{"corrective", {{"shape", k.shape}, {"drivers", k.drivers}, {"combine", k.useMin ? "min" : "product"},
                                       {"tolerance", k.tolerance}}}});
    bool recipe = false;
    for (const auto& c : o.rig.combines) {
        if (c.byRule) {  // written once, as the recipe it came from
            if (!recipe) ops.push_back({{"addVisemes", "oculus"}});
            recipe = true;
            continue;
        }
        ojson mix = ojson::object();
        for (const auto& [source, w] : c.terms) mix[source] = w;
        ops.push_back({{"combine", {{"name", c.name}, {"mix", mix}}}});
    }
    if (!ops.empty()) doc["operations"] = ops;
    try {
        return doc.dump(2) + "\n";
    } catch (const nlohmann::json::type_error&) {  // 316: a path or name that is not UTF-8
        return Error{ErrorKind::Output, rigPath, 0,
                     "the rig file cannot hold a path or name that is not UTF-8 (JSON text is UTF-8)",
                     "rename the file or folder to UTF-8, or build without {writeRig}"};
    }
}

}  // namespace morphkit
