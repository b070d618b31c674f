// Capture readers: Live Link Face / ARKit CSV, generic CSV and Audio2Face JSON -> CaptureTake
// (per channel: name and values; per row: seconds from the first row). Columns are found by their
// header name, never by position. Every error names the file, the line (row) and the column.
// The CSV splitter is hand-written: no CSV library is packaged for Debian 12, and the takes are
// numbers under one header row (RFC 4180 quoting is honoured within a line).
#include "morphkit/morphkit.hpp"
#include "io/name_table.hpp"
#include "io/json_input.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cstdint>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include "io/input.hpp"

namespace morphkit {
namespace {

using json = nlohmann::json;

constexpr std::array<std::pair<CaptureFormat, const char*>, 4> kFormatNames{{
    {CaptureFormat::Auto, "auto"},
    {CaptureFormat::LiveLinkFace, "livelinkface"},
    {CaptureFormat::Csv, "csv"},
    {CaptureFormat::Audio2Face, "a2f"},
}};

// Live Link Face's head and eye rotations (radians): a skeleton's data, not morph weights.
const std::set<std::string> kRotationColumns{"headyaw",     "headpitch",    "headroll",    "lefteyeyaw",
                                             "lefteyepitch", "lefteyeroll", "righteyeyaw", "righteyepitch",
                                             "righteyeroll"};

std::string lower(std::string s) {
    for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string trimmed(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t");
    if (a == std::string::npos) return {};
    const size_t b = s.find_last_not_of(" \t");
    return s.substr(a, b - a + 1);
}

std::string shortText(const std::string& s) { return s.size() > 40 ? s.substr(0, 37) + "..." : s; }

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

Error inputError(const std::string& file, int line, const std::string& what, const std::string& advice) {
    return Error{ErrorKind::Input, file, line, what, advice};
}

const char* const kSeeDocs = "see docs/capture.md for the formats morphkit reads";

// A finite number filling the whole cell; nullopt otherwise (empty, text, nan, inf, 1e400).
std::optional<double> parseNumber(const std::string& cell) {
    const std::string s = trimmed(cell);
    if (s.empty()) return std::nullopt;
    const char* first = s.data() + (s[0] == '+' ? 1 : 0);
    double v = 0;
    const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

// One CSV record within a line: fields split at commas outside double quotes ("" is a quote).
// Stops after `cap` fields (the caller refuses that many): a hostile line cannot allocate millions.
std::vector<std::string> splitCsv(const std::string& line, size_t cap) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size() && fields.size() <= cap; ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
            else if (c == '"') quoted = false;
            else fields.back() += c;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            if (fields.size() == cap) {
                fields.emplace_back();
                break;
            }
            fields.emplace_back();
        } else {
            fields.back() += c;
        }
    }
    return fields;
}

struct CsvLine {
    int line = 0;  // 1-based
    std::vector<std::string> fields;
};

// The non-blank lines of a text as records, one at a time (a take is never held split in memory);
// a UTF-8 byte order mark and CR line ends are dropped.
struct CsvReader {
    const std::string& text;
    size_t start = 0;
    int line = 1;

    explicit CsvReader(const std::string& t) : text(t), start(t.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0) {}

