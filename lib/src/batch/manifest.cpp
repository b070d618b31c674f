// The batch manifest (docs/batch.md): one JSON object a line, each a request of build, extract,
// animate or targets. Every line is checked before any job runs: JSON, its command and members,
// option values through the option table (unknown keys get the table's "did you mean"), every path
// inside the manifest's folder tree (the path policy every input's side files get), and no output
// that is an input or another line's output. A bad line becomes an Error naming the manifest and
// the line; the other lines still run.
#include "batch_internal.hpp"
#include "request/similar.hpp"

#include "morphkit/morphkit.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include "io/input.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace morphkit {
namespace {

// The members each command takes besides "command" (a misspelt one is an error, not ignored).
const std::map<std::string, std::vector<std::string>>& commandMembers() {
    static const std::map<std::string, std::vector<std::string>> m{
        {"build", {"neutral", "targets", "targetsDir", "exclude", "rig", "name", "output", "options"}},
        {"extract", {"input", "output", "mesh", "scale", "options"}},
        {"animate", {"input", "output", "mesh", "replaceClips", "options"}},
        {"targets", {"input", "output", "mesh", "add", "replace", "remove", "rename", "renameMap", "reorder", "scale",
                     "options"}},
    };
    return m;
}

std::string nearest(const std::string& word, const std::vector<std::string>& names) {
    std::string best;
    size_t bestDistance = 3;  // at most 2 edits away
    for (const auto& n : names)
        if (const size_t d = editDistance(word, n); d < bestDistance) best = n, bestDistance = d;
    return best.empty() ? "" : "did you mean \"" + best + "\"?";
}

// .glb or .gltf; a missing folder is no error: the job makes it (inside the manifest's folder).
Result<Unit> checkBatchOutput(const std::string& output) {
    auto ok = checkOutputPath(output);
    if (!ok && ok.error().kind == ErrorKind::Output) return Unit{};
    return ok;
}

// A manifest line's option key is spelled as the key itself.
std::string keySpelling(const OptionSpec& spec) { return "\"" + spec.key + "\""; }

// Reads one line into a job; every error names the line (the caller sets file and line).
struct LineReader {
    const std::string& root;  // resolved manifest folder
    const json& doc;
    BatchJob& job;
    std::vector<std::string> named;  // input paths as resolved, in order

    Error usage(const std::string& message, const std::string& advice = "") const {
        return Error{ErrorKind::Usage, "", 0, message, advice};
    }

    // `ref` relative to the manifest, inside its folder tree (symlinks followed).
    Result<std::string> path(const json& v, const std::string& member) const {
        if (!v.is_string() || v.get<std::string>().empty())
            return usage("\"" + member + "\" must be a path (a non-empty string)");
        auto p = resolveInside(v.get<std::string>(), root, root, false, "");
        if (!p) {
            Error e = p.error();
            e.kind = ErrorKind::Usage;
            e.message = "\"" + member + "\": " + e.message;
            e.advice = "a manifest line reads and writes only inside the manifest's folder (docs/batch.md)";
            return e;
        }
        return p.value();
    }

    Result<std::string> input(const std::string& member, bool required = true) {
        if (!doc.contains(member)) {
            if (!required) return std::string();
            return usage("a " + job.requestKey + " line needs \"" + member + "\"");
        }
        auto p = path(doc[member], member);
        if (p) named.push_back(p.value());
        return p;
    }

    // A JSON value for a table row: the row's type, or (any type but text) its command-line text.
    Result<OptionValue> optionValue(const OptionSpec& spec, const json& v) const {
        auto wrong = [&](const char* what) {
            Error e = usage(std::string("must be ") + what + ", not " + v.dump());
            e.option = spec.key;
            return e;
        };
        const bool text = spec.type == OptionType::Text || spec.type == OptionType::Choice ||
                          spec.type == OptionType::Path;
        if (v.is_string() && !text && spec.type != OptionType::PathList) return parseOptionText(spec, v.get<std::string>());
        switch (spec.type) {
            case OptionType::Flag:
                if (!v.is_boolean()) return wrong("true or false");
                return OptionValue(v.get<bool>());
            case OptionType::Integer:
                if (v.is_number_integer()) return OptionValue(v.get<int64_t>());
                if (v.is_number()) return OptionValue(v.get<double>());
                return wrong("a whole number");
            case OptionType::Number:
                if (!v.is_number()) return wrong("a number");
                return OptionValue(v.get<double>());
            case OptionType::Interval:
                if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
                    return wrong("[START, END] or \"START:END\"");
                return OptionValue(std::vector<double>{v[0].get<double>(), v[1].get<double>()});
            case OptionType::Path: {
                auto p = path(v, spec.key);
                if (!p) return p.error();
                return OptionValue(p.value());
            }
            case OptionType::PathList: {
                std::vector<std::string> list;
                for (const auto& item : v.is_array() ? v : json::array({v})) {
                    auto p = path(item, spec.key);
                    if (!p) return p.error();
                    list.push_back(p.value());
                }
                return OptionValue(list);
            }
            default:
                if (!v.is_string()) return wrong("a string");
                return OptionValue(v.get<std::string>());
        }
    }

