// Speech readers (docs/speech.md): Azure TTS viseme events (a JSON array; IDs, and blend-shape
// frames with FacialExpression), Amazon Polly speech marks (JSON lines) and Rhubarb Lip Sync's TSV,
// JSON and XML -> SpeechTrack (cues on the audio's clock). Every error names the file and the line
// or the JSON pointer. Rhubarb's XML is read by a small strict reader of its one fixed layout
// (below): no XML library is linked, and the file is a flat list of <mouthCue> elements.
#include "morphkit/speech.hpp"
#include "morphkit/morphkit.hpp"

#include "io/json_input.hpp"
#include "io/name_table.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include "io/input.hpp"

namespace morphkit {
namespace {

using json = nlohmann::json;

constexpr std::array<std::pair<SpeechFormat, const char*>, 6> kFormatNames{{
    {SpeechFormat::Auto, "auto"},
    {SpeechFormat::Azure, "azure"},
    {SpeechFormat::Polly, "polly"},
    {SpeechFormat::RhubarbTsv, "rhubarb-tsv"},
    {SpeechFormat::RhubarbJson, "rhubarb-json"},
    {SpeechFormat::RhubarbXml, "rhubarb-xml"},
}};

const char* const kSeeDocs = "see docs/speech.md for the formats morphkit reads";

// Azure's blend-shape frame: the 52 ARKit shapes in Azure's documented order, then 3 rotations.
const char* const kAzureShapes[55] = {
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft", "eyeSquintLeft",
    "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight", "eyeWideRight", "jawForward", "jawLeft", "jawRight", "jawOpen", "mouthClose", "mouthFunnel",
    "mouthPucker", "mouthLeft", "mouthRight", "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft",
    "mouthFrownRight", "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper", "mouthPressLeft", "mouthPressRight",
    "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft", "mouthUpperUpRight", "browDownLeft",
    "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight", "cheekPuff", "cheekSquintLeft",
    "cheekSquintRight", "noseSneerLeft", "noseSneerRight", "tongueOut", "headRoll", "leftEyeRoll", "rightEyeRoll"};
constexpr size_t kAzureWeights = 52, kAzureFrameValues = 55;
constexpr double kAzureFps = 60;       // Azure's blend-shape frame rate
constexpr double kTicksPerSecond = 1e7;  // AudioOffset is in 100-ns ticks
// Polly and Azure give each viseme its start only: the last one lasts this long (seconds). It is
// nearly always silence; 0.1 s is a typical viseme length.
constexpr double kLastCueSeconds = 0.1;

Error inputError(const std::string& file, int line, const std::string& what, const std::string& advice = kSeeDocs) {
    return Error{ErrorKind::Input, file, line, what, advice};
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string trimmed(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return {};
    return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::optional<double> parseNumber(const std::string& cell) {
    const std::string s = trimmed(cell);
    if (s.empty()) return std::nullopt;
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

bool defined(VisemeSet set, const std::string& value) {
    for (const auto& v : visemeValues(set))
        if (v == value) return true;
    return false;
}

std::string valueList(VisemeSet set) {
    std::string out;
    for (const auto& v : visemeValues(set)) out += (out.empty() ? "" : " ") + v;
    return out;
}

// The cue's place in messages: "line N" or the JSON pointer.
std::string where(const SpeechCue& c) { return c.pointer.empty() ? "" : c.pointer + ": "; }

// Checks shared by every format once the cues are read: values of the set, times increasing,
// within the float seconds glTF stores, at least one cue, no more than limits.maxKeys.
Result<Unit> finishCues(SpeechTrack& track, const Limits& limits) {
    if (track.cues.empty() && !track.frames)
        return inputError(track.file, 1, "no viseme events in the file",
                          track.format == SpeechFormat::Polly
                              ? "ask Polly for viseme marks too (--speech-mark-types '[\"viseme\"]')"
                              : "a speech file needs at least one viseme cue; " + std::string(kSeeDocs));
    if (track.cues.size() > limits.maxKeys)
        return inputError(track.file, track.cues[limits.maxKeys].line,
                          std::to_string(track.cues.size()) + " cues, more than the limit of " +
                              std::to_string(limits.maxKeys) + " keys per clip",
                          "split the line, or raise {maxKeys} if it is genuine (docs/limits.md)");
    for (size_t i = 0; i < track.cues.size(); ++i) {
        const SpeechCue& c = track.cues[i];
        if (!defined(track.set, c.value))
            return inputError(track.file, c.line,
                              where(c) + "unknown " + visemeSetName(track.set) + " viseme '" + c.value + "'",
                              std::string("the ") + visemeSetName(track.set) + " values are: " + valueList(track.set) +
                                  " (is {speechFormat} right?)");
        if (!(c.start >= 0) || !(c.end <= FLT_MAX))
            return inputError(track.file, c.line, where(c) + "time " + num(c.start) + " s is negative or beyond the float "
                                                            "seconds glTF stores");
        if (!(c.end > c.start))
            return inputError(track.file, c.line,
                              where(c) + "cue '" + c.value + "' ends at " + num(c.end) + " s, not after its start (" +
                                  num(c.start) + " s): times must increase",
                              "sort the cues by time; each must end after it starts");
        if (i > 0 && c.start < track.cues[i - 1].end - 1e-9)
            return inputError(track.file, c.line,
                              where(c) + "cue '" + c.value + "' starts at " + num(c.start) +
                                  " s, before the previous cue ends (" + num(track.cues[i - 1].end) +
                                  " s): times go backwards",
                              "sort the cues by time");
    }
    return Unit{};
}

// Cues from start times alone (Polly, Azure IDs): each lasts until the next; the last kLastCueSeconds.
void chainEnds(std::vector<SpeechCue>& cues) {
    for (size_t i = 0; i < cues.size(); ++i)
        cues[i].end = i + 1 < cues.size() ? cues[i + 1].start : cues[i].start + kLastCueSeconds;
}

// Chained cues must have strictly increasing starts; names the first that does not.
Result<Unit> checkStarts(const SpeechTrack& track) {
    for (size_t i = 1; i < track.cues.size(); ++i)
        if (!(track.cues[i].start > track.cues[i - 1].start))
            return inputError(track.file, track.cues[i].line,
                              where(track.cues[i]) + "viseme '" + track.cues[i].value + "' at " +
                                  num(track.cues[i].start) + " s is not after the previous one (" +
                                  num(track.cues[i - 1].start) + " s): times go backwards",
                              "keep the events in the order the engine sent them");
    return Unit{};
}

// --- Azure -------------------------------------------------------------------------------------

// A member by its PascalCase (REST, C#) or camelCase (JavaScript SDK) name.
const json* member(const json& o, const char* pascal) {
    if (auto it = o.find(pascal); it != o.end()) return &*it;
    std::string camel = pascal;
    camel[0] = char(std::tolower(static_cast<unsigned char>(camel[0])));
    if (auto it = o.find(camel); it != o.end()) return &*it;
    return nullptr;
}

Error azureError(const std::string& path, const std::string& pointer, const std::string& what) {
    return inputError(path, 0, pointer + ": " + what,
                      "an Azure viseme file is a JSON array of events {AudioOffset (100-ns ticks), VisemeId 0-21, "
                      "Animation}; docs/speech.md");
}

// One event's Animation: {"FrameIndex": n, "BlendShapes": [[55 numbers], ...]}, as a JSON string
// (what the SDK hands over) or an object. Appends the frames to `take` at FrameIndex / 60 s.
Result<Unit> azureFrames(const json& animation, const std::string& pointer, const std::string& path,
                         const Limits& limits, CaptureTake& take) {
    json anim;
    if (animation.is_string()) {
        const std::string text = animation.get<std::string>();
        if (trimmed(text).empty()) return Unit{};
        auto parsed = jsonin::parseText(text, path, limits, kSeeDocs);
        if (!parsed) return azureError(path, pointer, "not valid JSON inside the string: " + parsed.error().message);
        anim = std::move(parsed.value());
    } else {
        anim = animation;
    }
    if (!anim.is_object()) return azureError(path, pointer, "must be {\"FrameIndex\", \"BlendShapes\"}");
    const json* index = member(anim, "FrameIndex");
    const json* shapes = member(anim, "BlendShapes");
    if (!index || !index->is_number_unsigned())
        return azureError(path, pointer + "/FrameIndex", "must be a whole number >= 0");
    if (!shapes || !shapes->is_array()) return azureError(path, pointer + "/BlendShapes", "must be an array of frames");
    const size_t first = index->get<size_t>();
    for (size_t k = 0; k < shapes->size(); ++k) {
        const std::string at = pointer + "/BlendShapes/" + std::to_string(k);
        const json& frame = (*shapes)[k];
        if (!frame.is_array() || frame.size() != kAzureFrameValues)
            return azureError(path, at,
                              "frame " + std::to_string(first + k) + " has " +
                                  (frame.is_array() ? std::to_string(frame.size()) + " values" : "no array") +
                                  ", not 55 (52 ARKit shapes, then headRoll, leftEyeRoll, rightEyeRoll)");
        if (take.times.size() >= limits.maxKeys)
            return azureError(path, at, "more than " + std::to_string(limits.maxKeys) +
                                            " frames, the limit of keys per clip (raise {maxKeys} if genuine)");
        const double t = double(first + k) / kAzureFps;
        if (!take.times.empty() && !(keyTime(t) > keyTime(take.times.back())))
            return azureError(path, at, "frame " + std::to_string(first + k) + " (FrameIndex " + std::to_string(first) +
                                            ") is not after the previous frame: times go backwards");
        for (size_t p = 0; p < kAzureWeights; ++p) {
            const json& v = frame[p];
            if (!v.is_number() || !(std::abs(v.get<double>()) <= FLT_MAX))
                return azureError(path, at + "/" + std::to_string(p),
                                  std::string(kAzureShapes[p]) + ": not a finite number (value: " + jsonin::shortDump(v) + ")");
            take.channels[p].values.push_back(v.get<double>());
        }
        take.times.push_back(t);
        take.lines.push_back(0);
    }
    return Unit{};
}

Result<SpeechTrack> parseAzure(const std::string& text, SpeechTrack track, const Limits& limits, Diagnostics& diag) {
    auto parsed = jsonin::parseText(text, track.file, limits, kSeeDocs);
    if (!parsed) return parsed.error();
    const json& doc = parsed.value();
    if (!doc.is_array()) return azureError(track.file, "", "not a JSON array of viseme events");
    CaptureTake take;
    take.file = track.file;
    take.format = CaptureFormat::Audio2Face;  // a JSON take; its channels are named like ARKit's
    for (size_t p = 0; p < kAzureWeights; ++p) take.channels.push_back({kAzureShapes[p], int(p + 1), {}});
    double lastOffset = 0;
    for (size_t i = 0; i < doc.size(); ++i) {
        const std::string at = "/" + std::to_string(i);
        const json& e = doc[i];
        if (!e.is_object()) return azureError(track.file, at, "an event must be an object");
        const json* offset = member(e, "AudioOffset");
        const json* id = member(e, "VisemeId");
        if (!offset || !offset->is_number() || !(offset->get<double>() >= 0))
            return azureError(track.file, at + "/AudioOffset", "must be a number of 100-ns ticks >= 0");
        if (!id || !id->is_number_integer())
            return azureError(track.file, at + "/VisemeId", "must be a whole number 0-21");
        const double seconds = offset->get<double>() / kTicksPerSecond;
        lastOffset = std::max(lastOffset, seconds);
        track.cues.push_back({seconds, 0, std::to_string(id->get<long long>()), 0, at});
        if (const json* anim = member(e, "Animation"); anim && !anim->is_null())
            if (auto ok = azureFrames(*anim, at + "/Animation", track.file, limits, take); !ok) return ok.error();
    }
    if (auto ok = checkStarts(track); !ok) return ok.error();
    chainEnds(track.cues);
    if (!take.times.empty()) {
        if (take.times.size() < 2) return azureError(track.file, "", "a single blend-shape frame; a clip needs 2");
        const double framesEnd = take.times.back() + 1 / kAzureFps;
        // The frames keep their own clock (FrameIndex / 60 s): say so when they and the audio differ.
        if (std::abs(framesEnd - lastOffset) > 1 / kAzureFps)
            diag.warnings.push_back({track.file, 0,
                                     std::to_string(take.times.size()) + " blend-shape frames last " + num(framesEnd) +
                                         " s at 60 fps, the viseme events " + num(lastOffset) +
                                         " s: the frames are kept at FrameIndex / 60 s"});
        diag.warnings.push_back({track.file, 0,
                                 "blend-shape values headRoll, leftEyeRoll, rightEyeRoll ignored (a morph-target file "
                                 "has no skeleton); the VisemeId events are not used: the frames drive the targets"});
        take.fps = kAzureFps;
        take.startTime = 0;  // the audio's clock: frame k plays at k / 60 s
        track.frames = std::move(take);
    }
    return track;
}

// --- Polly -------------------------------------------------------------------------------------

Result<SpeechTrack> parsePolly(const std::string& text, SpeechTrack track, const Limits& limits) {
    size_t start = 0;
    int line = 0;
    while (start <= text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string s = trimmed(text.substr(start, end - start));
        start = end + 1;
        ++line;
        if (s.empty()) continue;
        auto parsed = jsonin::parseText(s, track.file, limits, kSeeDocs);
        if (!parsed) return inputError(track.file, line, "not a JSON speech mark: " + parsed.error().message);
        const json& m = parsed.value();
        if (!m.is_object() || !m.contains("type") || !m["type"].is_string())
            return inputError(track.file, line, "a speech mark needs a \"type\" (viseme, word, sentence or ssml)");
        const std::string type = m["type"].get<std::string>();
        if (type == "sentence" || type == "word" || type == "ssml") {
            ++track.skippedMarks;
            continue;
        }
        if (type != "viseme")
            return inputError(track.file, line, "unknown speech mark type '" + type + "'",
                              "Polly writes viseme, word, sentence and ssml marks");
        if (!m.contains("time") || !m["time"].is_number() || !m.contains("value") || !m["value"].is_string())
            return inputError(track.file, line, "a viseme mark needs \"time\" (milliseconds) and \"value\"");
        track.cues.push_back({m["time"].get<double>() / 1000.0, 0, m["value"].get<std::string>(), line, ""});
    }
    if (auto ok = checkStarts(track); !ok) return ok.error();
    chainEnds(track.cues);
    return track;
}

// --- Rhubarb -----------------------------------------------------------------------------------

// TSV: "seconds<TAB>shape" per line; each cue runs to the next line's time; the last line marks the
// end of the sound (its shape, X in Rhubarb's output, starts nothing).
Result<SpeechTrack> parseRhubarbTsv(const std::string& text, SpeechTrack track) {
    size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    int line = 0;
    std::vector<SpeechCue> rows;
    while (start <= text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string s = trimmed(text.substr(start, end - start));
        start = end + 1;
        ++line;
        if (s.empty()) continue;
        const size_t tab = s.find('\t');
        if (tab == std::string::npos)
            return inputError(track.file, line, "not 'seconds<TAB>shape': no tab in '" + s.substr(0, 40) + "'");
        const auto t = parseNumber(s.substr(0, tab));
        if (!t) return inputError(track.file, line, "'" + s.substr(0, tab) + "' is not a time in seconds");
        rows.push_back({*t, 0, trimmed(s.substr(tab + 1)), line, ""});
    }
    for (size_t i = 1; i < rows.size(); ++i)
        if (!(rows[i].start > rows[i - 1].start))
            return inputError(track.file, rows[i].line,
                              "time " + num(rows[i].start) + " s is not after the previous line's (" +
                                  num(rows[i - 1].start) + " s): times go backwards",
                              "Rhubarb writes increasing times; sort the lines");
    if (rows.size() == 1)
        return inputError(track.file, rows[0].line, "a single line: the last line marks the end, so there is no cue",
                          "a Rhubarb TSV has one line per cue and a last line at the end time");
    for (size_t i = 0; i + 1 < rows.size(); ++i) {
        rows[i].end = rows[i + 1].start;
        track.cues.push_back(rows[i]);
    }
    if (!rows.empty() && !defined(VisemeSet::Rhubarb, rows.back().value))
        return inputError(track.file, rows.back().line, "unknown Rhubarb shape '" + rows.back().value + "'",
                          "the shapes are: " + valueList(VisemeSet::Rhubarb));
    return track;
}

Result<SpeechTrack> parseRhubarbJson(const std::string& text, SpeechTrack track, const Limits& limits) {
    auto parsed = jsonin::parseText(text, track.file, limits, kSeeDocs);
    if (!parsed) return parsed.error();
    const json& doc = parsed.value();
    auto bad = [&](const std::string& pointer, const std::string& what) {
        return inputError(track.file, 0, pointer + ": " + what,
                          "a Rhubarb JSON file has \"mouthCues\": [{\"start\", \"end\", \"value\"}]; docs/speech.md");
    };
    if (!doc.is_object() || !doc.contains("mouthCues") || !doc["mouthCues"].is_array())
        return bad("/mouthCues", "missing or not an array");
    const json& cues = doc["mouthCues"];
    for (size_t i = 0; i < cues.size(); ++i) {
        const std::string at = "/mouthCues/" + std::to_string(i);
        const json& c = cues[i];
        if (!c.is_object()) return bad(at, "a cue must be an object");
        for (const char* key : {"start", "end"})
            if (!c.contains(key) || !c[key].is_number()) return bad(at + "/" + key, "must be a number of seconds");
        if (!c.contains("value") || !c["value"].is_string()) return bad(at + "/value", "must be a shape letter");
        track.cues.push_back({c["start"].get<double>(), c["end"].get<double>(), c["value"].get<std::string>(), 0, at});
    }
    return track;
}

// Rhubarb's XML, strictly its own layout: <rhubarbResult> ... <mouthCues> then <mouthCue start="s"
// end="s">SHAPE</mouthCue> elements. Not a general XML parser: comments and the metadata are
// skipped, attributes must be double-quoted, the shape text is one letter.
struct XmlScan {
    const std::string& text;
    size_t at = 0;   // lines are counted up to here (positions only move forward)
    int line = 1;
    int lineAt(size_t pos) {
        line += int(std::count(text.begin() + long(at), text.begin() + long(pos), '\n'));
        at = pos;
        return line;
    }
};

std::optional<std::string> attribute(const std::string& tag, const std::string& name) {
    const std::string key = " " + name + "=\"";
    size_t p = tag.find(key);
    if (p == std::string::npos) {
        const std::string alt = "\t" + name + "=\"";
        p = tag.find(alt);
        if (p == std::string::npos) return std::nullopt;
    }
    p += key.size();
    const size_t q = tag.find('"', p);
    if (q == std::string::npos) return std::nullopt;
    return tag.substr(p, q - p);
}

Result<SpeechTrack> parseRhubarbXml(const std::string& text, SpeechTrack track) {
    XmlScan x{text};
    const size_t root = text.find("<rhubarbResult");
    if (root == std::string::npos)
        return inputError(track.file, 1, "no <rhubarbResult> element: not Rhubarb's XML output");
    const size_t list = text.find("<mouthCues", root);
    if (list == std::string::npos) return inputError(track.file, x.lineAt(root), "no <mouthCues> element");
    const size_t listEnd = text.find("</mouthCues>", list);
    if (listEnd == std::string::npos) return inputError(track.file, x.lineAt(list), "<mouthCues> is not closed");
    size_t p = text.find('>', list) + 1;
    while (true) {
        const size_t open = text.find('<', p);
        if (open == std::string::npos || open >= listEnd) break;
        const int line = x.lineAt(open);
        if (text.compare(open, 4, "<!--") == 0) {
            const size_t close = text.find("-->", open);
            if (close == std::string::npos) return inputError(track.file, line, "comment not closed");
            p = close + 3;
            continue;
        }
        if (text.compare(open, 10, "<mouthCue ") != 0 && text.compare(open, 10, "<mouthCue\t") != 0)
            return inputError(track.file, line, "expected <mouthCue start=\"..\" end=\"..\">SHAPE</mouthCue>",
                              "only Rhubarb's own XML layout is read (docs/speech.md)");
        const size_t tagEnd = text.find('>', open);
        if (tagEnd == std::string::npos || tagEnd > listEnd) return inputError(track.file, line, "<mouthCue> tag not closed");
        const std::string tag = text.substr(open, tagEnd - open);
        const auto s = attribute(tag, "start"), e = attribute(tag, "end");
        const auto start = s ? parseNumber(*s) : std::nullopt, end = e ? parseNumber(*e) : std::nullopt;
        if (!start || !end)
            return inputError(track.file, line, "<mouthCue> needs start=\"seconds\" and end=\"seconds\"");
        const size_t close = text.find("</mouthCue>", tagEnd);
        if (close == std::string::npos || close > listEnd) return inputError(track.file, line, "<mouthCue> not closed");
        track.cues.push_back({*start, *end, trimmed(text.substr(tagEnd + 1, close - tagEnd - 1)), line, ""});
        p = close + 11;
    }
    return track;
}

// auto: '[' Azure; '<' Rhubarb XML; '{' Polly when the first line is a mark with "type", else
// Rhubarb JSON; anything else Rhubarb TSV.
SpeechFormat detectFormat(const std::string& text) {
    const size_t bom = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    const size_t at = text.find_first_not_of(" \t\r\n", bom);
    if (at == std::string::npos) return SpeechFormat::RhubarbTsv;
    if (text[at] == '[') return SpeechFormat::Azure;
    if (text[at] == '<') return SpeechFormat::RhubarbXml;
    if (text[at] != '{') return SpeechFormat::RhubarbTsv;
    const std::string line = text.substr(at, text.find('\n', at) - at);
    const json mark = json::parse(line, nullptr, false);
    return mark.is_object() && mark.contains("type") && mark.contains("time") ? SpeechFormat::Polly
                                                                               : SpeechFormat::RhubarbJson;
}

VisemeSet setOf(SpeechFormat format) {
    if (format == SpeechFormat::Azure) return VisemeSet::Azure;
    if (format == SpeechFormat::Polly) return VisemeSet::Polly;
    return VisemeSet::Rhubarb;
}

}  // namespace

std::optional<SpeechFormat> speechFormatFromName(const std::string& name) { return valueOfName(kFormatNames, name); }
const char* speechFormatName(SpeechFormat format) { return nameOfValue(kFormatNames, format, "auto"); }

const char* visemeSetName(VisemeSet set) {
    switch (set) {
        case VisemeSet::Azure: return "azure";
        case VisemeSet::Polly: return "polly";
        case VisemeSet::Rhubarb: return "rhubarb";
        case VisemeSet::Oculus: return "oculus";
    }
    return "oculus";
}

Result<SpeechTrack> parseSpeech(const std::string& text, const std::string& path, SpeechFormat format,
                                const Limits& limits, Diagnostics& diag) {
    SpeechTrack track;
    track.file = path;
    track.format = format == SpeechFormat::Auto ? detectFormat(text) : format;
    track.set = setOf(track.format);
    Result<SpeechTrack> read = Error{};
    switch (track.format) {
        case SpeechFormat::Azure: read = parseAzure(text, std::move(track), limits, diag); break;
        case SpeechFormat::Polly: read = parsePolly(text, std::move(track), limits); break;
        case SpeechFormat::RhubarbJson: read = parseRhubarbJson(text, std::move(track), limits); break;
        case SpeechFormat::RhubarbXml: read = parseRhubarbXml(text, std::move(track)); break;
        default: read = parseRhubarbTsv(text, std::move(track)); break;
    }
    if (!read) return read;
    if (auto ok = finishCues(read.value(), limits); !ok) return ok.error();
    return read;
}

Result<SpeechTrack> loadSpeech(const std::string& path, SpeechFormat format, const Limits& limits, Diagnostics& diag) {
    auto text = readInputText(path, limits.maxSideFileBytes);
    if (!text) return text.error();
    return parseSpeech(text.value(), path, format, limits, diag);
}

}  // namespace morphkit