    // The next record, split into at most cap + 1 fields.
    std::optional<CsvLine> next(size_t cap) {
        while (start <= text.size()) {
            size_t end = text.find('\n', start);
            if (end == std::string::npos) end = text.size();
            std::string s = text.substr(start, end - start);
            if (!s.empty() && s.back() == '\r') s.pop_back();
            start = end + 1;
            const int at = line++;
            if (s.find_first_not_of(" \t") != std::string::npos) return CsvLine{at, splitCsv(s, cap)};
        }
        return std::nullopt;
    }
};

// HH:MM:SS:FF.fff (';' before FF for drop-frame) -> seconds, FF counted at `fps`.
std::optional<double> parseTimecode(const std::string& cell, double fps) {
    std::string s = trimmed(cell);
    std::replace(s.begin(), s.end(), ';', ':');
    std::array<double, 4> parts{};
    size_t at = 0;
    for (int i = 0; i < 4; ++i) {
        const size_t colon = i < 3 ? s.find(':', at) : s.size();
        if (colon == std::string::npos) return std::nullopt;
        const auto v = parseNumber(s.substr(at, colon - at));
        if (!v || *v < 0 || (i < 3 && *v != std::floor(*v))) return std::nullopt;
        parts[size_t(i)] = *v;
        at = colon + 1;
    }
    if (parts[1] >= 60 || parts[2] >= 60 || parts[3] >= fps) return std::nullopt;
    return (parts[0] * 60 + parts[1]) * 60 + parts[2] + parts[3] / fps;
}

// Rows per second: the mean rate, an integer when it is one (to rounding).
double estimateFps(const std::vector<double>& times) {
    if (times.size() < 2 || !(times.back() > times.front())) return 0;
    const double rate = double(times.size() - 1) / (times.back() - times.front());
    if (std::abs(rate - std::round(rate)) <= 1e-6 * rate) return std::round(rate);
    return std::round(rate * 1000) / 1000;
}

// The rows' times, shifted to start at 0, strictly increasing as the float seconds glTF stores.
Result<Unit> finishTimes(CaptureTake& take, const std::string& timeColumn) {
    if (take.times.empty())
        return inputError(take.file, take.lines.empty() ? 1 : take.lines[0], "the take has no rows (an empty take)",
                          "export the take again; a clip needs at least 2 rows");
    if (take.times.size() < 2)
        return inputError(take.file, take.lines[0], "the take has a single row; a clip needs at least 2", kSeeDocs);
    take.startTime = take.times.front();
    for (auto& t : take.times) t -= take.startTime;
    // glTF stores key times as float seconds: beyond 3.4e38 s a time would be clamped, not kept.
    for (size_t j = 0; j < take.times.size(); ++j)
        if (!(take.times[j] <= FLT_MAX))
            return inputError(take.file, take.lines[j],
                              "column '" + timeColumn + "': data row " + std::to_string(j + 1) + " is " +
                                  num(take.times[j]) + " s after the first row, beyond the float seconds glTF "
                                  "stores (3.4e38)",
                              "check the time column (and {fps} for a frame column)");
    for (size_t j = 1; j < take.times.size(); ++j)
        if (!(keyTime(take.times[j]) > keyTime(take.times[j - 1])))
            return inputError(take.file, take.lines[j],
                              "column '" + timeColumn + "': data row " + std::to_string(j + 1) + " is at " +
                                  num(take.times[j] + take.startTime) + " s, not after the previous row (" +
                                  num(take.times[j - 1] + take.startTime) +
                                  " s): times must strictly increase (duplicate or out-of-order row)",
                              "remove the duplicate rows or sort the take by time");
    if (take.fps <= 0) take.fps = estimateFps(take.times);
    return Unit{};
}

struct CsvLayout {
    int timeColumn = -1;  // 0-based
    bool timecode = false;
    bool frames = false;
    std::vector<int> channelColumns;
};

Result<CsvLayout> csvLayout(const CaptureTake& take, const std::vector<std::string>& header, int headerLine,
                            Diagnostics& diag) {
    CsvLayout layout;
    std::map<std::string, int> seen;
    int frameColumn = -1;
    for (size_t c = 0; c < header.size(); ++c) {
        const std::string name = trimmed(header[c]), key = lower(name);
        if (name.empty())
            return inputError(take.file, headerLine, "column " + std::to_string(c + 1) + " has no name in the header",
                              "every column needs a name: the channels are found by name");
        if (!seen.emplace(name, int(c)).second)
            return inputError(take.file, headerLine,
                              "column '" + name + "' appears twice (columns " + std::to_string(seen[name] + 1) +
                                  " and " + std::to_string(c + 1) + ")",
                              "rename or remove one: a channel must be found by its name alone");
        if (take.format == CaptureFormat::LiveLinkFace && key == "timecode") layout.timeColumn = int(c);
        else if (take.format == CaptureFormat::Csv && key == "time") layout.timeColumn = int(c);
        else if (take.format == CaptureFormat::Csv && key == "frame") frameColumn = int(c);
        else if (take.format == CaptureFormat::LiveLinkFace && key == "blendshapecount") continue;
        else if (take.format == CaptureFormat::LiveLinkFace && kRotationColumns.count(key)) continue;
        else layout.channelColumns.push_back(int(c));
    }
    layout.timecode = take.format == CaptureFormat::LiveLinkFace;
    if (layout.timeColumn < 0 && frameColumn >= 0) layout.timeColumn = frameColumn, layout.frames = true;
    else if (frameColumn >= 0) diag.warnings.push_back({take.file, headerLine, "column 'frame' ignored: the 'time' column gives the times"});
    if (layout.timeColumn < 0)
        return inputError(take.file, headerLine,
                          take.format == CaptureFormat::LiveLinkFace ? "no 'Timecode' column in the header"
                                                                     : "no 'time' or 'frame' column in the header",
                          "a generic CSV needs a 'time' column (seconds) or a 'frame' column with {fps}; "
                          "a Live Link Face CSV starts with Timecode,BlendShapeCount");
    return layout;
}

Result<CaptureTake> parseCsv(const std::string& text, CaptureTake take, const CaptureOptions& options,
                             const Limits& limits, Diagnostics& diag) {
    CsvReader reader(text);
    const std::optional<CsvLine> first = reader.next(size_t(std::min<uint64_t>(limits.maxCaptureColumns, SIZE_MAX - 1)));
    if (!first) return inputError(take.file, 1, "the file is empty (no header row)", kSeeDocs);
    if (first->fields.size() > limits.maxCaptureColumns)
        return inputError(take.file, first->line,
                          "the header has more than " + std::to_string(limits.maxCaptureColumns) + " columns",
                          "a capture take has one column per channel (Live Link Face: 63); raise "
                          "{maxCaptureColumns} if yours is genuine (docs/limits.md)");
    const std::vector<std::string>& header = first->fields;
    const int headerLine = first->line;
    auto layout = csvLayout(take, header, headerLine, diag);
    if (!layout) return layout.error();
    const CsvLayout& l = layout.value();
    if (l.frames && !(options.fps > 0))
        return Error{ErrorKind::Usage, take.file, headerLine, "the take has a 'frame' column but no frame rate",
                     "give the frames per second with {fps} (timeline: \"fps\" on the clip)"};
    for (size_t c = 0; c < header.size(); ++c) {
        const std::string key = lower(trimmed(header[c]));
        if (take.format == CaptureFormat::LiveLinkFace && kRotationColumns.count(key))
            take.ignoredColumns.push_back(trimmed(header[c]));
    }
    for (int c : l.channelColumns) take.channels.push_back({trimmed(header[size_t(c)]), c + 1, {}});
    const std::string timeName = trimmed(header[size_t(l.timeColumn)]);
    while (const std::optional<CsvLine> next = reader.next(header.size())) {
        const CsvLine& row = *next;
        if (take.times.size() >= limits.maxKeys)
            return inputError(take.file, row.line,
                              "more than " + std::to_string(limits.maxKeys) + " rows, the limit of keys per clip",
                              "trim the take, or raise {maxKeys} if it is genuine (docs/limits.md)");
        if (row.fields.size() != header.size()) {
            const size_t at = std::min(row.fields.size(), header.size());
            const std::string column = at < header.size() ? trimmed(header[at]) : "(beyond the header)";
            return inputError(take.file, row.line,
                              "ragged row: " + std::string(row.fields.size() > header.size() ? "more than " : "") +
                                  std::to_string(std::min(row.fields.size(), header.size())) + " fields, the header has " +
                                  std::to_string(header.size()) + " (first missing or extra: column " +
                                  std::to_string(at + 1) + " '" + column + "')",
                              "every row needs one value per header column");
        }
        const std::string& tcell = row.fields[size_t(l.timeColumn)];
        const auto t = l.timecode ? parseTimecode(tcell, options.timecodeFps) : parseNumber(tcell);
        if (!t)
            return inputError(take.file, row.line,
                              "column '" + timeName + "': '" + shortText(tcell) + "' is not " +
                                  (l.timecode ? "a timecode HH:MM:SS:FF.fff at " + num(options.timecodeFps) + " fps"
                                              : "a finite number"),
                              l.timecode ? "check {timecodeFps} (the FF field must stay below it)" : kSeeDocs);
        take.times.push_back(l.frames ? *t / options.fps : *t);
        take.lines.push_back(row.line);
        for (size_t k = 0; k < l.channelColumns.size(); ++k) {
            const std::string& cell = row.fields[size_t(l.channelColumns[k])];
            const auto v = parseNumber(cell);
            if (!v || std::abs(*v) > FLT_MAX)
                return inputError(take.file, row.line,
                                  "column '" + take.channels[k].name + "': '" + shortText(cell) +
                                      "' is not a finite number within float range (empty, text, NaN and infinity are refused)",
                                  "every weight cell must be a number");
            take.channels[k].values.push_back(*v);
        }
    }
    if (l.frames) take.fps = options.fps;
    if (auto ok = finishTimes(take, timeName); !ok) return ok.error();
    if (!take.ignoredColumns.empty()) {
        std::string list;
        for (const auto& c : take.ignoredColumns) list += (list.empty() ? "" : ", ") + c;
        diag.warnings.push_back({take.file, headerLine,
                                 "head and eye rotation columns ignored (a morph-target file has no skeleton): " + list});
    }
    return take;
}

// --- Audio2Face JSON ------------------------------------------------------------------------------

using jsonin::lineColumn;

Result<json> parseJsonText(const std::string& text, const std::string& path, const Limits& limits) {
    if (auto ok = checkJsonDepth(text.data(), text.size(), limits.maxJsonDepth, path); !ok) return ok.error();
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        const auto [line, column] = lineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
        return inputError(path, line, "column " + std::to_string(column) + ": not valid JSON: " + e.what(), kSeeDocs);
    } catch (const json::exception& e) {  // a number beyond a double
        return inputError(path, 0, std::string("not valid JSON: ") + e.what(), "weights must be finite numbers");
    }
}

