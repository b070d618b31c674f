// A glTF file opened for editing: read through the checked layer, edited by appending, written back.
#include "edit/edit_doc.hpp"
#include "compress/meshopt_decode.hpp"
#include "gltf/glb.hpp"
#include "gltf/gltf_check.hpp"
#include "gltf/target_names.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <tuple>
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

using json = nlohmann::json;

Error fileError(const std::string& path, const std::string& what,
                const std::string& advice = "check the file with the Khronos glTF-Validator") {
    return Error{ErrorKind::Input, path, 0, what, advice};
}

void align4(std::vector<uint8_t>& b) { b.resize((b.size() + 3) & ~size_t(3), 0); }

bool startsWith(const std::vector<uint8_t>& b, const char* magic, size_t n) {
    return b.size() >= n && std::memcmp(b.data(), magic, n) == 0;
}

// Extensions whose members name buffers by index, or which we cannot tell about: a file that
// needs its buffers renumbered (several data buffers) keeps only those we know to be safe.
bool knownExtension(const std::string& name) { return name.rfind("KHR_", 0) == 0 || name.rfind("EXT_", 0) == 0; }

// External images become views of buffer 0 (their bytes unchanged): the output is one file.
Result<Unit> embedImages(EditDoc& d, const Limits& limits) {
    if (!d.doc.contains("images")) return Unit{};
    for (size_t i = 0; i < d.doc["images"].size(); ++i) {
        json& image = d.doc["images"][i];
        const std::string uri = image.value("uri", "");
        if (uri.empty() || uri.rfind("data:", 0) == 0) continue;  // a bufferView, or a data: URI kept as written
        const std::string ptr = "/images/" + std::to_string(i) + "/uri";
        auto file = resolveGltfUri(uri, ptr, d.path, limits);
        if (!file) return file.error();
        auto bytes = readInputFile(file.value(), limits.maxInputBytes);
        if (!bytes) return pointerError(d.path, ptr, file.value() + " " + bytes.error().message);
        d.readFiles.push_back(file.value());
        std::string mime = image.value("mimeType", "");
        if (mime.empty()) {
            if (startsWith(bytes.value(), "\x89PNG", 4)) mime = "image/png";
            else if (startsWith(bytes.value(), "\xFF\xD8\xFF", 3)) mime = "image/jpeg";
            else
                return pointerError(d.path, ptr, "'" + uri + "' is neither PNG nor JPEG and the image has no mimeType, "
                                                     "so it cannot be embedded in the output");
        }
        image.erase("uri");
        image["mimeType"] = mime;
        image["bufferView"] = appendView(d, bytes.value().data(), bytes.value().size());
    }
    return Unit{};
}

glm::mat4 nodeMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        float m[16];
        for (int i = 0; i < 16; ++i) m[i] = float(n.matrix[size_t(i)]);
        return glm::make_mat4(m);
    }
    glm::mat4 t(1.0f), r(1.0f), s(1.0f);
    if (n.translation.size() == 3)
        t = glm::translate(glm::mat4(1.0f), glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4)
        r = glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3) s = glm::scale(glm::mat4(1.0f), glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
    return t * r * s;
}

// Index values read exactly (readAccessor gives floats, which hold integers only up to 2^24).
Result<std::vector<uint32_t>> readIndices(const tinygltf::Model& model, int index, size_t vertices,
                                          const std::string& path, const std::string& where) {
    uint64_t total = 0;
    for (const auto& b : model.buffers) total += b.data.size();
    if (auto ok = checkModelAccessor(model, size_t(index), total, path); !ok) return ok.error();
    const auto& acc = model.accessors[size_t(index)];
    const size_t size = acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                        : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                        : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                                      : 0;
    if (size == 0 || acc.type != TINYGLTF_TYPE_SCALAR || acc.bufferView < 0 || acc.sparse.isSparse)
        return fileError(path, where + ": indices must be an unsigned SCALAR accessor with a bufferView");
    const auto& view = model.bufferViews[size_t(acc.bufferView)];
    const auto& data = model.buffers[size_t(view.buffer)].data;
    const size_t stride = view.byteStride ? view.byteStride : size;
    std::vector<uint32_t> out(acc.count);
    for (size_t i = 0; i < acc.count; ++i) {
        const uint8_t* p = data.data() + view.byteOffset + acc.byteOffset + i * stride;  // bounds: checked above
        uint32_t v = 0;
        if (size == 1) v = p[0];
        else if (size == 2) { uint16_t s; std::memcpy(&s, p, 2); v = s; }
        else std::memcpy(&v, p, 4);
        if (v >= vertices)
            return fileError(path, where + ": index " + std::to_string(v) + " at " + std::to_string(i) +
                                       " is not below the vertex count " + std::to_string(vertices));
        out[i] = v;
    }
    return out;
}

