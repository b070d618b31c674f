// Rig files (docs/rig.md): JSON text -> schema check (schema/rig.schema.json compiled in) ->
// BuildFileOptions with the rig's operations; and the other way, a build's rig file. Paths are
// relative to the rig file's folder. Errors name the file and the JSON pointer, and show the value.
#include "rig/rig_ops.hpp"

#include "io/json_input.hpp"
#include "rig_schema.hpp"

#include <filesystem>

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
            auto listed = targetsInDir(file(t["dir"]), out.neutral);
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

    void options() {
        if (!doc.contains("options")) return;
        const json& o = doc["options"];
        BuildOptions& b = out.build;
        b.scale = o.value("scale", b.scale);
        if (o.contains("normals")) b.normals = o["normals"] == "none" ? NormalsMode::None : NormalsMode::Auto;
        if (o.contains("sparse"))
            b.sparse = o["sparse"] == "always" ? SparseMode::Always : o["sparse"] == "never" ? SparseMode::Never : SparseMode::Auto;
        b.deltaEpsilon = o.value("deltaEpsilon", b.deltaEpsilon);
        b.threads = o.value("threads", b.threads);
        b.quantize = o.value("quantize", b.quantize);
        b.positionBits = o.value("positionBits", b.positionBits);
        b.positionError = o.value("positionError", b.positionError);
        if (o.contains("morphRounding"))
            b.morphRounding = o["morphRounding"] == "position" ? MorphRounding::Position : MorphRounding::Delta;
        if (o.contains("normalDeltas")) b.clampNormalDeltas = o["normalDeltas"] == "clamp";
        if (o.contains("compress"))
            b.compress = o["compress"] == "meshopt" ? Compression::Meshopt : o["compress"] == "draco" ? Compression::Draco
                                                                                                      : Compression::None;
        b.dropUnusedTexcoords = o.value("dropUnusedTexcoords", b.dropUnusedTexcoords);
        b.mergeMaterials = o.value("mergeMaterials", b.mergeMaterials);
        out.fsync = o.value("fsync", out.fsync);
    }

    Result<Unit> animation() {
        if (!doc.contains("animation")) return Unit{};
        const json& a = doc["animation"];
        ClipInputs& c = out.clips;
        if (a.contains("timeline")) c.timelineFile = file(a["timeline"]);
        c.animation.frames = a.value("frames", 0);
        if (a.contains("timeline") && a.contains("frames"))
            return problem(path, "/animation/frames", a["frames"], "\"frames\" makes its own clips: not with \"timeline\"",
                           "keep one of them");
        c.animation.fps = a.value("fps", c.animation.fps);
        if (a.contains("interpolation")) {
            if (!a.contains("frames"))
                return problem(path, "/animation/interpolation", a["interpolation"],
                               "\"interpolation\" is the curve of \"frames\" clips", "add \"frames\", or remove it");
            c.animation.interpolation = *curveFromName(a["interpolation"].get<std::string>());
        }
        c.animation.bakeFps = a.value("bake", 0.0);
        if (a.contains("captures"))
            for (const auto& take : a["captures"]) c.captures.push_back(file(take));
        if (a.contains("captureMap")) c.capture.mapPath = file(a["captureMap"]);
        if (a.contains("fit")) c.capture.fit = *fitModeFromName(a["fit"].get<std::string>());
        c.capture.tolerance = a.value("fitTolerance", c.capture.tolerance);
        c.clipName = a.value("clipName", "");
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
    r.options();
    if (auto ok = r.animation(); !ok) return ok.error();
    r.operations();
    return std::move(r.out);
}

Result<BuildFileOptions> loadRigFile(const std::string& path, const Limits& limits) {
    auto text = readInputText(path, limits.maxSideFileBytes);
    if (!text) return text.error();
    return parseRigText(text.value(), path, limits);
}

