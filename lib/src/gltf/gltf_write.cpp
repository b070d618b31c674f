// Stage 5: model -> bytes in memory. GLB is the one serialisation path; a .gltf is the GLB's JSON
// chunk with buffers[0] pointing at a .bin that holds the BIN chunk, so both forms carry the same data.
#include "gltf/gltf_model.hpp"
#include "gltf/glb.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <sstream>
#include "io/input.hpp"
#include "obj/obj.hpp"
#include "compress/compress.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

void putU32(std::vector<uint8_t>& b, uint32_t v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    b.insert(b.end(), p, p + 4);
}

// Buffer 0's bytes appended to `out` (its parts in offset order, zeros between), then zeros up to
// a multiple of 4; each part is freed once copied, so the bytes exist about once.
void appendBin(std::vector<uint8_t>& out, BinParts& bin) {
    const size_t base = out.size();
    for (auto& part : bin.parts) {
        out.resize(base + part.offset, 0);
        out.insert(out.end(), part.bytes.begin(), part.bytes.end());
        std::vector<uint8_t>().swap(part.bytes);
    }
    out.resize(base + bin.size, 0);
    out.resize(base + ((bin.size + 3) & ~size_t(3)), 0);
}

// The model's JSON as tinygltf writes it into a GLB. The model's buffer 0 has no data (its bytes
// are in `bin`), so tinygltf writes byteLength 0, which is set to the real length here.
Result<std::string> glbJson(const tinygltf::Model& model, size_t binBytes) {
    std::ostringstream ss;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, ss, false, true))
        return Error{ErrorKind::Output, "", 0, "could not serialise the glTF model", ""};
    std::string glb = ss.str();  // header (12), JSON chunk header (8), JSON padded with spaces
    if (glb.size() < 20) return Error{ErrorKind::Output, "", 0, "could not serialise the glTF model", ""};
    std::string json = glb.substr(20);
    while (!json.empty() && json.back() == ' ') json.pop_back();
    // Inside JSON strings every '"' is escaped, so this text can only be the buffers array itself.
    const std::string empty = "\"buffers\":[{\"byteLength\":0}]";
    const size_t at = json.find(empty);
    if (at == std::string::npos || json.find(empty, at + 1) != std::string::npos)
        return Error{ErrorKind::Output, "", 0, "internal: unexpected buffers in the serialised glTF model", ""};
    json.replace(at, empty.size(), "\"buffers\":[{\"byteLength\":" + std::to_string(binBytes) + "}]");
    // A KHR_animation_pointer channel's target has no node, but tinygltf writes target_node -1 as
    // "node":-1 (its keys sorted: "extensions" before it, "path" after). Only channel targets have
    // a "node" member, and only ours are -1.
    const std::string noNode = "\"node\":-1,";
    for (size_t p = json.find(noNode); p != std::string::npos; p = json.find(noNode, p)) json.erase(p, noNode.size());
    return json;
}


// The GLB's first bytes: header, JSON chunk and (when there is a buffer) the BIN chunk's header.
Result<std::vector<uint8_t>> glbHead(const tinygltf::Model& model, const BinParts& bin, size_t reserveBin) {
    auto json = glbJson(model, bin.size);
    if (!json) return json.error();
    std::string& text = json.value();
    text.resize((text.size() + 3) & ~size_t(3), ' ');
    const size_t binChunk = (bin.size + 3) & ~size_t(3);
    std::vector<uint8_t> out;
    out.reserve(12 + 8 + text.size() + (bin.size ? 8 + reserveBin : 0));
    putU32(out, 0x46546C67u);  // "glTF"
    putU32(out, 2);
    putU32(out, uint32_t(12 + 8 + text.size() + (bin.size ? 8 + binChunk : 0)));
    putU32(out, uint32_t(text.size()));
    putU32(out, 0x4E4F534Au);  // "JSON"
    out.insert(out.end(), text.begin(), text.end());
    if (bin.size) {
        putU32(out, uint32_t(binChunk));
        putU32(out, 0x004E4942u);  // "BIN\0"
    }
    return out;
}

}  // namespace

Result<std::vector<uint8_t>> serializeGlb(const tinygltf::Model& model, BinParts& bin) {
    auto out = glbHead(model, bin, (bin.size + 3) & ~size_t(3));
    if (!out) return out;
    if (bin.size) appendBin(out.value(), bin);
    return out;
}

