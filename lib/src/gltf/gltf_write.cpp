// Stage 5: model -> bytes in memory. GLB is the one serialisation path; a .gltf is the GLB's JSON
// chunk with buffers[0] pointing at a .bin that holds the BIN chunk, so both forms carry the same data.
#include "gltf/gltf_model.hpp"
#include "gltf/glb.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace morphkit {
Result<std::vector<uint8_t>> serializeGlb(const tinygltf::Model& model) {
    std::ostringstream ss;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, ss, false, true))
        return Error{ErrorKind::Output, "", 0, "could not serialise the glTF model", ""};
    const std::string s = ss.str();
    return std::vector<uint8_t>(s.begin(), s.end());
}

Result<std::vector<EncodedFile>> encodeAsset(const Asset& asset, const BuildOptions& options,
                                             const std::string& outputPath) {
    std::string ext = fs::path(outputPath).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".glb" && ext != ".gltf")
        return Error{ErrorKind::Usage, outputPath, 0, "output must end in .glb or .gltf",
                     "use -o NAME.glb for binary glTF or -o NAME.gltf for JSON plus .bin"};
    auto model = assembleModel(asset, options);
    if (!model) return model.error();
    auto glb = serializeGlb(model.value());
    if (!glb) return glb.error();
    if (options.compress == Compression::Meshopt) {  // a pass over the finished GLB (meshopt_encode.cpp)
        glb = meshoptCompressGlb(glb.value());
        if (!glb) return glb.error();
    }
    if (ext == ".glb") return std::vector<EncodedFile>{{outputPath, std::move(glb.value())}};

    auto parsed = parseGlb(glb.value());
    if (!parsed) return Error{ErrorKind::Output, outputPath, 0, "could not split the serialised GLB", ""};
    nlohmann::json& doc = parsed.value().doc;
    std::vector<uint8_t>& bin = parsed.value().bin;
    const fs::path binPath = fs::path(outputPath).replace_extension(".bin");
    if (doc.contains("buffers") && !doc["buffers"].empty()) {
        doc["buffers"][0]["uri"] = binPath.filename().string();
        doc["buffers"][0]["byteLength"] = bin.size();
    }
    const std::string text = doc.dump(2) + "\n";
    std::vector<EncodedFile> files;
    files.push_back({binPath.string(), std::move(bin)});
    files.push_back({outputPath, std::vector<uint8_t>(text.begin(), text.end())});
    return files;
}

}  // namespace morphkit