template <class V>
Result<std::vector<V>> readVecs(const tinygltf::Model& model, int accessor, int want, size_t count,
                                const std::string& path, const std::string& what) {
    int comps = 0;
    auto values = readAccessor(model, accessor, comps);
    if (!values) return fileError(path, what + ": " + values.error().message);
    if (comps != want || values.value().size() != count * size_t(want))
        return fileError(path, what + " (accessor " + std::to_string(accessor) + ") has " +
                                   std::to_string(values.value().size() / size_t(std::max(comps, 1))) + " elements of " +
                                   std::to_string(comps) + " components, expected " + std::to_string(count) + " of " +
                                   std::to_string(want));
    std::vector<V> out(count);
    std::memcpy(static_cast<void*>(out.data()), values.value().data(), count * sizeof(V));
    return out;
}

}  // namespace

Result<EditDoc> openEditDoc(const std::string& path, Diagnostics& diag, const Limits& limits) {
    auto bytes = readGltfInput(path, limits.maxInputBytes, diag);
    if (!bytes) return bytes.error();
    EditDoc d;
    d.path = path;
    // One read of the text (a .gltf's base64 buffers are decoded once): the model is made from it.
    auto raw = readRawGltf(bytes.value(), path, diag, limits);
    if (!raw) return raw.error();
    RawGltf& r = raw.value();
    const uint64_t fileBytes = bytes.value().size();
    std::vector<uint8_t>().swap(bytes.value());  // all of it is in `r` now (a .gltf's text can be 200 MB)
    auto model = modelOfRaw(r, fileBytes, path, diag, limits);
    if (!model) return model.error();
    d.model = std::move(model.value());
    d.doc = std::move(r.doc);
    // The input and its external buffers: an output named like one (-o X.gltf writes X.bin) must not
    // replace it (encodeEditDoc checks).
    d.readFiles.push_back(path);
    d.readFiles.insert(d.readFiles.end(), r.files.begin(), r.files.end());

    // Buffer 0 of the output holds every data buffer, each 4-aligned; meshopt fallback buffers (no
    // data) follow as buffers 1.. as they were.
    std::vector<uint64_t> base(r.specs.size(), 0);
    json buffers = json::array({json::object()});
    size_t dataBuffers = 0;
    d.bufferMap.assign(r.specs.size(), 0);
    for (size_t b = 0; b < r.specs.size(); ++b) {
        if (r.specs[b].fallback) {
            json kept = d.doc["buffers"][b];
            kept.erase("uri");
            d.bufferMap[b] = int(buffers.size());
            buffers.push_back(kept);
            continue;
        }
        // Buffer 0 keeps the first data buffer's name, extras and extensions (docs/editing.md); those
        // of the others joined into it have no buffer left to stay on.
        const json& given = d.doc["buffers"][b];
        for (const char* key : {"name", "extras", "extensions"})
            if (given.is_object() && given.contains(key)) {
                if (dataBuffers == 0) buffers[0][key] = given[key];
                else diag.warnings.push_back({path, 0, "/buffers/" + std::to_string(b) + "/" + key + " is dropped: "
                                              "the edit joins every buffer into buffer 0, which keeps only the first "
                                              "data buffer's"});
            }
        align4(d.bin);
        base[b] = d.bin.size();
        d.bin.insert(d.bin.end(), r.buffers[b].begin(), r.buffers[b].end());
        ++dataBuffers;
    }
    r.buffers.clear();
    bool renumbered = dataBuffers > 1;
    for (size_t b = 0; b < r.specs.size(); ++b) renumbered |= d.bufferMap[b] != int(b);
    if (renumbered && d.doc.contains("extensionsUsed"))
        for (const auto& e : d.doc["extensionsUsed"])
            if (!knownExtension(e.get<std::string>()))
                return Error{ErrorKind::Input, path, 0,
                             "uses the extension '" + e.get<std::string>() +
                                 "', which may name buffers by index, and its buffers must be joined into one",
                             "join the buffers first (e.g. gltf-transform copy IN OUT.glb), then edit the .glb"};
    if (d.doc.contains("bufferViews"))
        for (json& view : d.doc["bufferViews"]) {
            const size_t b = view["buffer"].get<size_t>();  // checked: an existing buffer
            if (!r.specs[b].fallback) view["byteOffset"] = base[b] + view.value("byteOffset", uint64_t(0));
            view["buffer"] = d.bufferMap[b];
            if (const char* name = meshoptExtensionOf(view)) {  // EXT_ or KHR_meshopt_compression
                json& ext = view["extensions"][name];
                const size_t from = ext["buffer"].get<size_t>();
                ext["byteOffset"] = base[from] + ext.value("byteOffset", uint64_t(0));
                ext["buffer"] = d.bufferMap[from];
            }
        }
    if (!r.specs.empty()) d.doc["buffers"] = buffers;
    if (auto ok = embedImages(d, limits); !ok) return ok.error();
    return d;
}

