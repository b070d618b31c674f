// Stage 4: Asset -> glTF model. One buffer; one bufferView per accessor; one node and one mesh
// whose primitives (one per material) all carry every target, as the spec requires.
#include "gltf_model.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace morphkit {
namespace {

constexpr int kArrayBuffer = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kElementArrayBuffer = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

// Appends views to buffer 0, each 4-byte aligned (the strictest alignment glTF asks of us).
struct BufferWriter {
    tinygltf::Model& model;
    int addView(const void* data, size_t bytes, int target) {
        auto& buf = model.buffers[0].data;
        buf.resize((buf.size() + 3) & ~size_t(3), 0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buf.size();
        view.byteLength = bytes;
        view.target = target;  // 0 = none: animation, sparse and image data must not have one
        const auto* p = static_cast<const uint8_t*>(data);
        buf.insert(buf.end(), p, p + bytes);
        model.bufferViews.push_back(view);
        return int(model.bufferViews.size() - 1);
    }
    int addAccessor(tinygltf::Accessor acc) {
        model.accessors.push_back(std::move(acc));
        return int(model.accessors.size() - 1);
    }
};

std::pair<std::vector<double>, std::vector<double>> bounds(const std::vector<glm::vec3>& v) {
    std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
    for (const auto& p : v)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], double(p[k]));
            hi[k] = std::max(hi[k], double(p[k]));
        }
    return {lo, hi};
}

int addVec3(BufferWriter& w, const std::vector<glm::vec3>& v, bool withBounds) {
    tinygltf::Accessor acc;
    acc.bufferView = w.addView(v.data(), v.size() * sizeof(glm::vec3), kArrayBuffer);
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.type = TINYGLTF_TYPE_VEC3;
    acc.count = v.size();
    if (withBounds) std::tie(acc.minValues, acc.maxValues) = bounds(v);
    return w.addAccessor(std::move(acc));
}

// A target attribute: dense, or sparse (no bufferView: the base is zeros) when that is smaller.
// An all-zero target stays dense: some engines crash on accessors without a bufferView.
int addDelta(BufferWriter& w, const std::vector<glm::vec3>& d, bool withBounds, SparseMode mode) {
    std::vector<uint32_t> nonzero;
    for (size_t i = 0; i < d.size(); ++i)
        if (d[i] != glm::vec3(0.0f)) nonzero.push_back(uint32_t(i));
    const bool wideIndices = d.size() > 65535;
    const size_t indexBytes = wideIndices ? 4 : 2;
    const size_t denseBytes = d.size() * 12;
    const size_t sparseBytes = ((nonzero.size() * indexBytes + 3) & ~size_t(3)) + nonzero.size() * 12;
    const bool sparse = !nonzero.empty() &&
                        (mode == SparseMode::Always || (mode == SparseMode::Auto && sparseBytes < denseBytes));
    if (!sparse) return addVec3(w, d, withBounds);

    tinygltf::Accessor acc;
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.type = TINYGLTF_TYPE_VEC3;
    acc.count = d.size();
    acc.sparse.isSparse = true;
    acc.sparse.count = int(nonzero.size());
    acc.sparse.indices.byteOffset = 0;  // tinygltf leaves these uninitialised
    acc.sparse.values.byteOffset = 0;
    std::vector<glm::vec3> values;
    values.reserve(nonzero.size());
    for (uint32_t i : nonzero) values.push_back(d[i]);
    if (wideIndices) {
        acc.sparse.indices.bufferView = w.addView(nonzero.data(), nonzero.size() * 4, 0);
        acc.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    } else {
        std::vector<uint16_t> narrow(nonzero.begin(), nonzero.end());
        acc.sparse.indices.bufferView = w.addView(narrow.data(), narrow.size() * 2, 0);
        acc.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    }
    acc.sparse.values.bufferView = w.addView(values.data(), values.size() * 12, 0);
    if (withBounds) {
        // Bounds describe the array after substitution: the untouched zeros count too.
        std::tie(acc.minValues, acc.maxValues) = bounds(values);
        if (values.size() < d.size())
            for (int k = 0; k < 3; ++k) {
                acc.minValues[size_t(k)] = std::min(acc.minValues[size_t(k)], 0.0);
                acc.maxValues[size_t(k)] = std::max(acc.maxValues[size_t(k)], 0.0);
            }
    }
    return w.addAccessor(std::move(acc));
}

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

int addScalars(BufferWriter& w, const std::vector<float>& v, bool withBounds) {
    tinygltf::Accessor acc;
    acc.bufferView = w.addView(v.data(), v.size() * 4, 0);
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.type = TINYGLTF_TYPE_SCALAR;
    acc.count = v.size();
    if (withBounds && !v.empty()) {
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        acc.minValues = {double(*lo)};
        acc.maxValues = {double(*hi)};
    }
    return w.addAccessor(std::move(acc));
}

