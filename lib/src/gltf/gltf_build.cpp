// Stage 4: Asset -> glTF model. One buffer; one bufferView per accessor; one node and one mesh
// whose primitives (one per material) all carry every target, as the spec requires.
#include "gltf/gltf_model.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <map>
#include <atomic>
#include <thread>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"
#include "io/input.hpp"
#include "compress/compress.hpp"
#include "anim/weight_storage.hpp"

namespace morphkit {
namespace {

constexpr int kArrayBuffer = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kElementArrayBuffer = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

// Lays views out in buffer 0, each 4-byte aligned (the strictest alignment glTF asks of us). The
// bytes are not copied into one buffer here: each view's vector is kept as a part, and the file
// writer copies the parts once, straight into the output (gltf_write.cpp).
struct BufferWriter {
    tinygltf::Model& model;
    BinParts& bin;
    std::map<std::vector<uint8_t>, int> textureOf;  // image bytes -> texture index, so each is embedded once
    int addView(std::vector<uint8_t> bytes, int target) {
        const size_t offset = (bin.size + 3) & ~size_t(3);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = offset;
        view.byteLength = bytes.size();
        view.target = target;  // 0 = none: animation, sparse and image data must not have one
        bin.size = offset + bytes.size();
        bin.parts.push_back({offset, std::move(bytes)});
        model.bufferViews.push_back(view);
        return int(model.bufferViews.size() - 1);
    }
    int addView(const void* data, size_t bytes, int target) {
        const auto* p = static_cast<const uint8_t*>(data);
        return addView(std::vector<uint8_t>(p, p + bytes), target);
    }
    int addAccessor(tinygltf::Accessor acc) {
        model.accessors.push_back(std::move(acc));
        return int(model.accessors.size() - 1);
    }
};

// One vertex attribute, encoded: `count` elements of `packed` meaningful bytes, laid out `stride`
// bytes apart in `dense` (stride > packed when vertex elements are padded to 4-byte alignment).
struct Stream {
    std::vector<uint8_t> dense;
    size_t count = 0;
    size_t stride = 0;
    size_t packed = 0;
    int componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    int type = TINYGLTF_TYPE_VEC3;
    bool normalized = false;
};

template <class T, size_t N>
Stream makeStream(const std::vector<std::array<T, N>>& v, int components, int componentType, int type,
                  bool normalized) {
    Stream s;
    s.count = v.size();
    s.stride = sizeof(T) * N;
    s.packed = sizeof(T) * size_t(components);
    s.componentType = componentType;
    s.type = type;
    s.normalized = normalized;
    s.dense.resize(v.size() * s.stride);
    if (!v.empty()) std::memcpy(s.dense.data(), v.data(), s.dense.size());
    return s;
}

// Float VEC3; -0 becomes +0, so that "zero" means all-zero bytes and sparse choices are stable.
Stream floatVec3(const std::vector<glm::vec3>& v) {
    std::vector<std::array<float, 3>> a(v.size());
    for (size_t i = 0; i < v.size(); ++i) a[i] = {v[i].x + 0.0f, v[i].y + 0.0f, v[i].z + 0.0f};
    return makeStream(a, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, false);
}

double rawComponent(const uint8_t* p, int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
        case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return v; }
        case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return v; }
        default: return p[0];
    }
}

const uint8_t* element(const Stream& s, size_t i) { return s.dense.data() + i * s.stride; }

bool isZero(const Stream& s, size_t i) {
    const uint8_t* e = element(s, i);
    return std::all_of(e, e + s.packed, [](uint8_t b) { return b == 0; });
}

// Bounds over the given elements, in the stored (raw, for integers: quantized) units.
void addBounds(tinygltf::Accessor& acc, const Stream& s, const std::vector<uint32_t>* only) {
    const int comps = tinygltf::GetNumComponentsInType(uint32_t(s.type));
    const size_t csize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(s.componentType)));
    acc.minValues.assign(size_t(comps), std::numeric_limits<double>::infinity());
    acc.maxValues.assign(size_t(comps), -std::numeric_limits<double>::infinity());
    const size_t n = only ? only->size() : s.count;
    for (size_t j = 0; j < n; ++j) {
        const uint8_t* e = element(s, only ? (*only)[j] : j);
        for (size_t k = 0; k < size_t(comps); ++k) {
            const double v = rawComponent(e + k * csize, s.componentType);
            acc.minValues[k] = std::min(acc.minValues[k], v);
            acc.maxValues[k] = std::max(acc.maxValues[k], v);
        }
    }
}

tinygltf::Accessor accessorOf(const Stream& s) {
    tinygltf::Accessor acc;
    acc.componentType = s.componentType;
    acc.type = s.type;
    acc.normalized = s.normalized;
    acc.count = s.count;
    return acc;
}

int addAttribute(BufferWriter& w, Stream s, bool withBounds) {
    tinygltf::Accessor acc = accessorOf(s);
    if (withBounds) addBounds(acc, s, nullptr);
    acc.bufferView = w.addView(std::move(s.dense), kArrayBuffer);
    if (s.stride != s.packed) w.model.bufferViews.back().byteStride = s.stride;
    return w.addAccessor(std::move(acc));
}

