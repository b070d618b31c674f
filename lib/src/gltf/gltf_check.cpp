// The bounds-checked glTF reading layer, part 1: every member the reader, tinygltf or a decoder will
// use is checked for its JSON type, its legal values and its byte range before anything reads data.
// Written from the glTF 2.0 specification (accessors, buffers, sparse), EXT_meshopt_compression,
// KHR_meshopt_compression and KHR_draco_mesh_compression; sizes in bytes, all arithmetic in uint64 with overflow checks.
#include "gltf/gltf_check.hpp"
#include "gltf/pointer_read.hpp"

#include <map>
#include <set>

#include <cmath>
#include <cstring>

namespace morphkit {
namespace {

using json = nlohmann::json;

constexpr uint64_t kMaxSafeInteger = (uint64_t(1) << 53) - 1;  // JSON numbers are exact up to here
constexpr uint64_t kMaxInt32 = 0x7fffffffu;                    // tinygltf keeps some members as int

const char* const kTopArrays[] = {"accessors", "animations", "buffers", "bufferViews", "cameras", "images",
                                  "materials", "meshes",     "nodes",   "samplers",    "scenes",  "skins",
                                  "textures"};

std::string shown(const json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

// A JSON value as a non-negative glTF integer (an integral float such as 3.0 is accepted).
std::optional<uint64_t> asUint(const json& v) {
    if (v.is_number_unsigned()) return v.get<uint64_t>();
    if (v.is_number_integer()) {
        const int64_t i = v.get<int64_t>();
        if (i >= 0) return uint64_t(i);
        return std::nullopt;
    }
    if (v.is_number_float()) {
        const double d = v.get<double>();
        if (d >= 0 && d <= double(kMaxSafeInteger) && d == std::floor(d)) return uint64_t(d);
    }
    return std::nullopt;
}

// The JSON checks in one place: the file name for errors, and readers of typed members.
struct Checker {
    const std::string& file;

    Error error(const std::string& ptr, const std::string& what) const { return pointerError(file, ptr, what); }

    // Member `key` of `obj` as an integer in [lo, hi]; `def` when absent (absent and no default: error).
    Result<uint64_t> uint(const json& obj, const char* key, const std::string& ptr, std::optional<uint64_t> def,
                          uint64_t lo = 0, uint64_t hi = kMaxSafeInteger) const {
        auto it = obj.find(key);
        if (it == obj.end()) {
            if (def) return *def;
            return error(ptr, "the required member '" + std::string(key) + "' is missing");
        }
        const auto v = asUint(*it);
        if (!v) return error(ptr + "/" + key, shown(*it) + " is not a non-negative integer");
        if (*v < lo || *v > hi)
            return error(ptr + "/" + key, std::to_string(*v) + " is out of range (" + std::to_string(lo) + ".." +
                                              std::to_string(hi) + ")");
        return *v;
    }
    // An index into an array of `size` elements named `what`.
    Result<uint64_t> index(const json& obj, const char* key, const std::string& ptr, size_t size, const char* what,
                           bool required) const {
        auto it = obj.find(key);
        if (it == obj.end()) {
            if (required) return error(ptr, "the required member '" + std::string(key) + "' is missing");
            return uint64_t(-1);
        }
        const auto v = asUint(*it);
        if (!v) return error(ptr + "/" + key, shown(*it) + " is not an index");
        if (*v >= size)
            return error(ptr + "/" + key, "refers to " + std::string(what) + " " + std::to_string(*v) + ", but the file has " +
                                              std::to_string(size));
        return *v;
    }
    Result<std::string> string(const json& obj, const char* key, const std::string& ptr, const char* def) const {
        auto it = obj.find(key);
        if (it == obj.end()) {
            if (def) return std::string(def);
            return error(ptr, "the required member '" + std::string(key) + "' is missing");
        }
        if (!it->is_string()) return error(ptr + "/" + key, shown(*it) + " is not a string");
        return it->get<std::string>();
    }
    Result<bool> boolean(const json& obj, const char* key, const std::string& ptr) const {
        auto it = obj.find(key);
        if (it == obj.end()) return false;
        if (!it->is_boolean()) return error(ptr + "/" + key, shown(*it) + " is not true or false");
        return it->get<bool>();
    }
    // Member `key` (optional) must be an object; returns null json when absent.
    Result<const json*> object(const json& obj, const char* key, const std::string& ptr, bool required) const {
        auto it = obj.find(key);
        if (it == obj.end()) {
            if (required) return error(ptr, "the required member '" + std::string(key) + "' is missing");
            return static_cast<const json*>(nullptr);
        }
        if (!it->is_object()) return error(ptr + "/" + key, shown(*it) + " is not an object");
        return &*it;
    }
    Result<const json*> array(const json& obj, const char* key, const std::string& ptr, bool required) const {
        auto it = obj.find(key);
        if (it == obj.end()) {
            if (required) return error(ptr, "the required member '" + std::string(key) + "' is missing");
            return static_cast<const json*>(nullptr);
        }
        if (!it->is_array()) return error(ptr + "/" + key, shown(*it) + " is not an array");
        return &*it;
    }
};

#define MK_TRY(var, expr)              \
    auto var##_r = (expr);             \
    if (!var##_r) return var##_r.error(); \
    auto var = var##_r.value()

const json& arrayOf(const json& doc, const char* key) {
    static const json empty = json::array();
    auto it = doc.find(key);
    return it == doc.end() ? empty : *it;
}


// The legal byteStride values of a meshopt view for its mode and filter (EXT_ and
// KHR_meshopt_compression; meshoptimizer 0.18 asserts on anything else).
std::string meshoptStrideProblem(const std::string& mode, const std::string& filter, uint64_t stride, uint64_t count) {
    if (mode == "ATTRIBUTES") {
        if (stride == 0 || stride % 4 != 0 || stride > 256) return "byteStride must be a multiple of 4 in 4..256 for ATTRIBUTES";
        if (filter == "OCTAHEDRAL" && stride != 4 && stride != 8) return "byteStride must be 4 or 8 for the OCTAHEDRAL filter";
        if (filter == "COLOR" && stride != 4 && stride != 8) return "byteStride must be 4 or 8 for the COLOR filter";
        if (filter == "QUATERNION" && stride != 8) return "byteStride must be 8 for the QUATERNION filter";
        return {};
    }
    if (filter != "NONE") return "filter " + filter + " is only legal with mode ATTRIBUTES";
    if (stride != 2 && stride != 4) return "byteStride must be 2 or 4 for mode " + mode;
    if (mode == "TRIANGLES" && count % 3 != 0) return "count must be a multiple of 3 for mode TRIANGLES";
    return {};
}

struct DocChecker : Checker {
    const json& doc;
    const std::vector<BufferSpec>& buffers;
    const std::vector<uint64_t>& present;

    // One EXT_ or KHR_meshopt_compression object of a bufferView (`khr`: the KHR one, which also
    // has the COLOR filter).
    Result<Unit> meshopt(const json& ext, const std::string& ptr, uint64_t viewLength, bool khr) const {
        MK_TRY(buffer, index(ext, "buffer", ptr, buffers.size(), "buffer", true));
        if (buffers[buffer].fallback) return error(ptr + "/buffer", "names the fallback buffer, which holds no data");
        MK_TRY(offset, uint(ext, "byteOffset", ptr, 0));
        MK_TRY(length, uint(ext, "byteLength", ptr, std::nullopt, 1));
        MK_TRY(stride, uint(ext, "byteStride", ptr, std::nullopt, 1, 256));
        MK_TRY(count, uint(ext, "count", ptr, std::nullopt, 1));
        MK_TRY(mode, string(ext, "mode", ptr, nullptr));
        MK_TRY(filter, string(ext, "filter", ptr, "NONE"));
        if (mode != "ATTRIBUTES" && mode != "TRIANGLES" && mode != "INDICES")
            return error(ptr + "/mode", "'" + mode + "' is not ATTRIBUTES, TRIANGLES or INDICES");
        if (filter != "NONE" && filter != "OCTAHEDRAL" && filter != "QUATERNION" && filter != "EXPONENTIAL" &&
            !(khr && filter == "COLOR"))
            return error(ptr + "/filter", "'" + filter + "' is not NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL" +
                                              (khr ? " or COLOR" : " (COLOR is KHR_meshopt_compression's only)"));
        const std::string problem = meshoptStrideProblem(mode, filter, stride, count);
        if (!problem.empty()) return error(ptr + "/byteStride", std::to_string(stride) + ": " + problem);
        uint64_t end = 0;
        if (!mulAdd(1, offset, length, end) || end > present[buffer])
            return error(ptr, "compressed bytes " + std::to_string(offset) + "+" + std::to_string(length) +
                                  " reach past the " + std::to_string(present[buffer]) + " bytes of buffer " +
                                  std::to_string(buffer));
        uint64_t decoded = 0;
        if (!mulAdd(count, stride, 0, decoded) || decoded != viewLength)
            return error(ptr, "count x byteStride (" + std::to_string(count) + " x " + std::to_string(stride) +
                                  ") differs from the bufferView's byteLength " + std::to_string(viewLength));
        return Unit{};
    }

    Result<Unit> bufferView(const json& view, const std::string& ptr) const {
        MK_TRY(buffer, index(view, "buffer", ptr, buffers.size(), "buffer", true));
        MK_TRY(offset, uint(view, "byteOffset", ptr, 0));
        MK_TRY(length, uint(view, "byteLength", ptr, std::nullopt, 1));
        MK_TRY(stride, uint(view, "byteStride", ptr, 0));
        if (view.contains("byteStride") && (stride < 4 || stride > 252 || stride % 4 != 0))
            return error(ptr + "/byteStride", std::to_string(stride) + " is not a multiple of 4 in 4..252");
        uint64_t end = 0;
        if (!mulAdd(1, offset, length, end) || end > buffers[buffer].byteLength)
            return error(ptr, "bytes " + std::to_string(offset) + "+" + std::to_string(length) + " reach past the " +
                                  std::to_string(buffers[buffer].byteLength) + " bytes of buffer " + std::to_string(buffer));
        MK_TRY(exts, object(view, "extensions", ptr, false));
        const bool hasExt = exts && exts->contains("EXT_meshopt_compression");
        const bool hasKhr = exts && exts->contains("KHR_meshopt_compression");
        if (hasExt && hasKhr)
            return error(ptr + "/extensions", "has both EXT_meshopt_compression and KHR_meshopt_compression, which "
                                              "KHR_meshopt_compression forbids");
        if (hasExt || hasKhr) {
            const char* name = hasKhr ? "KHR_meshopt_compression" : "EXT_meshopt_compression";
            MK_TRY(ext, object(*exts, name, ptr + "/extensions", true));
            return meshopt(*ext, ptr + "/extensions/" + name, length, hasKhr);
        }
        if (buffers[buffer].fallback)
            return error(ptr + "/buffer", "names a meshopt fallback buffer, which holds no data, without "
                                          "EXT_meshopt_compression or KHR_meshopt_compression");
        return Unit{};
    }

    // `byteOffset` + `count` elements of `elementBytes`, `stride` apart, within bufferView `view`.
    Result<Unit> range(const std::string& ptr, uint64_t view, uint64_t offset, uint64_t count, uint64_t elementBytes,
                       uint64_t stride) const {
        const json& v = arrayOf(doc, "bufferViews")[view];
        const uint64_t length = asUint(v.value("byteLength", json(0))).value_or(0);
        uint64_t end = 0;
        if (count == 0 || !mulAdd(count - 1, stride, elementBytes, end) || !mulAdd(1, end, offset, end) || end > length)
            return error(ptr, std::to_string(count) + " elements of " + std::to_string(elementBytes) + " bytes, " +
                                  std::to_string(stride) + " apart, from byte " + std::to_string(offset) +
                                  " reach past the " + std::to_string(length) + " bytes of bufferView " +
                                  std::to_string(view));
        return Unit{};
    }

    Result<Unit> sparse(const json& sp, const std::string& ptr, uint64_t count, uint64_t elementBytes) const {
        const size_t views = arrayOf(doc, "bufferViews").size();
        MK_TRY(n, uint(sp, "count", ptr, std::nullopt, 1, std::min<uint64_t>(count, kMaxInt32)));
        MK_TRY(indices, object(sp, "indices", ptr, true));
        MK_TRY(values, object(sp, "values", ptr, true));
        const std::string ip = ptr + "/indices", vp = ptr + "/values";
        MK_TRY(iview, index(*indices, "bufferView", ip, views, "bufferView", true));
        MK_TRY(ioffset, uint(*indices, "byteOffset", ip, 0, 0, kMaxInt32));
        MK_TRY(itype, uint(*indices, "componentType", ip, std::nullopt));
        if (itype != 5121 && itype != 5123 && itype != 5125)
            return error(ip + "/componentType", std::to_string(itype) + " is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
        auto r = range(ip, iview, ioffset, n, componentBytes(itype), componentBytes(itype));
        if (!r) return r.error();
        MK_TRY(vview, index(*values, "bufferView", vp, views, "bufferView", true));
        MK_TRY(voffset, uint(*values, "byteOffset", vp, 0, 0, kMaxInt32));
        return range(vp, vview, voffset, n, elementBytes, elementBytes);
    }

    Result<Unit> accessor(const json& acc, const std::string& ptr) const {
        const json& views = arrayOf(doc, "bufferViews");
        MK_TRY(view, index(acc, "bufferView", ptr, views.size(), "bufferView", false));
        MK_TRY(offset, uint(acc, "byteOffset", ptr, 0));
        MK_TRY(componentType, uint(acc, "componentType", ptr, std::nullopt));
        const uint64_t csize = componentBytes(componentType);
        if (csize == 0) return error(ptr + "/componentType", std::to_string(componentType) + " is not a glTF component type");
        MK_TRY(normalized, boolean(acc, "normalized", ptr));
        if (normalized && (componentType == 5126 || componentType == 5125))
            return error(ptr + "/normalized", "only BYTE, UNSIGNED_BYTE, SHORT and UNSIGNED_SHORT may be normalized");
        MK_TRY(type, string(acc, "type", ptr, nullptr));
        const uint64_t components = componentsOf(type);
        if (components == 0) return error(ptr + "/type", "'" + type + "' is not SCALAR, VEC2..4 or MAT2..4");
        MK_TRY(count, uint(acc, "count", ptr, std::nullopt, 1));
        for (const char* bound : {"min", "max"}) {
            MK_TRY(arr, array(acc, bound, ptr, false));
            if (!arr) continue;
            if (arr->size() != components)
                return error(ptr + "/" + bound, "has " + std::to_string(arr->size()) + " values, the type needs " +
                                                    std::to_string(components));
            for (size_t i = 0; i < arr->size(); ++i)
                if (!(*arr)[i].is_number()) return error(ptr + "/" + bound + "/" + std::to_string(i), "is not a number");
        }
        uint64_t elementBytes = 0;
        if (!mulAdd(components, csize, 0, elementBytes)) return error(ptr, "element size overflows");
        if (view != uint64_t(-1)) {
            const uint64_t stride = asUint(views[view].value("byteStride", json(0))).value_or(0);
            if (stride != 0 && stride < elementBytes)
                return error("/bufferViews/" + std::to_string(view) + "/byteStride",
                             std::to_string(stride) + " is smaller than the " + std::to_string(elementBytes) +
                                 "-byte elements of accessor " + ptr.substr(ptr.rfind('/') + 1));
            auto r = range(ptr, view, offset, count, elementBytes, stride ? stride : elementBytes);
            if (!r) return r.error();
        }
        MK_TRY(sp, object(acc, "sparse", ptr, false));
        if (sp) return sparse(*sp, ptr + "/sparse", count, elementBytes);
        return Unit{};
    }

    Result<Unit> accessorMap(const json& obj, const std::string& ptr) const {
        if (!obj.is_object()) return error(ptr, shown(obj) + " is not an object");
        const size_t n = arrayOf(doc, "accessors").size();
        for (auto it = obj.begin(); it != obj.end(); ++it) {
            const auto v = asUint(it.value());
            if (!v || *v >= n) return error(ptr + "/" + it.key(), shown(it.value()) + " is not an accessor index below " + std::to_string(n));
        }
        return Unit{};
    }

    Result<Unit> draco(const json& ext, const json& prim, const std::string& ptr) const {
        MK_TRY(view, index(ext, "bufferView", ptr, arrayOf(doc, "bufferViews").size(), "bufferView", true));
        (void)view;
        MK_TRY(attrs, object(ext, "attributes", ptr, true));
        for (auto it = attrs->begin(); it != attrs->end(); ++it) {
            const auto id = asUint(it.value());
            if (!id || *id > kMaxInt32) return error(ptr + "/attributes/" + it.key(), shown(it.value()) + " is not a Draco attribute id");
            if (!prim["attributes"].contains(it.key()))
                return error(ptr + "/attributes/" + it.key(), "the primitive has no attribute " + it.key());
        }
        return Unit{};
    }

    Result<Unit> primitive(const json& prim, const std::string& ptr) const {
        if (!prim.is_object()) return error(ptr, "is not an object");
        MK_TRY(attrs, object(prim, "attributes", ptr, true));
        if (auto r = accessorMap(*attrs, ptr + "/attributes"); !r) return r.error();
        MK_TRY(indices, index(prim, "indices", ptr, arrayOf(doc, "accessors").size(), "accessor", false));
        (void)indices;
        MK_TRY(mode, uint(prim, "mode", ptr, 4, 0, 6));
        (void)mode;
        MK_TRY(targets, array(prim, "targets", ptr, false));
        if (targets)
            for (size_t t = 0; t < targets->size(); ++t)
                if (auto r = accessorMap((*targets)[t], ptr + "/targets/" + std::to_string(t)); !r) return r.error();
        MK_TRY(exts, object(prim, "extensions", ptr, false));
        if (exts && exts->contains("KHR_draco_mesh_compression")) {
            MK_TRY(ext, object(*exts, "KHR_draco_mesh_compression", ptr + "/extensions", true));
            return draco(*ext, prim, ptr + "/extensions/KHR_draco_mesh_compression");
        }
        return Unit{};
    }

    Result<Unit> animation(const json& anim, const std::string& ptr) const {
        MK_TRY(samplers, array(anim, "samplers", ptr, true));
        MK_TRY(channels, array(anim, "channels", ptr, true));
        const size_t accessors = arrayOf(doc, "accessors").size();
        for (size_t s = 0; s < samplers->size(); ++s) {
            const json& smp = (*samplers)[s];
            const std::string sp = ptr + "/samplers/" + std::to_string(s);
            if (!smp.is_object()) return error(sp, "is not an object");
            for (const char* key : {"input", "output"})
                if (auto r = index(smp, key, sp, accessors, "accessor", true); !r) return r.error();
            if (auto r = string(smp, "interpolation", sp, "LINEAR"); !r) return r.error();
        }
        for (size_t c = 0; c < channels->size(); ++c) {
            const json& ch = (*channels)[c];
            const std::string cp = ptr + "/channels/" + std::to_string(c);
            if (!ch.is_object()) return error(cp, "is not an object");
            if (auto r = index(ch, "sampler", cp, samplers->size(), "sampler", true); !r) return r.error();
            MK_TRY(target, object(ch, "target", cp, true));
            if (auto r = index(*target, "node", cp + "/target", arrayOf(doc, "nodes").size(), "node", false); !r) return r.error();
            if (auto r = string(*target, "path", cp + "/target", nullptr); !r) return r.error();
        }
        return weightChannels(*samplers, *channels, ptr);
    }

    // The accessor at `index` is SCALAR float (what a pointer to a float, or a weights array, takes).
    bool scalarFloat(const json& index) const {
        const json& accessors = arrayOf(doc, "accessors");
        const auto a = asUint(index);
        if (!a || *a >= accessors.size()) return false;
        const json& acc = accessors[size_t(*a)];
        return acc.value("type", "") == "SCALAR" && acc.contains("componentType") && acc["componentType"] == 5126;
    }

    // The morph-weight channels of one animation (docs/pointer.md): a KHR_animation_pointer
    // pointer is a string; one to /nodes/{n}/weights[/k] names a node with a mesh and a target that
    // exists, its sampler's output is SCALAR float, no target is animated twice, and a node's whole
    // weights array (a weights channel, or a pointer to it) is not animated with one of its elements.
    Result<Unit> weightChannels(const json& samplers, const json& channels, const std::string& ptr) const {
        const json& nodes = arrayOf(doc, "nodes");
        const json& meshes = arrayOf(doc, "meshes");
        std::map<size_t, std::string> whole;                    // node -> where its array is animated
        std::map<std::pair<size_t, size_t>, std::string> element;  // (node, target) -> where
        for (size_t c = 0; c < channels.size(); ++c) {
            const json& target = channels[c]["target"];
            const std::string cp = ptr + "/channels/" + std::to_string(c);
            const std::string path = target.value("path", "");
            WeightPointer wp;
            std::string at = cp + "/target", what;
            if (path == "weights" && target.contains("node")) {
                wp.node = size_t(*asUint(target["node"]));
                what = "its weights channel";
            } else if (path == "pointer") {
                at += "/extensions/KHR_animation_pointer/pointer";
                const auto pointer = channelPointer(target);
                if (!pointer) return error(at, "a \"pointer\" channel needs KHR_animation_pointer's \"pointer\" string");
                if (pointer->empty() || (*pointer)[0] != '/')
                    return error(at, "\"" + *pointer + "\" is not a JSON pointer (it starts with '/')");
                const auto parsed = parseWeightPointer(*pointer);
                if (!parsed) {
                    if (pointer->rfind("/nodes/", 0) == 0 && pointer->find("/weights") != std::string::npos)
                        return error(at, "\"" + *pointer + "\": node and target indices are plain whole numbers");
                    continue;  // another property: kept, not read here
                }
                wp = *parsed;
                what = "\"" + *pointer + "\"";
                if (wp.node >= nodes.size())
                    return error(at, what + ": node " + std::to_string(wp.node) + " does not exist (the file has " +
                                         std::to_string(nodes.size()) + ")");
                const auto mesh = nodes[wp.node].contains("mesh") ? asUint(nodes[wp.node]["mesh"]) : std::nullopt;
                if (!mesh) return error(at, what + ": node " + std::to_string(wp.node) + " has no mesh, so no morph weights");
                const json& prims = meshes[size_t(*mesh)]["primitives"];
                const size_t count = prims.empty() || !prims[0].contains("targets") ? 0 : prims[0]["targets"].size();
                if (wp.target && *wp.target >= count)
                    return error(at, what + ": target " + std::to_string(*wp.target) + " does not exist (mesh " +
                                         std::to_string(*mesh) + " has " + std::to_string(count) + " targets)");
                const json& smp = samplers[size_t(*asUint(channels[c]["sampler"]))];
                if (!scalarFloat(smp["output"]))
                    return error(at, what + ": its sampler's output must be a SCALAR float accessor (the object "
                                            "model's weights are floats)");
            } else {
                continue;
            }
            if (!wp.target) {
                if (!whole.emplace(wp.node, at).second)
                    return error(at, what + " animates node " + std::to_string(wp.node) + "'s weights again (also " +
                                         whole[wp.node] + ")");
                continue;
            }
            if (!element.emplace(std::pair{wp.node, *wp.target}, at).second)
                return error(at, what + " animates the same target twice in one animation (also " +
                                     element[{wp.node, *wp.target}] + ")");
        }
        for (const auto& [key, at] : element)
            if (whole.count(key.first))
                return error(at, "node " + std::to_string(key.first) + "'s weights are animated whole (" +
                                     whole[key.first] + ") and by element in one animation: give each its own animation");
        return Unit{};
    }

    Result<Unit> run() const {
        const json& views = arrayOf(doc, "bufferViews");
        for (size_t i = 0; i < views.size(); ++i)
            if (auto r = bufferView(views[i], "/bufferViews/" + std::to_string(i)); !r) return r.error();
        const json& accessors = arrayOf(doc, "accessors");
        for (size_t i = 0; i < accessors.size(); ++i)
            if (auto r = accessor(accessors[i], "/accessors/" + std::to_string(i)); !r) return r.error();
        const json& images = arrayOf(doc, "images");
        for (size_t i = 0; i < images.size(); ++i) {
            const std::string ip = "/images/" + std::to_string(i);
            if (auto r = index(images[i], "bufferView", ip, views.size(), "bufferView", false); !r) return r.error();
            if (auto r = string(images[i], "uri", ip, ""); !r) return r.error();
            if (auto r = string(images[i], "mimeType", ip, ""); !r) return r.error();
        }
        const json& meshes = arrayOf(doc, "meshes");
        for (size_t m = 0; m < meshes.size(); ++m) {
            const std::string mp = "/meshes/" + std::to_string(m);
            MK_TRY(prims, array(meshes[m], "primitives", mp, true));
            for (size_t p = 0; p < prims->size(); ++p)
                if (auto r = primitive((*prims)[p], mp + "/primitives/" + std::to_string(p)); !r) return r.error();
        }
        const json& nodes = arrayOf(doc, "nodes");
        for (size_t n = 0; n < nodes.size(); ++n)
            if (auto r = index(nodes[n], "mesh", "/nodes/" + std::to_string(n), meshes.size(), "mesh", false); !r)
                return r.error();
        const json& animations = arrayOf(doc, "animations");
        for (size_t a = 0; a < animations.size(); ++a)
            if (auto r = animation(animations[a], "/animations/" + std::to_string(a)); !r) return r.error();
        return Unit{};
    }
};

}  // namespace

uint64_t componentBytes(uint64_t componentType) {
    switch (componentType) {
        case 5120: case 5121: return 1;  // BYTE, UNSIGNED_BYTE
        case 5122: case 5123: return 2;  // SHORT, UNSIGNED_SHORT
        case 5125: case 5126: return 4;  // UNSIGNED_INT, FLOAT
        default: return 0;
    }
}

uint64_t componentsOf(const std::string& type) {
    if (type == "SCALAR") return 1;
    if (type == "VEC2") return 2;
    if (type == "VEC3") return 3;
    if (type == "VEC4" || type == "MAT2") return 4;
    if (type == "MAT3") return 9;
    if (type == "MAT4") return 16;
    return 0;
}

bool mulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t& out) {
    uint64_t p = 0;
    if (__builtin_mul_overflow(a, b, &p)) return false;
    return !__builtin_add_overflow(p, c, &out);
}

Error pointerError(const std::string& file, const std::string& pointer, const std::string& what) {
    return Error{ErrorKind::Input, file, 0, (pointer.empty() ? std::string("/") : pointer) + ": " + what,
                 "the file is not valid glTF 2.0: check it with the Khronos glTF-Validator (docs/gltf-reading.md)"};
}

Result<std::vector<BufferSpec>> checkTopLevel(const json& doc, const std::string& file) {
    const Checker c{file};
    if (!doc.is_object()) return c.error("", "the JSON top level is not an object");
    MK_TRY(asset, c.object(doc, "asset", "", true));
    MK_TRY(version, c.string(*asset, "version", "/asset", nullptr));
    if (version.rfind("2.", 0) != 0)
        return c.error("/asset/version", "'" + version + "': only glTF 2.0 is read (convert older files first)");
    for (const char* key : kTopArrays) {
        MK_TRY(arr, c.array(doc, key, "", false));
        if (!arr) continue;
        for (size_t i = 0; i < arr->size(); ++i)
            if (!(*arr)[i].is_object()) return c.error("/" + std::string(key) + "/" + std::to_string(i), "is not an object");
    }
    for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
        MK_TRY(arr, c.array(doc, key, "", false));
        if (arr)
            for (size_t i = 0; i < arr->size(); ++i)
                if (!(*arr)[i].is_string()) return c.error("/" + std::string(key) + "/" + std::to_string(i), "is not a string");
    }
    std::vector<BufferSpec> out;
    const json& buffers = arrayOf(doc, "buffers");
    for (size_t i = 0; i < buffers.size(); ++i) {
        const std::string ptr = "/buffers/" + std::to_string(i);
        BufferSpec spec;
        MK_TRY(length, c.uint(buffers[i], "byteLength", ptr, std::nullopt, 1));
        spec.byteLength = length;
        spec.hasUri = buffers[i].contains("uri");
        MK_TRY(uri, c.string(buffers[i], "uri", ptr, ""));
        spec.uri = uri;
        MK_TRY(exts, c.object(buffers[i], "extensions", ptr, false));
        for (const char* name : {"EXT_meshopt_compression", "KHR_meshopt_compression"})
            if (exts && exts->contains(name)) {
                MK_TRY(ext, c.object(*exts, name, ptr + "/extensions", true));
                MK_TRY(fallback, c.boolean(*ext, "fallback", ptr + "/extensions/" + name));
                spec.fallback = spec.fallback || fallback;
            }
        out.push_back(spec);
    }
    return out;
}

Result<Unit> checkDocument(const json& doc, const std::vector<BufferSpec>& buffers, const std::vector<uint64_t>& present,
                           const std::string& file) {
    return DocChecker{{file}, doc, buffers, present}.run();
}

namespace {

// Bytes `offset` .. + (count-1) x stride + elementBytes of bufferView `viewIndex`, and the view
// within its buffer's real bytes.
Result<Unit> modelRange(const tinygltf::Model& model, int viewIndex, uint64_t offset, uint64_t count,
                        uint64_t elementBytes, const std::string& ptr, const std::string& file) {
    if (viewIndex < 0 || size_t(viewIndex) >= model.bufferViews.size())
        return pointerError(file, ptr, "bufferView " + std::to_string(viewIndex) + " does not exist");
    const auto& view = model.bufferViews[size_t(viewIndex)];
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
        return pointerError(file, ptr, "bufferView " + std::to_string(viewIndex) + " has no buffer");
    uint64_t viewEnd = 0;
    if (!mulAdd(1, view.byteOffset, view.byteLength, viewEnd) || viewEnd > model.buffers[size_t(view.buffer)].data.size())
        return pointerError(file, ptr, "bufferView " + std::to_string(viewIndex) + " reaches past its buffer");
    const uint64_t stride = view.byteStride ? view.byteStride : elementBytes;
    if (stride < elementBytes)
        return pointerError(file, ptr, "bufferView " + std::to_string(viewIndex) + " has a byteStride of " +
                                           std::to_string(stride) + ", less than the element size " +
                                           std::to_string(elementBytes));
    uint64_t end = 0;
    if (count == 0 || !mulAdd(count - 1, stride, elementBytes, end) || !mulAdd(1, end, offset, end) ||
        end > view.byteLength)
        return pointerError(file, ptr, std::to_string(count) + " elements of " + std::to_string(elementBytes) +
                                           " bytes from byte " + std::to_string(offset) + " reach past the " +
                                           std::to_string(view.byteLength) + " bytes of bufferView " +
                                           std::to_string(viewIndex));
    return Unit{};
}

uint64_t legalComponentBytes(int componentType) {
    return componentType == TINYGLTF_COMPONENT_TYPE_INT || componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE
               ? 0
               : componentBytes(uint64_t(componentType < 0 ? 0 : componentType));
}

}  // namespace

Result<Unit> checkModelAccessor(const tinygltf::Model& model, size_t index, uint64_t maxZeroBytes,
                                const std::string& file) {
    const std::string ptr = "/accessors/" + std::to_string(index);
    if (index >= model.accessors.size()) return pointerError(file, ptr, "does not exist");
    const auto& acc = model.accessors[index];
    const int components = tinygltf::GetNumComponentsInType(uint32_t(acc.type));
    const uint64_t csize = legalComponentBytes(acc.componentType);
    if (components <= 0 || csize == 0) return pointerError(file, ptr, "has an unknown type or componentType");
    uint64_t elementBytes = 0, total = 0;
    if (acc.count == 0 || !mulAdd(uint64_t(components), csize, 0, elementBytes) ||
        !mulAdd(acc.count, elementBytes, 0, total))
        return pointerError(file, ptr + "/count", std::to_string(acc.count) + " is not a usable element count");
    if (acc.bufferView >= 0) {
        if (auto r = modelRange(model, acc.bufferView, acc.byteOffset, acc.count, elementBytes, ptr, file); !r) return r;
    } else if (total > maxZeroBytes) {
        // No bytes back these elements (all zeros, or sparse): bound them by what the file holds.
        return pointerError(file, ptr + "/count", std::to_string(acc.count) + " elements without a bufferView would take " +
                                                      std::to_string(total) + " bytes, more than the " +
                                                      std::to_string(maxZeroBytes) + " bytes the file's buffers hold");
    }
    if (!acc.sparse.isSparse) return Unit{};
    const auto& sp = acc.sparse;
    if (sp.count <= 0 || uint64_t(sp.count) > acc.count)
        return pointerError(file, ptr + "/sparse/count", std::to_string(sp.count) + " is not in 1.." + std::to_string(acc.count));
    const int itype = sp.indices.componentType;
    const uint64_t isize = itype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1
                           : itype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                           : itype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ? 4 : 0;
    if (isize == 0) return pointerError(file, ptr + "/sparse/indices/componentType", "is not an unsigned integer type");
    if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
        return pointerError(file, ptr + "/sparse", "has a negative byteOffset");
    if (auto r = modelRange(model, sp.indices.bufferView, uint64_t(sp.indices.byteOffset), uint64_t(sp.count), isize,
                            ptr + "/sparse/indices", file); !r)
        return r;
    if (auto r = modelRange(model, sp.values.bufferView, uint64_t(sp.values.byteOffset), uint64_t(sp.count), elementBytes,
                            ptr + "/sparse/values", file); !r)
        return r;
    // The index values themselves: each must name an element of the accessor.
    const auto& view = model.bufferViews[size_t(sp.indices.bufferView)];
    const uint64_t stride = view.byteStride ? view.byteStride : isize;
    const uint8_t* base = model.buffers[size_t(view.buffer)].data.data() + view.byteOffset + uint64_t(sp.indices.byteOffset);
    for (uint64_t i = 0; i < uint64_t(sp.count); ++i) {
        uint32_t v = 0;
        const uint8_t* p = base + i * stride;
        if (isize == 1) v = p[0];
        else if (isize == 2) { uint16_t s; std::memcpy(&s, p, 2); v = s; }
        else std::memcpy(&v, p, 4);
        if (v >= acc.count)
            return pointerError(file, ptr + "/sparse/indices", "index " + std::to_string(i) + " is " + std::to_string(v) +
                                                                   ", not below the count " + std::to_string(acc.count));
    }
    return Unit{};
}

}  // namespace morphkit
