// What the option table's rows mean (morphkit/options.hpp): values checked against their row, the
// rules between options, spellings, the enum name tables and "did you mean".
#include "morphkit/options.hpp"
#include "request/similar.hpp"
#include "morphkit/pointer.hpp"
#include "morphkit/speech.hpp"

#include "morphkit/engines.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace morphkit {
namespace {

template <class E>
struct Names {
    std::vector<std::pair<E, const char*>> rows;
    const char* name(E v) const {
        for (const auto& [e, n] : rows)
            if (e == v) return n;
        return rows.front().second;
    }
    std::optional<E> parse(const std::string& s) const {
        for (const auto& [e, n] : rows)
            if (s == n) return e;
        return std::nullopt;
    }
};

const Names<NormalsMode> kNormals{{{NormalsMode::Auto, "auto"}, {NormalsMode::None, "none"}}};
const Names<SparseMode> kSparse{{{SparseMode::Auto, "auto"}, {SparseMode::Always, "always"}, {SparseMode::Never, "never"}}};
const Names<Compression> kCompression{
    {{Compression::None, "none"}, {Compression::Meshopt, "meshopt"}, {Compression::Draco, "draco"}}};
const Names<MorphRounding> kRounding{{{MorphRounding::Delta, "delta"}, {MorphRounding::Position, "position"},
                                   {MorphRounding::Bounded, "bounded"}}};
const Names<MeshoptExtension> kMeshoptExtension{{{MeshoptExtension::Ext, "ext"}, {MeshoptExtension::Khr, "khr"}}};
const Names<WeightOutputs> kWeightOutputs{{{WeightOutputs::Float, "float"}, {WeightOutputs::Normalized, "normalized"}}};
const Names<AnimationChannels> kAnimationChannels{{{AnimationChannels::Weights, "weights"},
                                                    {AnimationChannels::Pointer, "pointer"}}};

Error optionError(const OptionSpec& spec, std::string message, std::string advice = "") {
    Error e{ErrorKind::Usage, "", 0, std::move(message), std::move(advice)};
    e.option = spec.key;
    return e;
}

const char* typeWords(OptionType t) {
    switch (t) {
        case OptionType::Flag: return "true or false";
        case OptionType::Integer: return "a whole number";
        case OptionType::Number: return "a number";
        case OptionType::Choice: return "a name";
        case OptionType::Text: return "text";
        case OptionType::Path: return "a file path";
        case OptionType::PathList: return "a list of file paths";
        case OptionType::Interval: return "two numbers START:END";
    }
    return "a value";
}

std::string joinedNames(const std::vector<std::string>& names) {
    std::string out;
    for (size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    return out;
}

std::string numberText(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// "must be 8..16", "must be a positive number (at most 1e+06)".
std::string rangeWords(const OptionSpec& s) {
    // A value stored as float says so: 1e308 is refused as beyond 3.4e38, not as "not positive".
    auto upTo = [&]() -> std::string {
        if (s.max < 3e38) return " up to " + numberText(s.max);
        return s.max < 1e300 ? " up to 3.4e38 (it is stored as a float)" : std::string();
    };
    if (s.min == 0 && s.minExclusive) return "a positive number" + upTo();
    if (s.type == OptionType::Integer) return numberText(s.min) + ".." + numberText(s.max);
    if (s.min == 0) return "zero or positive" + upTo();
    return "from " + numberText(s.min) + " to " + numberText(s.max);
}

Result<OptionValue> checkNumber(const OptionSpec& spec, double v) {
    const bool below = spec.minExclusive ? !(v > spec.min) : !(v >= spec.min);
    if (!std::isfinite(v) || below || v > spec.max)
        return optionError(spec, "must be " + rangeWords(spec) + ", not " + numberText(v), spec.advice);
    if (spec.type == OptionType::Integer) {
        if (v != std::floor(v)) return optionError(spec, "must be a whole number, not " + numberText(v));
        return OptionValue(int64_t(v));
    }
    return OptionValue(v);
}


}  // namespace

size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

const char* normalsModeName(NormalsMode m) { return kNormals.name(m); }
std::optional<NormalsMode> normalsModeFromName(const std::string& n) { return kNormals.parse(n); }
const char* sparseModeName(SparseMode m) { return kSparse.name(m); }
std::optional<SparseMode> sparseModeFromName(const std::string& n) { return kSparse.parse(n); }
const char* compressionName(Compression m) { return kCompression.name(m); }
std::optional<Compression> compressionFromName(const std::string& n) { return kCompression.parse(n); }
const char* morphRoundingName(MorphRounding m) { return kRounding.name(m); }
std::optional<MorphRounding> morphRoundingFromName(const std::string& n) { return kRounding.parse(n); }
const char* meshoptExtensionName(MeshoptExtension m) { return kMeshoptExtension.name(m); }
std::optional<MeshoptExtension> meshoptExtensionFromName(const std::string& n) { return kMeshoptExtension.parse(n); }
const char* weightOutputsName(WeightOutputs w) { return kWeightOutputs.name(w); }
std::optional<WeightOutputs> weightOutputsFromName(const std::string& n) { return kWeightOutputs.parse(n); }
const char* animationChannelsName(AnimationChannels c) { return kAnimationChannels.name(c); }
std::optional<AnimationChannels> animationChannelsFromName(const std::string& n) { return kAnimationChannels.parse(n); }

const OptionSpec* findBuildOption(const std::string& key) {
    for (const auto& s : buildOptionTable())
        if (s.key == key) return &s;
    return nullptr;
}

std::string optionFlag(const OptionSpec& spec) { return "--" + spec.flag; }

std::string optionPythonName(const OptionSpec& spec) {
    std::string out;
    for (char c : spec.key) {
        if (c >= 'A' && c <= 'Z') out += '_', out += char(c - 'A' + 'a');
        else out += c;
    }
    return out;
}

OptionValue optionDefault(const OptionSpec& spec) { return spec.get(BuildFileOptions{}); }

bool isOptionDefault(const OptionSpec& spec, const BuildFileOptions& options) {
    return spec.get(options) == optionDefault(spec);
}

std::string spellKey(const std::string& key, const OptionSpelling& spell) {
    if (const OptionSpec* spec = findBuildOption(key)) return spell(*spec);
    OptionSpec loose;  // a command's own argument (split, mirror, ...): spelled by the same rule
    loose.key = key;
    for (char c : key) {
        if (c >= 'A' && c <= 'Z') loose.flag += '-', loose.flag += char(c - 'A' + 'a');
        else loose.flag += c;
    }
    return spell(loose);
}

// The commands' own arguments that library messages name: spelled like table keys.
bool isArgumentKey(const std::string& key) {
    static const std::set<std::string> keys{"target", "targetsDir", "exclude", "mesh", "clip", "add",
                                            "replace", "remove",    "rename", "renameMap",  "reorder",
                                            "replaceClips", "keepClips", "split", "mirror", "corrective",
                                            "inbetweens", "combine", "addVisemes", "writeRig"};
    return keys.count(key) > 0;
}

std::string spellOptions(const std::string& text, const OptionSpelling& spell) {
    std::string out;
    for (size_t i = 0; i < text.size(); ++i) {
        const size_t close = text[i] == '{' ? text.find('}', i) : std::string::npos;
        const std::string key = close == std::string::npos ? std::string() : text.substr(i + 1, close - i - 1);
        if (key.empty() || !(findBuildOption(key) || isArgumentKey(key))) {
            out += text[i];
            continue;
        }
        out += spellKey(key, spell);
        i = close;
    }
    return out;
}

std::string optionHelp(const OptionSpec& spec, const OptionSpelling& spell) { return spellOptions(spec.help, spell); }

Error spelledError(Error e, const OptionSpelling& spell) {
    e.message = spellOptions(e.message, spell);
    e.advice = spellOptions(e.advice, spell);
    if (!e.option.empty()) e.message = spellKey(e.option, spell) + " " + e.message;
    return e;
}

Warning spelledWarning(Warning w, const OptionSpelling& spell) {
    w.message = spellOptions(w.message, spell);
    if (!w.option.empty()) w.message = spellKey(w.option, spell) + " " + w.message;
    w.option.clear();
    return w;
}

std::string optionValueText(const OptionValue& value) {
    struct {
        std::string operator()(bool b) const { return b ? "true" : "false"; }
        std::string operator()(int64_t i) const { return std::to_string(i); }
        std::string operator()(double d) const { return numberText(d); }
        std::string operator()(const std::string& s) const { return s; }
        std::string operator()(const std::vector<std::string>& list) const {
            std::string out;
            for (const auto& s : list) out += (out.empty() ? "" : ",") + s;
            return out;
        }
        std::string operator()(const std::vector<double>& t) const {
            return t.size() == 2 ? numberText(t[0]) + ":" + numberText(t[1]) : std::string();
        }
    } text;
    return std::visit(text, value);
}

std::vector<std::string> similarOptionKeys(const std::string& unknown, unsigned scope,
                                           const std::function<std::string(const OptionSpec&)>& spell) {
    std::vector<std::pair<size_t, std::string>> scored;
    for (const auto& s : buildOptionTable()) {
        if (!(s.scopes & scope)) continue;
        const std::string name = spell(s);
        size_t d = editDistance(unknown, name);
        // A prefix or a plural ("capture" for "captures") is as good as one edit.
        if (name.rfind(unknown, 0) == 0 || unknown.rfind(name, 0) == 0) d = std::min<size_t>(d, 1);
        if (d <= std::max<size_t>(2, name.size() / 4)) scored.emplace_back(d, s.key);
    }
    std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> out;
    for (size_t i = 0; i < scored.size() && i < 3; ++i) out.push_back(scored[i].second);
    return out;
}

Result<OptionValue> parseOptionText(const OptionSpec& spec, const std::string& text) {
    auto number = [&](const std::string& t, double& out) {
        char* end = nullptr;
        errno = 0;
        out = std::strtod(t.c_str(), &end);
        return !t.empty() && end == t.c_str() + t.size();
    };
    double v = 0;
    switch (spec.type) {
        case OptionType::Flag:
            if (text == "true" || text == "1" || text.empty()) return checkOptionValue(spec, true);
            if (text == "false" || text == "0") return checkOptionValue(spec, false);
            return optionError(spec, "must be true or false, not '" + text + "'");
        case OptionType::Integer:
        case OptionType::Number:
            if (!number(text, v)) return optionError(spec, "must be " + std::string(typeWords(spec.type)) + ", not '" + text + "'");
            return checkOptionValue(spec, v);
        case OptionType::Interval: {
            const size_t colon = text.find(':');
            double a = 0, b = 0;
            if (colon == std::string::npos || !number(text.substr(0, colon), a) || !number(text.substr(colon + 1), b))
                return optionError(spec, "'" + text + "' is not START:END in seconds", "for example 1.5:12");
            return checkOptionValue(spec, std::vector<double>{a, b});
        }
        case OptionType::PathList: return checkOptionValue(spec, std::vector<std::string>{text});
        default: return checkOptionValue(spec, text);
    }
}

Result<OptionValue> checkOptionValue(const OptionSpec& spec, const OptionValue& value) {
    auto wrongType = [&]() { return optionError(spec, std::string("must be ") + typeWords(spec.type)); };
    switch (spec.type) {
        case OptionType::Flag:
            if (!std::holds_alternative<bool>(value)) return wrongType();
            return value;
        case OptionType::Integer:
        case OptionType::Number:
            if (std::holds_alternative<int64_t>(value)) return checkNumber(spec, double(std::get<int64_t>(value)));
            if (std::holds_alternative<double>(value)) return checkNumber(spec, std::get<double>(value));
            return wrongType();
        case OptionType::Choice: {
            if (!std::holds_alternative<std::string>(value)) return wrongType();
            const std::string& s = std::get<std::string>(value);
            if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end())
                return optionError(spec, "must be " + joinedNames(spec.choices) + ", not '" + s + "'");
            return value;
        }
        case OptionType::Text:
        case OptionType::Path:
            if (!std::holds_alternative<std::string>(value)) return wrongType();
            if (std::get<std::string>(value).find('\0') != std::string::npos)
                return optionError(spec, "must not contain a NUL byte");
            // A path given empty names no file: refused, not read as "not given".
            if (spec.type == OptionType::Path && std::get<std::string>(value).empty())
                return optionError(spec, "must not be an empty path");
            return value;
        case OptionType::PathList:
            if (!std::holds_alternative<std::vector<std::string>>(value)) return wrongType();
            for (const auto& p : std::get<std::vector<std::string>>(value)) {
                if (p.find('\0') != std::string::npos) return optionError(spec, "must not contain a NUL byte");
                if (p.empty()) return optionError(spec, "must not hold an empty path");
            }
            return value;
        case OptionType::Interval: {
            if (!std::holds_alternative<std::vector<double>>(value)) return wrongType();
            const auto& t = std::get<std::vector<double>>(value);
            if (t.size() != 2 || !std::isfinite(t[0]) || !std::isfinite(t[1]))
                return optionError(spec, "must be two finite numbers START:END", "for example 1.5:12");
            return value;
        }
    }
    return wrongType();
}

Result<Unit> setBuildOption(BuildRequest& request, const std::string& key, const OptionValue& value) {
    const OptionSpec* spec = findBuildOption(key);
    if (!spec) {
        Error e{ErrorKind::Usage, "", 0, "is not an option of build", ""};
        e.option = key;
        return e;
    }
    auto checked = checkOptionValue(*spec, value);
    if (!checked) return checked.error();
    if (spec->type == OptionType::PathList && request.given.count(key)) {  // repeatable: appended
        auto list = std::get<std::vector<std::string>>(spec->get(request.build));
        for (const auto& p : std::get<std::vector<std::string>>(checked.value())) list.push_back(p);
        spec->set(request.build, list);
    } else {
        spec->set(request.build, checked.value());
    }
    request.given.insert(key);
    return Unit{};
}

Result<Unit> finishBuildRequest(BuildRequest& request, Diagnostics& diag) {
    BuildFileOptions& o = request.build;
    for (const auto& spec : buildOptionTable()) {
        if (!request.given.count(spec.key)) continue;
        if (!spec.excludes.empty() && request.given.count(spec.excludes)) {
            return optionError(spec, "cannot be given with {" + spec.excludes + "}", "keep one of them");
        }
        if (spec.needs.empty()) continue;
        const OptionSpec& needed = *findBuildOption(spec.needs);
        if (!isOptionDefault(needed, o)) continue;
        // The fit switches ({fit}, {fitTolerance}, {strict}, {clipName}) serve a {speech} file too.
        if (spec.needs == "captures" && !o.clips.speech.empty()) continue;
        if (spec.needsIsError)
            return optionError(spec, "applies with {" + spec.needs + "} only", "give {" + spec.needs + "} too, or leave it out");
        Warning w{"", 0, "ignored: it only applies with {" + spec.needs + "}"};
        w.option = spec.key;
        diag.warnings.push_back(w);
    }
    // --fps is also the frame rate of a generic CSV's frame column (docs/capture.md).
    if (request.given.count("fps")) {
        if (o.clips.animation.frames == 0 && o.clips.captures.empty())
            return optionError(*findBuildOption("fps"), "applies to {frames} clips and {captures} takes only",
                               "give {frames} N, or a {captures} take with a frame column");
        // Only with takes: a rig file cannot hold a take's frame rate, and without takes it means nothing.
        if (!o.clips.captures.empty()) o.clips.capture.fps = o.clips.animation.fps;
    }
    if (auto ok = checkSpeechOptions(o.clips.speechOptions); !ok) return ok.error();
    if (!o.clips.clipName.empty() && o.clips.captures.size() > 1)
        return optionError(*findBuildOption("clipName"),
                           "names one clip; " + std::to_string(o.clips.captures.size()) + " {captures} takes given",
                           "leave it out: each take's clip is named after its file stem");
    if (auto ok = checkCaptureOptions(o.clips.capture); !ok) return ok.error();
    if (auto ok = checkOptionRanges(o); !ok) return ok;
    if (o.targetEngine.empty()) return Unit{};
    auto changes = applyTargetEngine(o);
    if (!changes) return changes.error();
    request.engineChanges = std::move(changes.value());
    return Unit{};
}

Result<std::vector<std::string>> applyTargetEngine(BuildFileOptions& options) {
    if (options.targetEngine.empty()) return std::vector<std::string>{};
    const auto engine = engineFromName(options.targetEngine);
    if (!engine) return optionError(*findBuildOption("targetEngine"), "must be " + joinedNames(engineNames()) +
                                                                          ", not '" + options.targetEngine + "'");
    auto changes = applyEnginePreset(*engine, options.build, options.clips);
    if (!changes) return changes.error();
    options.targetEngine.clear();
    return changes;
}

Result<Unit> checkOptionRanges(const BuildFileOptions& options) {
    for (const auto& spec : buildOptionTable()) {
        if (isOptionDefault(spec, options)) continue;  // a default is always a valid value
        if (auto ok = checkOptionValue(spec, spec.get(options)); !ok) return ok.error();
    }
    return Unit{};
}

std::vector<std::pair<std::string, OptionValue>> optionEcho(const BuildFileOptions& options) {
    std::vector<std::pair<std::string, OptionValue>> out;
    for (const auto& spec : buildOptionTable()) out.emplace_back(spec.key, spec.get(options));
    return out;
}

}  // namespace morphkit