std::string meshLabel(const tinygltf::Model& model, int mesh) {
    const std::string& name = model.meshes[size_t(mesh)].name;
    return std::to_string(mesh) + (name.empty() ? "" : " '" + name + "'");
}

Result<int> selectMesh(const tinygltf::Model& model, const MeshSelector& select, const std::string& path,
                       bool needTargets) {
    auto targetsOf = [&](size_t m) {
        return model.meshes[m].primitives.empty() ? size_t(0) : model.meshes[m].primitives[0].targets.size();
    };
    std::vector<int> candidates;
    std::string list;
    for (size_t m = 0; m < model.meshes.size(); ++m)
        if (targetsOf(m) > 0) {
            candidates.push_back(int(m));
            list += (list.empty() ? "" : ", ") + meshLabel(model, int(m)) + " (" +
                    std::to_string(targetsOf(m)) + (targetsOf(m) == 1 ? " target)" : " targets)");
        }
    int chosen = -1;
    if (!select.mesh.empty()) {
        const bool number = std::all_of(select.mesh.begin(), select.mesh.end(), [](char c) { return c >= '0' && c <= '9'; });
        for (size_t m = 0; m < model.meshes.size() && chosen < 0; ++m)
            if (model.meshes[m].name == select.mesh) chosen = int(m);
        if (chosen < 0 && number && select.mesh.size() < 10 && std::stoul(select.mesh) < model.meshes.size())
            chosen = int(std::stoul(select.mesh));
        if (chosen < 0)
            return Error{ErrorKind::Usage, path, 0, "no mesh named or numbered '" + select.mesh + "'",
                         list.empty() ? "the file has no mesh with morph targets" : "meshes with morph targets: " + list};
    } else {
        if (candidates.size() == 1) return candidates[0];
        if (candidates.empty() && !needTargets && model.meshes.size() == 1 && !model.meshes[0].primitives.empty())
            return 0;  // one mesh without targets yet: extract it, give it its first targets
        if (candidates.empty())
            return Error{ErrorKind::Input, path, 0, "no mesh has morph targets",
                         "add targets with 'morphkit targets IN {add} NAME=SHAPE.obj' (docs/editing.md)"};
        return Error{ErrorKind::Usage, path, 0, std::to_string(candidates.size()) + " meshes have morph targets",
                     "choose one with {mesh} NAME|INDEX: " + list};
    }
    if (needTargets && targetsOf(size_t(chosen)) == 0)
        return Error{ErrorKind::Usage, path, 0, "mesh " + meshLabel(model, chosen) + " has no morph targets",
                     list.empty() ? "the file has no mesh with morph targets" : "meshes with morph targets: " + list};
    if (model.meshes[size_t(chosen)].primitives.empty())
        return fileError(path, "mesh " + meshLabel(model, chosen) + " has no primitives");
    return chosen;
}