// One target attribute of one primitive, encoded and its dense/sparse form chosen, not yet laid
// out: made on worker threads, then added to the model in target order (addDelta).
struct EncodedDelta {
    bool untouched = false;           // every byte zero: the primitive's shared zero accessor
    bool sparse = false;
    Stream dense;                     // dense (and untouched) form
    tinygltf::Accessor accessor;      // sparse form: everything but the view indices
    std::vector<uint8_t> indices;     // sparse form
    std::vector<uint8_t> values;
};

// A target attribute: dense, or sparse (no bufferView: the base is zeros) when that is smaller.
// An all-zero target stays dense: some engines crash on accessors without a bufferView.
EncodedDelta encodeDelta(Stream d, bool withBounds, SparseMode mode) {
    EncodedDelta out;
    std::vector<uint32_t> nonzero;
    for (size_t i = 0; i < d.count; ++i)
        if (!isZero(d, i)) nonzero.push_back(uint32_t(i));
    out.untouched = nonzero.empty() &&
                    std::all_of(d.dense.begin(), d.dense.end(), [](uint8_t b) { return b == 0; });
    const bool wideIndices = d.count > 65535;
    const size_t indexBytes = wideIndices ? 4 : 2;
    const size_t denseBytes = d.count * d.stride;
    const size_t sparseBytes = ((nonzero.size() * indexBytes + 3) & ~size_t(3)) + nonzero.size() * d.packed;
    out.sparse = !nonzero.empty() &&
                 (mode == SparseMode::Always || (mode == SparseMode::Auto && sparseBytes < denseBytes));
    if (!out.sparse) {
        out.dense = std::move(d);
        // An untouched target keeps no bytes: all of them are zero, and the one shared zero accessor
        // per primitive is made from the count (52 targets x 200k vertices would hold 125 MB here).
        if (out.untouched) std::vector<uint8_t>().swap(out.dense.dense);
        return out;
    }
    tinygltf::Accessor& acc = out.accessor;
    acc = accessorOf(d);
    acc.sparse.isSparse = true;
    acc.sparse.count = int(nonzero.size());
    acc.sparse.indices.byteOffset = 0;  // tinygltf leaves these uninitialised
    acc.sparse.values.byteOffset = 0;
    out.values.reserve(nonzero.size() * d.packed);  // packed: sparse values views have no byteStride
    for (uint32_t i : nonzero) out.values.insert(out.values.end(), element(d, i), element(d, i) + d.packed);
    if (wideIndices) {
        out.indices.resize(nonzero.size() * 4);
        if (!nonzero.empty()) std::memcpy(out.indices.data(), nonzero.data(), out.indices.size());
        acc.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    } else {
        std::vector<uint16_t> narrow(nonzero.begin(), nonzero.end());
        out.indices.resize(narrow.size() * 2);
        if (!narrow.empty()) std::memcpy(out.indices.data(), narrow.data(), out.indices.size());
        acc.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    }
    if (withBounds) {
        // Bounds describe the array after substitution: the untouched zeros count too.
        addBounds(acc, d, &nonzero);
        if (nonzero.size() < d.count)
            for (size_t k = 0; k < acc.minValues.size(); ++k) {
                acc.minValues[k] = std::min(acc.minValues[k], 0.0);
                acc.maxValues[k] = std::max(acc.maxValues[k], 0.0);
            }
    }
    return out;
}

// encodeDelta(floatVec3(expandDeltas(d))) for a sparse DeltaArray, without making the dense array:
// its non-zero elements are d's own (compactDeltas keeps exactly the vectors with a non-zero
// component, and floatVec3 turns -0 into +0), so the choice and the bytes are the same. Nothing
// when the dense form is chosen: the caller then takes the dense path.
std::optional<EncodedDelta> encodeSparseFloat(const DeltaArray& d, bool withBounds, SparseMode mode) {
    if (d.dense) return std::nullopt;
    if (d.indices.empty()) {  // all zeros: the primitive's shared zero accessor (its bytes made once)
        EncodedDelta out;
        out.untouched = true;
        out.dense.count = d.count;
        out.dense.stride = out.dense.packed = 12;
        return out;
    }
    if (mode == SparseMode::Never) return std::nullopt;
    const size_t n = d.indices.size();
    const bool wideIndices = d.count > 65535;
    const size_t sparseBytes = ((n * (wideIndices ? 4 : 2) + 3) & ~size_t(3)) + n * 12;
    if (mode == SparseMode::Auto && !(sparseBytes < d.count * 12)) return std::nullopt;
    EncodedDelta out;
    out.sparse = true;
    tinygltf::Accessor& acc = out.accessor;
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.type = TINYGLTF_TYPE_VEC3;
    acc.count = d.count;
    acc.sparse.isSparse = true;
    acc.sparse.count = int(n);
    acc.sparse.indices.byteOffset = 0;
    acc.sparse.values.byteOffset = 0;
    out.values.resize(n * 12);
    std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
    for (size_t j = 0; j < n; ++j) {
        const float v[3] = {d.values[j].x + 0.0f, d.values[j].y + 0.0f, d.values[j].z + 0.0f};
        std::memcpy(out.values.data() + j * 12, v, 12);
        for (size_t k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], double(v[k]));
            hi[k] = std::max(hi[k], double(v[k]));
        }
    }
    if (wideIndices) {
        out.indices.resize(n * 4);
        std::memcpy(out.indices.data(), d.indices.data(), out.indices.size());
        acc.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    } else {
        std::vector<uint16_t> narrow(d.indices.begin(), d.indices.end());
        out.indices.resize(n * 2);
        std::memcpy(out.indices.data(), narrow.data(), out.indices.size());
        acc.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    }
    if (withBounds) {  // after substitution: the untouched zeros count too
        for (size_t k = 0; k < 3 && n < d.count; ++k) {
            lo[k] = std::min(lo[k], 0.0);
            hi[k] = std::max(hi[k], 0.0);
        }
        acc.minValues = lo;
        acc.maxValues = hi;
    }
    return out;
}

