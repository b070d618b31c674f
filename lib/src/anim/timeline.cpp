// Timeline files: JSON text -> schema check (valijson, schema/timeline.schema.json compiled in)
// -> semantic check against the rig's target names -> Timeline (keys in seconds, one weight per target).
// Every error names the file and the JSON pointer of the offending value, and shows the value.
#include "morphkit/morphkit.hpp"

#include "timeline_schema.hpp"
#include "io/json_input.hpp"

#include <nlohmann/json.hpp>
#include <valijson/schema.hpp>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include "io/input.hpp"

namespace morphkit {
namespace {

using json = nlohmann::json;

const char* const kSeeDocs = "see docs/timeline.md (the schema is schema/timeline.schema.json)";

// RFC 6901: '~' -> "~0", '/' -> "~1".
std::string pointerToken(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
}

std::string child(const std::string& pointer, const std::string& token) { return pointer + "/" + pointerToken(token); }
std::string child(const std::string& pointer, size_t index) { return pointer + "/" + std::to_string(index); }

using jsonin::lineColumn;
using jsonin::shortDump;

std::string frameText(double frame) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", frame);
    return buf;
}

Error problem(const std::string& path, const std::string& pointer, const json& value, const std::string& what,
              const std::string& advice = kSeeDocs) {
    return Error{ErrorKind::Input, path, 0,
                 (pointer.empty() ? std::string("/") : pointer) + ": " + what + " (value: " + shortDump(value) + ")",
                 advice};
}

Result<json> parseJson(const std::string& text, const std::string& path, const Limits& limits) {
    return jsonin::parseText(text, path, limits, kSeeDocs);
}

// The embedded schema, parsed once (a function-local static: thread-safe initialisation).
const valijson::Schema& compiledSchema() {
    static const std::unique_ptr<valijson::Schema> schema = jsonin::compileSchema(kTimelineSchema);
    return *schema;
}

Result<Unit> validateAgainstSchema(const json& doc, const std::string& path) {
    jsonin::SchemaViolation v;
    if (!jsonin::firstViolation(compiledSchema(), doc, v)) return Unit{};
    std::string what = v.description;
    if (!what.empty() && what.back() == '.') what.pop_back();
    std::string advice = kSeeDocs;
    if (v.pointer.size() >= 14 && v.pointer.compare(v.pointer.size() - 14, 14, "/interpolation") == 0)
        advice = "interpolation is one of step, linear, hermite, catmull-rom, cubic";
    return problem(path, v.pointer, v.value, "does not match the timeline schema: " + what, advice);
}

// --- semantic resolution -------------------------------------------------------------------------

struct Resolver {
    const std::string& path;
    const std::vector<std::string>& names;
    const Limits& limits;
    std::map<std::string, size_t> index;  // target name -> position
    // The clip being resolved: the targets it owns ("targets"; null: any), and those its poses name.
    const std::set<size_t>* owned = nullptr;
    std::set<size_t>* named = nullptr;

    std::string targetList() const {
        std::string out;
        for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
        return names.empty() ? "the build has no targets" : "targets: " + out;
    }

    Result<size_t> target(const std::string& name, const std::string& pointer, const json& value) const {
        const auto it = index.find(name);
        if (it == index.end()) return problem(path, pointer, value, "unknown target '" + name + "'", targetList());
        if (owned && !owned->count(it->second))
            return problem(path, pointer, value, "target '" + name + "' is not among the clip's \"targets\"",
                           "add it to \"targets\", or leave it to the clip that owns it (docs/pointer.md)");
        if (named) named->insert(it->second);
        return it->second;
    }