std::vector<std::string> meshTargetNames(const tinygltf::Model& model, int mesh, Diagnostics* diag,
                                         const std::string& path) {
    const auto& m = model.meshes[size_t(mesh)];
    const size_t n = m.primitives.empty() ? 0 : m.primitives[0].targets.size();
    std::vector<std::string> names;
    if (m.extras.Has("targetNames")) {
        const auto& v = m.extras.Get("targetNames");
        std::set<std::string> seen;
        bool usable = v.IsArray() && v.ArrayLen() == n;
        for (size_t i = 0; usable && i < n; ++i) {
            const auto& e = v.Get(int(i));
            usable = e.IsString() && !e.Get<std::string>().empty() && seen.insert(e.Get<std::string>()).second;
            if (usable) names.push_back(e.Get<std::string>());
        }
        if (!usable) {
            names.clear();
            if (diag)
                diag->warnings.push_back({path, 0, "mesh " + meshLabel(model, mesh) +
                                                       ": extras.targetNames is not one unique name per target; "
                                                       "the targets are called target0, target1, ..."});
        }
    }
    for (size_t i = names.size(); i < n; ++i) names.push_back(unnamedTargetName(i));
    return names;
}

std::vector<int> nodesOfMesh(const tinygltf::Model& model, int mesh) {
    std::vector<int> out;
    for (size_t n = 0; n < model.nodes.size(); ++n)
        if (model.nodes[n].mesh == mesh) out.push_back(int(n));
    return out;
}

Result<MorphMesh> readMorphMesh(const tinygltf::Model& model, int mesh, const std::string& path, Diagnostics& diag) {
    MorphMesh out;
    out.index = mesh;
    out.label = meshLabel(model, mesh);
    const auto& m = model.meshes[size_t(mesh)];
    out.targetCount = m.primitives[0].targets.size();
    out.targetNames = meshTargetNames(model, mesh, &diag, path);
    for (size_t p = 0; p < m.primitives.size(); ++p) {
        const auto& prim = m.primitives[p];
        const std::string where = "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(p);
        if (prim.targets.size() != out.targetCount)
            return fileError(path, where + ": " + std::to_string(prim.targets.size()) + " morph targets, primitive 0 has " +
                                       std::to_string(out.targetCount) + " (glTF requires the same count)");
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
            return fileError(path, where + ": mode " + std::to_string(mode) + " (points or lines): only triangle primitives are read",
                             "remove the primitive, or keep it out of the mesh that has morph targets");
        auto attr = [&](const char* name) {
            auto it = prim.attributes.find(name);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        if (attr("POSITION") < 0) return fileError(path, where + ": no POSITION attribute");
        MorphPrimitive mp;
        mp.material = prim.material;
        const size_t count = model.accessors[size_t(attr("POSITION"))].count;
        auto pos = readVecs<glm::vec3>(model, attr("POSITION"), 3, count, path, where + "/attributes/POSITION");
        if (!pos) return pos.error();
        mp.positions = std::move(pos.value());
        if (attr("NORMAL") >= 0) {
            auto n = readVecs<glm::vec3>(model, attr("NORMAL"), 3, count, path, where + "/attributes/NORMAL");
            if (!n) return n.error();
            mp.normals = std::move(n.value());
        }
        if (attr("TEXCOORD_0") >= 0) {
            auto t = readVecs<glm::vec2>(model, attr("TEXCOORD_0"), 2, count, path, where + "/attributes/TEXCOORD_0");
            if (!t) return t.error();
            mp.texcoords = std::move(t.value());
        }
        std::vector<uint32_t> idx;
        if (prim.indices >= 0) {
            auto r = readIndices(model, prim.indices, count, path, where + "/indices");
            if (!r) return r.error();
            idx = std::move(r.value());
        } else {
            idx.resize(count);
            for (size_t i = 0; i < count; ++i) idx[i] = uint32_t(i);
        }
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            idx.resize(idx.size() / 3 * 3);
            mp.indices = std::move(idx);
        } else {
            for (size_t i = 2; i < idx.size(); ++i) {
                const bool fan = mode == TINYGLTF_MODE_TRIANGLE_FAN;
                const uint32_t a = fan ? idx[0] : idx[i - 2], b = idx[i - 1], c = idx[i];
                if (!fan && i % 2 == 1) mp.indices.insert(mp.indices.end(), {b, a, c});
                else mp.indices.insert(mp.indices.end(), {a, b, c});
            }
        }
        for (size_t t = 0; t < out.targetCount; ++t) {
            const auto& target = prim.targets[t];
            std::vector<glm::vec3> pd, nd;
            for (const auto& [name, accessor] : target) {
                const std::string what = where + "/targets/" + std::to_string(t) + "/" + name;
                if (name != "POSITION" && name != "NORMAL") continue;  // TANGENT, TEXCOORD: kept in the file, not extracted
                auto r = readVecs<glm::vec3>(model, accessor, 3, count, path, what);
                if (!r) return r.error();
                (name == "POSITION" ? pd : nd) = std::move(r.value());
            }
            mp.positionDeltas.push_back(std::move(pd));
            mp.normalDeltas.push_back(std::move(nd));
        }
        out.primitives.push_back(std::move(mp));
    }
    return out;
}

