// `extract`: a mesh's base, morph targets and weight clips out of any glTF file, as files `build`
// reads back: DIR/neutral.obj (+ .mtl and base-colour images as stored), one OBJ per target with
// the neutral's face list, and the clips as timelines (docs/editing.md).
#include "edit/edit_doc.hpp"
#include "gltf/gltf_check.hpp"
#include "gltf/target_names.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include "mesh/mesh.hpp"
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

using json = nlohmann::ordered_json;  // timelines keep their fields in the order a person writes them

// %.9g: every float reads back as itself (the OBJ reader rounds correctly to float).
void putNumber(std::string& out, float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", double(v + 0.0f));
    out += buf;
}

void putVec(std::string& out, const char* tag, const float* v, int n) {
    out += tag;
    for (int k = 0; k < n; ++k) {
        out += ' ';
        putNumber(out, v[k]);
    }
    out += '\n';
}

// A file name for `name`: path separators, control characters and a leading dot replaced, so the
// file lands in DIR; `build --targets-dir` names the target after the stem.
// A file name holds at most 255 bytes (NAME_MAX on Linux and macOS): stems are cut to 200, at a
// UTF-8 character's start, leaving room for "_NN" (uniqueStem) and ".obj"/".json". A glTF name
// has no length limit (a 300-character target name is legal; issue 24).
constexpr size_t kMaxStemBytes = 200;

std::string fileStem(const std::string& name, const std::string& fallback) {
    std::string s;
    for (unsigned char c : name) s += (c < 0x20 || c == '/' || c == '\\' || c == 0x7F) ? '_' : char(c);
    if (s.size() > kMaxStemBytes) {
        size_t cut = kMaxStemBytes;
        while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
        s.resize(cut);
    }
    if (s.empty() || s == "." || s == "..") s = fallback;
    if (s[0] == '.') s[0] = '_';
    return s;
}

// Unique within `used` (case-insensitively, for file systems that fold case): stem, stem_2, ...
std::string uniqueStem(std::string stem, std::set<std::string>& used) {
    auto fold = [](std::string s) {
        for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
        return s;
    };
    std::string candidate = stem;
    for (int i = 2; used.count(fold(candidate)); ++i) candidate = stem + "_" + std::to_string(i);
    used.insert(fold(candidate));
    return candidate;
}

EncodedFile textFile(const std::string& path, const std::string& text) {
    return EncodedFile{path, std::vector<uint8_t>(text.begin(), text.end())};
}

// KHR_texture_transform on a texture reference, as the extension defines it:
// uv' = translation(offset) * rotation(rotation) * scale(scale) * uv. Quantized texture coordinates
// (gltfpack's, three.js's facecap.glb) are dequantized by it; an OBJ has no such transform, so
// `vt` gets the transformed coordinates. Identity without the extension.
struct UvTransform {
    glm::vec2 offset{0.0f}, scale{1.0f};
    float rotation = 0;
    bool any = false;
};

UvTransform uvTransformOf(const tinygltf::TextureInfo& info) {
    UvTransform t;
    const auto it = info.extensions.find("KHR_texture_transform");
    if (it == info.extensions.end() || !it->second.IsObject()) return t;
    const tinygltf::Value& v = it->second;
    auto pair = [&](const char* key, glm::vec2& out) {
        if (!v.Has(key) || !v.Get(key).IsArray() || v.Get(key).ArrayLen() != 2) return;
        for (int k = 0; k < 2; ++k)
            if (v.Get(key).Get(k).IsNumber()) out[k] = float(v.Get(key).Get(k).GetNumberAsDouble());
    };
    pair("offset", t.offset);
    pair("scale", t.scale);
    if (v.Has("rotation") && v.Get("rotation").IsNumber()) t.rotation = float(v.Get("rotation").GetNumberAsDouble());
    t.any = true;
    return t;
}

