// The report writers (morphkit/reports.hpp): build, inspect, sample and validate, each once.
#include "morphkit/reports.hpp"

#include "morphkit/version.hpp"

#include <nlohmann/json.hpp>

namespace morphkit {
namespace {

// Raised when a member changes meaning or is removed: 2 made "ok" the process result (it was the
// build's alone, so --warnings-as-errors runs said true) and added exitCode, options, captures, rig.
constexpr int kBuildReportVersion = 2;

nlohmann::json inspectJson(const InspectReport& r) {
    nlohmann::json j;
    j["file"] = r.file;
    j["fileBytes"] = r.fileBytes;
    j["generator"] = r.generator;
    j["extensionsUsed"] = r.extensionsUsed;
    j["extensionsRequired"] = r.extensionsRequired;
    j["bytes"] = r.bytesByCategory;
    if (r.quantization)
        j["quantization"] = {{"step", r.quantization->step},
                             {"maxBaseError", r.quantization->maxBaseError},
                             {"maxMorphedError", r.quantization->maxMorphedError}};
    j["meshes"] = nlohmann::json::array();
    for (const auto& m : r.meshes) {
        nlohmann::json jm{{"name", m.name}, {"primitives", nlohmann::json::array()}, {"targets", nlohmann::json::array()}};
        // maxDisplacement includes this node's scale (null: the mesh's own units)
        jm["displacementScaleNode"] = m.scaleNode >= 0 ? nlohmann::json(m.scaleNode) : nlohmann::json(nullptr);
        jm["displacementScale"] = {m.scale[0], m.scale[1], m.scale[2]};
        for (const auto& p : m.primitives)
            jm["primitives"].push_back({{"vertices", p.vertices}, {"triangles", p.triangles}, {"mode", p.mode},
                                        {"material", p.material}, {"attributes", p.attributes},
                                        {"compression", p.compression}});
        for (const auto& t : m.targets) {
            nlohmann::json jt{{"name", t.name}, {"maxDisplacement", t.maxDisplacement}, {"sparse", t.sparse}};
            if (t.origin) {
                jt["derived"] = {{"op", t.origin->op}, {"from", t.origin->from}, {"detail", t.origin->detail}};
                if (t.origin->maxWeightError)
                    jt["derived"]["maxWeightError"] = *t.origin->maxWeightError, jt["derived"]["fitted"] = t.origin->fitted;
            }
            jm["targets"].push_back(jt);
        }
        j["meshes"].push_back(jm);
    }
    j["animations"] = nlohmann::json::array();
    for (const auto& a : r.animations)
        j["animations"].push_back({{"name", a.name}, {"duration", a.duration}, {"keys", a.keys},
                                   {"interpolations", a.interpolations}, {"curve", a.curve}, {"fps", a.fps},
                                   {"channels", a.channels}, {"minWeight", a.minWeight}, {"maxWeight", a.maxWeight},
                                   {"cubicTangents", a.cubicTangents}, {"cubicSlopedKeys", a.cubicSlopedKeys},
                                   {"pointerChannels", a.pointerChannels}, {"otherPointers", a.otherPointers},
                                   {"normalizedOutputs", a.normalizedOutputs}});
    return j;
}

nlohmann::json optionValueJson(const OptionValue& v) {
    return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

nlohmann::json resultJson(const BuildReport& r) {
    nlohmann::json j;
    j["files"] = r.files;
    j["counts"] = {{"vertices", r.vertices}, {"triangles", r.triangles}, {"primitives", r.primitives},
                   {"targets", r.targets}, {"clips", r.clips}};
    j["bytes"] = {{"input", r.inputBytes}, {"output", r.outputBytes}, {"byCategory", r.bytesByCategory}};
    j["quantization"] = nullptr;
    if (r.quantization)
        j["quantization"] = {{"step", r.quantization->step}, {"maxBaseError", r.quantization->maxBaseError},
                             {"maxMorphedError", r.quantization->maxMorphedError}};
    j["captures"] = nlohmann::json::array();
    for (const auto& c : r.captures) {
        j["captures"].push_back({{"file", c.file}, {"clip", c.clip}, {"format", captureFormatName(c.format)},
                                 {"channels", c.channels}, {"targets", c.targets}, {"fit", fitModeName(c.fit.mode)},
                                 {"rows", c.fit.rows}, {"keys", c.fit.keys}, {"maxError", c.fit.maxError},
                                 {"tolerance", c.fit.tolerance}, {"worstTarget", c.worstTarget},
                                 {"worstTime", c.fit.worstTime}});
        // A speech file (docs/speech.md): its format, and its cues in place of channels.
        if (!c.speechFormat.empty()) j["captures"].back()["format"] = c.speechFormat, j["captures"].back()["cues"] = c.cues;
    }
    j["rig"] = nlohmann::json::array();
    for (const auto& op : r.rig)
        j["rig"].push_back({{"op", op.op}, {"source", op.source}, {"targets", op.targets}, {"keys", op.keys},
                            {"maxError", op.maxError}, {"fitted", op.fitted}, {"unmatched", op.unmatched}});
    j["timings"] = {{"read", r.readSeconds}, {"encode", r.encodeSeconds}, {"write", r.writeSeconds}};
    return j;
}

}  // namespace

int exitCodeOf(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::Usage: return 2;
        case ErrorKind::Input: return 3;
        case ErrorKind::Output: return 4;
        case ErrorKind::MissingTool: return 6;
        case ErrorKind::ToolFailed: return 7;
    }
    return 1;
}

const char* errorKindName(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::Usage: return "usage";
        case ErrorKind::Input: return "input";
        case ErrorKind::Output: return "output";
        case ErrorKind::MissingTool: return "missing_tool";
        case ErrorKind::ToolFailed: return "tool_failed";
    }
    return "input";
}

