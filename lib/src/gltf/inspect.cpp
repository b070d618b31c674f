// `inspect`: what a glTF file holds, for any valid glTF 2.0 file.
#include "build/build_stages.hpp"
#include "compress/meshopt_decode.hpp"
#include "gltf/gltf_model.hpp"
#include "gltf/pointer_read.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include "io/input.hpp"
#include "compress/compress.hpp"

namespace morphkit {
namespace {

// Which part of the file a bufferView serves; the first use found wins.
struct Categories {
    std::vector<std::string> ofView;
    void mark(const tinygltf::Model& model, int accessor, const char* category) {
        if (accessor < 0 || size_t(accessor) >= model.accessors.size()) return;
        const auto& acc = model.accessors[size_t(accessor)];
        markView(acc.bufferView, category);
        if (acc.sparse.isSparse) {
            markView(acc.sparse.indices.bufferView, category);
            markView(acc.sparse.values.bufferView, category);
        }
    }
    void markView(int view, const char* category) {
        if (view >= 0 && size_t(view) < ofView.size() && ofView[size_t(view)].empty()) ofView[size_t(view)] = category;
    }
};

// `stored[v]`: the bytes view v takes in the file, when that differs from the (decoded) model's.
std::map<std::string, size_t> bytesByCategory(const tinygltf::Model& model, const std::vector<size_t>& stored) {
    Categories cat{std::vector<std::string>(model.bufferViews.size())};
    for (const auto& mesh : model.meshes)
        for (const auto& prim : mesh.primitives) {
            // Draco: the bitstream is the base mesh's bytes; the views tinygltf decoded it into are
            // not in the file ("decoded", not counted).
            auto draco = prim.extensions.find("KHR_draco_mesh_compression");
            if (draco != prim.extensions.end() && draco->second.Has("bufferView") &&
                draco->second.Get("bufferView").IsNumber()) {
                cat.markView(draco->second.Get("bufferView").GetNumberAsInt(), "geometry");
                cat.mark(model, prim.indices, "decoded");
                for (const auto& [name, acc] : prim.attributes) cat.mark(model, acc, "decoded");
            }
            cat.mark(model, prim.indices, "geometry");
            for (const auto& [name, acc] : prim.attributes) cat.mark(model, acc, "geometry");
            for (const auto& target : prim.targets)
                for (const auto& [name, acc] : target) cat.mark(model, acc, "targets");
        }
    for (const auto& anim : model.animations)
        for (const auto& s : anim.samplers) {
            cat.mark(model, s.input, "animation");
            cat.mark(model, s.output, "animation");
        }
    for (const auto& image : model.images) cat.markView(image.bufferView, "images");
    std::map<std::string, size_t> bytes{{"geometry", 0}, {"targets", 0}, {"animation", 0}, {"images", 0}, {"other", 0}};
    for (size_t v = 0; v < model.bufferViews.size(); ++v)
        if (cat.ofView[v] != "decoded")
            bytes[cat.ofView[v].empty() ? "other" : cat.ofView[v]] +=
                v < stored.size() ? stored[v] : model.bufferViews[v].byteLength;
    return bytes;
}

// mesh.extras.derivedTargets[name] (docs/rig.md), when the file has it.
std::optional<TargetOrigin> originOf(const tinygltf::Mesh& mesh, const std::string& name) {
    if (!mesh.extras.Has("derivedTargets")) return std::nullopt;
    const auto& all = mesh.extras.Get("derivedTargets");
    if (!all.IsObject() || !all.Has(name) || !all.Get(name).IsObject()) return std::nullopt;
    const auto& o = all.Get(name);
    TargetOrigin out;
    if (o.Has("op") && o.Get("op").IsString()) out.op = o.Get("op").Get<std::string>();
    if (o.Has("detail") && o.Get("detail").IsString()) out.detail = o.Get("detail").Get<std::string>();
    if (o.Has("maxWeightError") && o.Get("maxWeightError").IsNumber())
        out.maxWeightError = o.Get("maxWeightError").GetNumberAsDouble();
    out.fitted = o.Has("curve") && o.Get("curve").IsString() && o.Get("curve").Get<std::string>() == "fitted";
    if (o.Has("from") && o.Get("from").IsArray())
        for (size_t i = 0; i < o.Get("from").ArrayLen(); ++i)
            if (o.Get("from").Get(int(i)).IsString()) out.from.push_back(o.Get("from").Get(int(i)).Get<std::string>());
    return out;
}

// The scale of the first node that uses mesh `index` (1 when none), and that node (-1 when none):
// a quantized file keeps its dequantisation there, so deltas read in grid steps become output units.
glm::dvec3 nodeScaleOf(const tinygltf::Model& model, size_t index, int& node) {
    node = -1;
    for (size_t i = 0; i < model.nodes.size(); ++i)
        if (model.nodes[i].mesh == int(index) && model.nodes[i].scale.size() == 3) {
            node = int(i);
            return {model.nodes[i].scale[0], model.nodes[i].scale[1], model.nodes[i].scale[2]};
        }
    return glm::dvec3(1.0);
}

InspectMesh inspectMesh(const tinygltf::Model& model, const tinygltf::Mesh& mesh, const glm::dvec3& scale) {
    InspectMesh out;
    out.name = mesh.name;
    size_t targets = 0;
    for (const auto& prim : mesh.primitives) {
        InspectPrimitive p;
        p.mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        auto pos = prim.attributes.find("POSITION");
        if (pos != prim.attributes.end() && size_t(pos->second) < model.accessors.size())
            p.vertices = model.accessors[size_t(pos->second)].count;
        const size_t elements = prim.indices >= 0 && size_t(prim.indices) < model.accessors.size()
                                    ? model.accessors[size_t(prim.indices)].count
                                    : p.vertices;
        if (p.mode == TINYGLTF_MODE_TRIANGLES) p.triangles = elements / 3;
        else if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP || p.mode == TINYGLTF_MODE_TRIANGLE_FAN)
            p.triangles = elements >= 2 ? elements - 2 : 0;
        if (prim.material >= 0 && size_t(prim.material) < model.materials.size())
            p.material = model.materials[size_t(prim.material)].name;
        for (const auto& [name, acc] : prim.attributes) p.attributes.push_back(name);
        for (const auto& [name, ext] : prim.extensions) p.compression.push_back(name);
        targets = std::max(targets, prim.targets.size());
        out.primitives.push_back(std::move(p));
    }
    const auto names = targetNamesOf(mesh, targets);
    for (size_t t = 0; t < targets; ++t) {
        InspectTarget it;
        it.name = names[t];
        it.origin = originOf(mesh, it.name);
        for (const auto& prim : mesh.primitives) {
            if (t >= prim.targets.size()) continue;
            auto pos = prim.targets[t].find("POSITION");
            if (pos == prim.targets[t].end()) continue;
            if (size_t(pos->second) < model.accessors.size() && model.accessors[size_t(pos->second)].sparse.isSparse)
                it.sparse = true;
            int comps = 0;
            auto d = readAccessor(model, pos->second, comps);
            if (!d || comps != 3) continue;
            for (size_t i = 0; i + 2 < d.value().size(); i += 3) {
                const double x = d.value()[i] * scale.x, y = d.value()[i + 1] * scale.y, z = d.value()[i + 2] * scale.z;
                it.maxDisplacement = std::max(it.maxDisplacement, std::sqrt(x * x + y * y + z * z));
            }
        }
        out.targets.push_back(std::move(it));
    }
    return out;
}

InspectAnimation inspectAnimation(const tinygltf::Model& model, const tinygltf::Animation& anim) {
    InspectAnimation out;
    out.name = anim.name;
    out.channels = anim.channels.size();
    std::set<std::string> modes;
    for (const auto& s : anim.samplers) {
        modes.insert(s.interpolation.empty() ? "LINEAR" : s.interpolation);
        if (s.input < 0 || size_t(s.input) >= model.accessors.size()) continue;
        const auto& input = model.accessors[size_t(s.input)];
        out.keys = std::max(out.keys, input.count);
        if (!input.maxValues.empty()) out.duration = std::max(out.duration, input.maxValues[0]);
    }
    out.interpolations.assign(modes.begin(), modes.end());
    bool first = true;
    for (const auto& ch : anim.channels) {
        if (ch.target_path == "pointer" && ch.target_extensions.count("KHR_animation_pointer")) {
            const auto& ext = ch.target_extensions.at("KHR_animation_pointer");
            const std::string pointer = ext.Has("pointer") && ext.Get("pointer").IsString() ? ext.Get("pointer").Get<std::string>() : "";
            if (!parseWeightPointer(pointer)) {
                out.otherPointers.push_back(pointer);
                continue;
            }
            ++out.pointerChannels;
        } else if (ch.target_path != "weights") {
            continue;
        }
        if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size()) continue;
        const auto& s = anim.samplers[size_t(ch.sampler)];
        if (s.output >= 0 && size_t(s.output) < model.accessors.size() && model.accessors[size_t(s.output)].normalized)
            out.normalizedOutputs = true;
        int comps = 0;
        auto values = readAccessor(model, s.output, comps);
        if (!values) continue;
        const size_t keys = size_t(s.input) < model.accessors.size() ? model.accessors[size_t(s.input)].count : 0;
        const size_t n = keys > 0 ? values.value().size() / keys : 0;
        const bool cubic = s.interpolation == "CUBICSPLINE";
        const size_t per = cubic ? n / 3 : n;  // weights per key; CUBICSPLINE: in-tangents, values, out-tangents
        // A middle key strictly between its neighbours' values (Blender gives it a sloped handle).
        const auto valueAt = [&](size_t k, size_t i) { return values.value()[k * n + (cubic ? per : 0) + i]; };
        for (size_t k = 1; cubic && k + 1 < keys && per > 0; ++k)
            for (size_t i = 0; i < per; ++i) {
                const double a = valueAt(k - 1, i), b = valueAt(k, i), c = valueAt(k + 1, i);
                if ((a < b && b < c) || (a > b && b > c)) out.cubicSlopedKeys = true;
            }
        for (size_t k = 0; k < keys && per > 0; ++k)
            for (size_t i = 0; i < per; ++i) {
                if (cubic && (values.value()[k * n + i] != 0 || values.value()[k * n + 2 * per + i] != 0))
                    out.cubicTangents = true;
                const double w = values.value()[k * n + (cubic ? per : 0) + i];
                out.minWeight = first ? w : std::min(out.minWeight, w);
                out.maxWeight = first ? w : std::max(out.maxWeight, w);
                first = false;
            }
    }
    if (anim.extras.Has("fps") && anim.extras.Get("fps").IsNumber()) out.fps = anim.extras.Get("fps").GetNumberAsDouble();
    if (anim.extras.Has("curve") && anim.extras.Get("curve").IsString()) out.curve = anim.extras.Get("curve").Get<std::string>();
    return out;
}