    // "options": table keys; `allowed` says which rows this command takes.
    Result<std::vector<std::pair<std::string, OptionValue>>> options(const std::function<bool(const OptionSpec&)>& allowed) {
        std::vector<std::pair<std::string, OptionValue>> out;
        if (!doc.contains("options")) return out;
        if (!doc["options"].is_object()) return usage("\"options\" must be an object of option keys");
        for (const auto& [key, v] : doc["options"].items()) {
            const OptionSpec* spec = findBuildOption(key);
            if (!spec || !allowed(*spec)) {
                std::string near;
                for (const auto& k : similarOptionKeys(key, kEveryFrontEnd, [](const OptionSpec& s) { return s.key; }))
                    if (allowed(*findBuildOption(k))) near += (near.empty() ? "did you mean " : " or ") + ("\"" + k + "\"");
                return usage("\"options\": \"" + key + "\" is not an option of " + job.requestKey,
                             near.empty() ? "see 'morphkit options' for the keys" : near + "?");
            }
            if (key == "allowOutsidePaths")
                return usage("\"options\": \"allowOutsidePaths\" is not taken in a batch",
                             "a manifest line reads only inside the manifest's folder (docs/batch.md)");
            auto value = optionValue(*spec, v);
            if (!value) return value.error();
            if (key == "threads") job.threadsGiven = true;
            out.emplace_back(key, value.value());
        }
        return out;
    }

    Result<Unit> build() {
        BuildRequest& request = job.build;
        auto options = this->options([](const OptionSpec& s) { return (s.commands & kBuildCommand) != 0; });
        if (!options) return options.error();
        if (doc.contains("rig")) {
            for (const char* m : {"neutral", "targets", "targetsDir"})
                if (doc.contains(m)) return usage(std::string("\"") + m + "\" is not taken with \"rig\": the rig file holds it");
            auto rig = input("rig");
            if (!rig) return rig.error();
            auto made = rigBuildRequest(rig.value(), options.value());
            if (!made) return made.error();
            request = std::move(made.value());
        } else {
            for (const auto& [key, value] : options.value())
                if (auto ok = setBuildOption(request, key, value); !ok) return ok.error();
            auto neutral = input("neutral");
            if (!neutral) return neutral.error();
            request.build.neutral = neutral.value();
            if (auto ok = targets(); !ok) return ok.error();
        }
        if (doc.contains("name")) {
            if (!doc["name"].is_string()) return usage("\"name\" must be a string");
            request.build.name = doc["name"].get<std::string>();
        }
        auto out = path(doc["output"], "output");
        if (!out) return out.error();
        request.build.output = out.value();
        if (auto ok = checkBatchOutput(out.value()); !ok) return ok.error();
        Diagnostics rules;  // warnings about options are the build's: it gives them again
        if (auto ok = finishBuildRequest(request, rules); !ok) return ok.error();
        job.outputs = plannedOutputs(out.value());
        // Every file the request reads (a rig file's too) must lie inside the manifest's folder.
        const BuildFileOptions& b = request.build;
        std::vector<std::string> reads{b.neutral, b.clips.timelineFile, b.clips.capture.mapPath};
        for (const auto& t : b.targets) reads.push_back(t.path);
        for (const auto& c : b.clips.captures) reads.push_back(c);
        for (const auto& r : reads) {
            if (r.empty()) continue;
            auto p = path(json(r), "input");
            if (!p) return p.error();
            if (std::find(named.begin(), named.end(), p.value()) == named.end()) named.push_back(p.value());
        }
        return Unit{};
    }