namespace {

// The GLB as `file.bytes` (serializeGlb's head) and `file.tail`: the parts themselves, moved, with
// the zeros between them and the final padding as small parts of their own. Nothing is copied.
Result<Unit> serializeGlbParts(const tinygltf::Model& model, BinParts& bin, EncodedFile& file) {
    auto head = glbHead(model, bin, 0);
    if (!head) return head.error();
    file.bytes = std::move(head.value());
    size_t at = 0;
    for (auto& part : bin.parts) {
        if (part.offset > at) file.tail.emplace_back(part.offset - at, uint8_t(0));
        at = part.offset + part.bytes.size();
        file.tail.push_back(std::move(part.bytes));
    }
    const size_t end = bin.size ? (bin.size + 3) & ~size_t(3) : 0;
    if (end > at) file.tail.emplace_back(end - at, uint8_t(0));
    return Unit{};
}

// The length of the UTF-8 sequence at s[i] (1-4), 0 when the bytes there are not UTF-8.
size_t utf8Length(const std::string& s, size_t i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (size_t k = 1; k < n; ++k)
        if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return 0;
    return n;
}

// A file name as a URI reference (RFC 3986, as glTF's `uri` is read): bytes that are not UTF-8
// (a Linux name is bytes; JSON text must be UTF-8, issue 24), controls, space, '%', '#', '?' and
// '\' percent-encoded; UTF-8 letters kept as they are, as other tools write them.
std::string uriOfFileName(const std::string& name) {
    std::string out;
    static const char* hex = "0123456789ABCDEF";
    for (size_t i = 0; i < name.size();) {
        const unsigned char c = static_cast<unsigned char>(name[i]);
        const size_t n = utf8Length(name, i);
        const bool plain = n > 1 || (n == 1 && c > 0x20 && c != 0x7f && c != '%' && c != '#' && c != '?' && c != '\\');
        if (plain) {
            out.append(name, i, n);
            i += n;
        } else {
            out += '%', out += hex[c >> 4], out += hex[c & 15];
            ++i;
        }
    }
    return out;
}

}  // namespace

std::string gltfBinPath(const std::string& outputPath) {
    const fs::path out(outputPath);
    bool latin1 = false;
    return (out.parent_path() / (toUtf8(out.stem().string(), latin1) + ".bin")).string();
}

// A .gltf output: the .bin holding `data` (the BIN chunk's bytes) and the JSON with buffers[0]
// pointing at it; the .bin comes first, so it is renamed into place before the JSON that needs it.
std::vector<EncodedFile> gltfFiles(nlohmann::json& doc, std::vector<uint8_t> data, const std::string& binPath,
                                          const std::string& outputPath) {
    if (doc.contains("buffers") && !doc["buffers"].empty()) {
        doc["buffers"][0]["uri"] = uriOfFileName(fs::path(binPath).filename().string());
        doc["buffers"][0]["byteLength"] = data.size();
    }
    const std::string text = doc.dump(2) + "\n";
    std::vector<EncodedFile> files;
    files.push_back({binPath, std::move(data)});
    files.push_back({outputPath, std::vector<uint8_t>(text.begin(), text.end())});
    return files;
}

namespace {

Result<std::vector<EncodedFile>> encode(const Asset& asset, std::vector<Target>* release, const BuildOptions& options,
                                        const std::string& outputPath) {
    std::string ext = fs::path(outputPath).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".glb" && ext != ".gltf")
        return Error{ErrorKind::Usage, outputPath, 0, "output must end in .glb or .gltf",
                     "use -o NAME.glb for binary glTF or -o NAME.gltf for JSON plus .bin"};
    BinParts bin;
    auto model = assembleModel(asset, options, bin, release);
    if (!model) return model.error();
    const fs::path binPath = gltfBinPath(outputPath);
    if (ext == ".gltf" && options.compress != Compression::Meshopt) {
        // The GLB's JSON with buffers[0] pointing at the .bin, which holds what the BIN chunk would.
        auto json = glbJson(model.value(), bin.size);
        if (!json) return json.error();
        nlohmann::json doc = nlohmann::json::parse(json.value());
        std::vector<uint8_t> data;
        data.reserve((bin.size + 3) & ~size_t(3));
        appendBin(data, bin);
        return gltfFiles(doc, std::move(data), binPath.string(), outputPath);
    }
    if (release && ext == ".glb" && options.compress != Compression::Meshopt) {
        std::vector<EncodedFile> files(1);
        files[0].path = outputPath;
        if (auto ok = serializeGlbParts(model.value(), bin, files[0]); !ok) return ok.error();
        return files;
    }
    auto glb = serializeGlb(model.value(), bin);
    if (!glb) return glb.error();
    if (options.compress == Compression::Meshopt) {  // a pass over the finished GLB (meshopt_encode.cpp)
        glb = meshoptCompressGlb(glb.value(), workerCount(options), options.meshoptExtension);
        if (!glb) return glb.error();
    }
    if (ext == ".glb") {  // not an initializer list: its elements are const, so the bytes would be copied
        std::vector<EncodedFile> files(1);
        files[0].path = outputPath;
        files[0].bytes = std::move(glb.value());
        return files;
    }

    auto parsed = parseGlb(glb.value());
    if (!parsed) return Error{ErrorKind::Output, outputPath, 0, "could not split the serialised GLB", ""};
    nlohmann::json& doc = parsed.value().doc;
    std::vector<uint8_t>& data = parsed.value().bin;
    return gltfFiles(doc, std::move(data), binPath.string(), outputPath);
}

}  // namespace

Result<std::vector<EncodedFile>> encodeAsset(const Asset& asset, const BuildOptions& options,
                                             const std::string& outputPath) {
    return encode(asset, nullptr, options, outputPath);
}

Result<std::vector<EncodedFile>> encodeAssetReleasing(Asset& asset, const BuildOptions& options,
                                                      const std::string& outputPath) {
    return encode(asset, &asset.targets, options, outputPath);
}

}  // namespace morphkit
