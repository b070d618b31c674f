// `targets`: add, replace, remove, rename and reorder a mesh's morph targets in an existing glTF
// file. Every primitive keeps the same target count and order; default weights and every weights
// sampler are remapped so each clip keeps driving the same shapes (docs/editing.md).
#include "edit/edit_doc.hpp"
#include "gltf/pointer_read.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <map>
#include <set>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"
#include "io/input.hpp"

namespace morphkit {
namespace {

using json = nlohmann::json;

// One target of the edited mesh: where its data comes from, and its JSON per primitive.
struct Slot {
    std::string name;
    int from = -1;             // the input's target index whose weights it keeps; -1 = new (weight 0)
    std::vector<json> prims;   // [primitive]: the morph target object ({"POSITION": a, ...})
};

Error usage(const std::string& what, const std::vector<Slot>& slots) {
    std::string list;
    for (const auto& s : slots) list += (list.empty() ? "" : ", ") + s.name;
    return Error{ErrorKind::Usage, "", 0, what, "the mesh's targets: " + (list.empty() ? "(none)" : list)};
}

long find(const std::vector<Slot>& slots, const std::string& name) {
    for (size_t i = 0; i < slots.size(); ++i)
        if (slots[i].name == name) return long(i);
    return -1;
}

// What `extract` writes for the mesh, as an ObjFile: the topology a shape OBJ must have.
struct Neutral {
    ObjFile obj;
    std::vector<size_t> first;  // [primitive]: its first vertex's OBJ position index
    glm::mat3 toMesh{1.0f};     // output units -> the mesh's own (undoes the dequantizing transform and --scale)
    glm::mat3 normalToMesh{1.0f};
};

Result<Neutral> neutralOf(const std::string& path, float scale, const Limits& limits,
                          const tinygltf::Model& model, int mesh) {
    ExtractOptions options;
    options.select.mesh = std::to_string(mesh);  // the mesh chosen, by index
    options.scale = scale;
    options.limits = limits;
    Diagnostics quiet;  // extract's warnings are about files it writes; none are written here
    auto ex = extractGltf(path, "", options, quiet);
    if (!ex) return ex.error();
    const EncodedFile& file = ex.value().files[0];  // neutral.obj
    Neutral n;
    const std::string text(file.bytes.begin(), file.bytes.end());
    Limits objLimits = limits;
    objLimits.maxCoordinate = 3.4e38;  // the file's own floats: checked finite by the OBJ reader still
    auto obj = parseObjText(text, "", "neutral.obj of " + path, "", quiet, objLimits);
    if (!obj) return obj.error();
    n.obj = std::move(obj.value());
    n.first.push_back(0);
    for (const auto& p : model.meshes[size_t(mesh)].primitives) {
        const auto it = p.attributes.find("POSITION");
        n.first.push_back(n.first.back() + model.accessors[size_t(it->second)].count);
    }
    bool applied = false;
    const glm::mat4 m = dequantizeTransform(model, mesh, applied);
    n.toMesh = glm::inverse(glm::mat3(m) * scale);
    n.normalToMesh = glm::transpose(glm::mat3(m));
    return n;
}

// A shape OBJ as one morph target per primitive: POSITION deltas against the neutral, NORMAL
// deltas where the primitive's other targets have them (from the OBJ's normals, else zero).
Result<std::vector<json>> shapeTarget(EditDoc& d, int mesh, const Neutral& neutral, const std::string& objPath,
                                      const std::vector<Slot>& slots, const Limits& limits, Diagnostics& diag) {
    auto target = parseObjFile(objPath, diag, ObjRead::GeometryOnly, limits);
    if (!target) return target.error();
    if (auto ok = checkCorrespondence(neutral.obj, target.value()); !ok) return ok.error();
    const ObjFile& t = target.value();
    // The target's normal per OBJ position (= glTF vertex): its first corner's.
    std::vector<int> normalOf(neutral.obj.positions.size(), -1);
    for (const auto& c : t.corners)
        if (c.normal >= 0 && normalOf[size_t(c.position)] < 0) normalOf[size_t(c.position)] = c.normal;
    const auto& prims = d.model.meshes[size_t(mesh)].primitives;
    std::vector<json> out;
    for (size_t p = 0; p < prims.size(); ++p) {
        const size_t count = neutral.first[p + 1] - neutral.first[p];
        std::vector<glm::vec3> deltas(count);
        for (size_t v = 0; v < count; ++v) {
            const size_t g = neutral.first[p] + v;
            const glm::dvec3 diff = glm::dvec3(t.positions[g]) - glm::dvec3(neutral.obj.positions[g]);
            deltas[v] = neutral.toMesh * glm::vec3(diff);
        }
        json morph{{"POSITION", appendDeltas(d, deltas, true)}};
        bool withNormals = false;
        for (const auto& s : slots)
            withNormals |= p < s.prims.size() && s.prims[p].contains("NORMAL");
        const auto nit = prims[p].attributes.find("NORMAL");
        if (slots.empty()) withNormals = nit != prims[p].attributes.end() && !t.normals.empty();
        if (withNormals && nit != prims[p].attributes.end()) {
            int comps = 0;
            auto base = readAccessor(d.model, nit->second, comps);
            if (!base) return base.error();
            std::vector<glm::vec3> nd(count, glm::vec3(0.0f));
            for (size_t v = 0; v < count; ++v) {
                const int n = normalOf[neutral.first[p] + v];
                if (n < 0) continue;
                glm::vec3 shaped = neutral.normalToMesh * t.normals[size_t(n)];
                if (glm::length(shaped) > 0) shaped = glm::normalize(shaped);
                const glm::vec3 b(base.value()[v * 3], base.value()[v * 3 + 1], base.value()[v * 3 + 2]);
                nd[v] = shaped - b;
            }
            morph["NORMAL"] = appendDeltas(d, nd, false);
        }
        out.push_back(morph);
    }
    return out;
}

// Extensions known not to name morph targets by index. Others may (VRM's blend shape binds,
// KHR_animation_pointer's "/meshes/0/weights/2"): moving or removing targets would silently change
// what they point at, so such a file only takes edits that keep every index (replace, rename, add).
bool keepsTargetIndices(const std::string& ext) {
    static const char* const kSafe[] = {"KHR_mesh_quantization", "EXT_meshopt_compression", "KHR_meshopt_compression",
                                        "KHR_draco_mesh_compression",
                                        "KHR_lights_punctual", "EXT_lights_image_based", "EXT_mesh_gpu_instancing",
                                        "KHR_materials_variants", "KHR_xmp_json_ld", "EXT_texture_webp", "EXT_texture_avif"};
    if (ext.rfind("KHR_materials_", 0) == 0 || ext.rfind("KHR_texture_", 0) == 0) return true;
    return std::any_of(std::begin(kSafe), std::end(kSafe), [&](const char* s) { return ext == s; });
}

// KHR_animation_pointer (docs/pointer.md): a pointer to one weight of `mesh` (on a node that
// instances it, or /meshes/M/weights/K) follows its target to the slot it moved to; a pointer to a
// removed target loses its channel (and the sampler only it used; an animation left with no channel
// goes too, with a warning). Whole-array pointers hold n values per key: `wholeArray` says whether
// any exists, for the refusal below. Returns the channels remapped or dropped.
size_t remapWeightPointers(json& doc, int mesh, const std::set<int>& nodes, const std::vector<Slot>& slots,
                           bool& wholeArray, Diagnostics& diag, const std::string& path) {
    wholeArray = false;
    if (!doc.contains("animations")) return 0;
    std::map<size_t, size_t> to;  // old target index -> new
    for (size_t i = 0; i < slots.size(); ++i)
        if (slots[i].from >= 0) to[size_t(slots[i].from)] = i;
    const std::string meshWeights = "/meshes/" + std::to_string(mesh) + "/weights";
    size_t changed = 0;
    json kept = json::array();
    for (size_t a = 0; a < doc["animations"].size(); ++a) {
        json anim = doc["animations"][a];
        json channels = json::array();
        for (json ch : anim["channels"]) {
            auto p = channelPointer(ch["target"]);
            std::optional<size_t> target;
            std::string prefix;
            if (p && p->rfind(meshWeights, 0) == 0) {  // the mesh's default weights
                const std::string rest = p->substr(meshWeights.size());
                if (rest.empty()) wholeArray = true;
                auto parsed = parseWeightPointer("/nodes/0/weights" + rest);  // the same index syntax
                if (parsed && parsed->target) target = parsed->target, prefix = meshWeights + "/";
            } else if (p) {
                auto wp = parseWeightPointer(*p);
                if (wp && nodes.count(int(wp->node))) {
                    if (!wp->target) wholeArray = true;
                    else target = wp->target, prefix = "/nodes/" + std::to_string(wp->node) + "/weights/";
                }
            }
            if (!target) {
                channels.push_back(ch);
                continue;
            }
            ++changed;
            const auto it = to.find(*target);
            if (it == to.end()) {
                diag.warnings.push_back({path, 0, "animation '" + anim.value("name", "animation" + std::to_string(a)) +
                                                      "': the channel on removed target " + std::to_string(*target) +
                                                      " (" + *p + ") is dropped"});
                continue;
            }
            ch["target"]["extensions"]["KHR_animation_pointer"]["pointer"] = prefix + std::to_string(it->second);
            channels.push_back(ch);
        }
        if (channels.empty()) {
            diag.warnings.push_back({path, 0, "animation '" + anim.value("name", "animation" + std::to_string(a)) +
                                                  "' animated only removed targets: dropped"});
            continue;
        }
        if (channels.size() != anim["channels"].size()) {  // the samplers still used, renumbered
            std::map<int, int> newIndex;
            json samplers = json::array();
            for (json& ch : channels) {
                const int sm = ch["sampler"].get<int>();
                if (!newIndex.count(sm)) {
                    newIndex[sm] = int(samplers.size());
                    samplers.push_back(anim["samplers"][size_t(sm)]);
                }
                ch["sampler"] = newIndex[sm];
            }
            anim["samplers"] = samplers;
        }
        anim["channels"] = channels;
        kept.push_back(anim);
    }
    if (kept.empty()) doc.erase("animations");
    else doc["animations"] = kept;
    return changed;
}

// The weighted sum of targets `terms` (slot index, weight) of primitive p's `attribute`, summed in
// double and rounded once; sources without the attribute add nothing.
Result<std::vector<glm::vec3>> weightedSum(const EditDoc& d, const std::vector<Slot>& slots,
                                           const std::vector<std::pair<size_t, double>>& terms, size_t p,
                                           const char* attribute, size_t count) {
    std::vector<glm::dvec3> sum(count, glm::dvec3(0));
    for (const auto& [slot, w] : terms) {
        const json& target = slots[slot].prims[p];
        if (!target.contains(attribute)) continue;
        int comps = 0;
        auto values = readAccessor(d.model, target[attribute].get<int>(), comps);
        if (!values) return values.error();
        if (comps != 3 || values.value().size() != count * 3)
            return Error{ErrorKind::Input, "", 0, std::string("target '") + slots[slot].name + "' " + attribute +
                                                      ": not one VEC3 per vertex", ""};
        for (size_t v = 0; v < count; ++v)
            sum[v] += w * glm::dvec3(values.value()[v * 3], values.value()[v * 3 + 1], values.value()[v * 3 + 2]);
    }
    std::vector<glm::vec3> out(count);
    for (size_t v = 0; v < count; ++v) out[v] = glm::vec3(sum[v]);
    return out;
}

// --combine / --add-visemes: new slots from the input's targets. Recipe terms (ARKit names) are
// matched by the capture name rules and those the mesh lacks dropped with a warning; explicit
// terms name targets exactly. Each new target's mix goes into `derived` (mesh.extras.derivedTargets).
Result<Unit> combineTargets(EditDoc& d, int mesh, const std::string& path, const std::vector<CombineOp>& ops,
                            std::vector<Slot>& slots, json& derived, Diagnostics& diag) {
    const auto& prims = d.model.meshes[size_t(mesh)].primitives;
    const size_t inputCount = slots.size();
    for (const CombineOp& op : ops) {
        if (find(slots, op.name) >= 0) return usage(op.pointer + ": a target is already named '" + op.name + "'", slots);
        std::vector<std::pair<size_t, double>> terms;
        json from = json::array();
        std::string mix, dropped;
        for (const auto& [name, w] : op.terms) {
            long at = -1;
            for (size_t s = 0; s < inputCount && op.byRule && at < 0; ++s)
                if (canonicalChannelName(slots[s].name) == canonicalChannelName(name)) at = long(s);
            if (!op.byRule) at = find(slots, name) < long(inputCount) ? find(slots, name) : -1;
            if (at < 0 && !op.byRule) return usage(op.pointer + ": no target named '" + name + "'", slots);
            if (at < 0) {
                dropped += (dropped.empty() ? "" : ", ") + name;
                continue;
            }
            terms.emplace_back(size_t(at), w);
            from.push_back(slots[size_t(at)].name);
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.6g", w);
            mix += (mix.empty() ? "" : " + ") + std::string(buf) + "*" + slots[size_t(at)].name;
        }
        if (!dropped.empty())
            diag.warnings.push_back({path, 0, op.pointer + ": the mesh has no " + dropped + " (dropped from '" + op.name + "')"});
        Slot made{op.name, -1, {}};
        for (size_t p = 0; p < prims.size(); ++p) {
            const auto pos = prims[p].attributes.find("POSITION");
            const size_t count = d.model.accessors[size_t(pos->second)].count;
            auto deltas = weightedSum(d, slots, terms, p, "POSITION", count);
            if (!deltas) return deltas.error();
            json morph{{"POSITION", appendDeltas(d, deltas.value(), true)}};
            bool normals = false;  // as the mesh's other targets have them
            for (size_t s = 0; s < inputCount; ++s) normals = normals || slots[s].prims[p].contains("NORMAL");
            if (normals) {
                auto nd = weightedSum(d, slots, terms, p, "NORMAL", count);
                if (!nd) return nd.error();
                morph["NORMAL"] = appendDeltas(d, nd.value(), false);
            }
            made.prims.push_back(morph);
        }
        derived[op.name] = {{"op", "combine"}, {"from", from}, {"detail", mix.empty() ? "no terms: zero deltas" : mix}};
        slots.push_back(std::move(made));
    }
    return Unit{};
}

// `old` (keys x n, or keys x 3n for CUBICSPLINE) with its columns in slot order (new ones 0).
std::vector<float> remapColumns(const std::vector<float>& old, size_t n, const std::vector<Slot>& slots) {
    const size_t rows = n ? old.size() / n : 0;
    std::vector<float> out(rows * slots.size(), 0.0f);
    for (size_t r = 0; r < rows; ++r)
        for (size_t s = 0; s < slots.size(); ++s)
            if (slots[s].from >= 0) out[r * slots.size() + s] = old[r * n + size_t(slots[s].from)];
    return out;
}

}  // namespace

Result<std::vector<std::pair<std::string, std::string>>> loadRenameMap(const std::string& path, const Limits& limits) {
    auto text = readInputText(path, limits.maxSideFileBytes);
    if (!text) return text.error();
    if (auto ok = checkJsonDepth(text.value().data(), text.value().size(), limits.maxJsonDepth, path); !ok)
        return ok.error();
    const json j = json::parse(text.value(), nullptr, false);
    if (j.is_discarded() || !j.is_object())
        return Error{ErrorKind::Input, path, 0, "a rename map is a JSON object {\"old name\": \"new name\", ...}", ""};
    std::vector<std::pair<std::string, std::string>> out;
    for (auto it = j.begin(); it != j.end(); ++it) {
        if (!it.value().is_string())
            return Error{ErrorKind::Input, path, 0, "/" + it.key() + ": the new name must be a string", ""};
        out.emplace_back(it.key(), it.value().get<std::string>());
    }
    return out;
}

namespace {

Result<TargetsReport> editChecked(const std::string& path, const std::string& outputPath, const MeshSelector& select,
                                  const TargetEdits& edits, Diagnostics& diag, const Limits& limits) {
    auto opened = openEditDoc(path, diag, limits);
    if (!opened) return opened.error();
    EditDoc& d = opened.value();
    auto meshIndex = selectMesh(d.model, select, path, false);
    if (!meshIndex) return meshIndex.error();
    const int mesh = meshIndex.value();
    auto clips = readWeightClips(d.model, mesh, path);
    if (!clips) return clips.error();
    const auto& prims = d.model.meshes[size_t(mesh)].primitives;
    const size_t n = prims[0].targets.size();
    for (size_t p = 1; p < prims.size(); ++p)
        if (prims[p].targets.size() != n)
            return Error{ErrorKind::Input, path, 0,
                         "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(p) + ": " +
                             std::to_string(prims[p].targets.size()) + " morph targets, primitive 0 has " + std::to_string(n),
                         "glTF requires the same count in every primitive"};
    TargetsReport report;
    report.mesh = meshLabel(d.model, mesh);
    std::vector<Slot> slots;
    const std::vector<std::string> names = meshTargetNames(d.model, mesh, &diag, path);
    json& meshDoc = d.doc["meshes"][size_t(mesh)];
    for (size_t t = 0; t < n; ++t) {
        Slot s{names[t], int(t), {}};
        for (size_t p = 0; p < prims.size(); ++p) s.prims.push_back(meshDoc["primitives"][p]["targets"][t]);
        slots.push_back(std::move(s));
    }
    report.before = names;

    json derived = json::object();
    if (auto ok = combineTargets(d, mesh, path, edits.combine, slots, derived, diag); !ok) return ok.error();

    std::optional<Neutral> neutral;
    auto shape = [&](const std::string& objPath) -> Result<std::vector<json>> {
        if (!neutral) {
            auto made = neutralOf(path, edits.scale, limits, d.model, mesh);
            if (!made) return made.error();
            neutral = std::move(made.value());
        }
        return shapeTarget(d, mesh, *neutral, objPath, slots, limits, diag);
    };
    for (const auto& [name, obj] : edits.replace) {
        const long at = find(slots, name);
        if (at < 0) return usage("{replace} " + name + ": no target of that name", slots);
        auto t = shape(obj);
        if (!t) return t.error();
        slots[size_t(at)].prims = std::move(t.value());
    }
    for (const auto& name : edits.remove) {
        const long at = find(slots, name);
        if (at < 0) return usage("{remove} " + name + ": no target of that name", slots);
        slots.erase(slots.begin() + at);
    }
    for (size_t r = 0; r < edits.rename.size(); ++r) {
        const auto& [from, to] = edits.rename[r];
        // Named as the user gave it: --rename, or the --rename-map file the pair came from.
        const std::string file = r < edits.renameSource.size() ? edits.renameSource[r] : std::string();
        const std::string by = file.empty() ? "{rename} " + from + "=" + to : "{renameMap} " + file + ": \"" + from + "\"";
        const long at = find(slots, from);
        if (at < 0) return usage(by + ": no target named '" + from + "'", slots);
        if (to.empty()) return usage(by + ": the new name is empty", slots);
        const long clash = find(slots, to);
        if (clash >= 0 && clash != at) return usage(by + ": a target is already named '" + to + "'", slots);
        slots[size_t(at)].name = to;
    }
    for (const auto& [name, obj] : edits.add) {
        if (name.empty()) return usage("{add} =" + obj + ": the name is empty", slots);
        if (find(slots, name) >= 0) return usage("{add} " + name + ": a target is already named '" + name + "' (use {replace})", slots);
        auto t = shape(obj);
        if (!t) return t.error();
        slots.push_back(Slot{name, -1, std::move(t.value())});
    }
    if (!edits.reorder.empty()) {
        std::set<std::string> listed(edits.reorder.begin(), edits.reorder.end());
        if (listed.size() != edits.reorder.size() || edits.reorder.size() != slots.size())
            return usage("{reorder} must list every target once (" + std::to_string(slots.size()) + " names)", slots);
        std::vector<Slot> ordered;
        for (const auto& name : edits.reorder) {
            const long at = find(slots, name);
            if (at < 0) return usage("{reorder}: no target named '" + name + "'", slots);
            ordered.push_back(slots[size_t(at)]);
        }
        slots = std::move(ordered);
    }
    if (slots.empty() && !clips.value().empty())
        return usage("removing every target would leave " + std::to_string(clips.value().size()) +
                         " weights clips driving nothing", slots);

    bool indicesKept = slots.size() >= n;
    for (size_t t = 0; t < n && indicesKept; ++t) indicesKept = slots[t].from == int(t);
    // KHR_animation_pointer: pointers to one weight follow their target; a pointer that animates
    // the weights whole holds n values per key, which this edit would no longer match.
    const bool countKept = indicesKept && slots.size() == n;
    bool wholeArray = false;
    const std::vector<int> meshNodes = nodesOfMesh(d.model, mesh);
    const std::set<int> nodeSet(meshNodes.begin(), meshNodes.end());
    // Done on the animations alone (meshDoc refers into d.doc), after the weights samplers are
    // rewritten (they are found by animation and sampler index, which dropping channels changes).
    auto remapPointers = [&](Diagnostics& into) {
        json holder = json::object();
        if (d.doc.contains("animations")) holder["animations"] = d.doc["animations"];
        const size_t count = remapWeightPointers(holder, mesh, nodeSet, slots, wholeArray, into, path);
        return std::pair{std::move(holder), count};
    };
    if (!countKept) {
        Diagnostics dry;
        remapPointers(dry);
    }
    if (wholeArray)
        return Error{ErrorKind::Usage, path, 0,
                     "a KHR_animation_pointer channel animates mesh " + std::to_string(mesh) +
                         "'s weights as a whole (n values per key): this edit would change the count",
                     "{replace}, {rename} and {add} keep every index and are safe"};
    if (!countKept && d.doc.contains("extensionsUsed"))
        for (const auto& e : d.doc["extensionsUsed"])
            if (e != "KHR_animation_pointer" && !indicesKept && e.is_string() && !keepsTargetIndices(e.get<std::string>()))
                return Error{ErrorKind::Usage, path, 0,
                             "the file uses the extension '" + e.get<std::string>() +
                                 "', which may name morph targets by index or animate their weights as a whole: "
                                 "this edit would change what it points at",
                             "edit the targets in a tool that knows the extension; {replace}, {rename} and {add} "
                             "keep every index and are safe"};

    // Write back: targets per primitive, names, default weights, node weights, weight samplers.
    for (size_t p = 0; p < prims.size(); ++p) {
        json targets = json::array();
        for (const auto& s : slots) targets.push_back(s.prims[p]);
        if (targets.empty()) meshDoc["primitives"][p].erase("targets");
        else meshDoc["primitives"][p]["targets"] = targets;
    }
    json namesJson = json::array();
    for (const auto& s : slots) namesJson.push_back(s.name), report.after.push_back(s.name);
    // extras of any other JSON type (a string, a number, an array: legal glTF) belong to whoever
    // wrote them: kept as they are, and the names cannot be written (docs/editing.md).
    if (meshDoc.contains("extras") && !meshDoc["extras"].is_object() && !meshDoc["extras"].is_null()) {
        if (!slots.empty())
            diag.warnings.push_back({path, 0, "/meshes/" + std::to_string(mesh) + "/extras is a " +
                                                  std::string(meshDoc["extras"].type_name()) +
                                                  ", not an object: kept as it is, so the target names (" +
                                                  namesJson.dump() + ") are not written and readers will call "
                                                  "the targets target0, target1, ..."});
    } else {
        if (!meshDoc.contains("extras") || !meshDoc["extras"].is_object()) meshDoc["extras"] = json::object();
        if (slots.empty()) meshDoc["extras"].erase("targetNames");
        else meshDoc["extras"]["targetNames"] = namesJson;
        for (const auto& [name, origin] : derived.items())
            if (find(slots, name) >= 0) meshDoc["extras"]["derivedTargets"][name] = origin;
        if (meshDoc["extras"].empty()) meshDoc.erase("extras");
    }
    auto remapWeights = [&](json& holder) {
        if (!holder.contains("weights") || !holder["weights"].is_array() || holder["weights"].size() != n) return;
        json w = json::array();
        for (const auto& s : slots) w.push_back(s.from >= 0 ? holder["weights"][size_t(s.from)] : json(0.0));
        if (w.empty()) holder.erase("weights");
        else holder["weights"] = w;
    };
    remapWeights(meshDoc);
    for (int node : nodesOfMesh(d.model, mesh)) remapWeights(d.doc["nodes"][size_t(node)]);
    std::set<std::pair<int, int>> done;  // (animation, sampler): a sampler two channels share is rewritten once
    // Every index kept (--rename, --rename-map, --replace): the samplers' outputs stay as they are,
    // in their own encoding (quantized, meshopt), with no second copy appended.
    for (const auto& clip : clips.value()) {
        if (countKept) break;
        if (!done.insert({clip.animation, clip.sampler}).second) continue;
        setSamplerOutput(d, clip, remapColumns(clip.output, n, slots));
        ++report.clipsRemapped;
    }
    if (!countKept) {
        auto [holder, count] = remapPointers(diag);
        if (holder.contains("animations")) d.doc["animations"] = holder["animations"];
        else d.doc.erase("animations");
        report.clipsRemapped += count;
    }
    auto files = encodeEditDoc(d, outputPath);
    if (!files) return files.error();
    report.files = std::move(files.value());
    return report;
}

}  // namespace

Result<TargetsReport> editTargets(const std::string& path, const std::string& outputPath, const MeshSelector& select,
                                  const TargetEdits& edits, Diagnostics& diag, const Limits& limits) {
    try {
        return editChecked(path, outputPath, select, edits, diag, limits);
    } catch (const nlohmann::json::exception& e) {  // a backstop: the members used were checked
        return Error{ErrorKind::Input, path, 0, std::string("unexpected JSON member type: ") + e.what(),
                     "check the file with the Khronos glTF-Validator"};
    }
}

}  // namespace morphkit
