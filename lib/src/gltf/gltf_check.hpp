// Internal: the checks every glTF file passes before any of its data is touched (gltf_check.cpp).
// Errors are Input errors naming the file and the JSON pointer of the bad member
// (`/accessors/7/sparse/count: ...`); docs/gltf-reading.md lists what is checked.
#pragma once

#include "gltf/gltf_model.hpp"

#include <nlohmann/json.hpp>

#include <optional>

namespace morphkit {

// Bytes per component of a glTF componentType, 0 when it is not one (5130 DOUBLE is not glTF 2.0).
uint64_t componentBytes(uint64_t componentType);
// Components per element of an accessor type ("VEC3" -> 3), 0 when it is not one.
uint64_t componentsOf(const std::string& type);

// One entry of the file's `buffers` array, as declared.
struct BufferSpec {
    uint64_t byteLength = 0;
    std::string uri;        // empty: the GLB BIN chunk, or none
    bool hasUri = false;
    bool fallback = false;  // EXT_/KHR_meshopt_compression fallback buffer: holds no data
};

// An Input error about the member at `pointer` of `file`.
Error pointerError(const std::string& file, const std::string& pointer, const std::string& what);

// The top level is an object and its arrays are arrays of objects; `buffers` entries well formed.
Result<std::vector<BufferSpec>> checkTopLevel(const nlohmann::json& doc, const std::string& file);

// bufferViews, their EXT_meshopt_compression objects, accessors (with sparse parts), images,
// meshes (attribute, target and KHR_draco_mesh_compression references) and animations, against
// `present[b]`: the bytes buffer b really holds (0 for a meshopt fallback buffer).
Result<Unit> checkDocument(const nlohmann::json& doc, const std::vector<BufferSpec>& buffers,
                           const std::vector<uint64_t>& present, const std::string& file);

// The same bounds for a loaded model's accessor (what readAccessor relies on): views within their
// buffers' real bytes, sparse parts within their views, sparse indices < count, an accessor without
// a bufferView no larger than `maxZeroBytes`. Overflow-safe; never allocates.
Result<Unit> checkModelAccessor(const tinygltf::Model& model, size_t accessor, uint64_t maxZeroBytes,
                                const std::string& file);

// Overflow-checked a * b + c; false when it does not fit in 64 bits.
bool mulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t& out);


// gltf_read.cpp, for the editing commands (docs/editing.md): a file's JSON as written and each
// buffer's bytes, meshopt views still compressed, after the same checks parseModel makes
// (container, depth, top level, buffers and URI policy, checkDocument).
struct RawGltf {
    nlohmann::json doc;
    bool glb = false;
    std::vector<BufferSpec> specs;
    std::vector<std::vector<uint8_t>> buffers;  // [buffer]: its bytes (empty for a meshopt fallback)
    std::vector<std::string> files;             // the external buffer files read (resolved): never outputs
};
Result<RawGltf> readRawGltf(const std::vector<uint8_t>& bytes, const std::string& path, Diagnostics& diag,
                            const Limits& limits);
// The model parseModel would give for the file `raw` was read from (fileBytes: its size), without
// reading it again: the editing commands need both (the JSON as it is, and the decoded model).
Result<tinygltf::Model> modelOfRaw(const RawGltf& raw, uint64_t fileBytes, const std::string& path, Diagnostics& diag,
                                   const Limits& limits);
// A relative URI named at `pointer` of `path`, percent-decoded and resolved under the folder policy.
Result<std::string> resolveGltfUri(const std::string& uri, const std::string& pointer, const std::string& path,
                                   const Limits& limits);
// The bytes of a base64 data: URI; nullopt when it is not one or does not decode.
std::optional<std::vector<uint8_t>> decodeDataUri(const std::string& uri);

}  // namespace morphkit