Error a2fError(const std::string& path, const std::string& pointer, const std::string& what) {
    return inputError(path, 0, pointer + ": " + what,
                      "an Audio2Face export has exportFps, numFrames, facsNames[] and weightMat[frame][pose]");
}

Result<Unit> a2fHeader(const json& doc, const std::string& path, size_t& frames, double& fps) {
    if (!doc.is_object()) return a2fError(path, "/", "not a JSON object");
    for (const char* key : {"exportFps", "numFrames", "facsNames", "weightMat"})
        if (!doc.contains(key)) return a2fError(path, "/", std::string("no \"") + key + "\" member");
    const json& f = doc["exportFps"];
    if (!f.is_number() || !(f.get<double>() > 0)) return a2fError(path, "/exportFps", "must be a number > 0 (value: " + f.dump() + ")");
    const json& n = doc["numFrames"];
    if (!n.is_number_unsigned()) return a2fError(path, "/numFrames", "must be a whole number >= 0 (value: " + n.dump() + ")");
    if (!doc["facsNames"].is_array()) return a2fError(path, "/facsNames", "must be an array of pose names");
    if (!doc["weightMat"].is_array()) return a2fError(path, "/weightMat", "must be an array of frames");
    fps = f.get<double>();
    frames = n.get<size_t>();
    if (doc["weightMat"].size() != frames)
        return a2fError(path, "/weightMat", "has " + std::to_string(doc["weightMat"].size()) +
                                                " frames, numFrames says " + std::to_string(frames));
    if (doc.contains("numPoses") && (!doc["numPoses"].is_number_unsigned() ||
                                     doc["numPoses"].get<size_t>() != doc["facsNames"].size()))
        return a2fError(path, "/numPoses", "does not match the " + std::to_string(doc["facsNames"].size()) +
                                               " names of facsNames (value: " + doc["numPoses"].dump() + ")");
    return Unit{};
}