glm::vec2 applyUvTransform(const UvTransform& t, glm::vec2 uv) {
    if (!t.any) return uv;
    const glm::vec2 s = uv * t.scale;
    const float c = std::cos(t.rotation), n = std::sin(t.rotation);
    return glm::vec2(c * s.x - n * s.y, n * s.x + c * s.y) + t.offset;  // the extension's column-major mat3
}

// An image's file name: its glTF name (or URI's file name), without the image extension it may
// already carry ("uv_texture.jpg" stays "uv_texture.jpg", not "uv_texture.jpg.jpg"), plus `ext`.
std::string imageFileName(const tinygltf::Image& img, size_t index, const std::string& ext) {
    std::string name = img.name;
    if (name.empty() && !img.uri.empty() && img.uri.rfind("data:", 0) != 0) name = fs::path(img.uri).filename().string();
    std::string stem = name;
    const std::string e = fs::path(name).extension().string();
    std::string lower = e;
    for (auto& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (lower == ".png" || lower == ".jpg" || lower == ".jpeg" || lower == ".ktx2" || lower == ".webp")
        stem = name.substr(0, name.size() - e.size());
    return fileStem(stem, "texture" + std::to_string(index)) + ext;
}

// The image a texture shows: its PNG/JPEG `source`, else the KHR_texture_basisu (KTX2) source.
int textureImage(const tinygltf::Texture& texture) {
    if (texture.source >= 0) return texture.source;
    const auto it = texture.extensions.find("KHR_texture_basisu");
    if (it != texture.extensions.end() && it->second.Has("source") && it->second.Get("source").IsInt())
        return it->second.Get("source").GetNumberAsInt();
    return -1;
}

struct ImageOut {
    std::string file;  // relative to DIR
    std::vector<uint8_t> bytes;
};

// Image `i`'s bytes as stored (a bufferView, a data: URI or a file beside the glTF).
Result<std::vector<uint8_t>> imageBytes(const tinygltf::Model& model, size_t i, const std::string& path,
                                        const Limits& limits, std::vector<std::string>& read) {
    const auto& img = model.images[i];
    if (img.bufferView >= 0) {
        const auto& view = model.bufferViews[size_t(img.bufferView)];  // checked: within its buffer
        const auto& data = model.buffers[size_t(view.buffer)].data;
        return std::vector<uint8_t>(data.begin() + long(view.byteOffset), data.begin() + long(view.byteOffset + view.byteLength));
    }
    if (auto d = decodeDataUri(img.uri)) return std::move(*d);
    const std::string ptr = "/images/" + std::to_string(i) + "/uri";
    auto file = resolveGltfUri(img.uri, ptr, path, limits);
    if (!file) return file.error();
    read.push_back(file.value());
    return readInputFile(file.value(), limits.maxSideFileBytes);
}

// One timeline clip of a weights sampler, in seconds (the float key times exactly), interpolation
// kept: STEP -> step, LINEAR -> linear, CUBICSPLINE -> cubic with its tangents (hermite when all are 0).
json timelineClip(const WeightClip& clip, const std::string& name, const std::vector<std::string>& targets,
                  double fps, Diagnostics& diag, const std::string& path) {
    const size_t n = targets.size();
    const bool cubic = clip.interpolation == "CUBICSPLINE";
    bool tangents = false;
    if (cubic)
        for (size_t k = 0; k < clip.times.size(); ++k)
            for (size_t t = 0; t < n; ++t)
                tangents |= clip.output[k * 3 * n + t] != 0.0f || clip.output[k * 3 * n + 2 * n + t] != 0.0f;
    json c{{"name", name},
           {"interpolation", !cubic ? (clip.interpolation == "STEP" ? "step" : "linear") : tangents ? "cubic" : "hermite"}};
    json keys = json::array();
    for (size_t k = 0; k < clip.times.size(); ++k) {
        json key{{"time", double(clip.times[k])}};
        json weights = json::object(), in = json::object(), out = json::object();
        for (size_t t = 0; t < n; ++t) {
            const float w = cubic ? clip.output[k * 3 * n + n + t] : clip.output[k * n + t];
            if (w != 0.0f) weights[targets[t]] = double(w);
            if (cubic && tangents) {
                const float a = clip.output[k * 3 * n + t], b = clip.output[k * 3 * n + 2 * n + t];
                if (a != 0.0f && k > 0) in[targets[t]] = double(a);
                if (b != 0.0f && k + 1 < clip.times.size()) out[targets[t]] = double(b);
            }
        }
        key["weights"] = weights;
        if (!in.empty()) key["in"] = in;
        if (!out.empty()) key["out"] = out;
        keys.push_back(key);
    }
    if (keys.size() == 1) {  // a timeline clip has at least 2 keys: hold the one pose for a frame
        json hold = keys[0];
        hold["time"] = double(clip.times[0]) + 1.0 / fps;
        hold.erase("in");
        hold.erase("out");
        keys.push_back(hold);
        diag.warnings.push_back({path, 0, "clip '" + clip.name + "' has one key; its timeline holds it for one frame"});
    }
    c["keys"] = keys;
    return c;
}

// A timeline file: one line per key, so it reads (and diffs) like a hand-written one.
std::string timelineText(double fps, const json& clips) {
    std::string out = "{\n  \"fps\": " + json(fps).dump() + ",\n  \"clips\": [";
    for (size_t c = 0; c < clips.size(); ++c) {
        const json& clip = clips[c];
        out += std::string(c ? "," : "") + "\n    { \"name\": " + clip["name"].dump() +
               ", \"interpolation\": " + clip["interpolation"].dump() + ",\n      \"keys\": [";
        for (size_t k = 0; k < clip["keys"].size(); ++k)
            out += std::string(k ? "," : "") + "\n        " + clip["keys"][k].dump();
        out += "\n      ] }";
    }
    return out + "\n  ]\n}\n";
}

}  // namespace

