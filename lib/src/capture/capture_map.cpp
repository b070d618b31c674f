// Capture channel -> morph target mapping: an explicit map file (schema/capture-map.schema.json,
// compiled in and checked with valijson like the timeline schema), then the automatic rules
// (docs/capture.md): names compared without case, separators and prefixes such as `blendShape1.`;
// Left/Right, _L/_R and camelCase L/R suffixes are one side marker; a channel without a side drives
// the rig's _L and _R targets of the same name when the rig splits it (BrowInnerUp -> browInnerUp_L/_R).
#include "morphkit/morphkit.hpp"

#include "capture_map_schema.hpp"
#include "io/json_input.hpp"

#include <nlohmann/json.hpp>
#include <valijson/schema.hpp>

#include <algorithm>
#include <cctype>
#include <memory>
#include <set>
#include "io/input.hpp"

namespace morphkit {
namespace {

using json = nlohmann::json;

const char* const kMapDocs = "see docs/capture.md (the schema is schema/capture-map.schema.json)";

bool endsWithNoCase(const std::string& s, const std::string& suffix) {
    if (s.size() < suffix.size()) return false;
    for (size_t i = 0; i < suffix.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
    return true;
}

std::string alnumLower(const std::string& s) {
    std::string out;
    for (char c : s)
        if (std::isalnum(static_cast<unsigned char>(c))) out += char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::string list(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

using jsonin::shortDump;

const valijson::Schema& compiledSchema() {
    static const std::unique_ptr<valijson::Schema> schema = jsonin::compileSchema(kCaptureMapSchema);
    return *schema;
}

Result<Unit> validateMap(const json& doc, const std::string& path) {
    jsonin::SchemaViolation v;
    if (!jsonin::firstViolation(compiledSchema(), doc, v)) return Unit{};
    return Error{ErrorKind::Input, path, 0,
                 (v.pointer.empty() ? "/" : v.pointer) + ": does not match the capture-map schema: " + v.description +
                     " (value: " + shortDump(v.value) + ")",
                 kMapDocs};
}

CaptureMapEntry entryOf(const json& v) {
    if (v.is_string()) return {v.get<std::string>(), 1.0};
    return {v["target"].get<std::string>(), v.value("gain", 1.0)};
}

Error mapError(const std::string& file, const std::string& what, const std::string& advice) {
    return Error{ErrorKind::Input, file, 0, what, advice};
}

struct Mapper {
    const CaptureTake& take;
    const std::vector<std::string>& targets;
    CaptureMapping mapping;
    std::vector<int> driverOf;  // per target: the channel driving it automatically, -1 none
    std::vector<bool> mapped;   // per target: driven by the map file

    Result<Unit> applyMap(const CaptureMap& map, std::vector<bool>& handled) {
        std::map<std::string, size_t> channelIndex, targetIndex;
        for (size_t c = 0; c < take.channels.size(); ++c) channelIndex[take.channels[c].name] = c;
        for (size_t t = 0; t < targets.size(); ++t) targetIndex[targets[t]] = t;
        const std::string channelsHint = "the take " + take.file + " has channels: " + list(channelNames());
        for (const auto& name : map.ignore) {
            const auto c = channelIndex.find(name);
            if (c == channelIndex.end())
                return mapError(map.file, "/ignore: unknown channel '" + name + "' (not a column of " + take.file + ")",
                                channelsHint);
            handled[c->second] = true;
            mapping.ignoredChannels.push_back(name);
        }
        for (const auto& [name, entries] : map.channels) {
            const auto c = channelIndex.find(name);
            if (c == channelIndex.end())
                return mapError(map.file, "/channels/" + name + ": unknown channel '" + name + "' (not a column of " +
                                              take.file + ")",
                                channelsHint);
            if (handled[c->second])
                return mapError(map.file, "/channels/" + name + ": channel '" + name + "' is also in \"ignore\"",
                                "keep it in one place");
            handled[c->second] = true;
            for (const auto& e : entries) {
                const auto t = targetIndex.find(e.target);
                if (t == targetIndex.end())
                    return mapError(map.file, "/channels/" + name + ": unknown target '" + e.target + "'",
                                    "targets: " + list(targets));
                mapping.drives.push_back({c->second, t->second, e.gain, true});
                mapped[t->second] = true;
            }
        }
        return Unit{};
    }

    std::vector<std::string> channelNames() const {
        std::vector<std::string> names;
        for (const auto& c : take.channels) names.push_back(c.name);
        return names;
    }

    // The automatic rules for channel `c`: the target(s) of the same canonical name, else (for a
    // channel without a side) the rig's left and right targets of that name.
    Result<Unit> autoMap(size_t c, const std::map<std::string, std::vector<size_t>>& byCanon) {
        const std::string canon = canonicalChannelName(take.channels[c].name);
        std::vector<size_t> hits;
        if (const auto it = byCanon.find(canon); it != byCanon.end()) hits = it->second;
        else if (canon.find('|') == std::string::npos)
            for (const char* side : {"|l", "|r"})
                if (const auto s = byCanon.find(canon + side); s != byCanon.end())
                    hits.insert(hits.end(), s->second.begin(), s->second.end());
        for (size_t t : hits) {
            if (mapped[t]) continue;  // the map file drives it: the map wins
            if (driverOf[t] >= 0)
                return mapError(take.file,
                                "channels '" + take.channels[size_t(driverOf[t])].name + "' and '" +
                                    take.channels[c].name + "' both map to target '" + targets[t] +
                                    "' by the automatic rules",
                                "say which drives it with {captureMap} (docs/capture.md)");
            driverOf[t] = int(c);
            mapping.drives.push_back({c, t, 1.0, false});
        }
        return Unit{};
    }
};

}  // namespace

std::string canonicalChannelName(const std::string& name) {
    std::string s = name;
    if (const size_t dot = s.find_last_of(".:"); dot != std::string::npos && dot + 1 < s.size()) s = s.substr(dot + 1);
    std::string side;
    auto cut = [&](size_t n, const char* mark) {
        s = s.substr(0, s.size() - n);
        side = mark;
    };
    if (endsWithNoCase(s, "left") && s.size() > 4) cut(4, "|l");
    else if (endsWithNoCase(s, "right") && s.size() > 5) cut(5, "|r");
    else if (s.size() > 2 && (s[s.size() - 2] == '_' || s[s.size() - 2] == '-') && endsWithNoCase(s, "l")) cut(1, "|l");
    else if (s.size() > 2 && (s[s.size() - 2] == '_' || s[s.size() - 2] == '-') && endsWithNoCase(s, "r")) cut(1, "|r");
    // camelCase side: an upper-case L/R after a lower-case letter (mouthSmileL), never a word's own
    // last letter (mouthRollUpper ends in a lower-case r).
    else if (s.size() > 2 && (s.back() == 'L' || s.back() == 'R') && std::islower(static_cast<unsigned char>(s[s.size() - 2])))
        cut(1, s.back() == 'L' ? "|l" : "|r");
    return alnumLower(s) + side;
}

const char* captureMapSchemaText() { return kCaptureMapSchema; }

Result<CaptureMap> parseCaptureMap(const std::string& text, const std::string& path, const Limits& limits) {
    if (auto ok = checkJsonDepth(text.data(), text.size(), limits.maxJsonDepth, path); !ok) return ok.error();
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::exception& e) {
        return Error{ErrorKind::Input, path, 0, std::string("not valid JSON: ") + e.what(), kMapDocs};
    }
    if (auto ok = validateMap(doc, path); !ok) return ok.error();
    CaptureMap map;
    map.file = path;
    map.automatic = doc.value("auto", true);
    if (doc.contains("ignore")) map.ignore = doc["ignore"].get<std::vector<std::string>>();
    if (doc.contains("channels"))
        for (const auto& [name, v] : doc["channels"].items()) {
            auto& entries = map.channels[name];
            if (v.is_array())
                for (const auto& e : v) entries.push_back(entryOf(e));
            else
                entries.push_back(entryOf(v));
        }
    return map;
}

Result<CaptureMap> loadCaptureMap(const std::string& path, const Limits& limits) {
    auto text = readInputText(path, limits.maxSideFileBytes);
    if (!text) return text.error();
    return parseCaptureMap(text.value(), path, limits);
}

Result<CaptureMapping> mapCapture(const CaptureTake& take, const std::vector<std::string>& targetNames,
                                  const CaptureMap* map, bool strict, Diagnostics& diag) {
    Mapper m{take, targetNames, {}, std::vector<int>(targetNames.size(), -1), std::vector<bool>(targetNames.size())};
    std::vector<bool> handled(take.channels.size(), false);
    if (map)
        if (auto ok = m.applyMap(*map, handled); !ok) return ok.error();
    std::map<std::string, std::vector<size_t>> byCanon;
    for (size_t t = 0; t < targetNames.size(); ++t) byCanon[canonicalChannelName(targetNames[t])].push_back(t);
    if (!map || map->automatic)
        for (size_t c = 0; c < take.channels.size(); ++c)
            if (!handled[c])
                if (auto ok = m.autoMap(c, byCanon); !ok) return ok.error();
    CaptureMapping mapping = std::move(m.mapping);
    std::stable_sort(mapping.drives.begin(), mapping.drives.end(), [](const ChannelDrive& a, const ChannelDrive& b) {
        return a.channel != b.channel ? a.channel < b.channel : a.target < b.target;
    });
    std::vector<bool> driving(take.channels.size()), driven(targetNames.size());
    for (const auto& d : mapping.drives) driving[d.channel] = true, driven[d.target] = true;
    for (size_t c = 0; c < take.channels.size(); ++c)
        if (!driving[c] && !handled[c]) mapping.unmappedChannels.push_back(take.channels[c].name);
    for (size_t t = 0; t < targetNames.size(); ++t)
        if (!driven[t]) mapping.undrivenTargets.push_back(targetNames[t]);
    // An empty clip is never what was meant (docs/capture.md): a take for another rig, or names that
    // follow another convention.
    if (mapping.drives.empty())
        return Error{ErrorKind::Input, take.file, 0,
                     "the take drives no target: none of its " + std::to_string(take.channels.size()) +
                         (take.channels.size() == 1 ? " channel (" : " channels (") +
                         list(mapping.unmappedChannels) +
                         ") maps to one of the rig's " + std::to_string(targetNames.size()) + " targets",
                     "name the channels after the targets (the case and prefix rules of docs/capture.md) or map them "
                     "with {captureMap}"};
    const std::string strictHint = "map them with {captureMap} (\"ignore\" drops a channel on purpose), or leave out {strict}";
    if (!mapping.unmappedChannels.empty()) {
        const size_t n = mapping.unmappedChannels.size();
        const std::string what = std::to_string(n) + (n == 1 ? " capture channel reaches" : " capture channels reach") +
                                 " no target: " + list(mapping.unmappedChannels);
        if (strict) return Error{ErrorKind::Input, take.file, 0, "{strict}: " + what, strictHint};
        diag.warnings.push_back({take.file, 0, what + " (ignored)"});
    }
    if (!mapping.undrivenTargets.empty()) {
        const size_t n = mapping.undrivenTargets.size();
        const std::string what = std::to_string(n) + (n == 1 ? " target is" : " targets are") +
                                 " driven by no channel: " + list(mapping.undrivenTargets);
        if (strict) return Error{ErrorKind::Input, take.file, 0, "{strict}: " + what, strictHint};
        diag.warnings.push_back({take.file, 0, what + " (weight 0 in this clip)"});
    }
    return mapping;
}

std::vector<std::vector<double>> targetCurves(const CaptureTake& take, const CaptureMapping& mapping,
                                              size_t targetCount) {
    std::vector<std::vector<double>> curves(targetCount, std::vector<double>(take.times.size(), 0.0));
    for (const auto& d : mapping.drives)
        for (size_t j = 0; j < take.times.size(); ++j) curves[d.target][j] += d.gain * take.channels[d.channel].values[j];
    return curves;
}

}  // namespace morphkit
