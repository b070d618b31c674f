// Viseme -> target mapping (docs/speech.md). Two built-in tables: each input set's values onto the
// 15 Oculus visemes (weighted when a value is a diphthong), and each Oculus viseme onto ARKit
// targets as a weighted mix. A rig's own viseme_* targets (capture name rules: case, separators and
// prefixes dropped) play their viseme directly; the ARKit mix is the fallback. A map file
// (schema/speech-map.schema.json) replaces any entry of either table.
#include "morphkit/speech.hpp"
#include "morphkit/morphkit.hpp"

#include "io/json_input.hpp"
#include "speech_map_schema.hpp"

#include <nlohmann/json.hpp>
#include <valijson/schema.hpp>

#include <algorithm>
#include <memory>
#include <set>
#include "io/input.hpp"

namespace morphkit {
namespace {

using json = nlohmann::json;

const char* const kMapDocs = "see docs/speech.md (the schema is schema/speech-map.schema.json)";

struct Mix {
    const char* value;
    std::vector<SpeechWeight> weights;
};

const std::vector<std::string> kOculus{"sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS",
                                       "nn",  "RR", "aa", "E",  "I",  "O",  "U"};

// Azure viseme IDs (en-US; the SAPI groups: Microsoft's viseme table) -> Oculus visemes.
// Diphthongs 9, 10, 11 mix their two ends.
const std::vector<Mix>& azureTable() {
    static const std::vector<Mix> t{
        {"0", {{"sil", 1}}},   {"1", {{"aa", 1}}},  {"2", {{"aa", 1}}},   {"3", {{"O", 1}}},
        {"4", {{"E", 1}}},     {"5", {{"RR", 1}}},  {"6", {{"I", 1}}},    {"7", {{"U", 1}}},
        {"8", {{"O", 1}}},     {"9", {{"aa", 0.6}, {"U", 0.4}}},          {"10", {{"O", 0.6}, {"I", 0.4}}},
        {"11", {{"aa", 0.6}, {"I", 0.4}}},          {"12", {{"kk", 1}}},  {"13", {{"RR", 1}}},
        {"14", {{"nn", 1}}},   {"15", {{"SS", 1}}}, {"16", {{"CH", 1}}},  {"17", {{"TH", 1}}},
        {"18", {{"FF", 1}}},   {"19", {{"DD", 1}}}, {"20", {{"kk", 1}}},  {"21", {{"PP", 1}}},
    };
    return t;
}

// Polly visemes (the en-US phoneme/viseme table; J and B from its Spanish tables) -> Oculus.
const std::vector<Mix>& pollyTable() {
    static const std::vector<Mix> t{
        {"sil", {{"sil", 1}}}, {"p", {{"PP", 1}}}, {"t", {{"DD", 1}}}, {"S", {{"CH", 1}}}, {"T", {{"TH", 1}}},
        {"f", {{"FF", 1}}},    {"k", {{"kk", 1}}}, {"i", {{"I", 1}}},  {"r", {{"RR", 1}}}, {"s", {{"SS", 1}}},
        {"u", {{"U", 1}}},     {"@", {{"aa", 1}}}, {"a", {{"aa", 1}}}, {"e", {{"E", 1}}},  {"E", {{"E", 1}}},
        {"o", {{"O", 1}}},     {"O", {{"O", 1}}},  {"l", {{"nn", 1}}}, {"J", {{"CH", 1}}}, {"B", {{"PP", 1}}},
    };
    return t;
}

// Rhubarb's mouth shapes (its README's descriptions) -> Oculus. B (clenched teeth: K, S, T, EE)
// is half kk, half SS.
const std::vector<Mix>& rhubarbTable() {
    static const std::vector<Mix> t{
        {"A", {{"PP", 1}}}, {"B", {{"kk", 0.5}, {"SS", 0.5}}}, {"C", {{"E", 1}}}, {"D", {{"aa", 1}}},
        {"E", {{"O", 1}}},  {"F", {{"U", 1}}},  {"G", {{"FF", 1}}}, {"H", {{"nn", 1}}}, {"X", {{"sil", 1}}},
    };
    return t;
}

// Oculus visemes -> ARKit shapes (docs/speech.md gives each row's reasoning).
const std::vector<Mix>& arkitTable() {
    static const std::vector<Mix> t{
        {"sil", {}},
        {"PP", {{"mouthPressLeft", 0.6}, {"mouthPressRight", 0.6}, {"mouthRollLower", 0.2}, {"mouthRollUpper", 0.1}}},
        {"FF", {{"mouthRollLower", 0.7}, {"mouthUpperUpLeft", 0.2}, {"mouthUpperUpRight", 0.2}, {"jawOpen", 0.05}}},
        {"TH", {{"jawOpen", 0.15}, {"tongueOut", 0.4}, {"mouthLowerDownLeft", 0.15}, {"mouthLowerDownRight", 0.15}}},
        {"DD", {{"jawOpen", 0.2}, {"mouthStretchLeft", 0.15}, {"mouthStretchRight", 0.15},
                {"mouthLowerDownLeft", 0.1}, {"mouthLowerDownRight", 0.1}}},
        {"kk", {{"jawOpen", 0.3}, {"mouthStretchLeft", 0.2}, {"mouthStretchRight", 0.2}}},
        {"CH", {{"jawOpen", 0.15}, {"mouthFunnel", 0.5}, {"mouthShrugUpper", 0.2}}},
        {"SS", {{"jawOpen", 0.08}, {"mouthStretchLeft", 0.35}, {"mouthStretchRight", 0.35},
                {"mouthSmileLeft", 0.15}, {"mouthSmileRight", 0.15}}},
        {"nn", {{"jawOpen", 0.18}, {"mouthStretchLeft", 0.1}, {"mouthStretchRight", 0.1}}},
        {"RR", {{"jawOpen", 0.15}, {"mouthFunnel", 0.35}, {"mouthPucker", 0.25}}},
        {"aa", {{"jawOpen", 0.6}, {"mouthFunnel", 0.1}, {"mouthLowerDownLeft", 0.15}, {"mouthLowerDownRight", 0.15}}},
        {"E", {{"jawOpen", 0.35}, {"mouthStretchLeft", 0.3}, {"mouthStretchRight", 0.3},
               {"mouthSmileLeft", 0.1}, {"mouthSmileRight", 0.1}}},
        {"I", {{"jawOpen", 0.2}, {"mouthSmileLeft", 0.35}, {"mouthSmileRight", 0.35},
               {"mouthStretchLeft", 0.2}, {"mouthStretchRight", 0.2}}},
        {"O", {{"jawOpen", 0.4}, {"mouthFunnel", 0.6}, {"mouthPucker", 0.1}}},
        {"U", {{"jawOpen", 0.12}, {"mouthPucker", 0.8}, {"mouthFunnel", 0.3}}},
    };
    return t;
}

const std::vector<Mix>* tableOf(VisemeSet set) {
    switch (set) {
        case VisemeSet::Azure: return &azureTable();
        case VisemeSet::Polly: return &pollyTable();
        case VisemeSet::Rhubarb: return &rhubarbTable();
        case VisemeSet::Oculus: return nullptr;
    }
    return nullptr;
}

const std::vector<SpeechWeight>* find(const std::vector<Mix>& table, const std::string& value) {
    for (const auto& m : table)
        if (value == m.value) return &m.weights;
    return nullptr;
}

std::string list(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

const valijson::Schema& compiledSchema() {
    static const std::unique_ptr<valijson::Schema> schema = jsonin::compileSchema(kSpeechMapSchema);
    return *schema;
}

std::vector<SpeechWeight> poseOf(const json& v) {
    if (v.is_string()) return {{v.get<std::string>(), 1.0}};
    std::vector<SpeechWeight> out;
    for (const auto& [target, w] : v.items()) out.push_back({target, w.get<double>()});
    return out;
}

// Resolves names to target indices: exact first, then by the capture rules' canonical name.
struct TargetIndex {
    std::map<std::string, size_t> exact;
    std::map<std::string, std::vector<size_t>> canon;

    explicit TargetIndex(const std::vector<std::string>& names) {
        for (size_t t = 0; t < names.size(); ++t) {
            exact.emplace(names[t], t);
            canon[canonicalChannelName(names[t])].push_back(t);
        }
    }
    std::optional<size_t> byRule(const std::string& name) const {
        if (auto it = exact.find(name); it != exact.end()) return it->second;
        if (auto it = canon.find(canonicalChannelName(name)); it != canon.end() && it->second.size() == 1)
            return it->second[0];
        return std::nullopt;
    }
};

struct Resolver {
    const SpeechTrack& track;
    const std::vector<std::string>& targets;
    const SpeechMap* map;
    bool strict;
    Diagnostics& diag;
    TargetIndex index{targets};
    SpeechMapping out;
    std::set<std::string> missing;

    const std::vector<SpeechWeight>* mapEntry(const std::string& section, const std::string& value) const {
        if (!map) return nullptr;
        const auto s = map->sections.find(section);
        if (s == map->sections.end()) return nullptr;
        const auto v = s->second.find(value);
        return v == s->second.end() ? nullptr : &v->second;
    }

    // A map's pose: its targets by exact name; one the rig lacks is a warning (an error with strict).
    Result<Unit> addMapped(const std::string& /*pointer: named by checkMapTargets*/, const std::vector<SpeechWeight>& pose, double scale,
                           SpeechPose& into) {
        for (const auto& w : pose) {
            const auto t = index.exact.find(w.target);
            if (t == index.exact.end()) {
                continue;  // checkMapTargets said so, for every entry, before any cue
            }
            into.push_back({t->second, scale * w.weight});
        }
        return Unit{};
    }

    // Every target the map names, whether or not this speech file reaches that entry: one the rig
    // lacks is a warning (an error with strict), so a typo never goes unseen.
    Result<Unit> checkMapTargets() {
        if (!map) return Unit{};
        for (const auto& [section, values] : map->sections)
            for (const auto& [value, pose] : values)
                for (const auto& w : pose) {
                    if (index.exact.count(w.target)) continue;
                    const std::string what = "/" + section + "/" + value + ": target '" + w.target + "' is not in the rig";
                    if (strict)
                        return Error{ErrorKind::Input, map->file, 0, "{strict}: " + what, "targets: " + list(targets)};
                    diag.warnings.push_back({map->file, 0, what + " (that weight dropped)"});
                }
        return Unit{};
    }

    Result<Unit> addOculus(const std::string& viseme, double scale, SpeechPose& into) {
        if (const auto* m = mapEntry("oculus", viseme)) return addMapped("/oculus/" + viseme, *m, scale, into);
        if (const auto own = index.byRule("viseme_" + viseme)) {
            into.push_back({*own, scale});
            if (std::find(out.visemeTargets.begin(), out.visemeTargets.end(), viseme) == out.visemeTargets.end())
                out.visemeTargets.push_back(viseme);
            return Unit{};
        }
        for (const auto& w : builtinArkitMix(viseme)) {
            if (const auto t = index.byRule(w.target)) into.push_back({*t, scale * w.weight});
            else missing.insert(w.target);
        }
        return Unit{};
    }

    Result<SpeechPose> pose(const std::string& value) {
        SpeechPose p;
        if (const auto* m = mapEntry(visemeSetName(track.set), value)) {
            if (auto ok = addMapped(std::string("/") + visemeSetName(track.set) + "/" + value, *m, 1.0, p); !ok)
                return ok.error();
        } else {
            for (const auto& o : builtinOculusMix(track.set, value))
                if (auto ok = addOculus(o.target, o.weight, p); !ok) return ok.error();
        }
        // One weight per target: a value mixing two visemes sums their shares.
        std::sort(p.begin(), p.end());
        SpeechPose merged;
        for (const auto& [t, w] : p)
            if (!merged.empty() && merged.back().first == t) merged.back().second += w;
            else merged.push_back({t, w});
        return merged;
    }
};

}  // namespace

std::vector<std::string> visemeValues(VisemeSet set) {
    if (set == VisemeSet::Oculus) return kOculus;
    std::vector<std::string> out;
    for (const auto& m : *tableOf(set)) out.push_back(m.value);
    return out;
}

std::vector<SpeechWeight> builtinOculusMix(VisemeSet set, const std::string& value) {
    if (set == VisemeSet::Oculus) {
        if (std::find(kOculus.begin(), kOculus.end(), value) == kOculus.end()) return {};
        return {{value, 1.0}};
    }
    const auto* w = find(*tableOf(set), value);
    return w ? *w : std::vector<SpeechWeight>{};
}

std::vector<SpeechWeight> builtinArkitMix(const std::string& oculusViseme) {
    const auto* w = find(arkitTable(), oculusViseme);
    return w ? *w : std::vector<SpeechWeight>{};
}

bool isClosure(VisemeSet set, const std::string& value) {
    const auto mix = builtinOculusMix(set, value);
    return mix.size() == 1 && (mix[0].target == "PP" || mix[0].target == "FF");
}

bool isSilence(VisemeSet set, const std::string& value) {
    const auto mix = builtinOculusMix(set, value);
    return mix.size() == 1 && mix[0].target == "sil";
}

const char* speechMapSchemaText() { return kSpeechMapSchema; }

Result<SpeechMap> parseSpeechMap(const std::string& text, const std::string& path, const Limits& limits) {
    auto parsed = jsonin::parseText(text, path, limits, kMapDocs);
    if (!parsed) return parsed.error();
    const json& doc = parsed.value();
    jsonin::SchemaViolation v;
    if (jsonin::firstViolation(compiledSchema(), doc, v))
        return Error{ErrorKind::Input, path, 0,
                     (v.pointer.empty() ? "/" : v.pointer) + ": does not match the speech-map schema: " + v.description +
                         " (value: " + jsonin::shortDump(v.value) + ")",
                     kMapDocs};
    SpeechMap map;
    map.file = path;
    for (const VisemeSet set : {VisemeSet::Azure, VisemeSet::Polly, VisemeSet::Rhubarb, VisemeSet::Oculus}) {
        const std::string section = visemeSetName(set);
        if (!doc.contains(section)) continue;
        const std::vector<std::string> values = visemeValues(set);
        for (const auto& [value, pose] : doc[section].items()) {
            if (std::find(values.begin(), values.end(), value) == values.end())
                return Error{ErrorKind::Input, path, 0,
                             "/" + section + "/" + value + ": '" + value + "' is not a " + section + " viseme",
                             "the " + section + " values are: " + list(values)};
            map.sections[section][value] = poseOf(pose);
        }
    }
    return map;
}

Result<SpeechMap> loadSpeechMap(const std::string& path, const Limits& limits) {
    auto text = readInputText(path, limits.maxSideFileBytes);
    if (!text) return text.error();
    return parseSpeechMap(text.value(), path, limits);
}

Result<SpeechMapping> mapSpeech(const SpeechTrack& track, const std::vector<std::string>& targetNames,
                                const SpeechMap* map, bool strict, Diagnostics& diag) {
    Resolver r{track, targetNames, map, strict, diag, TargetIndex{targetNames}, {}, {}};
    if (auto ok = r.checkMapTargets(); !ok) return ok.error();
    std::set<size_t> driven;
    for (const auto& cue : track.cues) {
        if (r.out.poses.count(cue.value)) continue;
        auto p = r.pose(cue.value);
        if (!p) return p.error();
        for (const auto& [t, w] : p.value()) driven.insert(t);
        r.out.poses[cue.value] = std::move(p.value());
    }
    r.out.driven.assign(driven.begin(), driven.end());
    r.out.missingTargets.assign(r.missing.begin(), r.missing.end());
    if (!r.out.missingTargets.empty())
        diag.warnings.push_back({track.file, 0,
                                 std::to_string(r.out.missingTargets.size()) +
                                     " ARKit targets of the built-in viseme mixes are not in the rig (their share "
                                     "dropped): " + list(r.out.missingTargets)});
    if (r.out.driven.empty())
        return Error{ErrorKind::Input, track.file, track.cues.empty() ? 0 : track.cues[0].line,
                     "the speech drives no target of the rig: it has no viseme_* targets and none of the ARKit "
                     "targets the viseme mixes use",
                     "map the visemes onto the rig's targets with {speechMap} (docs/speech.md)"};
    return r.out;
}

}  // namespace morphkit