Result<std::vector<WeightClip>> readWeightClips(const tinygltf::Model& model, int mesh, const std::string& path) {
    std::vector<WeightClip> out;
    const size_t n = model.meshes[size_t(mesh)].primitives[0].targets.size();
    for (size_t a = 0; a < model.animations.size(); ++a) {
        const auto& anim = model.animations[a];
        for (size_t c = 0; c < anim.channels.size(); ++c) {
            const auto& ch = anim.channels[c];
            if (ch.target_path != "weights" || ch.target_node < 0 || size_t(ch.target_node) >= model.nodes.size() ||
                model.nodes[size_t(ch.target_node)].mesh != mesh)
                continue;
            const std::string where = "/animations/" + std::to_string(a) + "/samplers/" + std::to_string(ch.sampler);
            if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size())
                return fileError(path, "/animations/" + std::to_string(a) + "/channels/" + std::to_string(c) + ": no sampler");
            const auto& s = anim.samplers[size_t(ch.sampler)];
            WeightClip clip;
            clip.animation = int(a);
            clip.channel = int(c);
            clip.sampler = ch.sampler;
            clip.name = anim.name.empty() ? "animation" + std::to_string(a) : anim.name;
            clip.interpolation = s.interpolation.empty() ? "LINEAR" : s.interpolation;
            if (clip.interpolation != "STEP" && clip.interpolation != "LINEAR" && clip.interpolation != "CUBICSPLINE")
                return fileError(path, where + "/interpolation: '" + clip.interpolation + "' is not a glTF interpolation");
            if (anim.extras.Has("fps") && anim.extras.Get("fps").IsNumber())
                clip.fps = anim.extras.Get("fps").GetNumberAsDouble();
            if (anim.extras.Has("curve") && anim.extras.Get("curve").IsString())
                clip.curve = anim.extras.Get("curve").Get<std::string>();
            int comps = 0;
            auto in = readAccessor(model, s.input, comps);
            if (!in || comps != 1) return fileError(path, where + "/input: not a readable SCALAR accessor");
            auto outv = readAccessor(model, s.output, comps);
            if (!outv || comps != 1) return fileError(path, where + "/output: not a readable SCALAR accessor");
            clip.times = std::move(in.value());
            clip.output = std::move(outv.value());
            const size_t per = n * (clip.interpolation == "CUBICSPLINE" ? 3 : 1);
            if (clip.output.size() != clip.times.size() * per)
                return fileError(path, where + "/output: " + std::to_string(clip.output.size()) + " values for " +
                                           std::to_string(clip.times.size()) + " keys of " + std::to_string(n) +
                                           " targets (expected " + std::to_string(clip.times.size() * per) + ")");
            // NaN and infinity have no place in a clip (a timeline cannot hold them, and the rebuild of
            // extract's output would fail): refused here, naming the accessor.
            for (const auto& [values, accessor, what] :
                 {std::tuple{&clip.times, s.input, "input"}, std::tuple{&clip.output, s.output, "output"}})
                for (size_t k = 0; k < values->size(); ++k)
                    if (!std::isfinite((*values)[k]))
                        return fileError(path, "/accessors/" + std::to_string(accessor) + " (" + where + "/" + what +
                                                   "): value " + std::to_string(k) + " is not finite (NaN or infinity)");
            for (size_t k = 1; k < clip.times.size(); ++k)
                if (!(clip.times[k] > clip.times[k - 1]))
                    return fileError(path, where + "/input: key times are not strictly increasing at key " + std::to_string(k));
            out.push_back(std::move(clip));
        }
    }
    return out;
}