int addMaterial(tinygltf::Model& model, BufferWriter& w, const Material& m, bool hasTexcoords) {
    tinygltf::Material gm;
    gm.name = m.name;
    gm.pbrMetallicRoughness.baseColorFactor = {m.baseColor.r, m.baseColor.g, m.baseColor.b, m.baseColor.a};
    gm.pbrMetallicRoughness.metallicFactor = 0.0;  // OBJ has no metalness; glTF's default 1 looks black
    gm.pbrMetallicRoughness.roughnessFactor = 0.8;
    if (m.baseColor.a < 1.0f) gm.alphaMode = "BLEND";
    if (!m.textureBytes.empty() && hasTexcoords) {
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
        gm.pbrMetallicRoughness.baseColorTexture.index = int(model.textures.size() - 1);
    }
    model.materials.push_back(std::move(gm));
    return int(model.materials.size() - 1);
}

void addPrimitive(tinygltf::Model& model, BufferWriter& w, const Asset& asset, size_t p, const BuildOptions& options) {
    const Primitive& src = asset.mesh.primitives[p];
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.indices = addIndices(w, src.indices, src.positions.size());
    prim.attributes["POSITION"] = addVec3(w, src.positions, true);
    if (!src.normals.empty()) prim.attributes["NORMAL"] = addVec3(w, src.normals, false);
    if (!src.texcoords.empty()) {
        tinygltf::Accessor acc;
        acc.bufferView = w.addView(src.texcoords.data(), src.texcoords.size() * 8, kArrayBuffer);
        acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        acc.type = TINYGLTF_TYPE_VEC2;
        acc.count = src.texcoords.size();
        prim.attributes["TEXCOORD_0"] = w.addAccessor(std::move(acc));
    }
    prim.material = addMaterial(model, w, asset.mesh.materials[size_t(src.material)], !src.texcoords.empty());
    for (const Target& t : asset.targets) {
        std::map<std::string, int> attrs;
        attrs["POSITION"] = addDelta(w, t.positionDeltas[p], true, options.sparse);
        if (!src.normals.empty()) attrs["NORMAL"] = addDelta(w, t.normalDeltas[p], false, options.sparse);
        prim.targets.push_back(std::move(attrs));
    }
    model.meshes[0].primitives.push_back(std::move(prim));
}

const char* samplerName(Interpolation i) {
    switch (i) {
        case Interpolation::Step: return "STEP";
        case Interpolation::Linear: return "LINEAR";
        case Interpolation::CubicSpline: return "CUBICSPLINE";
    }
    return "LINEAR";
}

Result<Unit> addClip(tinygltf::Model& model, BufferWriter& w, const Clip& clip, size_t targets) {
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
    tinygltf::Animation anim;
    anim.name = clip.name;
    tinygltf::AnimationSampler sampler;
    sampler.input = addScalars(w, clip.times, true);
    sampler.output = addScalars(w, out, false);
    sampler.interpolation = samplerName(clip.interpolation);
    anim.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    anim.channels.push_back(channel);
    tinygltf::Value::Object extras;
    extras["fps"] = tinygltf::Value(clip.fps);
    if (!clip.curve.empty()) extras["curve"] = tinygltf::Value(clip.curve);
    anim.extras = tinygltf::Value(extras);
    model.animations.push_back(std::move(anim));
    return Unit{};
}

}  // namespace

Result<tinygltf::Model> assembleModel(const Asset& asset, const BuildOptions& options) {
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = options.generator.empty() ? std::string("morphkit ") + kVersion : options.generator;
    model.buffers.resize(1);
    BufferWriter w{model};

    tinygltf::Mesh mesh;
    mesh.name = asset.mesh.name;
    if (!asset.targets.empty()) {
        mesh.weights.assign(asset.targets.size(), 0.0);
        tinygltf::Value::Array names;
        for (const auto& t : asset.targets) names.emplace_back(t.name);
        tinygltf::Value::Object extras;
        extras["targetNames"] = tinygltf::Value(names);
        mesh.extras = tinygltf::Value(extras);
    }
    model.meshes.push_back(std::move(mesh));
    for (size_t p = 0; p < asset.mesh.primitives.size(); ++p) addPrimitive(model, w, asset, p, options);
    for (const Clip& clip : asset.clips)
        if (auto ok = addClip(model, w, clip, asset.targets.size()); !ok) return ok.error();

    tinygltf::Node node;
    node.name = asset.mesh.name;
    node.mesh = 0;
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;
    return model;
}

}  // namespace morphkit
