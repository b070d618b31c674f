// Reading any glTF 2.0 file (ours or another tool's) for inspect and sample.
#include "gltf/gltf_model.hpp"
#include "gltf/glb.hpp"
#include "morphkit/compress.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>

namespace fs = std::filesystem;

namespace morphkit {
namespace {

// Images are not decoded: inspect and sample only need their byte sizes.
bool keepImageUndecoded(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                        const unsigned char*, int, void*) {
    return true;
}

double componentValue(const uint8_t* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
        case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
        case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
        default: return 0;
    }
}

Error accessorError(int accessor, const std::string& what) {
    return Error{ErrorKind::Input, "", 0, "accessor " + std::to_string(accessor) + ": " + what,
                 "run the Khronos glTF-Validator on the file"};
}

// Reads `count` elements of `components` values each from a bufferView; false when out of range.
bool readView(const tinygltf::Model& model, int viewIndex, size_t offset, size_t count, int components,
              int type, bool normalized, std::vector<double>& out) {
    if (viewIndex < 0 || size_t(viewIndex) >= model.bufferViews.size()) return false;
    const auto& view = model.bufferViews[size_t(viewIndex)];
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size()) return false;
    const auto& data = model.buffers[size_t(view.buffer)].data;
    const size_t csize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(type)));
    const size_t stride = view.byteStride ? view.byteStride : csize * size_t(components);
    const size_t start = view.byteOffset + offset;
    if (count > 0 && (start + (count - 1) * stride + csize * size_t(components) > data.size() ||
                      offset + (count - 1) * stride + csize * size_t(components) > view.byteLength))
        return false;
    out.resize(count * size_t(components));
    for (size_t i = 0; i < count; ++i)
        for (int c = 0; c < components; ++c)
            out[i * size_t(components) + size_t(c)] =
                componentValue(data.data() + start + i * stride + size_t(c) * csize, type, normalized);
    return true;
}

bool usesMeshopt(const std::string& json) { return json.find("\"EXT_meshopt_compression\"") != std::string::npos; }

}  // namespace

std::string gltfJsonText(const std::vector<uint8_t>& b) {
    if (b.size() < 4 || std::memcmp(b.data(), "glTF", 4) != 0) return std::string(b.begin(), b.end());
    if (b.size() < 20) return {};
    uint32_t len;
    std::memcpy(&len, b.data() + 12, 4);
    if (20 + size_t(len) > b.size()) return {};
    return std::string(reinterpret_cast<const char*>(b.data() + 20), len);
}

namespace {

// A .gltf whose buffer 0 is a file beside it, as a GLB in memory (JSON with that uri removed,
// the file as BIN chunk), so a meshopt .gltf can go through the same decoder as a .glb.
Result<std::vector<uint8_t>> gltfAsGlb(const std::vector<uint8_t>& text, const std::string& path) {
    auto doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
    if (doc.is_discarded() || !doc.contains("buffers") || doc["buffers"].empty() ||
        !doc["buffers"][0].contains("uri") || !doc["buffers"][0]["uri"].is_string())
        return Error{ErrorKind::Input, path, 0, "a meshopt-compressed .gltf needs its buffer 0 in a file beside it",
                     "check the file with the Khronos glTF-Validator"};
    const std::string uri = doc["buffers"][0]["uri"].get<std::string>();
    auto bin = readBinaryFile((fs::path(path).parent_path() / uri).string());
    if (!bin) return bin.error();
    doc["buffers"][0].erase("uri");
    return writeGlb(doc, std::move(bin.value()));
}

}  // namespace

Result<tinygltf::Model> parseModel(std::vector<uint8_t> b, const std::string& path, Diagnostics& diag) {
    // tinygltf cannot read meshopt's data-less fallback buffer: decode the views first.
    const bool glb = b.size() >= 4 && std::memcmp(b.data(), "glTF", 4) == 0;
    if (usesMeshopt(gltfJsonText(b))) {
        if (!glb) {
            auto packed = gltfAsGlb(b, path);
            if (!packed) return packed.error();
            b = std::move(packed.value());
        }
        auto plain = meshoptDecompressGlb(b);
        if (!plain) return Error{ErrorKind::Input, path, 0, plain.error().message,
                                 "check the file with the Khronos glTF-Validator"};
        b = std::move(plain.value());
    }
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keepImageUndecoded, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    const std::string baseDir = fs::path(path).parent_path().string();
    bool ok;
    if (b.size() >= 4 && std::memcmp(b.data(), "glTF", 4) == 0)
        ok = loader.LoadBinaryFromMemory(&model, &err, &warn, b.data(), unsigned(b.size()), baseDir);
    else
        ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(b.data()),
                                        unsigned(b.size()), baseDir);
    if (!warn.empty()) diag.warnings.push_back({path, 0, warn});
    if (!ok) {
        while (!err.empty() && err.back() == '\n') err.pop_back();
        return Error{ErrorKind::Input, path, 0, "not a readable glTF 2.0 file: " + err,
                     "check the file with the Khronos glTF-Validator"};
    }
    return model;
}

Result<tinygltf::Model> loadModel(const std::string& path, Diagnostics& diag) {
    auto bytes = readBinaryFile(path);
    if (!bytes) return bytes.error();
    return parseModel(std::move(bytes.value()), path, diag);
}

Result<std::vector<float>> readAccessor(const tinygltf::Model& model, int index, int& components) {
    if (index < 0 || size_t(index) >= model.accessors.size()) return accessorError(index, "does not exist");
    const auto& acc = model.accessors[size_t(index)];
    components = tinygltf::GetNumComponentsInType(uint32_t(acc.type));
    if (components <= 0 || tinygltf::GetComponentSizeInBytes(uint32_t(acc.componentType)) <= 0)
        return accessorError(index, "has an unknown type");
    std::vector<double> values(acc.count * size_t(components), 0.0);  // no bufferView: zeros
    if (acc.bufferView >= 0 && !readView(model, acc.bufferView, acc.byteOffset, acc.count, components,
                                         acc.componentType, acc.normalized, values))
        return accessorError(index, "reaches past its bufferView or buffer");
    if (acc.sparse.isSparse) {
        std::vector<double> idx, val;
        const size_t n = size_t(acc.sparse.count);
        if (!readView(model, acc.sparse.indices.bufferView, size_t(acc.sparse.indices.byteOffset), n, 1,
                      acc.sparse.indices.componentType, false, idx) ||
            !readView(model, acc.sparse.values.bufferView, size_t(acc.sparse.values.byteOffset), n, components,
                      acc.componentType, acc.normalized, val))
            return accessorError(index, "sparse data reaches past its bufferView");
        for (size_t i = 0; i < n; ++i) {
            const size_t at = size_t(idx[i]);
            if (at >= acc.count) return accessorError(index, "sparse index out of range");
            for (int c = 0; c < components; ++c)
                values[at * size_t(components) + size_t(c)] = val[i * size_t(components) + size_t(c)];
        }
    }
    return std::vector<float>(values.begin(), values.end());
}

}  // namespace morphkit