ErrorKind errorKindFromName(const std::string& name) {
    for (ErrorKind k : {ErrorKind::Usage, ErrorKind::Input, ErrorKind::Output, ErrorKind::MissingTool, ErrorKind::ToolFailed})
        if (name == errorKindName(k)) return k;
    return ErrorKind::Input;
}

std::string sampleReportJson(const SampleReport& report) {
    nlohmann::json j{{"file", report.file}, {"clips", nlohmann::json::array()}};
    for (const auto& clip : report.clips)
        j["clips"].push_back({{"name", clip.name}, {"fps", clip.fps}, {"duration", clip.duration},
                              {"targets", clip.columns}, {"times", clip.times}, {"weights", clip.rows}});
    return j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace);  // non-UTF-8 bytes as U+FFFD (inspectReportJson)
}

namespace {

nlohmann::json messagesJson(const std::vector<ValidateMessage>& messages) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& m : messages)
        a.push_back({{"severity", m.severity}, {"code", m.code}, {"where", m.where}, {"message", m.message},
                     {"source", m.source}});
    return a;
}

}  // namespace

std::string validateReportJson(const ValidateReport& report, int exitCode) {
    nlohmann::json files = nlohmann::json::array();
    for (const auto& f : report.files) {
        nlohmann::json refused = nlohmann::json::array();
        for (const auto& e : f.refused)
            refused.push_back({{"file", e.file}, {"line", e.line}, {"message", e.message}, {"advice", e.advice}});
        files.push_back({{"file", f.file}, {"ok", f.ok()}, {"errors", f.errors}, {"warnings", f.warnings},
                         {"infos", f.infos}, {"hints", f.hints}, {"rejected", f.rejected},
                         {"messages", messagesJson(f.messages)}, {"replaced", messagesJson(f.replaced)},
                         {"refused", refused},
                         {"pointerCheck", {{"channels", f.pointerChannels}, {"weightChannels", f.pointerWeightChannels},
                                           {"errors", f.pointerErrors}, {"otherPointers", f.otherPointers}}}});
    }
    nlohmann::json j{{"morphkit", kVersion}, {"validator", report.validatorVersion}, {"ok", exitCode == 0},
                     {"exitCode", exitCode}, {"files", files}};
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// Paths and names need not be UTF-8 (a Linux file name is bytes): the reports write each byte that
// is not UTF-8 as U+FFFD rather than fail (issue 24); the messages on stderr keep the bytes.
std::string inspectReportJson(const InspectReport& report) {
    return inspectJson(report).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string buildReportJson(const BuildReportInput& in) {
    nlohmann::json j{{"reportVersion", kBuildReportVersion}, {"morphkit", kVersion}, {"output", in.output},
                     {"ok", in.exitCode == 0}, {"exitCode", in.exitCode}};
    if (in.request) {
        nlohmann::json options = nlohmann::json::object();
        for (const auto& [key, value] : optionEcho(*in.request)) options[key] = optionValueJson(value);
        j["options"] = options;
    }
    if (in.report) j.update(resultJson(*in.report));
    if (in.error)
        j["error"] = {{"file", in.error->file}, {"line", in.error->line}, {"message", in.error->message},
                      {"advice", in.error->advice}, {"exitCode", exitCodeOf(in.error->kind)}};
    j["warnings"] = nlohmann::json::array();
    for (const auto& w : in.warnings) j["warnings"].push_back({{"file", w.file}, {"line", w.line}, {"message", w.message}});
    if (!j.contains("timings")) j["timings"] = nlohmann::json::object();
    j["timings"]["total"] = in.totalSeconds;
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace morphkit