int appendView(EditDoc& d, const void* bytes, size_t size, int target) {
    align4(d.bin);
    json view{{"buffer", 0}, {"byteOffset", d.bin.size()}, {"byteLength", size}};
    if (target) view["target"] = target;
    const auto* p = static_cast<const uint8_t*>(bytes);
    d.bin.insert(d.bin.end(), p, p + size);
    if (!d.doc.contains("bufferViews")) d.doc["bufferViews"] = json::array();
    d.doc["bufferViews"].push_back(view);
    return int(d.doc["bufferViews"].size() - 1);
}

int appendAccessor(EditDoc& d, json accessor) {
    if (!d.doc.contains("accessors")) d.doc["accessors"] = json::array();
    d.doc["accessors"].push_back(std::move(accessor));
    return int(d.doc["accessors"].size() - 1);
}

int appendFloats(EditDoc& d, const std::vector<float>& values, bool bounds) {
    json acc{{"bufferView", appendView(d, values.data(), values.size() * 4)},
             {"componentType", TINYGLTF_COMPONENT_TYPE_FLOAT},
             {"count", values.size()},
             {"type", "SCALAR"}};
    if (bounds && !values.empty()) {
        const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        acc["min"] = json::array({double(*lo)});
        acc["max"] = json::array({double(*hi)});
    }
    return appendAccessor(d, acc);
}