// The file's own JSON: per bufferView the bytes it stores (a meshopt view: its compressed bytes),
// and the extensions it uses (the decoded copy no longer lists EXT_/KHR_meshopt_compression).
struct StoredJson {
    std::vector<size_t> viewBytes;
    std::vector<std::string> extensionsUsed, extensionsRequired;
    std::optional<InspectQuantization> quantization;  // asset.extras.morphkit.quantization
};

// What `build --quantize` recorded (gltf_build.cpp); absent or malformed: none.
std::optional<InspectQuantization> quantizationRecord(const nlohmann::json& doc) {
    const auto q = doc.value("/asset/extras/morphkit/quantization"_json_pointer, nlohmann::json());
    if (!q.is_object()) return std::nullopt;
    auto number = [&q](const char* key) { return q.contains(key) && q[key].is_number() ? q[key].get<double>() : -1.0; };
    InspectQuantization out{number("step"), number("maxBaseError"), number("maxMorphedError")};
    if (out.step < 0 || out.maxBaseError < 0 || out.maxMorphedError < 0) return std::nullopt;
    return out;
}

// Called after parseModel accepted the same bytes, so every member read here has its type checked;
// the catch is a backstop that keeps a missed case an empty record rather than an internal error.
StoredJson storedJsonOf(const nlohmann::json& doc) try {
    StoredJson out;
    if (doc.is_discarded() || !doc.is_object()) return out;
    for (const auto& e : doc.value("extensionsUsed", nlohmann::json::array()))
        if (e.is_string()) out.extensionsUsed.push_back(e.get<std::string>());
    for (const auto& e : doc.value("extensionsRequired", nlohmann::json::array()))
        if (e.is_string()) out.extensionsRequired.push_back(e.get<std::string>());
    for (const auto& v : doc.value("bufferViews", nlohmann::json::array())) {
        const char* packed = meshoptExtensionOf(v);  // EXT_ or KHR_meshopt_compression
        out.viewBytes.push_back((packed ? v["extensions"][packed] : v).value("byteLength", size_t(0)));
    }
    out.quantization = quantizationRecord(doc);
    return out;
} catch (const nlohmann::json::exception&) {
    return StoredJson{};
}