Result<std::string> rigFileText(const BuildFileOptions& o, const std::string& rigPath) {
    auto refuse = [](const std::string& what) -> Result<std::string> {
        return Error{ErrorKind::Usage, "", 0, "--write-rig: a rig file cannot hold " + what,
                     "leave it out, or put it in a timeline file (docs/rig.md lists what a rig file holds)"};
    };
    const CaptureOptions capture;
    if (o.clips.timeline) return refuse("an in-memory timeline");
    if (o.clips.capture.format != capture.format || o.clips.capture.trim || o.clips.capture.strict ||
        o.clips.capture.fps != capture.fps || o.clips.capture.timecodeFps != capture.timecodeFps)
        return refuse("--capture-format, --trim, --strict, --timecode-fps or a capture --fps (use a timeline's "
                      "capture clip instead)");
    if (o.clips.animation.bakeTolerance != AnimationOptions{}.bakeTolerance) return refuse("a bake tolerance");
    if (!o.rig.enabled)
        for (const auto& t : o.targets)
            if (t.name.find('@') != std::string::npos)
                return refuse("the target name '" + t.name + "' without --inbetweens (in a rig file, NAME@W is an in-between)");
    const fs::path dir = fs::u8path(rigPath).parent_path();
    ojson doc = ojson::object();  // members in the order docs/rig.md lists them
    doc["$schema"] = "https://morphkit.dev/schema/rig.schema.json";
    doc["neutral"] = relativeTo(o.neutral, dir);
    if (!o.name.empty()) doc["name"] = o.name;
    ojson targets = ojson::array();
    for (const auto& t : o.targets) {
        const std::string p = relativeTo(t.path, dir);
        if (fs::path(t.path).stem().string() == t.name) targets.push_back(p);
        else targets.push_back({{"name", t.name}, {"path", p}});
    }
    if (!targets.empty()) doc["targets"] = targets;
    const BuildOptions d, &b = o.build;
    ojson opt = ojson::object();
    if (b.scale != d.scale) opt["scale"] = b.scale;
    if (b.normals != d.normals) opt["normals"] = b.normals == NormalsMode::None ? "none" : "auto";
    if (b.sparse != d.sparse) opt["sparse"] = b.sparse == SparseMode::Always ? "always" : b.sparse == SparseMode::Never ? "never" : "auto";
    if (b.deltaEpsilon != d.deltaEpsilon) opt["deltaEpsilon"] = b.deltaEpsilon;
    if (b.threads != d.threads) opt["threads"] = b.threads;
    if (b.quantize != d.quantize) opt["quantize"] = b.quantize;
    if (b.positionBits != d.positionBits) opt["positionBits"] = b.positionBits;
    if (b.positionError != d.positionError) opt["positionError"] = b.positionError;
    if (b.morphRounding != d.morphRounding) opt["morphRounding"] = b.morphRounding == MorphRounding::Position ? "position" : "delta";
    if (b.clampNormalDeltas != d.clampNormalDeltas) opt["normalDeltas"] = b.clampNormalDeltas ? "clamp" : "float";
    if (b.compress != d.compress) opt["compress"] = b.compress == Compression::Meshopt ? "meshopt" : "draco";
    if (b.dropUnusedTexcoords != d.dropUnusedTexcoords) opt["dropUnusedTexcoords"] = b.dropUnusedTexcoords;
    if (b.mergeMaterials != d.mergeMaterials) opt["mergeMaterials"] = b.mergeMaterials;
    if (o.fsync) opt["fsync"] = true;
    if (!opt.empty()) doc["options"] = opt;
    const ClipInputs& c = o.clips;
    const AnimationOptions ad;
    ojson anim = ojson::object();
    if (!c.timelineFile.empty()) anim["timeline"] = relativeTo(c.timelineFile, dir);
    if (c.animation.frames > 0) anim["frames"] = c.animation.frames;
    if (c.animation.fps != ad.fps) anim["fps"] = c.animation.fps;
    if (c.animation.frames > 0 && c.animation.interpolation != ad.interpolation)
        anim["interpolation"] = curveName(c.animation.interpolation);
    if (c.animation.bakeFps > 0) anim["bake"] = c.animation.bakeFps;
    for (const auto& take : c.captures) anim["captures"].push_back(relativeTo(take, dir));
    if (!c.capture.mapPath.empty()) anim["captureMap"] = relativeTo(c.capture.mapPath, dir);
    if (c.capture.fit != capture.fit) anim["fit"] = fitModeName(c.capture.fit);
    if (c.capture.tolerance != capture.tolerance) anim["fitTolerance"] = c.capture.tolerance;
    if (!c.clipName.empty()) anim["clipName"] = c.clipName;
    if (!anim.empty()) doc["animation"] = anim;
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
    if (!ops.empty()) doc["operations"] = ops;
    return doc.dump(2) + "\n";
}

}  // namespace morphkit