    // "targets": paths or {"name", "path"}; "targetsDir": a folder or several, in the order given.
    Result<Unit> targets() {
        BuildFileOptions& b = job.build.build;
        if (doc.contains("targets")) {
            if (!doc["targets"].is_array()) return usage("\"targets\" must be an array of paths or {\"name\", \"path\"}");
            for (const auto& t : doc["targets"]) {
                const json& p = t.is_object() ? t.value("path", json()) : t;
                auto resolved = path(p, "targets");
                if (!resolved) return resolved.error();
                std::string name = fs::path(p.get<std::string>()).stem().string();
                if (t.is_object() && t.contains("name")) {
                    if (!t["name"].is_string()) return usage("a target's \"name\" must be a string");
                    name = t["name"].get<std::string>();
                }
                b.targets.push_back({name, resolved.value()});
            }
        }
        std::vector<std::string> exclude;
        if (doc.contains("exclude")) {
            const json& globs = doc["exclude"];
            if (!globs.is_array() || !std::all_of(globs.begin(), globs.end(), [](const json& g) { return g.is_string(); }))
                return usage("\"exclude\" must be an array of file-name globs");
            exclude = globs.get<std::vector<std::string>>();
        }
        if (doc.contains("targetsDir")) {
            const json& dirs = doc["targetsDir"];
            for (const auto& d : dirs.is_array() ? dirs : json::array({dirs})) {
                auto dir = path(d, "targetsDir");
                if (!dir) return dir.error();
                auto listed = targetsInDir(dir.value(), b.neutral, exclude);
                if (!listed) return listed.error();
                for (const auto& t : listed.value()) b.targets.push_back(t);
            }
        }
        return Unit{};
    }

    // The limit rows ("options") that bound `command` (extract, targets).
    Result<Limits> limits(OptionCommand command) {
        auto options = this->options([command](const OptionSpec& s) { return (s.commands & command) != 0; });
        if (!options) return options.error();
        BuildRequest scratch;
        for (const auto& [key, value] : options.value())
            if (auto ok = setBuildOption(scratch, key, value); !ok) return ok.error();
        return scratch.build.build.limits;
    }

    Result<std::string> mesh() const {
        if (!doc.contains("mesh")) return std::string();
        if (doc["mesh"].is_number_integer()) return std::to_string(doc["mesh"].get<int64_t>());
        if (!doc["mesh"].is_string()) return usage("\"mesh\" must be a name or an index");
        return doc["mesh"].get<std::string>();
    }

    Result<float> scale() const {
        if (!doc.contains("scale")) return 1.0f;
        if (!doc["scale"].is_number() || !(doc["scale"].get<double>() > 0))
            return usage("\"scale\" must be a positive number");
        return float(doc["scale"].get<double>());
    }

    Result<Unit> extract() {
        auto in = input("input");
        if (!in) return in.error();
        auto out = path(doc["output"], "output");
        if (!out) return out.error();
        auto mesh = this->mesh();
        auto scale = this->scale();
        auto limits = this->limits(kExtractCommand);
        if (!mesh) return mesh.error();
        if (!scale) return scale.error();
        if (!limits) return limits.error();
        job.extract = ExtractRequest{in.value(), out.value(), {}};
        job.extract.options.select.mesh = mesh.value();
        job.extract.options.scale = scale.value();
        job.extract.options.limits = limits.value();
        job.outputs = {out.value()};
        return Unit{};
    }

    Result<Unit> animate() {
        auto in = input("input");
        if (!in) return in.error();
        auto out = path(doc["output"], "output");
        if (!out) return out.error();
        if (auto ok = checkBatchOutput(out.value()); !ok) return ok.error();
        auto mesh = this->mesh();
        if (!mesh) return mesh.error();
        auto options = this->options([](const OptionSpec& s) { return (s.commands & kAnimateCommand) != 0; });
        if (!options) return options.error();
        AnimateRequest& r = job.animate;
        r.input = in.value();
        r.output = out.value();
        r.select.mesh = mesh.value();
        r.options = options.value();
        if (doc.contains("replaceClips")) {
            if (!doc["replaceClips"].is_boolean()) return usage("\"replaceClips\" must be true or false");
            r.merge = doc["replaceClips"].get<bool>() ? ClipMerge::Replace : ClipMerge::Keep;
        }
        for (const auto& [key, value] : r.options)
            if (const auto* s = std::get_if<std::string>(&value); s && findBuildOption(key)->type == OptionType::Path)
                named.push_back(*s);
        job.outputs = plannedOutputs(out.value());
        return Unit{};
    }