Result<ExtractReport> extractGltf(const std::string& path, const std::string& dirArg, const ExtractOptions& options,
                                  Diagnostics& diag) {
    if (!(options.scale > 0.0f) || !std::isfinite(options.scale))
        return Error{ErrorKind::Usage, "", 0, "{scale} must be a positive number", ""};
    std::vector<std::string> buffers;  // external .bin files: inputs, never outputs (sourceFiles)
    auto loaded = loadModel(path, diag, options.limits, &buffers);
    if (!loaded) return loaded.error();
    const tinygltf::Model& model = loaded.value();
    auto meshIndex = selectMesh(model, options.select, path, false);  // a mesh without targets gives its neutral
    if (!meshIndex) return meshIndex.error();
    auto read = readMorphMesh(model, meshIndex.value(), path, diag);
    if (!read) return read.error();
    const MorphMesh& mesh = read.value();
    auto clips = readWeightClips(model, meshIndex.value(), path);
    if (!clips) return clips.error();
    // KHR_animation_pointer clips (docs/pointer.md) have per-target keys, which a timeline's shared
    // keys would have to resample: not extracted, and said so.
    for (const auto& anim : model.animations)
        for (const auto& ch : anim.channels)
            if (ch.target_path == "pointer") {
                diag.warnings.push_back({path, 0, "animation '" + anim.name +
                                                      "' has KHR_animation_pointer channels: not extracted to the "
                                                      "timeline (docs/pointer.md)"});
                break;
            }

    const fs::path dir(dirArg);
    ExtractReport report;
    report.mesh = mesh.label;
    report.primitives = mesh.primitives.size();
    report.targets = mesh.targetNames;
    report.neutralFile = (dir / "neutral.obj").string();
    report.sourceFiles = buffers;

    // Positions in output units: the node's dequantizing transform (quantized files only), then --scale.
    const glm::mat4 m = dequantizeTransform(model, meshIndex.value(), report.dequantized);
    const glm::mat3 linear = glm::mat3(m) * options.scale;
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(m)));
    auto place = [&](const glm::vec3& p) { return glm::vec3(m * glm::vec4(p, 1.0f)) * options.scale; };
    auto orient = [&](const glm::vec3& n) {
        const glm::vec3 r = normalMatrix * n;
        return report.dequantized && glm::length(r) > 0 ? glm::normalize(r) : r;
    };

    // Every primitive writes the same attribute set: build reads UVs and normals only when every
    // corner has them.
    bool anyUV = false, anyNormals = false, allUV = true, allNormals = true;
    for (const auto& p : mesh.primitives) {
        anyUV |= !p.texcoords.empty(), allUV &= !p.texcoords.empty();
        anyNormals |= !p.normals.empty(), allNormals &= !p.normals.empty();
    }
    if (anyUV && !allUV)
        diag.warnings.push_back({path, 0, "some primitives have no TEXCOORD_0: they are written with UV (0, 0)"});
    if (anyNormals && !allNormals)
        diag.warnings.push_back({path, 0, "some primitives have no NORMAL: they are written with smooth normals"});

    // Material names, one per primitive (build makes one primitive per OBJ material).
    std::set<std::string> usedMaterials, usedFiles{"neutral.mtl"};
    std::vector<std::string> materialName(mesh.primitives.size());
    std::string mtl = "# morphkit extract: " + fs::path(path).filename().string() + ", mesh " + mesh.label + "\n";
    std::vector<ImageOut> images;
    std::map<int, std::string> imageFile;  // image index -> file written
    std::vector<UvTransform> uvTransforms(mesh.primitives.size());  // [primitive]: its base colour's
    std::set<int> warnedMaterials;
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const int mat = mesh.primitives[p].material;
        const tinygltf::Material* gm = mat >= 0 && size_t(mat) < model.materials.size() ? &model.materials[size_t(mat)] : nullptr;
        std::string base = gm && !gm->name.empty() ? gm->name : mat >= 0 ? "material" + std::to_string(mat) : "default";
        std::string word;  // usemtl keeps the first word
        for (char c : base) word += std::isspace(static_cast<unsigned char>(c)) ? '_' : c;
        materialName[p] = uniqueStem(word, usedMaterials);
        mtl += "\nnewmtl " + materialName[p] + "\n";
        std::vector<double> color = gm ? gm->pbrMetallicRoughness.baseColorFactor : std::vector<double>{1, 1, 1, 1};
        if (color.size() != 4) color = {1, 1, 1, 1};
        char buf[128];
        std::snprintf(buf, sizeof buf, "Kd %.9g %.9g %.9g\n", color[0], color[1], color[2]);
        mtl += buf;
        if (color[3] < 1.0) {
            std::snprintf(buf, sizeof buf, "d %.9g\n", color[3]);
            mtl += buf;
        }
        const int texture = gm ? gm->pbrMetallicRoughness.baseColorTexture.index : -1;
        if (gm) uvTransforms[p] = uvTransformOf(gm->pbrMetallicRoughness.baseColorTexture);
        // An OBJ material carries the base colour only: the other textures are named, not lost silently.
        if (gm && !warnedMaterials.count(mat)) {
            warnedMaterials.insert(mat);
            const std::pair<const char*, int> others[] = {
                {"normal", gm->normalTexture.index}, {"occlusion", gm->occlusionTexture.index},
                {"emissive", gm->emissiveTexture.index},
                {"metallic-roughness", gm->pbrMetallicRoughness.metallicRoughnessTexture.index}};
            for (const auto& [what, index] : others)
                if (index >= 0)
                    diag.warnings.push_back({path, 0, "material " + materialName[p] + "'s " + what + " texture (texture " +
                                                          std::to_string(index) + ") is not written: the .mtl carries "
                                                          "the base colour only"});
        }
        const int image = texture >= 0 && size_t(texture) < model.textures.size() ? textureImage(model.textures[size_t(texture)]) : -1;
        if (texture >= 0 && !(image >= 0 && size_t(image) < model.images.size())) {
            diag.warnings.push_back({path, 0, "texture " + std::to_string(texture) + " of material " + materialName[p] +
                                                  " has no image; the .mtl names no texture for it"});
        } else if (image >= 0) {
            if (!imageFile.count(image)) {
                auto bytes = imageBytes(model, size_t(image), path, options.limits, report.sourceFiles);
                const auto has = [&](const char* magic, size_t n) {
                    return bytes && bytes.value().size() >= n && std::memcmp(bytes.value().data(), magic, n) == 0;
                };
                const char* ext = has("\x89PNG", 4) ? ".png" : has("\xFF\xD8\xFF", 3) ? ".jpg"
                                  : has("\xABKTX 20\xBB\r\n\x1A\n", 12) ? ".ktx2" : nullptr;
                if (!ext) {
                    diag.warnings.push_back({path, 0, "image " + std::to_string(image) + " of material " + materialName[p] +
                                                          (bytes ? " is not PNG, JPEG or KTX2" : ": " + bytes.error().message) +
                                                          "; the .mtl names no texture for it"});
                    imageFile[image] = "";
                } else {
                    const std::string file = uniqueStem(imageFileName(model.images[size_t(image)], size_t(image), ext), usedFiles);
                    if (std::string(ext) == ".ktx2")  // build embeds PNG and JPEG only
                        diag.warnings.push_back({path, 0, "image " + std::to_string(image) + " of material " + materialName[p] +
                                                              " is KTX2 (Basis Universal): written as " + file +
                                                              "; convert it to PNG for a rebuild to embed it (e.g. "
                                                              "`ktx extract` of KTX-Software)"});
                    imageFile[image] = file;
                    images.push_back({file, std::move(bytes.value())});
                }
            }
            if (!imageFile[image].empty()) mtl += "map_Kd " + imageFile[image] + "\n";
        }
    }

    // The shared face list and the v/vt/vn layout: one `v` per glTF vertex, primitive after primitive.
    std::vector<size_t> first(mesh.primitives.size() + 1, 0);
    for (size_t p = 0; p < mesh.primitives.size(); ++p) first[p + 1] = first[p] + mesh.primitives[p].positions.size();
    report.vertices = first.back();
    std::vector<std::vector<glm::vec3>> baseNormals(mesh.primitives.size());
    for (size_t p = 0; p < mesh.primitives.size() && anyNormals; ++p) {
        const auto& prim = mesh.primitives[p];
        if (!prim.normals.empty()) {
            baseNormals[p] = prim.normals;
        } else {
            size_t fixed = 0;
            baseNormals[p] = smoothNormals(prim.positions, prim.indices, fixed);
        }
    }
    std::string faces, texcoords;
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const auto& prim = mesh.primitives[p];
        faces += "\ng primitive" + std::to_string(p) + "\nusemtl " + materialName[p] + "\n";
        for (size_t i = 0; i < prim.indices.size(); i += 3) {
            faces += 'f';
            for (size_t k = 0; k < 3; ++k) {
                const std::string v = std::to_string(first[p] + prim.indices[i + k] + 1);
                faces += ' ' + v;
                if (anyUV || anyNormals) faces += '/' + (anyUV ? v : std::string());
                if (anyNormals) faces += '/' + v;
            }
            faces += '\n';
        }
        for (size_t v = 0; v < prim.positions.size() && anyUV; ++v) {
            const glm::vec2 uv = prim.texcoords.empty() ? glm::vec2(0.0f) : applyUvTransform(uvTransforms[p], prim.texcoords[v]);
            const float obj[2] = {uv.x, 1.0f - uv.y};  // glTF v down, OBJ v up
            putVec(texcoords, "vt", obj, 2);
        }
    }

    // One OBJ text: the neutral (target < 0) or base + target's deltas.
    auto objText = [&](long target, const std::string& header) {
        std::string out = header;
        if (target < 0) out += "mtllib neutral.mtl\n";
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const auto& prim = mesh.primitives[p];
            const auto* d = target >= 0 && !prim.positionDeltas[size_t(target)].empty() ? &prim.positionDeltas[size_t(target)] : nullptr;
            for (size_t v = 0; v < prim.positions.size(); ++v) {
                const glm::vec3 pos = d ? place(prim.positions[v]) + linear * (*d)[v] : place(prim.positions[v]);
                putVec(out, "v", &pos.x, 3);
            }
        }
        out += texcoords;
        for (size_t p = 0; p < mesh.primitives.size() && anyNormals; ++p) {
            const auto& prim = mesh.primitives[p];
            const auto* d = target >= 0 && !prim.normalDeltas[size_t(target)].empty() ? &prim.normalDeltas[size_t(target)] : nullptr;
            for (size_t v = 0; v < prim.positions.size(); ++v) {
                glm::vec3 n = baseNormals[p][v];
                if (d) n += (*d)[v];
                n = orient(n);
                putVec(out, "vn", &n.x, 3);
            }
        }
        out += faces;  // the same face list: targets must correspond corner for corner
        return out;
    };
    const std::string source = fs::path(path).filename().string();
    report.files.push_back(textFile(report.neutralFile, objText(-1, "# morphkit extract: " + source + ", mesh " +
                                                                        mesh.label + ", neutral\n")));
    report.files.push_back(textFile((dir / "neutral.mtl").string(), mtl));
    for (auto& img : images) report.files.push_back(EncodedFile{(dir / img.file).string(), std::move(img.bytes)});

    // Target files: named after the target; `build --targets-dir` names each after its stem, so the
    // timelines use the stems too (a warning names any that differ).
    std::set<std::string> usedStems{"neutral"};
    for (const auto& img : images) usedStems.insert(fs::path(img.file).stem().string());
    std::vector<std::string> stems;
    for (size_t t = 0; t < mesh.targetCount; ++t) {
        const std::string stem = uniqueStem(fileStem(mesh.targetNames[t], unnamedTargetName(t)), usedStems);
        if (stem != mesh.targetNames[t])
            diag.warnings.push_back({path, 0, "target '" + mesh.targetNames[t] + "' is written as " + stem +
                                                  ".obj (a rebuild from the folder names it '" + stem + "')"});
        stems.push_back(stem);
        const std::string file = (dir / (stem + ".obj")).string();
        report.targetFiles.push_back(file);
        report.files.push_back(textFile(file, objText(long(t), "# morphkit extract: " + source + ", mesh " + mesh.label +
                                                                   ", target " + std::to_string(t) + " '" +
                                                                   mesh.targetNames[t] + "'\n")));
    }

    // Clips: all in clips.json (what a rebuild takes), and each alone in clips/NAME.json.
    if (!clips.value().empty()) {
        std::set<std::string> usedNames, usedClipFiles;
        json all = json::array();
        double fps = 0;
        for (const auto& clip : clips.value()) {
            const double clipFps = clip.fps > 0 ? clip.fps : 24.0;
            if (fps == 0) fps = clipFps;
            if (clipFps != fps)
                diag.warnings.push_back({path, 0, "clip '" + clip.name + "' is at " + std::to_string(clipFps) +
                                                      " fps, clips.json at " + std::to_string(fps) +
                                                      " (key times are kept in seconds either way)"});
            std::string name = clip.name;
            if (usedNames.count(name)) {
                name = uniqueStem(name, usedNames);
                diag.warnings.push_back({path, 0, "a second clip named '" + clip.name + "' is called '" + name + "'"});
            } else {
                usedNames.insert(name);
            }
            json c = timelineClip(clip, name, stems, clipFps, diag, path);
            all.push_back(c);
            const std::string file = (dir / "clips" / (uniqueStem(fileStem(name, "clip"), usedClipFiles) + ".json")).string();
            report.clipFiles.push_back(file);
            report.files.push_back(textFile(file, timelineText(clipFps, json::array({c}))));
        }
        report.files.push_back(textFile((dir / "clips.json").string(), timelineText(fps, all)));
    }
    return report;
}

}  // namespace morphkit