    // A pose object {name: weight} or a target name (that target at 1); absent = all zeros.
    Result<std::vector<double>> pose(const json* v, const std::string& pointer) const {
        std::vector<double> w(names.size(), 0.0);
        if (!v) return w;
        if (v->is_string()) {
            auto t = target(v->get<std::string>(), pointer, *v);
            if (!t) return t.error();
            w[t.value()] = 1.0;
            return w;
        }
        for (const auto& [name, weight] : v->items()) {
            auto t = target(name, child(pointer, name), weight);
            if (!t) return t.error();
            w[t.value()] = weight.get<double>();
            if (!(std::abs(w[t.value()]) <= FLT_MAX))  // glTF stores weights and tangents as float
                return problem(path, child(pointer, name), weight, "too large for a float weight",
                               "weights are usually within [0, 1]");
        }
        return w;
    }
};

const json* member(const json& obj, const char* name) {
    const auto it = obj.find(name);
    return it == obj.end() ? nullptr : &*it;
}

// A key time glTF can store as float seconds (NaN and infinity excluded).
bool inFloatRange(double seconds) { return std::fabs(seconds) <= FLT_MAX; }

// The first key not after its predecessor, 0 when every key is. Compared as the float seconds
// glTF stores, not just as written, so two keys can never collapse into one.
size_t firstNotIncreasing(const TimelineClip& clip) {
    for (size_t k = 1; k < clip.keys.size(); ++k)
        if (!(keyTime(clip.keys[k].time) > keyTime(clip.keys[k - 1].time))) return k;
    return 0;
}

Result<TimelineKey> keyOf(const Resolver& r, const json& key, const std::string& pointer, Curve curve, double fps) {
    TimelineKey out;
    if (const json* f = member(key, "frame")) out.frame = f->get<double>(), out.time = out.frame / fps;
    else out.time = key["time"].get<double>(), out.frame = out.time * fps;
    if (!inFloatRange(out.time)) {
        const char* field = member(key, "frame") ? "frame" : "time";
        return problem(r.path, child(pointer, field), key[field],
                       "is " + frameText(out.time) + " s at " + frameText(fps) + " fps, beyond the float seconds "
                       "glTF stores (3.4e38)",
                       "give key times within the float range (check \"fps\")");
    }
    auto w = r.pose(member(key, "weights"), child(pointer, "weights"));
    if (!w) return w.error();
    out.weights = std::move(w.value());
    for (const char* name : {"slope", "in", "out"})
        if (curve != Curve::Cubic && member(key, name))
            return problem(r.path, child(pointer, name), key[name],
                           "tangents apply to \"interpolation\": \"cubic\" only",
                           "remove them, or make the clip cubic");
    if (curve != Curve::Cubic) return out;
    auto slope = r.pose(member(key, "slope"), child(pointer, "slope"));
    if (!slope) return slope.error();
    out.inSlope = out.outSlope = slope.value();
    // "in" / "out" override "slope" only for the targets they name.
    for (auto [name, dest] : {std::pair{"in", &out.inSlope}, std::pair{"out", &out.outSlope}}) {
        const json* side = member(key, name);
        if (!side) continue;
        auto given = r.pose(side, child(pointer, name));
        if (!given) return given.error();
        for (const auto& [target, value] : side->items()) (*dest)[r.index.at(target)] = value.get<double>();
    }
    return out;
}

Result<Unit> checkKeyCount(const Resolver& r, size_t keys, const std::string& pointer, const std::string& clip) {
    if (keys <= r.limits.maxKeys) return Unit{};
    return Error{ErrorKind::Input, r.path, 0,
                 pointer + ": clip '" + clip + "' has " + std::to_string(keys) + " keys, more than the limit of " +
                     std::to_string(r.limits.maxKeys),
                 "split the clip, or raise the limit with {maxKeys} if it is genuine (docs/limits.md)"};
}

Result<TimelineClip> keysClip(const Resolver& r, const json& clipJson, const std::string& pointer, TimelineClip clip) {
    for (const char* name : {"from", "start"})
        if (member(clipJson, name))
            return problem(r.path, child(pointer, name), clipJson[name], "\"" + std::string(name) +
                           "\" applies to \"sequence\" clips only", "give the first key the starting pose instead");
    const json& keys = clipJson["keys"];
    const std::string keysPointer = child(pointer, "keys");
    if (auto ok = checkKeyCount(r, keys.size(), keysPointer, clip.name); !ok) return ok.error();
    for (size_t k = 0; k < keys.size(); ++k) {
        auto key = keyOf(r, keys[k], child(keysPointer, k), clip.curve, clip.fps);
        if (!key) return key.error();
        clip.keys.push_back(std::move(key.value()));
    }
    if (const size_t k = firstNotIncreasing(clip)) {
        const char* field = keys[k].contains("time") ? "time" : "frame";
        return problem(r.path, child(child(keysPointer, k), field), keys[k][field],
                       "keys must be strictly increasing in time: this key is not after the previous one (frame " +
                           frameText(clip.keys[k - 1].frame) + ")",
                       "list keys in time order, each later than the one before");
    }
    return clip;
}

TimelineKey poseKey(double frame, double fps, const std::vector<double>& weights, Curve curve) {
    TimelineKey key{frame / fps, frame, weights, {}, {}};
    if (curve == Curve::Cubic) key.inSlope = key.outSlope = std::vector<double>(weights.size(), 0.0);
    return key;
}

// from (or neutral) at `start`; each step: blend to `to` over `frames`, then hold it `hold` frames.
Result<TimelineClip> sequenceClip(const Resolver& r, const json& clipJson, const std::string& pointer, TimelineClip clip) {
    auto from = r.pose(member(clipJson, "from"), child(pointer, "from"));
    if (!from) return from.error();
    double frame = clipJson.value("start", 0.0);
    clip.keys.push_back(poseKey(frame, clip.fps, from.value(), clip.curve));
    const json& steps = clipJson["sequence"];
    // Each step makes one key (two with a hold): refuse before making them when even one each is too many.
    if (auto ok = checkKeyCount(r, 1 + steps.size(), child(pointer, "sequence"), clip.name); !ok) return ok.error();
    for (size_t s = 0; s < steps.size(); ++s) {
        const std::string stepPointer = child(child(pointer, "sequence"), s);
        auto to = r.pose(&steps[s]["to"], child(stepPointer, "to"));
        if (!to) return to.error();
        frame += steps[s]["frames"].get<double>();
        clip.keys.push_back(poseKey(frame, clip.fps, to.value(), clip.curve));
        const double hold = steps[s].value("hold", 0.0);
        if (hold > 0) {
            frame += hold;
            clip.keys.push_back(poseKey(frame, clip.fps, to.value(), clip.curve));
        }
    }
    if (auto ok = checkKeyCount(r, clip.keys.size(), child(pointer, "sequence"), clip.name); !ok) return ok.error();
    for (const auto& key : clip.keys)
        if (!inFloatRange(key.time))
            return problem(r.path, child(pointer, "sequence"), clipJson["sequence"],
                           "reaches " + frameText(key.time) + " s at " + frameText(clip.fps) +
                               " fps, beyond the float seconds glTF stores (3.4e38)",
                           "shorten the sequence (check \"fps\" and \"start\")");
    // Frames and holds are > 0 by the schema; only float rounding of huge frame numbers can collide.
    if (firstNotIncreasing(clip))
        return problem(r.path, child(pointer, "sequence"), clipJson["sequence"],
                       "sequence frames are too large to tell its keys apart as float seconds", kSeeDocs);
    return clip;
}

const char* const kCaptureFields[] = {"captureMap", "captureFormat", "fit", "fitTolerance", "trim",
                                      "timecodeFps", "fps", "strict"};
// What a "capture" clip alone takes, and a "speech" clip alone (fit, fitTolerance, strict: both).
const char* const kTakeOnlyFields[] = {"captureMap", "captureFormat", "trim", "timecodeFps", "fps"};
const char* const kSpeechFields[] = {"speechFormat", "speechMap", "speechAttack", "speechRelease", "over"};

// A "capture" clip: its take and map resolved against the timeline's folder (inside it unless
// limits.allowOutsidePaths), its fields as CaptureOptions. The take is read at build time.
Result<TimelineCapture> captureClip(const Resolver& r, const json& cj, const std::string& pointer, size_t position,
                                    const std::string& name) {
    const std::string dir = std::filesystem::path(r.path).parent_path().string();
    auto resolved = [&](const char* field) -> Result<std::string> {
        auto p = resolveInside(cj[field].get<std::string>(), dir, dir, r.limits.allowOutsidePaths, r.path);
        if (!p) {
            Error e = p.error();
            e.message = child(pointer, field) + ": " + e.message;
            return e;
        }
        return p;
    };
    TimelineCapture capture;
    capture.position = position;
    capture.name = name;
    capture.speech = cj.contains("speech");
    auto take = resolved(capture.speech ? "speech" : "capture");
    if (!take) return take.error();
    capture.path = take.value();
    CaptureOptions& o = capture.options;
    if (capture.speech) {
        for (const char* f : kTakeOnlyFields)
            if (member(cj, f))
                return problem(r.path, child(pointer, f), cj[f], "\"" + std::string(f) + "\" applies to \"capture\" clips only",
                               kSeeDocs);
        SpeechOptions& s = capture.speechOptions;
        if (member(cj, "speechMap")) {
            auto map = resolved("speechMap");
            if (!map) return map.error();
            s.mapPath = map.value();
        }
        s.format = *speechFormatFromName(cj.value("speechFormat", "auto"));  // the schema's enum
        s.attack = cj.value("speechAttack", s.attack);
        s.release = cj.value("speechRelease", s.release);
        capture.over = cj.value("over", "");
    } else {
        for (const char* f : kSpeechFields)
            if (member(cj, f))
                return problem(r.path, child(pointer, f), cj[f], "\"" + std::string(f) + "\" applies to \"speech\" clips only",
                               kSeeDocs);
    }
    if (member(cj, "captureMap")) {
        auto map = resolved("captureMap");
        if (!map) return map.error();
        o.mapPath = map.value();
    }
    o.format = *captureFormatFromName(cj.value("captureFormat", "auto"));  // the schema's enums
    o.fit = *fitModeFromName(cj.value("fit", "hermite"));
    o.tolerance = cj.value("fitTolerance", o.tolerance);
    o.timecodeFps = cj.value("timecodeFps", o.timecodeFps);
    o.fps = cj.value("fps", 0.0);
    o.strict = cj.value("strict", false);
    if (member(cj, "trim")) {
        o.trim = true, o.trimStart = cj["trim"][0].get<double>(), o.trimEnd = cj["trim"][1].get<double>();
        if (!(o.trimEnd > o.trimStart))
            return problem(r.path, child(pointer, "trim"), cj["trim"], "trim [start, end] needs end > start", kSeeDocs);
    }
    return capture;
}

Result<Timeline> resolve(const json& doc, const std::string& path, const std::vector<std::string>& targetNames,
                         const Limits& limits) {
    Resolver r{path, targetNames, limits, {}};
    for (size_t i = 0; i < targetNames.size(); ++i) r.index[targetNames[i]] = i;
    Timeline timeline;
    timeline.fps = doc.value("fps", Timeline{}.fps);
    std::set<std::string> seen;
    const json& clips = doc["clips"];
    for (size_t c = 0; c < clips.size(); ++c) {
        const std::string pointer = child("/clips", c);
        const json& cj = clips[c];
        TimelineClip clip;
        clip.name = cj["name"].get<std::string>();
        if (cj.contains("interpolation"))  // keys and sequence clips (the schema's enum); capture clips fit theirs
            clip.curve = *curveFromName(cj["interpolation"].get<std::string>());
        clip.fps = timeline.fps;
        if (!seen.insert(clip.name).second)
            return problem(path, child(pointer, "name"), cj["name"], "duplicate clip name",
                           "each clip becomes a glTF animation and needs its own name");
        if (cj.contains("capture") || cj.contains("speech")) {
            if (member(cj, "targets"))
                return problem(path, child(pointer, "targets"), cj["targets"],
                               "\"targets\" applies to keys and sequence clips: a capture or speech clip owns "
                               "the targets its take or cues drive", "leave it out, or map channels away with a capture map");
            auto capture = captureClip(r, cj, pointer, c, clip.name);
            if (!capture) return capture.error();
            timeline.captures.push_back(std::move(capture.value()));
            continue;
        }
        for (const char* name : kCaptureFields)
            if (member(cj, name))
                return problem(path, child(pointer, name), cj[name],
                               "\"" + std::string(name) + "\" applies to \"capture\" clips only", kSeeDocs);
        for (const char* name : kSpeechFields)
            if (member(cj, name))
                return problem(path, child(pointer, name), cj[name],
                               "\"" + std::string(name) + "\" applies to \"speech\" clips only", kSeeDocs);
        std::set<size_t> owned, named;
        if (const json* t = member(cj, "targets")) {
            for (size_t k = 0; k < t->size(); ++k) {
                auto i = r.target((*t)[k].get<std::string>(), child(child(pointer, "targets"), k), (*t)[k]);
                if (!i) return i.error();
                owned.insert(i.value());
            }
            r.owned = &owned;
        }
        r.named = &named;
        auto made = cj.contains("keys") ? keysClip(r, cj, pointer, std::move(clip))
                                        : sequenceClip(r, cj, pointer, std::move(clip));
        r.owned = nullptr, r.named = nullptr;
        if (!made) return made.error();
        // What the clip owns: "targets", else every target its poses name (an explicit 0 too).
        const std::set<size_t>& own = member(cj, "targets") ? owned : named;
        made.value().targets.assign(own.begin(), own.end());
        timeline.clips.push_back(std::move(made.value()));
    }
    return timeline;
}

}  // namespace

const char* timelineSchemaText() { return kTimelineSchema; }

Result<Unit> checkTimelineSchema(const std::string& text, const std::string& path, const Limits& limits) {
    auto doc = parseJson(text, path, limits);
    if (!doc) return doc.error();
    return validateAgainstSchema(doc.value(), path);
}

Result<Timeline> parseTimeline(const std::string& text, const std::string& path,
                               const std::vector<std::string>& targetNames, const Limits& limits) {
    auto doc = parseJson(text, path, limits);
    if (!doc) return doc.error();
    if (auto ok = validateAgainstSchema(doc.value(), path); !ok) return ok.error();
    return resolve(doc.value(), path, targetNames, limits);
}

Result<Timeline> loadTimeline(const std::string& path, const std::vector<std::string>& targetNames,
                              const Limits& limits) {
    // A regular file of bounded size: /dev/zero or a FIFO is refused before any byte is read.
    auto text = readInputText(path, limits.maxSideFileBytes);
    if (!text) return text.error();
    return parseTimeline(text.value(), path, targetNames, limits);
}

}  // namespace morphkit