int addDelta(BufferWriter& w, EncodedDelta d, bool withBounds) {
    if (!d.sparse) return addAttribute(w, std::move(d.dense), withBounds);
    d.accessor.sparse.indices.bufferView = w.addView(std::move(d.indices), 0);
    d.accessor.sparse.values.bufferView = w.addView(std::move(d.values), 0);
    return w.addAccessor(std::move(d.accessor));
}

// fn(i) for i in [0, n) on `threads` threads; fn must only touch what belongs to i.
template <class F>
void parallelFor(size_t n, unsigned threads, F fn) {
    std::atomic<size_t> next{0};
    auto work = [&]() {
        for (size_t i = next++; i < n; i = next++) fn(i);
    };
    std::vector<std::thread> pool;
    for (size_t t = 1; t < std::min<size_t>(threads, n); ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
}

// The encodings of one primitive's streams, float or quantized (KHR_mesh_quantization).
struct Encoder {
    bool quantize = false;
    bool clampNormalDeltas = true;
    PositionGrid grid;
    MorphRounding rounding = MorphRounding::Delta;
    bool octNormals = false;        // base normals go through the meshopt pass's OCTAHEDRAL filter
    double normalDeltaError = 0;    // degrees; 0: normal deltas rounded (quantizeNormalDeltas)

    Stream positions(const std::vector<glm::vec3>& p) const {
        if (!quantize) return floatVec3(p);
        return makeStream(quantizePositions(p, grid), 3, TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_TYPE_VEC3, false);
    }
    // Grid steps, non-normalized: BYTE (padded to 4 bytes) when every component fits in [-127, 127].
    Stream positionDeltas(const std::vector<glm::vec3>& base, const std::vector<glm::vec3>& d) const {
        if (!quantize) return floatVec3(d);
        const auto q = quantizeDeltas(base, d, grid, rounding);
        if (!fitsInt8(q)) return makeStream(q, 3, TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_TYPE_VEC3, false);
        std::vector<std::array<int8_t, 4>> narrow(q.size(), {0, 0, 0, 0});
        for (size_t i = 0; i < q.size(); ++i)
            for (size_t k = 0; k < 3; ++k) narrow[i][k] = int8_t(q[i][k]);
        return makeStream(narrow, 3, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_VEC3, false);
    }
    // Base normals as stored (quantized): snorm8, or what the 8-bit octahedral code the meshopt pass
    // writes decodes to.
    std::vector<std::array<int8_t, 4>> normals8(const std::vector<glm::vec3>& n) const {
        return octNormals ? quantizeNormalsOct(n) : quantizeNormals(n);
    }
    Stream normals(const std::vector<glm::vec3>& n, const std::vector<std::array<int8_t, 4>>& q) const {
        if (!quantize) return floatVec3(n);
        return makeStream(q, 3, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_VEC3, true);
    }
    // Normal deltas reach [-2, 2]; snorm8 holds [-1, 1]: clamped (the default), or float when any
    // component leaves [-1, 1] and clampNormalDeltas is off. base / base8: the base normals, float
    // and as stored (normals8), for normalDeltaError.
    Stream normalDeltas(const std::vector<glm::vec3>& base, const std::vector<std::array<int8_t, 4>>& base8,
                        const std::vector<glm::vec3>& d) const {
        const bool fits = clampNormalDeltas || std::all_of(d.begin(), d.end(), [](const glm::vec3& v) {
            return std::fabs(v.x) <= 1.0f && std::fabs(v.y) <= 1.0f && std::fabs(v.z) <= 1.0f;
        });
        if (!quantize || !fits) return floatVec3(d);
        return makeStream(quantizeNormalDeltas(base8, base, d, normalDeltaError), 3, TINYGLTF_COMPONENT_TYPE_BYTE,
                          TINYGLTF_TYPE_VEC3, true);
    }
    // unorm16 when every coordinate is in [0, 1] (the common case); otherwise float.
    Stream texcoords(const std::vector<glm::vec2>& t) const {
        const bool unit = std::all_of(t.begin(), t.end(), [](const glm::vec2& v) {
            return v.x >= 0.0f && v.x <= 1.0f && v.y >= 0.0f && v.y <= 1.0f;
        });
        if (quantize && unit) {
            std::vector<std::array<uint16_t, 2>> q(t.size());
            for (size_t i = 0; i < t.size(); ++i) q[i] = {quantizeUnorm16(t[i].x), quantizeUnorm16(t[i].y)};
            return makeStream(q, 2, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC2, true);
        }
        std::vector<std::array<float, 2>> f(t.size());
        for (size_t i = 0; i < t.size(); ++i) f[i] = {t[i].x, t[i].y};
        return makeStream(f, 2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, false);
    }
};

int addIndices(BufferWriter& w, const std::vector<uint32_t>& idx, size_t vertexCount) {
    tinygltf::Accessor acc;
    acc.count = idx.size();
    acc.type = TINYGLTF_TYPE_SCALAR;
    if (vertexCount <= 65535) {  // 65535 itself is the primitive-restart value, avoid it
        std::vector<uint16_t> narrow(idx.begin(), idx.end());
        acc.bufferView = w.addView(narrow.data(), narrow.size() * 2, kElementArrayBuffer);
        acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
        acc.bufferView = w.addView(idx.data(), idx.size() * 4, kElementArrayBuffer);
        acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    return w.addAccessor(std::move(acc));
}

// The shortest decimal that reads back as the same float: a .mtl's "Kd 0.6" is written as 0.6,
// not as 0.6000000238418579 (the float widened to double).
double shortestDecimal(float f) {
    char buf[32];
    for (int digits = 1; digits <= 9; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, double(f));
        if (std::strtof(buf, nullptr) == f) break;
    }
    return std::strtod(buf, nullptr);
}

// The texture of a material's image. Materials that use the same image share one texture, so its
// bytes are embedded once.
int textureFor(tinygltf::Model& model, BufferWriter& w, const Material& m) {
    if (auto known = w.textureOf.find(m.textureBytes); known != w.textureOf.end()) return known->second;
    tinygltf::Image image;
    image.name = m.name;
    image.mimeType = m.textureMime;
    image.bufferView = w.addView(m.textureBytes.data(), m.textureBytes.size(), 0);
    model.images.push_back(std::move(image));
    if (model.samplers.empty()) {
        tinygltf::Sampler s;
        s.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        s.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        model.samplers.push_back(s);
    }
    tinygltf::Texture tex;
    tex.source = int(model.images.size() - 1);
    tex.sampler = 0;
    model.textures.push_back(tex);
    const int index = int(model.textures.size() - 1);
    w.textureOf.emplace(m.textureBytes, index);
    return index;
}

int addMaterial(tinygltf::Model& model, BufferWriter& w, const Material& m, bool hasTexcoords) {
    tinygltf::Material gm;
    gm.name = m.name;
    gm.pbrMetallicRoughness.baseColorFactor = {shortestDecimal(m.baseColor.r), shortestDecimal(m.baseColor.g),
                                                shortestDecimal(m.baseColor.b), shortestDecimal(m.baseColor.a)};
    gm.pbrMetallicRoughness.metallicFactor = 0.0;  // OBJ has no metalness; glTF's default 1 looks black
    gm.pbrMetallicRoughness.roughnessFactor = 0.8;
    gm.alphaMode = !m.alphaMode.empty() ? m.alphaMode : m.baseColor.a < 1.0f ? "BLEND" : "OPAQUE";
    if (gm.alphaMode == "MASK") gm.alphaCutoff = shortestDecimal(float(m.alphaCutoff));
    gm.doubleSided = m.doubleSided;
    if (!m.mergedFrom.empty()) {  // --merge-materials: nothing lost silently
        tinygltf::Value::Array names;
        for (const auto& n : m.mergedFrom) names.emplace_back(n);
        tinygltf::Value::Object extras;
        extras["mergedFrom"] = tinygltf::Value(names);
        gm.extras = tinygltf::Value(extras);
    }
    if (!m.textureBytes.empty() && hasTexcoords) gm.pbrMetallicRoughness.baseColorTexture.index = textureFor(model, w, m);
    model.materials.push_back(std::move(gm));
    return int(model.materials.size() - 1);
}

// KHR_draco_mesh_compression: the base attributes and indices in one Draco bitstream (vertex order
// kept, draco_encode.cpp); their accessors keep count, types and bounds but have no bufferView.
Result<Unit> addDracoBase(BufferWriter& w, const Primitive& src, tinygltf::Primitive& prim) {
    auto d = dracoEncodePrimitive(src);
    if (!d) return d.error();
    auto accessor = [&](int componentType, int type, size_t count) {
        tinygltf::Accessor acc;
        acc.componentType = componentType;
        acc.type = type;
        acc.count = count;
        return acc;
    };
    const size_t n = src.positions.size();
    prim.indices = w.addAccessor(accessor(n <= 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                                                     : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                          TINYGLTF_TYPE_SCALAR, src.indices.size()));
    tinygltf::Accessor pos = accessor(TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
    const glm::vec3 lo = d.value().positionMin, hi = d.value().positionMax;
    pos.minValues = {lo.x + 0.0, lo.y + 0.0, lo.z + 0.0};
    pos.maxValues = {hi.x + 0.0, hi.y + 0.0, hi.z + 0.0};
    prim.attributes["POSITION"] = w.addAccessor(std::move(pos));
    if (!src.normals.empty())
        prim.attributes["NORMAL"] = w.addAccessor(accessor(TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n));
    if (!src.texcoords.empty())
        prim.attributes["TEXCOORD_0"] = w.addAccessor(accessor(TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n));
    tinygltf::Value::Object ids, ext;
    for (const auto& [name, id] : d.value().attributes) ids[name] = tinygltf::Value(id);
    ext["bufferView"] = tinygltf::Value(w.addView(d.value().bytes.data(), d.value().bytes.size(), 0));
    ext["attributes"] = tinygltf::Value(ids);
    prim.extensions["KHR_draco_mesh_compression"] = tinygltf::Value(ext);
    return Unit{};
}

// `release`: the targets whose deltas may be freed once encoded (asset.targets itself, or null).
Result<Unit> addPrimitive(tinygltf::Model& model, BufferWriter& w, const Asset& asset, size_t p, const Encoder& enc,
                          SparseMode sparse, bool draco, unsigned threads, std::vector<Target>* release) {
    const Primitive& src = asset.mesh.primitives[p];
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    const auto base8 = enc.quantize && !draco ? enc.normals8(src.normals) : std::vector<std::array<int8_t, 4>>{};
    if (draco) {
        if (auto ok = addDracoBase(w, src, prim); !ok) return ok.error();
    } else {
        prim.indices = addIndices(w, src.indices, src.positions.size());
        prim.attributes["POSITION"] = addAttribute(w, enc.positions(src.positions), true);
        if (!src.normals.empty())
            prim.attributes["NORMAL"] = addAttribute(w, enc.normals(src.normals, base8), false);
        if (!src.texcoords.empty())
            prim.attributes["TEXCOORD_0"] = addAttribute(w, enc.texcoords(src.texcoords), false);
    }
    prim.material = addMaterial(model, w, asset.mesh.materials[size_t(src.material)], !src.texcoords.empty());
    // A target that leaves this primitive alone (ICT rig: 69 of 120 pairs) points at one shared zero
    // accessor per attribute instead of its own: no repeated zero bytes, no repeated JSON. Dense, as
    // engines crash on target accessors that have neither a bufferView nor a sparse part.
    // Each target's deltas are encoded on the workers (from its compact form), then laid out in
    // target order, so the bytes do not depend on the thread count.
    const bool normals = !src.normals.empty();
    std::vector<EncodedDelta> pos(asset.targets.size()), nrm(normals ? asset.targets.size() : 0);
    parallelFor(asset.targets.size(), threads, [&](size_t t) {
        std::vector<glm::vec3> dense;
        const DeltaArray& pd = asset.targets[t].positionDeltas[p];
        auto fast = enc.quantize ? std::nullopt : encodeSparseFloat(pd, true, sparse);
        if (fast) {
            pos[t] = std::move(*fast);
        } else {
            expandDeltas(pd, dense);
            pos[t] = encodeDelta(enc.positionDeltas(src.positions, dense), true, sparse);
        }
        if (release) (*release)[t].positionDeltas[p] = DeltaArray{};
        if (!normals) return;
        const DeltaArray& nd = asset.targets[t].normalDeltas[p];
        fast = enc.quantize ? std::nullopt : encodeSparseFloat(nd, false, sparse);
        if (fast) {
            nrm[t] = std::move(*fast);
        } else {
            expandDeltas(nd, dense);
            nrm[t] = encodeDelta(enc.normalDeltas(src.normals, base8, dense), false, sparse);
        }
        if (release) (*release)[t].normalDeltas[p] = DeltaArray{};
    });
    std::map<std::string, int> zero;
    auto delta = [&](const std::string& name, EncodedDelta d, bool withBounds) {
        if (!d.untouched) return addDelta(w, std::move(d), withBounds);
        auto it = zero.find(name);
        if (it == zero.end()) {
            d.dense.dense.assign(d.dense.count * d.dense.stride, 0);
            it = zero.emplace(name, addAttribute(w, std::move(d.dense), withBounds)).first;
        }
        return it->second;
    };
    for (size_t t = 0; t < asset.targets.size(); ++t) {
        std::map<std::string, int> attrs;
        attrs["POSITION"] = delta("POSITION", std::move(pos[t]), true);
        if (normals) attrs["NORMAL"] = delta("NORMAL", std::move(nrm[t]), false);
        prim.targets.push_back(std::move(attrs));
    }
    model.meshes[0].primitives.push_back(std::move(prim));
    return Unit{};
}

const char* samplerName(Interpolation i) {
    switch (i) {
        case Interpolation::Step: return "STEP";
        case Interpolation::Linear: return "LINEAR";
        case Interpolation::CubicSpline: return "CUBICSPLINE";
    }
    return "LINEAR";
}

tinygltf::Value clipExtras(const Clip& clip) {
    tinygltf::Value::Object extras;
    extras["fps"] = tinygltf::Value(clip.fps);
    if (!clip.curve.empty()) extras["curve"] = tinygltf::Value(clip.curve);
    return tinygltf::Value(extras);
}

// A per-target clip (docs/pointer.md): one sampler and one KHR_animation_pointer channel per
// ClipChannel, on /nodes/0/weights/{target}. A clip's key times go in one bufferView (channels
// with the same times share an accessor: every flat channel's two keys are one) and its outputs in
// another, accessors at offsets into them, so 57 channels cost 2 views, not 114.
Result<Unit> addPointerClip(tinygltf::Model& model, BufferWriter& w, const Clip& clip, size_t targets) {
    const bool cubic = clip.interpolation == Interpolation::CubicSpline;
    auto bad = [&](const std::string& what) {
        return Error{ErrorKind::Usage, "", 0, "clip '" + clip.name + "': " + what, ""};
    };
    std::vector<bool> seen(targets, false);
    for (const ClipChannel& ch : clip.channels) {
        const size_t keys = ch.times.size();
        if (ch.target >= targets) return bad("a channel animates target " + std::to_string(ch.target) + " of " +
                                             std::to_string(targets));
        if (seen[ch.target]) return bad("two channels animate target " + std::to_string(ch.target));
        seen[ch.target] = true;
        if (keys == 0 || (cubic && keys < 2) || ch.values.size() != keys ||
            (cubic && (ch.inTangents.size() != keys || ch.outTangents.size() != keys)))
            return bad("target " + std::to_string(ch.target) + "'s channel needs one value (and, cubic, two "
                       "tangents) per key, at least " + std::string(cubic ? "2 keys" : "1 key"));
        for (size_t k = 0; k < keys; ++k)
            if (!std::isfinite(ch.times[k]) || ch.times[k] < 0 || (k > 0 && !(ch.times[k] > ch.times[k - 1])))
                return bad("key times must be finite, >= 0 and strictly increasing (target " +
                           std::to_string(ch.target) + ", key " + std::to_string(k) + ")");
    }
    std::vector<float> inputs, outputs;
    std::map<std::vector<float>, size_t> inputAt;  // times -> float offset in `inputs`
    std::vector<size_t> inAt, outAt;
    for (const ClipChannel& ch : clip.channels) {
        auto it = inputAt.find(ch.times);
        if (it == inputAt.end()) {
            it = inputAt.emplace(ch.times, inputs.size()).first;
            inputs.insert(inputs.end(), ch.times.begin(), ch.times.end());
        }
        inAt.push_back(it->second);
        outAt.push_back(outputs.size());
        for (size_t k = 0; k < ch.times.size(); ++k) {  // CUBICSPLINE: in-tangent, value, out-tangent per key
            if (cubic) outputs.push_back(ch.inTangents[k]);
            outputs.push_back(ch.values[k]);
            if (cubic) outputs.push_back(ch.outTangents[k]);
        }
    }
    const int inView = w.addView(inputs.data(), inputs.size() * 4, 0);
    const int outView = w.addView(outputs.data(), outputs.size() * 4, 0);
    auto scalars = [&](int view, size_t offset, size_t count, const float* bounds) {
        tinygltf::Accessor acc;
        acc.bufferView = view;
        acc.byteOffset = offset * 4;
        acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        acc.type = TINYGLTF_TYPE_SCALAR;
        acc.count = count;
        if (bounds) {
            const auto [lo, hi] = std::minmax_element(bounds, bounds + count);
            acc.minValues = {double(*lo)};
            acc.maxValues = {double(*hi)};
        }
        return w.addAccessor(std::move(acc));
    };
    tinygltf::Animation anim;
    anim.name = clip.name;
    std::map<size_t, int> inputAccessor;  // float offset -> accessor
    for (size_t c = 0; c < clip.channels.size(); ++c) {
        const ClipChannel& ch = clip.channels[c];
        auto in = inputAccessor.find(inAt[c]);
        if (in == inputAccessor.end())
            in = inputAccessor.emplace(inAt[c], scalars(inView, inAt[c], ch.times.size(), inputs.data() + inAt[c])).first;
        tinygltf::AnimationSampler sampler;
        sampler.input = in->second;
        sampler.output = scalars(outView, outAt[c], ch.times.size() * (cubic ? 3 : 1), nullptr);
        sampler.interpolation = samplerName(clip.interpolation);
        anim.samplers.push_back(sampler);
        tinygltf::AnimationChannel channel;
        channel.sampler = int(c);
        channel.target_node = -1;  // no node: the pointer names it (gltf_write.cpp leaves "node" out)
        channel.target_path = "pointer";
        tinygltf::Value::Object ext;
        ext["pointer"] = tinygltf::Value(weightPointer(0, ch.target));
        channel.target_extensions["KHR_animation_pointer"] = tinygltf::Value(ext);
        anim.channels.push_back(channel);
    }
    anim.extras = clipExtras(clip);
    model.animations.push_back(std::move(anim));
    return Unit{};
}

// The weights clips' data (compact animation, docs/compression.md): every clip's key times in one
// bufferView, clips with equal times sharing one input accessor, and the outputs in one view per
// storage type (float, or normalized 16/8-bit, weight_storage.hpp). The views are added after the
// last clip (`finish`), so the accessors get their bufferView then. Each output starts at a
// multiple of `stride`: one key's weights rounded up to 4 bytes (at most 256), the element the
// meshopt pass encodes with, so that each byte position follows one target through time.
struct AnimationData {
    struct Part {
        std::vector<uint8_t> bytes;
        std::vector<int> accessors;
        size_t stride = 4;
    };
    std::vector<float> inputs;
    std::vector<int> inputAccessors;
    std::map<std::vector<float>, int> inputOf;  // key times -> accessor
    std::map<int, Part> outputs;                // componentType -> part

    static size_t strideOf(size_t targets, size_t bytes) {
        const size_t element = targets * bytes;
        const size_t s = element % 4 == 0 ? element : (2 * element) % 4 == 0 ? 2 * element : 4 * element;
        return s == 0 || s > 256 ? 4 : s;
    }
    int input(BufferWriter& w, const std::vector<float>& times) {
        if (auto it = inputOf.find(times); it != inputOf.end()) return it->second;
        tinygltf::Accessor acc;
        acc.byteOffset = inputs.size() * 4;
        acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        acc.type = TINYGLTF_TYPE_SCALAR;
        acc.count = times.size();
        const auto [lo, hi] = std::minmax_element(times.begin(), times.end());
        acc.minValues = {double(*lo)};
        acc.maxValues = {double(*hi)};
        inputs.insert(inputs.end(), times.begin(), times.end());
        const int a = w.addAccessor(std::move(acc));
        inputAccessors.push_back(a);
        inputOf.emplace(times, a);
        return a;
    }
    int output(BufferWriter& w, const std::vector<float>& values, WeightStorage storage, size_t targets) {
        Part& p = outputs[storage.componentType];
        p.stride = strideOf(targets, storage.bytes());
        p.bytes.resize((p.bytes.size() + p.stride - 1) / p.stride * p.stride, 0);
        tinygltf::Accessor acc;
        acc.byteOffset = p.bytes.size();
        acc.componentType = storage.componentType;
        acc.normalized = storage.normalized();
        acc.type = TINYGLTF_TYPE_SCALAR;
        acc.count = values.size();
        appendWeights(p.bytes, values, storage);
        const int a = w.addAccessor(std::move(acc));
        p.accessors.push_back(a);
        return a;
    }
    void finish(BufferWriter& w) {
        if (!inputs.empty()) {
            const int view = w.addView(inputs.data(), inputs.size() * 4, 0);
            for (int a : inputAccessors) w.model.accessors[size_t(a)].bufferView = view;
        }
        for (auto& [type, p] : outputs) {
            p.bytes.resize((p.bytes.size() + p.stride - 1) / p.stride * p.stride, 0);
            const int view = w.addView(std::move(p.bytes), 0);
            for (int a : p.accessors) w.model.accessors[size_t(a)].bufferView = view;
        }
    }
};

Result<Unit> addClip(tinygltf::Model& model, BufferWriter& w, AnimationData& data, const Clip& clip, size_t targets,
                     WeightOutputs outputs) {
    if (!clip.channels.empty()) return addPointerClip(model, w, clip, targets);
    const size_t keys = clip.times.size();
    const bool cubic = clip.interpolation == Interpolation::CubicSpline;
    auto bad = [&](const std::string& what) {
        return Error{ErrorKind::Usage, "", 0, "clip '" + clip.name + "': " + what, ""};
    };
    if (keys == 0 || (cubic && keys < 2)) return bad("needs at least " + std::string(cubic ? "2 keys" : "1 key"));
    if (clip.values.size() != keys * targets) return bad("has " + std::to_string(clip.values.size()) +
                                                         " weights, expected keys x targets");
    if (cubic && (clip.inTangents.size() != keys * targets || clip.outTangents.size() != keys * targets))
        return bad("tangent count differs from keys x targets");
    for (size_t k = 0; k < keys; ++k)
        if (!std::isfinite(clip.times[k]) || clip.times[k] < 0 || (k > 0 && !(clip.times[k] > clip.times[k - 1])))
            return bad("key times must be finite, >= 0 and strictly increasing (key " + std::to_string(k) + ")");

    std::vector<float> out;
    if (!cubic) {
        out = clip.values;
    } else {  // per key: all in-tangents, all values, all out-tangents (glTF 2.0, Appendix C)
        out.reserve(keys * targets * 3);
        for (size_t k = 0; k < keys; ++k) {
            const auto range = [&](const std::vector<float>& v) {
                out.insert(out.end(), v.begin() + long(k * targets), v.begin() + long((k + 1) * targets));
            };
            range(clip.inTangents);
            range(clip.values);
            range(clip.outTangents);
        }
    }
    const WeightStorage storage =
        outputs == WeightOutputs::Normalized && !clip.floatOutputs ? chooseWeightStorage(out) : WeightStorage{};
    tinygltf::Animation anim;
    anim.name = clip.name;
    tinygltf::AnimationSampler sampler;
    sampler.input = data.input(w, clip.times);
    sampler.output = data.output(w, out, storage, targets);
    sampler.interpolation = samplerName(clip.interpolation);
    anim.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    anim.channels.push_back(channel);
    anim.extras = clipExtras(clip);
    model.animations.push_back(std::move(anim));
    return Unit{};
}

}  // namespace

Result<tinygltf::Model> assembleModel(const Asset& asset, const BuildOptions& options) {
    BinParts bin;
    auto model = assembleModel(asset, options, bin);
    if (!model) return model.error();
    auto& data = model.value().buffers[0].data;
    data.assign(bin.size, 0);
    for (const auto& part : bin.parts)
        if (!part.bytes.empty()) std::memcpy(data.data() + part.offset, part.bytes.data(), part.bytes.size());
    return model;
}

Result<tinygltf::Model> assembleModel(const Asset& input, const BuildOptions& options, BinParts& bin) {
    return assembleModel(input, options, bin, nullptr);
}

Result<tinygltf::Model> assembleModel(const Asset& input, const BuildOptions& options, BinParts& bin,
                                      std::vector<Target>* releaseInput) {
    // Draco would need integer attributes to match KHR_mesh_quantization's accessor types: not supported.
    if (options.compress == Compression::Draco && options.quantize)
        return Error{ErrorKind::Usage, "", 0, "{compress} draco cannot be combined with {quantize}",
                     "Draco quantises the base mesh itself (docs/compression.md); use {quantize} {compress} meshopt "
                     "for the smallest files"};
    // meshopt compresses best, and renders fastest, in vertex cache and fetch order: reorder a copy
    // (base and targets together) before anything is written.
    Asset reordered;
    if (options.compress == Compression::Meshopt) {
        reordered = input;
        reorderForCompression(reordered);
    }
    const Asset& asset = options.compress == Compression::Meshopt ? reordered : input;
    // The deltas that may be freed as they are encoded: the reordered copy's always, the input's
    // when the caller gave them up (encodeAssetReleasing). Peak memory is then about one output.
    std::vector<Target>* release = options.compress == Compression::Meshopt ? &reordered.targets : releaseInput;
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = options.generator.empty() ? std::string("morphkit ") + kVersion : options.generator;
    model.buffers.resize(1);
    bin = BinParts{};
    BufferWriter w{model, bin, {}};

    tinygltf::Mesh mesh;
    bool latin1 = false;  // the name comes from a file name: keep the JSON valid whatever it is
    mesh.name = toUtf8(asset.mesh.name, latin1);
    if (!asset.targets.empty()) {
        mesh.weights.assign(asset.targets.size(), 0.0);
        tinygltf::Value::Array names;
        for (const auto& t : asset.targets) names.emplace_back(t.name);
        tinygltf::Value::Object extras;
        extras["targetNames"] = tinygltf::Value(names);
        // Which targets a rig made and how (docs/rig.md); engines ignore it, `inspect` shows it.
        tinygltf::Value::Object derived;
        for (const auto& t : asset.targets) {
            if (!t.origin) continue;
            tinygltf::Value::Array from;
            for (const auto& f : t.origin->from) from.emplace_back(f);
            tinygltf::Value::Object o;
            o["op"] = tinygltf::Value(t.origin->op);
            o["from"] = tinygltf::Value(from);
            if (!t.origin->detail.empty()) o["detail"] = tinygltf::Value(t.origin->detail);
            if (t.origin->maxWeightError) {
                o["maxWeightError"] = tinygltf::Value(*t.origin->maxWeightError);
                o["curve"] = tinygltf::Value(std::string(t.origin->fitted ? "fitted" : "exact"));
            }
            derived[t.name] = tinygltf::Value(o);
        }
        if (!derived.empty()) extras["derivedTargets"] = tinygltf::Value(derived);
        mesh.extras = tinygltf::Value(extras);
    }
    model.meshes.push_back(std::move(mesh));
    if (options.positionBits < 8 || options.positionBits > 16)
        return Error{ErrorKind::Usage, "", 0, "position bits must be 8..16, not " + std::to_string(options.positionBits), ""};
    Encoder enc;
    enc.quantize = options.quantize;
    enc.clampNormalDeltas = options.clampNormalDeltas;
    enc.rounding = options.morphRounding;
    enc.octNormals = options.quantize && options.compress == Compression::Meshopt;
    enc.normalDeltaError = options.normalDeltaError;
    if (enc.quantize) {
        auto grid = positionGrid(asset, options);
        if (!grid) return grid.error();
        enc.grid = grid.value();
    }
    // meshopt compresses whole bufferViews and sparse ones gain little: its targets are dense.
    const SparseMode sparse = options.compress == Compression::Meshopt ? SparseMode::Never : options.sparse;
    // Measured before the primitives are added: they free the deltas they encode (`release`).
    const QuantizationError qerror = enc.quantize ? quantizationError(asset, enc.grid, enc.rounding) : QuantizationError{};
    const bool draco = options.compress == Compression::Draco;
    for (size_t p = 0; p < asset.mesh.primitives.size(); ++p)
        if (auto ok = addPrimitive(model, w, asset, p, enc, sparse, draco, workerCount(options), release); !ok)
            return ok.error();
    AnimationData animation;
    for (const Clip& clip : asset.clips)
        if (auto ok = addClip(model, w, animation, clip, asset.targets.size(), options.weightOutputs); !ok)
            return ok.error();
    animation.finish(w);
    // Not required: an engine without it plays no per-target clip but shows the mesh.
    if (std::any_of(asset.clips.begin(), asset.clips.end(), [](const Clip& c) { return !c.channels.empty(); }))
        model.extensionsUsed.push_back("KHR_animation_pointer");

    tinygltf::Node node;
    node.name = model.meshes[0].name;
    node.mesh = 0;
    if (enc.quantize) {  // the dequantisation of positions and position deltas (KHR_mesh_quantization)
        node.translation = {enc.grid.offset.x, enc.grid.offset.y, enc.grid.offset.z};
        node.scale = {enc.grid.scale, enc.grid.scale, enc.grid.scale};
        model.extensionsUsed.push_back("KHR_mesh_quantization");
        model.extensionsRequired.push_back("KHR_mesh_quantization");
        // What only the build can know, kept for `inspect`: the error against the float data.
        const QuantizationError& e = qerror;
        tinygltf::Value::Object q, morphkit, extras;
        q["step"] = tinygltf::Value(e.step);
        q["maxBaseError"] = tinygltf::Value(e.maxBase);
        q["maxMorphedError"] = tinygltf::Value(e.maxMorphed);
        morphkit["quantization"] = tinygltf::Value(q);
        extras["morphkit"] = tinygltf::Value(morphkit);
        model.asset.extras = tinygltf::Value(extras);
    }
    if (draco) {  // required: the base attributes and indices exist only in the Draco bitstreams
        model.extensionsUsed.push_back("KHR_draco_mesh_compression");
        model.extensionsRequired.push_back("KHR_draco_mesh_compression");
    }
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;
    return model;
}

}  // namespace morphkit