StoredJson storedJson(const std::vector<uint8_t>& bytes) {
    return storedJsonOf(gltfJsonOnly(bytes));
}

// The categories of bytesByCategoryOfGlb from the parsed JSON.
std::map<std::string, size_t> categoriesOf(const nlohmann::json& doc, const std::vector<size_t>& stored);

}  // namespace

// The same categories as bytesByCategory, from the JSON alone: the build's size report must not
// load (and decode) the file it has just written. A view's stored bytes are its byteLength, or a
// meshopt view's compressed byteLength; Draco's decoded views are not in the JSON at all.
Result<std::map<std::string, size_t>> bytesByCategoryOfGlb(const std::vector<uint8_t>& glb) {
    const nlohmann::json doc = gltfJsonOnly(glb);
    if (doc.is_discarded() || !doc.is_object()) return Error{ErrorKind::Input, "", 0, "not a glTF file", ""};
    return categoriesOf(doc, storedJsonOf(doc).viewBytes);
}

Result<GlbSummary> glbSummaryOf(const std::vector<uint8_t>& fileBytes) {
    const nlohmann::json doc = gltfJsonOnly(fileBytes);
    if (doc.is_discarded() || !doc.is_object()) return Error{ErrorKind::Input, "", 0, "not a glTF file", ""};
    const StoredJson stored = storedJsonOf(doc);
    return GlbSummary{categoriesOf(doc, stored.viewBytes), stored.quantization};
}