    // A list member of targets: strings; NAME=PATH ones (`withPath`) have the path resolved.
    Result<std::vector<std::string>> list(const std::string& member, bool withPath) {
        std::vector<std::string> out;
        if (!doc.contains(member)) return out;
        const json& v = doc[member];
        for (const auto& item : v.is_array() ? v : json::array({v})) {
            if (!item.is_string()) return usage("\"" + member + "\" must be a string or an array of strings");
            std::string s = item.get<std::string>();
            if (withPath) {
                const size_t eq = s.find('=');
                if (eq == std::string::npos || eq == 0) return usage("\"" + member + "\": '" + s + "' is not NAME=SHAPE.obj");
                auto p = path(json(s.substr(eq + 1)), member);
                if (!p) return p.error();
                named.push_back(p.value());
                s = s.substr(0, eq + 1) + p.value();
            }
            out.push_back(s);
        }
        return out;
    }

    Result<Unit> targetEdits() {
        auto in = input("input");
        if (!in) return in.error();
        auto out = path(doc["output"], "output");
        if (!out) return out.error();
        if (auto ok = checkBatchOutput(out.value()); !ok) return ok.error();
        auto mesh = this->mesh();
        auto scale = this->scale();
        auto limits = this->limits(kTargetsCommand);
        auto add = list("add", true), replace = list("replace", true), remove = list("remove", false),
             rename = list("rename", false);
        for (const Result<std::vector<std::string>>* r : {&add, &replace, &remove, &rename})
            if (!*r) return r->error();
        if (!mesh) return mesh.error();
        if (!scale) return scale.error();
        if (!limits) return limits.error();
        TargetsRequest& r = job.targets;
        r.input = in.value(), r.output = out.value(), r.select.mesh = mesh.value();
        r.add = add.value(), r.replace = replace.value(), r.remove = remove.value(), r.rename = rename.value();
        r.scale = scale.value(), r.limits = limits.value();
        if (doc.contains("renameMap")) {
            const json& v = doc["renameMap"];
            for (const auto& item : v.is_array() ? v : json::array({v})) {
                auto p = path(item, "renameMap");
                if (!p) return p.error();
                named.push_back(p.value());
                r.renameMaps.push_back(p.value());
            }
        }
        if (doc.contains("reorder")) {
            const json& v = doc["reorder"];
            if (v.is_string()) r.reorder = v.get<std::string>();
            else if (v.is_array())
                for (const auto& n : v) r.reorder += (r.reorder.empty() ? "" : ",") + n.get<std::string>();
            else return usage("\"reorder\" must be \"N1,N2,...\" or an array of names");
        }
        job.outputs = plannedOutputs(out.value());
        return Unit{};
    }

    Result<Unit> read() {
        if (!doc.is_object()) return usage("a manifest line must be a JSON object {\"command\": ..., ...}");
        if (!doc.contains("command") || !doc["command"].is_string())
            return usage("the line has no \"command\"", "add \"command\": \"build\" (or extract, animate, targets)");
        const std::string command = doc["command"].get<std::string>();
        const auto& members = commandMembers();
        const auto known = members.find(command);
        if (known == members.end()) {
            std::vector<std::string> names;
            for (const auto& [name, _] : members) names.push_back(name);
            return usage("\"" + command + "\" is not a batch command (build, extract, animate, targets)",
                         nearest(command, names));
        }
        job.requestKey = command;  // for messages until the key is made
        for (const auto& [member, _] : doc.items()) {
            if (member == "command") continue;
            if (std::find(known->second.begin(), known->second.end(), member) == known->second.end())
                return usage("\"" + member + "\" is not a member of a " + command + " line", nearest(member, known->second));
        }
        if (!doc.contains("output")) return usage("a " + command + " line needs \"output\"");
        Result<Unit> ok = Unit{};
        if (command == "build") job.command = BatchCommand::Build, ok = build();
        else if (command == "extract") job.command = BatchCommand::Extract, ok = extract();
        else if (command == "animate") job.command = BatchCommand::Animate, ok = animate();
        else job.command = BatchCommand::Targets, ok = targetEdits();
        if (!ok) return ok;
        job.sidecar = job.outputs.front() + ".morphkit-hash";
        job.outputs.push_back(job.sidecar);
        job.inputs = named;
        if (auto distinct = checkOutputsNotInputs(job.outputs, job.inputs); !distinct) return distinct;
        job.requestKey = doc.dump();  // std::map keys: sorted, so member order does not change the hash
        return Unit{};
    }
};

Error lineError(Error e, const std::string& manifest, const std::string& root, int line) {
    // The line is the place; a file the error names (a rig file, a target folder) goes in the message.
    if (!e.file.empty()) e.message = batch::relativeTo(e.file, root) + (e.line > 0 ? ":" + std::to_string(e.line) : "") + ": " + e.message;
    if (!e.option.empty()) e.message = "\"options\": \"" + e.option + "\" " + spellOptions(e.message, keySpelling);
    else e.message = spellOptions(e.message, keySpelling);
    e.advice = spellOptions(e.advice, keySpelling);
    e.option.clear();
    e.file = manifest, e.line = line;
    return e;
}

}  // namespace

