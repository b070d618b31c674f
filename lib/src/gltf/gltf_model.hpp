// Internal: the only header that exposes tinygltf. Included by the glTF assembly, writer and reader.
#pragma once

#include "morphkit/morphkit.hpp"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

namespace morphkit {

// Buffer 0's bytes as the views were laid out: each view's bytes at its offset, zeros between
// (4-byte alignment). Copied once, into the output file's bytes.
struct BinPart {
    size_t offset = 0;
    std::vector<uint8_t> bytes;
};
struct BinParts {
    std::vector<BinPart> parts;  // in offset order
    size_t size = 0;             // buffer 0's byteLength
};

// gltf_build.cpp: Asset -> tinygltf model (one buffer, one node, one mesh). The first form leaves
// buffers[0].data empty and returns its bytes as `bin`; the second fills buffers[0].data (tests).
Result<tinygltf::Model> assembleModel(const Asset& asset, const BuildOptions& options, BinParts& bin);
// The same, freeing each of `releaseInput`'s deltas (asset.targets) once encoded; null frees none.
Result<tinygltf::Model> assembleModel(const Asset& asset, const BuildOptions& options, BinParts& bin,
                                      std::vector<Target>* releaseInput);
Result<tinygltf::Model> assembleModel(const Asset& asset, const BuildOptions& options);

// gltf_write.cpp: model (buffers[0].data empty) + its buffer 0 -> GLB bytes (deterministic).
Result<std::vector<uint8_t>> serializeGlb(const tinygltf::Model& model, BinParts& bin);

// A .gltf output: `data` as the .bin at `binPath` (first, so it is renamed into place first), and
// `doc` with buffers[0] pointing at it (also used by the editing commands, lib/src/edit).
// The .bin beside a .gltf output: the output's stem, read as Latin-1 where it is not UTF-8 (a
// Linux name is bytes; the JSON that names the .bin is UTF-8, and the Khronos validator rejects a
// percent-encoded byte that is not UTF-8), then ".bin". Every writer and the output plan use it.
std::string gltfBinPath(const std::string& outputPath);
std::vector<EncodedFile> gltfFiles(nlohmann::json& doc, std::vector<uint8_t> data, const std::string& binPath,
                                   const std::string& outputPath);

// gltf_read.cpp: any .glb / .gltf -> model, external buffers and images resolved next to it.
// Meshopt-compressed files (.glb or .gltf) are decoded first. `parseModel` does the same from bytes.
// Every member is checked before data is read or decoded (gltf_check.cpp, docs/gltf-reading.md);
// buffer URIs follow the folder policy of `limits`; tinygltf itself never opens a file.
// `externalFiles`: when given, the external buffer files it read (resolved paths), which a command
// must never write over.
Result<tinygltf::Model> loadModel(const std::string& path, Diagnostics& diag, const Limits& limits = Limits{},
                                  std::vector<std::string>* externalFiles = nullptr);
// The JSON text of a .gltf, or the JSON chunk of a .glb (empty when it has none).
std::string gltfJsonText(const std::vector<uint8_t>& bytes);
// That JSON parsed (discarded when it does not parse), for readers of the JSON alone (inspect's
// extension list and view sizes): a large buffer data: URI is not copied nor kept, its string
// reads "data:," (docs/limits.md, base64 buffers).
nlohmann::json gltfJsonOnly(const std::vector<uint8_t>& bytes);
// Safe for any bytes. `path` names the file in errors and is where relative URIs are resolved.
Result<tinygltf::Model> parseModel(const std::vector<uint8_t>& bytes, const std::string& path, Diagnostics& diag,
                                   const Limits& limits = Limits{}, std::vector<std::string>* externalFiles = nullptr);
// An accessor's elements as floats (normalized integers mapped per the spec, sparse applied),
// `components` per element. Errors name the accessor. Safe on any model: bounds are checked first.
Result<std::vector<float>> readAccessor(const tinygltf::Model& model, int accessor, int& components);
// mesh.extras.targetNames when it holds one entry per target (the three.js / Blender convention),
// else unnamedTargetName(i) for all; a non-string or empty entry is unnamedTargetName(i) too.
std::vector<std::string> targetNamesOf(const tinygltf::Mesh& mesh, size_t count);

}  // namespace morphkit