namespace {

std::map<std::string, size_t> categoriesOf(const nlohmann::json& doc, const std::vector<size_t>& stored) {
    using nlohmann::json;
    const json views = doc.value("bufferViews", json::array()), accessors = doc.value("accessors", json::array());
    std::vector<std::string> cat(views.size());
    auto markView = [&](const json& v, const char* c) {
        if (v.is_number_unsigned() && v.get<size_t>() < cat.size() && cat[v.get<size_t>()].empty()) cat[v.get<size_t>()] = c;
    };
    auto mark = [&](const json& a, const char* c) {
        if (!a.is_number_unsigned() || a.get<size_t>() >= accessors.size()) return;
        const json& acc = accessors[a.get<size_t>()];
        if (acc.contains("bufferView")) markView(acc["bufferView"], c);
        if (acc.contains("sparse") && acc["sparse"].is_object())
            for (const char* part : {"indices", "values"})
                if (acc["sparse"].contains(part) && acc["sparse"][part].contains("bufferView"))
                    markView(acc["sparse"][part]["bufferView"], c);
    };
    const json meshes = doc.value("meshes", json::array()), animations = doc.value("animations", json::array()),
               images = doc.value("images", json::array());
    for (const auto& mesh : meshes)
        for (const auto& prim : mesh.value("primitives", json::array())) {
            const json draco = prim.value("/extensions/KHR_draco_mesh_compression/bufferView"_json_pointer, json());
            if (!draco.is_null()) markView(draco, "geometry");
            if (prim.contains("indices")) mark(prim["indices"], "geometry");
            const json attributes = prim.value("attributes", json::object());  // items() must not outlive it
            for (const auto& [name, a] : attributes.items()) mark(a, "geometry");
            const json targets = prim.value("targets", json::array());
            for (const auto& target : targets)
                for (const auto& [name, a] : target.items()) mark(a, "targets");
        }
    for (const auto& anim : animations)
        for (const auto& sampler : anim.value("samplers", json::array())) {
            if (sampler.contains("input")) mark(sampler["input"], "animation");
            if (sampler.contains("output")) mark(sampler["output"], "animation");
        }
    for (const auto& image : images)
        if (image.contains("bufferView")) markView(image["bufferView"], "images");
    std::map<std::string, size_t> bytes{{"geometry", 0}, {"targets", 0}, {"animation", 0}, {"images", 0}, {"other", 0}};
    for (size_t v = 0; v < cat.size() && v < stored.size(); ++v) bytes[cat[v].empty() ? "other" : cat[v]] += stored[v];
    return bytes;
}

}  // namespace

std::optional<InspectQuantization> quantizationRecordOf(const std::vector<uint8_t>& fileBytes) {
    return storedJson(fileBytes).quantization;
}

Result<InspectReport> inspectFile(const std::string& path, Diagnostics& diag, const Limits& limits) {
    auto bytes = readGltfInput(path, limits.maxInputBytes, diag);
    if (!bytes) return bytes.error();
    auto model = parseModel(bytes.value(), path, diag, limits);
    if (!model) return model.error();
    const tinygltf::Model& m = model.value();
    const StoredJson stored = storedJson(bytes.value());
    InspectReport report;
    report.file = path;
    report.generator = m.asset.generator;
    report.extensionsUsed = stored.extensionsUsed;
    report.extensionsRequired = stored.extensionsRequired;
    report.fileBytes = bytes.value().size();
    for (size_t i = 0; i < m.meshes.size(); ++i) {
        int node = -1;
        const glm::dvec3 scale = nodeScaleOf(m, i, node);
        report.meshes.push_back(inspectMesh(m, m.meshes[i], scale));
        InspectMesh& im = report.meshes.back();
        if (node >= 0 && scale != glm::dvec3(1.0)) im.scaleNode = node, im.scale[0] = scale.x, im.scale[1] = scale.y, im.scale[2] = scale.z;
    }
    report.quantization = stored.quantization;
    for (const auto& anim : m.animations) report.animations.push_back(inspectAnimation(m, anim));
    report.bytesByCategory = bytesByCategory(m, stored.viewBytes);
    return report;
}

}  // namespace morphkit