const char* batchCommandName(BatchCommand command) {
    switch (command) {
        case BatchCommand::Build: return "build";
        case BatchCommand::Extract: return "extract";
        case BatchCommand::Animate: return "animate";
        case BatchCommand::Targets: return "targets";
    }
    return "build";
}

BatchPlan planBatchText(const std::string& text, const std::string& manifestName, const std::string& root) {
    BatchPlan plan;
    plan.manifest = manifestName;
    std::error_code ec;
    plan.root = fs::weakly_canonical(fs::path(root.empty() ? "." : root), ec).string();
    std::map<std::string, int> writtenBy;  // resolved output -> line
    std::set<std::string> readByAny;
    size_t start = 0;
    for (int line = 1; start <= text.size(); ++line) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string s = text.substr(start, end - start);
        start = end + 1;
        if (!s.empty() && s.back() == '\r') s.pop_back();
        if (s.find_first_not_of(" \t") == std::string::npos) continue;
        ++plan.lines;
        BatchJob job;
        job.line = line;
        job.root = plan.root;
        // The depth first: nlohmann recurses, and a line of 100,000 '[' would overflow the stack.
        const bool shallow = checkJsonDepth(s.data(), s.size(), 16, "").ok();
        const json doc = shallow ? json::parse(s, nullptr, false) : json();
        if (!shallow || doc.is_discarded()) {
            plan.invalid.push_back(lineError({ErrorKind::Usage, "", 0, "the line is not a JSON object",
                                              "each line of a manifest is one JSON object (docs/batch.md)"},
                                             manifestName, plan.root, line));
            continue;
        }
        LineReader reader{plan.root, doc, job, {}};
        Result<Unit> ok = reader.read();
        // A line may not write what another line writes or reads: lines run in any order.
        for (size_t o = 0; ok && o < job.outputs.size(); ++o) {
            const auto other = writtenBy.find(job.outputs[o]);
            if (other != writtenBy.end())
                ok = Error{ErrorKind::Usage, "", 0,
                           "writes " + batch::relativeTo(job.outputs[o], plan.root) + ", as line " +
                               std::to_string(other->second) + " does",
                           "give each line its own output"};
            else if (readByAny.count(job.outputs[o]))
                ok = Error{ErrorKind::Usage, "", 0,
                           "writes " + batch::relativeTo(job.outputs[o], plan.root) + ", which an earlier line reads",
                           "lines run in any order: put a step that reads another's output in a second manifest"};
        }
        for (size_t i = 0; ok && i < job.inputs.size(); ++i)
            if (const auto w = writtenBy.find(job.inputs[i]); w != writtenBy.end())
                ok = Error{ErrorKind::Usage, "", 0,
                           "reads " + batch::relativeTo(job.inputs[i], plan.root) + ", which line " +
                               std::to_string(w->second) + " writes",
                           "lines run in any order: put a step that reads another's output in a second manifest"};
        if (!ok) {
            plan.invalid.push_back(lineError(ok.error(), manifestName, plan.root, line));
            continue;
        }
        for (const auto& o : job.outputs) writtenBy[o] = line;
        for (const auto& i : job.inputs) readByAny.insert(i);
        plan.jobs.push_back(std::move(job));
    }
    return plan;
}

Result<BatchPlan> planBatch(const std::string& manifestPath, const Limits& limits) {
    auto text = readInputText(manifestPath, limits.maxSideFileBytes);
    if (!text) return text.error();
    const std::string dir = fs::path(manifestPath).parent_path().string();
    return planBatchText(text.value(), manifestPath, dir);
}

}  // namespace morphkit