int appendDeltas(EditDoc& d, const std::vector<glm::vec3>& deltas, bool bounds) {
    std::vector<float> flat(deltas.size() * 3);
    std::vector<uint32_t> nonzero;
    for (size_t i = 0; i < deltas.size(); ++i) {
        for (int k = 0; k < 3; ++k) flat[i * 3 + size_t(k)] = deltas[i][k] + 0.0f;  // -0 -> +0
        if (deltas[i] != glm::vec3(0.0f)) nonzero.push_back(uint32_t(i));
    }
    json acc{{"componentType", TINYGLTF_COMPONENT_TYPE_FLOAT}, {"count", deltas.size()}, {"type", "VEC3"}};
    if (bounds) {
        json lo = json::array(), hi = json::array();
        for (int k = 0; k < 3; ++k) {
            float a = deltas.empty() ? 0.0f : flat[size_t(k)], b = a;
            for (size_t i = 0; i < deltas.size(); ++i) a = std::min(a, flat[i * 3 + size_t(k)]), b = std::max(b, flat[i * 3 + size_t(k)]);
            lo.push_back(double(a));
            hi.push_back(double(b));
        }
        acc["min"] = lo;
        acc["max"] = hi;
    }
    const bool wide = deltas.size() > 65535;
    const size_t sparseBytes = ((nonzero.size() * (wide ? 4 : 2) + 3) & ~size_t(3)) + nonzero.size() * 12;
    if (nonzero.empty() || sparseBytes >= flat.size() * 4) {
        acc["bufferView"] = appendView(d, flat.data(), flat.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
        return appendAccessor(d, acc);
    }
    std::vector<float> values;
    for (uint32_t i : nonzero) values.insert(values.end(), flat.begin() + i * 3, flat.begin() + i * 3 + 3);
    int indexView;
    if (wide) {
        indexView = appendView(d, nonzero.data(), nonzero.size() * 4);
    } else {
        std::vector<uint16_t> narrow(nonzero.begin(), nonzero.end());
        indexView = appendView(d, narrow.data(), narrow.size() * 2);
    }
    const int valueView = appendView(d, values.data(), values.size() * 4);
    acc["sparse"] = {{"count", nonzero.size()},
                     {"indices", {{"bufferView", indexView},
                                  {"componentType", wide ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT
                                                         : TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}}},
                     {"values", {{"bufferView", valueView}}}};
    return appendAccessor(d, acc);
}

namespace {

// Where the sampler's own output accessor can take `count` floats in place: a plain float SCALAR
// accessor (no sparse, no normalization) in an uncompressed, tightly packed view of buffer 0, read
// by this sampler alone and at least `count` long. Returns its byte offset in d.bin, or -1.
long inPlaceOutput(const EditDoc& d, const WeightClip& clip, size_t count) {
    const json& sampler = d.doc["animations"][size_t(clip.animation)]["samplers"][size_t(clip.sampler)];
    if (!sampler.contains("output") || !sampler["output"].is_number_unsigned()) return -1;
    const size_t index = sampler["output"].get<size_t>();
    size_t readers = 0;
    for (const auto& anim : d.doc["animations"])
        for (const auto& s : anim.value("samplers", json::array()))
            for (const char* k : {"input", "output"})
                if (s.contains(k) && s[k].is_number_unsigned() && s[k].get<size_t>() == index) ++readers;
    const json& acc = d.doc["accessors"][index];
    if (readers != 1 || !acc.contains("bufferView") || acc.contains("sparse") || acc.value("normalized", false) ||
        acc.value("componentType", 0) != TINYGLTF_COMPONENT_TYPE_FLOAT || acc.value("type", "") != "SCALAR" ||
        acc.value("count", size_t(0)) < count)
        return -1;
    const json& view = d.doc["bufferViews"][acc["bufferView"].get<size_t>()];
    if (view.value("buffer", 0) != 0 || view.contains("extensions") || view.value("byteStride", 4) != 4) return -1;
    const size_t at = view.value("byteOffset", size_t(0)) + acc.value("byteOffset", size_t(0));
    if (at % 4 != 0 || at + count * 4 > d.bin.size()) return -1;
    return long(at);
}

}  // namespace

// The new values over the old where they fit (--remove and --reorder keep a file's size, issue 25);
// otherwise a new accessor, and the old one stays in the file unused (--add).
void setSamplerOutput(EditDoc& d, const WeightClip& clip, const std::vector<float>& output) {
    json& sampler = d.doc["animations"][size_t(clip.animation)]["samplers"][size_t(clip.sampler)];
    if (const long at = inPlaceOutput(d, clip, output.size()); at >= 0) {
        std::memcpy(d.bin.data() + at, output.data(), output.size() * 4);
        json& acc = d.doc["accessors"][sampler["output"].get<size_t>()];
        acc["count"] = output.size();
        acc.erase("min"), acc.erase("max");  // not required on an output; the old ones may not hold
        return;
    }
    sampler["output"] = appendFloats(d, output, false);
}

Result<std::vector<EncodedFile>> encodeEditDoc(EditDoc& d, const std::string& outputPath) {
    std::string ext = fs::path(outputPath).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".glb" && ext != ".gltf")
        return Error{ErrorKind::Usage, outputPath, 0, "output must end in .glb or .gltf",
                     "use -o NAME.glb for binary glTF or -o NAME.gltf for JSON plus .bin"};
    if (!d.bin.empty()) {
        if (!d.doc.contains("buffers") || d.doc["buffers"].empty()) d.doc["buffers"] = json::array({json::object()});
        json& b0 = d.doc["buffers"][0];  // its name, extras and extensions stay (openEditDoc)
        b0.erase("uri");                 // a .glb's BIN chunk; a .gltf's .bin is named by gltfFiles
        b0["byteLength"] = d.bin.size();
    }
    const std::string binPath = gltfBinPath(outputPath);
    // Every file this edit writes against every file it read (the input's .bin and images too):
    // `animate A.gltf -o B.gltf` must not replace A's B.bin.
    std::vector<std::string> outputs{outputPath};
    if (ext == ".gltf") outputs.push_back(binPath);
    if (auto ok = checkOutputsNotInputs(outputs, d.readFiles); !ok) return ok.error();
    if (ext == ".glb") {
        std::vector<EncodedFile> files(1);
        files[0].path = outputPath;
        files[0].bytes = writeGlb(d.doc, std::move(d.bin));
        return files;
    }
    return gltfFiles(d.doc, std::move(d.bin), binPath, outputPath);
}

glm::mat4 dequantizeTransform(const tinygltf::Model& model, int mesh, bool& applied) {
    applied = false;
    const auto& prim = model.meshes[size_t(mesh)].primitives[0];
    auto it = prim.attributes.find("POSITION");
    if (it == prim.attributes.end() || model.accessors[size_t(it->second)].componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
        return glm::mat4(1.0f);
    const auto nodes = nodesOfMesh(model, mesh);
    if (nodes.size() != 1 || model.nodes[size_t(nodes[0])].skin >= 0) return glm::mat4(1.0f);
    applied = true;
    return nodeMatrix(model.nodes[size_t(nodes[0])]);
}

}  // namespace morphkit