Result<CaptureTake> parseA2f(const std::string& text, CaptureTake take, const Limits& limits) {
    auto parsed = parseJsonText(text, take.file, limits);
    if (!parsed) return parsed.error();
    const json& doc = parsed.value();
    size_t frames = 0;
    double fps = 0;
    if (auto ok = a2fHeader(doc, take.file, frames, fps); !ok) return ok.error();
    if (frames > limits.maxKeys)
        return inputError(take.file, 0, std::to_string(frames) + " frames, more than the limit of " +
                                            std::to_string(limits.maxKeys) + " keys per clip",
                          "trim the take, or raise {maxKeys} if it is genuine (docs/limits.md)");
    const json& names = doc["facsNames"];
    if (names.size() > limits.maxCaptureColumns)
        return a2fError(take.file, "/facsNames", std::to_string(names.size()) + " poses, more than the limit of " +
                                                     std::to_string(limits.maxCaptureColumns) + " ({maxCaptureColumns})");
    std::set<std::string> seen;
    for (size_t p = 0; p < names.size(); ++p) {
        const std::string pointer = "/facsNames/" + std::to_string(p);
        if (!names[p].is_string() || names[p].get<std::string>().empty())
            return a2fError(take.file, pointer, "must be a pose name (value: " + names[p].dump() + ")");
        if (!seen.insert(names[p].get<std::string>()).second)
            return a2fError(take.file, pointer, "pose '" + names[p].get<std::string>() + "' appears twice");
        take.channels.push_back({names[p].get<std::string>(), int(p + 1), {}});
    }
    const json& mat = doc["weightMat"];
    for (size_t k = 0; k < frames; ++k) {
        const std::string rowPointer = "/weightMat/" + std::to_string(k);
        if (!mat[k].is_array() || mat[k].size() != names.size())
            return a2fError(take.file, rowPointer,
                            "frame " + std::to_string(k) + " (ragged row): " +
                                (mat[k].is_array() ? std::to_string(mat[k].size()) + " weights" : "not an array") +
                                ", facsNames has " + std::to_string(names.size()));
        for (size_t p = 0; p < names.size(); ++p) {
            const json& v = mat[k][p];
            if (!v.is_number() || !(std::abs(v.get<double>()) <= FLT_MAX))
                return a2fError(take.file, rowPointer + "/" + std::to_string(p),
                                "frame " + std::to_string(k) + ", pose '" + take.channels[p].name +
                                    "': not a finite number within float range (value: " + shortText(v.dump()) + ")");
            take.channels[p].values.push_back(v.get<double>());
        }
        take.times.push_back(double(k) / fps);
        take.lines.push_back(0);
    }
    take.fps = fps;
    if (auto ok = finishTimes(take, "weightMat"); !ok) return ok.error();
    return take;
}

