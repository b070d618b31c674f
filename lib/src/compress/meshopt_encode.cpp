// EXT_meshopt_compression or KHR_meshopt_compression over a finished GLB: every vertex, index and
// animation bufferView is encoded into buffer 0 (index views and EXT's vertex views with
// meshoptimizer 0.18's codecs, KHR's vertex views with the version 1 codec, meshopt_v1_encode.cpp); the decoded views live in buffer 1, which
// has no data ("fallback": the extension is required). Working on the GLB's JSON keeps the rest of
// the pipeline unaware of compression. The decoder is here too, for `inspect`.
#include "compress/compress.hpp"
#include "gltf/glb.hpp"
#include "gltf/gltf_check.hpp"
#include "compress/meshopt_decode.hpp"
#include "compress/meshopt_v1.hpp"

#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <thread>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

namespace morphkit {
namespace {

using nlohmann::json;

constexpr const char* kExt = "EXT_meshopt_compression";
constexpr const char* kKhr = "KHR_meshopt_compression";

void addExtension(json& doc, const char* list, const char* name) {
    if (!doc.contains(list)) doc[list] = json::array();
    for (const auto& e : doc[list])
        if (e == name) return;
    doc[list].push_back(name);
}

void align4(std::vector<uint8_t>& b) { b.resize((b.size() + 3) & ~size_t(3), 0); }

// What each accessor is in the meshes: "base:NAME", "target:NAME", "indices", or "" (animation...).
std::vector<std::string> accessorRoles(const json& doc) {
    std::vector<std::string> role(doc.value("accessors", json::array()).size());
    auto set = [&](const json& a, const std::string& r) {
        if (a.is_number_unsigned() && a.get<size_t>() < role.size()) {
            std::string& cur = role[a.get<size_t>()];
            cur = cur.empty() || cur == r ? r : "mixed";
        }
    };
    for (const auto& mesh : doc.value("meshes", json::array()))
        for (const auto& prim : mesh.value("primitives", json::array())) {
            if (prim.contains("indices")) set(prim["indices"], "indices");
            if (prim.contains("attributes"))
                for (const auto& [name, a] : prim["attributes"].items()) set(a, "base:" + name);
            if (prim.contains("targets"))
                for (const auto& target : prim["targets"])
                    for (const auto& [name, a] : target.items()) set(a, "target:" + name);
        }
    return role;
}

// Fewer, larger views: the vertex views of one role (e.g. every primitive's base POSITION, or every
// target's NORMAL deltas) with the same stride and element type become one view, each accessor
// pointing at its part by byteOffset (the view gets an explicit byteStride). The JSON shrinks (one view
// and one extension object instead of hundreds) and the codec sees longer streams. Only views read
// by dense accessors of a single role are merged; everything else is kept as it was.
void mergeViewsByRole(json& doc, std::vector<uint8_t>& bin) {
    json& views = doc["bufferViews"];
    json& accessors = doc["accessors"];
    const auto role = accessorRoles(doc);
    std::vector<std::string> key(views.size());
    std::vector<bool> mergeable(views.size(), true);
    std::vector<size_t> strideOf(views.size(), 0);
    for (size_t a = 0; a < accessors.size(); ++a) {
        const json& acc = accessors[a];
        if (acc.contains("sparse")) {
            for (const char* part : {"indices", "values"}) {
                const size_t v = acc["sparse"][part].value("bufferView", size_t(0));
                if (v < views.size()) mergeable[v] = false;
            }
        }
        if (!acc.contains("bufferView")) continue;
        const size_t v = acc["bufferView"];
        if (v >= views.size()) continue;
        const json& view = views[v];
        const int target = view.value("target", 0);
        std::string k = role[a] + "|" + std::to_string(view.value("byteStride", 0)) + "|" +
                        std::to_string(acc.value("componentType", 0)) + "|" + acc.value("type", std::string()) + "|" +
                        (acc.value("normalized", false) ? "n" : "") + "|" + std::to_string(target);
        // Index views of one index type merge too (one TRIANGLES stream): in strip order with index
        // codec version 1 the restart at 0 of each primitive costs nothing measurable (ICT rig:
        // 58,376 bytes in 12 views, 58,213 in one, and 2 KB less JSON).
        const bool ok = (role[a].rfind("base:", 0) == 0 && target == 34962) ||
                        (role[a].rfind("target:", 0) == 0 && target == 34962) ||
                        (role[a] == "indices" && target == 34963);
        // Two accessors in one vertex view need an explicit byteStride (a multiple of 4).
        const size_t element = componentBytes(acc.value("componentType", 5126u)) *
                               componentsOf(acc.value("type", std::string()));
        const size_t stride = view.value("byteStride", element);
        if (target == 34962 && (stride % 4 != 0 || stride < element)) mergeable[v] = false;
        if (!ok || (!key[v].empty() && key[v] != k)) mergeable[v] = false;
        key[v] = k;
        if (target == 34962) strideOf[v] = stride;
    }
    std::vector<uint8_t> out;
    json merged = json::array();
    std::map<std::string, size_t> groupView;      // key -> index in `merged`
    std::vector<size_t> newView(views.size());
    std::vector<size_t> shift(views.size(), 0);   // byteOffset of the old view inside the new one
    for (size_t v = 0; v < views.size(); ++v) {
        const json& view = views[v];
        const size_t offset = view.value("byteOffset", size_t(0)), length = view.value("byteLength", size_t(0));
        if (view.value("buffer", 0) != 0 || offset + length > bin.size()) return;  // the caller reports it
        const size_t stride = view.value("byteStride", size_t(0));
        const bool join = mergeable[v] && !key[v].empty() && (stride == 0 || length % stride == 0);
        auto it = join ? groupView.find(key[v]) : groupView.end();
        if (it == groupView.end()) {
            merged.push_back(view);
            if (join && strideOf[v] > 0) merged.back()["byteStride"] = strideOf[v];
            newView[v] = merged.size() - 1;
            if (join) groupView.emplace(key[v], newView[v]);
        } else {
            newView[v] = it->second;
        }
    }
    // Write the data group by group so each merged view is contiguous.
    std::vector<std::vector<size_t>> parts(merged.size());
    for (size_t v = 0; v < views.size(); ++v) parts[newView[v]].push_back(v);
    for (size_t m = 0; m < merged.size(); ++m) {
        align4(out);
        merged[m]["byteOffset"] = out.size();
        size_t length = 0;
        for (size_t v : parts[m]) {
            const size_t offset = views[v].value("byteOffset", size_t(0)), n = views[v]["byteLength"].get<size_t>();
            shift[v] = length;
            out.insert(out.end(), bin.begin() + long(offset), bin.begin() + long(offset + n));
            length += n;
        }
        merged[m]["byteLength"] = length;
    }
    for (auto& acc : accessors) {
        if (acc.contains("bufferView")) {
            const size_t v = acc["bufferView"];
            if (v < views.size()) {
                acc["bufferView"] = newView[v];
                const size_t at = acc.value("byteOffset", size_t(0)) + shift[v];
                if (at) acc["byteOffset"] = at;
            }
        }
        if (acc.contains("sparse"))
            for (const char* part : {"indices", "values"}) {
                json& sp = acc["sparse"][part];
                const size_t v = sp.value("bufferView", size_t(0));
                if (v < views.size()) sp["bufferView"] = newView[v];  // never merged: shift is 0
            }
    }
    if (doc.contains("images"))
        for (auto& image : doc["images"])
            if (image.contains("bufferView") && image["bufferView"].get<size_t>() < views.size())
                image["bufferView"] = newView[image["bufferView"].get<size_t>()];
    views = merged;
    bin.swap(out);
}

}  // namespace

// Base normals that already are an 8-bit octahedral decode (quantizeNormalsOct) should get that
// code back, not a neighbour whose decode differs by a step (a second rounding): where the
// encoder's code does not decode to the stored snorm8 xyz, the first of its 8 neighbours that does
// is used. `code`: count x 4 bytes from meshopt_encodeFilterOct; `stored`: the snorm8 normals.
void keepOctahedralRoundTrip(uint8_t* code, const uint8_t* stored, size_t count) {
    for (size_t i = 0; i < count; ++i) {
        uint8_t* c = code + 4 * i;
        const uint8_t* want = stored + 4 * i;
        auto decodesTo = [&](int8_t x, int8_t y) {
            uint8_t t[4] = {uint8_t(x), uint8_t(y), c[2], c[3]};
            meshopt_decodeFilterOct(t, 1, 4);
            return t[0] == want[0] && t[1] == want[1] && t[2] == want[2];
        };
        const int8_t x = int8_t(c[0]), y = int8_t(c[1]), one = int8_t(c[2]);
        if (decodesTo(x, y)) continue;
        bool found = false;
        for (int dx = -1; dx <= 1 && !found; ++dx)
            for (int dy = -1; dy <= 1 && !found; ++dy) {
                const int nx = x + dx, ny = y + dy;
                if ((dx == 0 && dy == 0) || std::abs(nx) > one || std::abs(ny) > one) continue;
                if (decodesTo(int8_t(nx), int8_t(ny))) {
                    c[0] = uint8_t(int8_t(nx));
                    c[1] = uint8_t(int8_t(ny));
                    found = true;
                }
            }
    }
}

Result<std::vector<uint8_t>> meshoptCompressGlb(const std::vector<uint8_t>& glbBytes, unsigned threads,
                                                MeshoptExtension extension) {
    const bool khr = extension == MeshoptExtension::Khr;
    const char* name = khr ? kKhr : kExt;
    auto parsed = parseGlb(glbBytes);
    if (!parsed) return parsed.error();
    json& doc = parsed.value().doc;
    std::vector<uint8_t>& bin = parsed.value().bin;
    if (!doc.contains("bufferViews") || !doc.contains("accessors")) return glbBytes;
    mergeViewsByRole(doc, bin);
    json& views = doc["bufferViews"];
    // Index codec version 1 (EXT_meshopt_compression allows 0 and 1; gltfpack writes 1): it codes
    // the triangle-strip-like order reorder.cpp produces better. The setting is process-wide and
    // always the same, so output stays deterministic.
    meshopt_encodeIndexVersion(1);

    // Element size of each view, from the accessors that read it (dense data only: our sparse
    // parts are never written when compressing, see gltf_build.cpp).
    std::vector<size_t> elementSize(views.size(), 0);
    std::vector<bool> sparsePart(views.size(), false);
    for (const auto& acc : doc.value("accessors", json::array())) {
        if (acc.contains("bufferView")) {
            const size_t v = acc["bufferView"];
            if (v < views.size())
                elementSize[v] = componentBytes(acc.value("componentType", 5126u)) * componentsOf(acc.value("type", std::string()));
        }
        if (acc.contains("sparse")) {
            for (const char* part : {"indices", "values"}) {
                const size_t v = acc["sparse"][part].value("bufferView", size_t(0));
                if (v < views.size()) sparsePart[v] = true;
            }
        }
    }

    // Base normals stored as normalized BYTE VEC3 with stride 4, in a view of their own, take the
    // OCTAHEDRAL filter (8-bit; the spec allows it for int8x4 / int16x4 storage). Target normals are
    // deltas, not unit vectors: no filter there.
    std::vector<bool> octahedral(views.size(), false);
    {
        const auto role = accessorRoles(doc);
        std::vector<int> normals(views.size(), 0), others(views.size(), 0);
        const json& accessors = doc["accessors"];
        for (size_t a = 0; a < accessors.size(); ++a) {
            const json& acc = accessors[a];
            if (!acc.contains("bufferView") || acc["bufferView"].get<size_t>() >= views.size()) continue;
            const size_t v = acc["bufferView"];
            const bool unit = role[a] == "base:NORMAL" && !acc.contains("sparse") &&
                              acc.value("componentType", 0) == 5120 && acc.value("normalized", false) &&
                              acc.value("type", std::string()) == "VEC3" && acc.value("byteOffset", size_t(0)) % 4 == 0;
            ++(unit ? normals : others)[v];
        }
        for (size_t v = 0; v < views.size(); ++v)
            octahedral[v] = normals[v] > 0 && others[v] == 0 && views[v].value("byteStride", 0) == 4 &&
                            views[v].value("byteLength", size_t(0)) % 4 == 0;
    }

    // Each view is encoded on its own (on `threads` workers, into its own slot), then the results
    // are laid out in view order: the bytes do not depend on the thread count.
    struct Encoded {
        enum Kind { Stored, Triangles, Attributes } kind = Stored;
        std::vector<uint8_t> bytes;
        size_t count = 0, stride = 0;
        bool octahedral = false;
    };
    for (size_t v = 0; v < views.size(); ++v) {
        const size_t offset = views[v].value("byteOffset", size_t(0));
        const size_t length = views[v]["byteLength"];
        if (views[v].value("buffer", 0) != 0 || offset + length > bin.size())
            return Error{ErrorKind::Output, "", 0, "bufferView " + std::to_string(v) + " is outside the GLB body", ""};
    }
    std::vector<Encoded> enc(views.size());
    std::vector<size_t> offsetOf(views.size()), lengthOf(views.size()), strideOf(views.size());
    std::vector<int> targetOf(views.size());
    for (size_t v = 0; v < views.size(); ++v) {  // read the JSON before the workers start
        offsetOf[v] = views[v].value("byteOffset", size_t(0));
        lengthOf[v] = views[v]["byteLength"];
        targetOf[v] = views[v].value("target", 0);
        strideOf[v] = views[v].value("byteStride", elementSize[v]);
    }
    std::vector<size_t> otherStride(views.size(), 0);  // a second stride to try; the smaller stream is kept
    // Animation views (no target): outputs are encoded one key's weights per element (rounded up to
    // 4 bytes, as gltf_build.cpp lays them out), so each byte position follows one target through
    // time; 16- and 8-bit outputs need it, since a 2-byte element is not an ATTRIBUTES stride.
    // Times and anything else keep their element size, or 4 where that is not a stride.
    {
        const json& accessors = doc["accessors"];
        std::vector<size_t> animStride(views.size(), 0);
        std::vector<bool> conflict(views.size(), false), animation(views.size(), false);
        auto accessorAt = [&](const json& i) -> const json* {
            return i.is_number_unsigned() && i.get<size_t>() < accessors.size() ? &accessors[i.get<size_t>()] : nullptr;
        };
        for (const auto& anim : doc.value("animations", json::array()))
            for (const auto& smp : anim.value("samplers", json::array())) {
                const json* in = smp.contains("input") ? accessorAt(smp["input"]) : nullptr;
                const json* out = smp.contains("output") ? accessorAt(smp["output"]) : nullptr;
                for (const json* a : {in, out})
                    if (a && a->contains("bufferView") && (*a)["bufferView"].get<size_t>() < views.size())
                        animation[(*a)["bufferView"].get<size_t>()] = true;
                if (!in || !out || !out->contains("bufferView") || out->contains("sparse")) continue;
                const size_t v = (*out)["bufferView"];
                if (v >= views.size()) continue;
                const size_t keys = in->value("count", size_t(0)), count = out->value("count", size_t(0));
                const size_t per = smp.value("interpolation", std::string("LINEAR")) == "CUBICSPLINE" ? 3 : 1;
                const size_t cb = componentBytes(out->value("componentType", 5126u));
                size_t stride = 0;
                if (keys > 0 && count % (keys * per) == 0 && out->value("type", std::string()) == "SCALAR") {
                    const size_t element = count / (keys * per) * cb;
                    stride = element % 4 == 0 ? element : (2 * element) % 4 == 0 ? 2 * element : 4 * element;
                    if (stride == 0 || stride > 256) stride = 4;
                }
                if (stride == 0 || out->value("byteOffset", size_t(0)) % stride != 0 ||
                    (animStride[v] != 0 && animStride[v] != stride))
                    conflict[v] = true;
                animStride[v] = stride;
            }
        for (size_t v = 0; v < views.size(); ++v) {
            if (!animation[v] || targetOf[v] != 0 || views[v].contains("byteStride") || sparsePart[v]) continue;
            if (animStride[v] != 0 && !conflict[v] && lengthOf[v] % animStride[v] == 0) {
                strideOf[v] = animStride[v];
                if (animStride[v] != 4 && lengthOf[v] % 4 == 0) otherStride[v] = 4;  // whichever is smaller
            } else if (strideOf[v] % 4 != 0 && lengthOf[v] % 4 == 0) {
                strideOf[v] = 4;
            }
        }
    }
    std::atomic<size_t> next{0};
    auto work = [&]() {
        for (size_t v = next++; v < views.size(); v = next++) {
            const uint8_t* data = bin.data() + offsetOf[v];
            const size_t length = lengthOf[v], stride = strideOf[v];
            Encoded& e = enc[v];
            if (targetOf[v] == 34963 && (stride == 2 || stride == 4) && length % (3 * stride) == 0) {
                const size_t count = length / stride;
                std::vector<unsigned int> idx(count);
                unsigned int maxIndex = 0;
                for (size_t i = 0; i < count; ++i) {
                    if (stride == 2) { uint16_t s16; std::memcpy(&s16, data + 2 * i, 2); idx[i] = s16; }
                    else std::memcpy(&idx[i], data + 4 * i, 4);
                    maxIndex = std::max(maxIndex, idx[i]);
                }
                e.bytes.resize(meshopt_encodeIndexBufferBound(count, size_t(maxIndex) + 1));
                e.bytes.resize(meshopt_encodeIndexBuffer(e.bytes.data(), e.bytes.size(), idx.data(), count));
                e.kind = Encoded::Triangles;
                e.count = count;
                e.stride = stride;
            } else if (!sparsePart[v] && stride > 0 && stride % 4 == 0 && stride <= 256 && length % stride == 0 &&
                       elementSize[v] > 0) {
                // Vertex streams (base and morph targets alike) and animation keys and values.
                const size_t count = length / stride;
                std::vector<uint8_t> filtered;
                if (octahedral[v]) {  // snorm8 xyz -> unit vectors -> 8-bit octahedral
                    std::vector<float> unit(count * 4, 0.0f);
                    for (size_t i = 0; i < count; ++i)
                        for (size_t k = 0; k < 3; ++k)
                            unit[4 * i + k] = std::max(-1.0f, float(int8_t(data[4 * i + k])) / 127.0f);
                    filtered.resize(length);
                    meshopt_encodeFilterOct(filtered.data(), count, 4, 8, unit.data());
                    keepOctahedralRoundTrip(filtered.data(), data, count);
                    data = filtered.data();
                    e.octahedral = true;
                }
                auto encode = [&](size_t n, size_t s) {
                    if (khr) return encodeVertexStreamV1(data, n, s);
                    std::vector<uint8_t> b(meshopt_encodeVertexBufferBound(n, s));
                    b.resize(meshopt_encodeVertexBuffer(b.data(), b.size(), data, n, s));
                    return b;
                };
                e.bytes = encode(count, stride);
                e.kind = Encoded::Attributes;
                e.count = count;
                e.stride = stride;
                // Animation outputs: one key per element suits LINEAR weights; CUBICSPLINE keys
                // alternate in-tangents, values and out-tangents, which often code smaller 4 bytes
                // at a time (neighbouring targets). Both are exact; the smaller is kept.
                if (const size_t other = otherStride[v]; other != 0) {
                    auto alt = encode(length / other, other);
                    if (alt.size() < e.bytes.size()) e.bytes = std::move(alt), e.count = length / other, e.stride = other;
                }
            }
        }
    };
    std::vector<std::thread> pool;
    for (size_t t = 1; t < std::min<size_t>(std::max(1u, threads), views.size()); ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();

    std::vector<uint8_t> out;       // buffer 0: compressed data and the views left as they were
    size_t fallbackBytes = 0;       // buffer 1: where the decoded views go
    for (size_t v = 0; v < views.size(); ++v) {
        json& view = views[v];
        Encoded& e = enc[v];
        if (e.kind == Encoded::Stored) {  // images and anything the codecs cannot take: stored as is in buffer 0
            align4(out);
            view["byteOffset"] = out.size();
            out.insert(out.end(), bin.begin() + long(offsetOf[v]), bin.begin() + long(offsetOf[v] + lengthOf[v]));
            continue;
        }
        json ext;
        if (e.kind == Encoded::Triangles) {
            ext = {{"byteStride", e.stride}, {"count", e.count}, {"mode", "TRIANGLES"}};
        } else {
            if (e.octahedral) ext["filter"] = "OCTAHEDRAL";
            ext["byteStride"] = e.stride;
            ext["count"] = e.count;
            ext["mode"] = "ATTRIBUTES";
        }
        align4(out);
        ext["buffer"] = 0;
        ext["byteOffset"] = out.size();
        ext["byteLength"] = e.bytes.size();
        out.insert(out.end(), e.bytes.begin(), e.bytes.end());
        std::vector<uint8_t>().swap(e.bytes);
        fallbackBytes = (fallbackBytes + 3) & ~size_t(3);
        view["buffer"] = 1;
        view["byteOffset"] = fallbackBytes;
        fallbackBytes += lengthOf[v];
        view["extensions"][name] = ext;
    }
    align4(out);
    doc["buffers"] = json::array({json{{"byteLength", out.size()}},
                                  json{{"byteLength", fallbackBytes}, {"extensions", {{name, {{"fallback", true}}}}}}});
    addExtension(doc, "extensionsUsed", name);
    addExtension(doc, "extensionsRequired", name);
    return writeGlb(doc, std::move(out));
}

const char* meshoptExtensionOf(const json& object) {
    auto it = object.find("extensions");
    if (it == object.end() || !it->is_object()) return nullptr;
    return it->contains(kKhr) ? kKhr : it->contains(kExt) ? kExt : nullptr;
}

namespace {

// KHR_meshopt_compression: the vertex codec in both versions is ours (meshopt_v1_decode.cpp); the
// index codecs are EXT's version 1, whose header byte is the only one KHR allows.
Result<Unit> decodeKhrView(uint8_t* out, size_t n, size_t s, const std::string& mode, const std::string& filter,
                           const uint8_t* src, size_t srcBytes) {
    auto fail = [](const std::string& m) { return Error{ErrorKind::Input, "", 0, m, ""}; };
    if (mode == "ATTRIBUTES") {
        auto rc = decodeVertexStream(out, n, s, src, srcBytes);
        if (!rc) return rc;
        if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out, n, s);
        if (filter == "QUATERNION") meshopt_decodeFilterQuat(out, n, s);
        if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(out, n, s);
        if (filter == "COLOR") decodeFilterColor(out, n, s);
        return Unit{};
    }
    const unsigned header = mode == "TRIANGLES" ? 0xe1 : 0xd1;
    if (srcBytes == 0 || src[0] != header) {
        char got[8];
        std::snprintf(got, sizeof got, "0x%02x", srcBytes ? unsigned(src[0]) : 0u);
        return fail("the " + mode + " stream's header byte is " + (srcBytes ? std::string(got) : "missing") +
                    ", not " + (header == 0xe1 ? "0xe1" : "0xd1"));
    }
    const int rc = mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(out, n, s, src, srcBytes)
                                       : meshopt_decodeIndexSequence(out, n, s, src, srcBytes);
    if (rc != 0)
        return fail("the " + mode + " stream does not decode (meshoptimizer error " + std::to_string(rc) +
                    "): it is truncated, has bytes left over, or count does not match it");
    return Unit{};
}

}  // namespace

Result<Unit> meshoptDecodeView(uint8_t* out, uint64_t count, uint64_t stride, const std::string& mode,
                               const std::string& filter, const uint8_t* src, size_t srcBytes,
                               MeshoptExtension extension) {
    // Only ever called on a view gltf_check.cpp accepted: meshoptimizer asserts (aborts) on a stride
    // its codec or filter cannot take, so those are refused there, before we get here.
    const size_t n = size_t(count), s = size_t(stride);
    if (extension == MeshoptExtension::Khr) return decodeKhrView(out, n, s, mode, filter, src, srcBytes);
    int rc = -1;
    if (mode == "ATTRIBUTES") {
        rc = meshopt_decodeVertexBuffer(out, n, s, src, srcBytes);
        if (rc == 0 && filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out, n, s);
        if (rc == 0 && filter == "QUATERNION") meshopt_decodeFilterQuat(out, n, s);
        if (rc == 0 && filter == "EXPONENTIAL") meshopt_decodeFilterExp(out, n, s);
    } else if (mode == "TRIANGLES") {
        rc = meshopt_decodeIndexBuffer(out, n, s, src, srcBytes);
    } else if (mode == "INDICES") {
        rc = meshopt_decodeIndexSequence(out, n, s, src, srcBytes);
    }
    if (rc != 0)
        return Error{ErrorKind::Input, "", 0, "the compressed data does not decode (meshoptimizer error " +
                                                  std::to_string(rc) + ")", ""};
    return Unit{};
}

// The inverse: a GLB whose meshopt views are decoded into buffer 0, extension removed, so that a
// plain glTF reader (tinygltf) can read it. Filters are undone as the extension specifies. Every
// member is checked first (gltf_check.cpp), so any bytes are safe here.
Result<std::vector<uint8_t>> meshoptDecompressGlb(const std::vector<uint8_t>& glbBytes) {
    auto parsed = parseGlb(glbBytes);
    if (!parsed) return parsed.error();
    json& doc = parsed.value().doc;
    const std::vector<uint8_t>& bin = parsed.value().bin;
    auto specs = checkTopLevel(doc, "");
    if (!specs) return specs.error();
    std::vector<uint64_t> present;
    for (size_t b = 0; b < specs.value().size(); ++b) {
        const BufferSpec& spec = specs.value()[b];
        if (!spec.fallback && (b != 0 || spec.hasUri))
            return pointerError("", "/buffers/" + std::to_string(b), "only buffer 0 (the BIN chunk) can hold data here");
        present.push_back(spec.fallback ? 0 : bin.size());
        if (!spec.fallback && bin.size() < spec.byteLength)
            return pointerError("", "/buffers/0", "the BIN chunk is shorter than its byteLength");
    }
    if (auto ok = checkDocument(doc, specs.value(), present, ""); !ok) return ok.error();
    if (!doc.contains("bufferViews")) return glbBytes;
    std::vector<uint8_t> out;
    size_t v = 0;
    for (json& view : doc["bufferViews"]) {
        const std::string ptr = "/bufferViews/" + std::to_string(v++);
        const char* ext = meshoptExtensionOf(view);
        const bool compressed = ext != nullptr;
        const json& src = compressed ? view["extensions"][ext] : view;
        const size_t offset = src.value("byteOffset", size_t(0)), length = src["byteLength"].get<size_t>();
        align4(out);
        const size_t at = out.size();
        if (!compressed) {
            out.insert(out.end(), bin.begin() + long(offset), bin.begin() + long(offset + length));
        } else {
            const uint64_t stride = src["byteStride"].get<uint64_t>(), count = src["count"].get<uint64_t>();
            out.resize(at + size_t(stride * count));  // checked: equals the view's byteLength
            auto rc = meshoptDecodeView(out.data() + at, count, stride, src["mode"].get<std::string>(),
                                        src.value("filter", "NONE"), bin.data() + offset, length,
                                        ext == std::string(kKhr) ? MeshoptExtension::Khr : MeshoptExtension::Ext);
            if (!rc) return pointerError("", ptr, rc.error().message);
            view.erase("extensions");
        }
        view["buffer"] = 0;
        view["byteOffset"] = at;
    }
    align4(out);
    doc["buffers"] = json::array({json{{"byteLength", out.size()}}});
    for (const char* list : {"extensionsUsed", "extensionsRequired"})
        if (doc.contains(list)) {
            json kept = json::array();
            for (const auto& e : doc[list])
                if (e != kExt && e != kKhr) kept.push_back(e);
            doc[list] = kept;
        }
    return writeGlb(doc, std::move(out));
}

}  // namespace morphkit
