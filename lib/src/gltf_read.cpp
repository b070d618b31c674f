// Reading any glTF 2.0 file (ours or another tool's) for inspect and sample.
#include "gltf_model.hpp"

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

}  // namespace

Result<tinygltf::Model> loadModel(const std::string& path, Diagnostics& diag) {
    auto bytes = readBinaryFile(path);
    if (!bytes) return bytes.error();
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keepImageUndecoded, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    const std::string baseDir = fs::path(path).parent_path().string();
    const auto& b = bytes.value();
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