// auto: JSON when the text starts with '{', Live Link Face when the header has Timecode and
// BlendShapeCount, else generic CSV.
CaptureFormat detectFormat(const std::string& text) {
    const size_t first = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
    if (first != std::string::npos && text[first] == '{') return CaptureFormat::Audio2Face;
    const std::string head = text.substr(0, text.find('\n', first == std::string::npos ? 0 : first));
    const std::optional<CsvLine> header = CsvReader(head).next(64);
    bool timecode = false, count = false;
    if (header)
        for (const auto& f : header->fields) {
            timecode = timecode || lower(trimmed(f)) == "timecode";
            count = count || lower(trimmed(f)) == "blendshapecount";
        }
    return timecode && count ? CaptureFormat::LiveLinkFace : CaptureFormat::Csv;
}

}  // namespace

std::optional<CaptureFormat> captureFormatFromName(const std::string& name) { return valueOfName(kFormatNames, name); }

const char* captureFormatName(CaptureFormat format) { return nameOfValue(kFormatNames, format, "auto"); }

Result<CaptureTake> parseCapture(const std::string& text, const std::string& path, const CaptureOptions& options,
                                 const Limits& limits, Diagnostics& diag) {
    CaptureTake take;
    take.file = path;
    take.format = options.format == CaptureFormat::Auto ? detectFormat(text) : options.format;
    if (take.format == CaptureFormat::Audio2Face) return parseA2f(text, std::move(take), limits);
    return parseCsv(text, std::move(take), options, limits, diag);
}

Result<CaptureTake> trimCapture(const CaptureTake& take, double start, double end) {
    CaptureTake out = take;
    out.times.clear(), out.lines.clear();
    for (auto& c : out.channels) c.values.clear();
    for (size_t j = 0; j < take.times.size(); ++j) {
        if (take.times[j] < start || take.times[j] > end) continue;
        out.times.push_back(take.times[j]);
        out.lines.push_back(take.lines[j]);
        for (size_t c = 0; c < take.channels.size(); ++c) out.channels[c].values.push_back(take.channels[c].values[j]);
    }
    if (out.times.size() < 2)
        return Error{ErrorKind::Usage, take.file, 0,
                     "{trim} " + num(start) + ":" + num(end) + " keeps " + std::to_string(out.times.size()) +
                         " rows of the take (0 s to " + num(take.times.back()) + " s); a clip needs at least 2",
                     "trim times are seconds from the take's first row"};
    const double shift = out.times.front();
    out.startTime += shift;
    for (auto& t : out.times) t -= shift;
    for (size_t j = 1; j < out.times.size(); ++j)  // shifting can only separate float times, but check
        if (!(keyTime(out.times[j]) > keyTime(out.times[j - 1])))
            return Error{ErrorKind::Input, take.file, out.lines[j], "rows too close to tell apart as float seconds",
                         "trim elsewhere"};
    return out;
}

Result<CaptureTake> loadCapture(const std::string& path, const CaptureOptions& options, const Limits& limits,
                                Diagnostics& diag) {
    auto text = readInputText(path, limits.maxSideFileBytes);
    if (!text) return text.error();
    auto take = parseCapture(text.value(), path, options, limits, diag);
    if (!take || !options.trim) return take;
    return trimCapture(take.value(), options.trimStart, options.trimEnd);
}

}  // namespace morphkit
