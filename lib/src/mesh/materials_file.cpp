// --materials FILE.json (docs/materials.md): per-material settings by MTL name, for what an MTL
// cannot say or says in a way engines do not read (the ICT rig's see-through eye layers use `Tf`,
// which no glTF exporter maps). Read once per build, applied to each material as it is made.
#include "mesh/mesh.hpp"

#include "io/input.hpp"
#include "io/json_input.hpp"
#include "materials_schema.hpp"

#include <filesystem>

namespace fs = std::filesystem;
using nlohmann::json;

namespace morphkit {
namespace {

const char* const kDocs = "see docs/materials.md and schema/materials.schema.json";

Error fileError(const std::string& file, const std::string& message, const std::string& advice = kDocs) {
    return Error{ErrorKind::Input, file, 0, message, advice};
}

// The texture a setting names: inside the materials file's folder tree (symlinks resolved), a
// regular file within the side-file limit, PNG or JPEG by its bytes. Named on purpose, so any
// failure is an error, not the warning an MTL's map_Kd gets.
Result<Unit> loadSettingTexture(const std::string& file, const std::string& material, const std::string& ref,
                                const Limits& limits, MaterialSetting& s) {
    const std::string dir = fs::path(file).parent_path().string();
    const std::string where = "/materials/" + material + "/texture: ";
    auto real = resolveInside(ref, dir, dir, limits.allowOutsidePaths, file);
    if (!real) return fileError(file, where + real.error().message, real.error().advice);
    auto bytes = readInputFile(real.value(), limits.maxSideFileBytes);
    if (!bytes) return fileError(file, where + real.value() + " " + bytes.error().message, bytes.error().advice);
    s.textureMime = imageMimeOfBytes(bytes.value());
    if (s.textureMime.empty())
        return fileError(file, where + real.value() + " is not a PNG or JPEG image", "glTF embeds only those");
    s.texturePath = real.value();
    s.textureBytes = std::move(bytes.value());
    return Unit{};
}

}  // namespace

Result<MaterialSettings> loadMaterialSettings(const std::string& file, const Limits& limits) {
    MaterialSettings out;
    if (file.empty()) return out;
    auto text = readInputText(file, limits.maxSideFileBytes);
    if (!text) return text.error();
    auto doc = jsonin::parseText(text.value(), file, limits, kDocs);
    if (!doc) return doc.error();
    static const std::unique_ptr<valijson::Schema> schema = jsonin::compileSchema(kMaterialsSchema);
    jsonin::SchemaViolation v;
    if (jsonin::firstViolation(*schema, doc.value(), v))
        return fileError(file, (v.pointer.empty() ? "/" : v.pointer) + ": does not match the materials schema: " +
                                   v.description + " (value: " + jsonin::shortDump(v.value) + ")");
    out.file = file;
    for (const auto& [name, m] : doc.value()["materials"].items()) {
        MaterialSetting s;
        if (m.contains("baseColor")) {
            const auto c = m["baseColor"].get<std::vector<float>>();
            s.baseColor = glm::vec4(c[0], c[1], c[2], c.size() > 3 ? c[3] : 1.0f);
        }
        if (m.contains("alpha")) s.alpha = m["alpha"].get<float>();
        if (m.contains("alphaMode")) s.alphaMode = m["alphaMode"].get<std::string>();
        if (m.contains("alphaCutoff")) s.alphaCutoff = m["alphaCutoff"].get<double>();
        if (m.contains("doubleSided")) s.doubleSided = m["doubleSided"].get<bool>();
        if (m.contains("texture"))
            if (auto ok = loadSettingTexture(file, name, m["texture"].get<std::string>(), limits, s); !ok)
                return ok.error();
        out.byName.emplace(name, std::move(s));
    }
    return out;
}

void applyMaterialSetting(const MaterialSetting& s, Material& m) {
    if (s.baseColor) m.baseColor = *s.baseColor;
    if (s.alpha) m.baseColor.a = *s.alpha;
    if (!s.alphaMode.empty()) m.alphaMode = s.alphaMode;
    if (s.alphaCutoff) m.alphaCutoff = *s.alphaCutoff;
    if (s.doubleSided) m.doubleSided = *s.doubleSided;
    if (!s.texturePath.empty()) {
        m.texturePath = s.texturePath;
        m.textureBytes = s.textureBytes;
        m.textureMime = s.textureMime;
    }
}

Result<Unit> checkMaterialSettingsUsed(const MaterialSettings& settings, const std::vector<std::string>& used,
                                       bool strict, Diagnostics& diag) {
    std::string missing;
    size_t count = 0;
    for (const auto& [name, _] : settings.byName)
        if (std::find(used.begin(), used.end(), name) == used.end()) missing += (count++ ? ", " : "") + name;
    if (count == 0) return Unit{};
    const std::string what = std::to_string(count) + (count == 1 ? " material" : " materials") +
                             " of the file not in the mesh: " + missing;
    if (strict)
        return Error{ErrorKind::Input, settings.file, 0, "{strict}: " + what,
                     "check the names against the OBJ's usemtl lines (morphkit inspect lists a file's materials)"};
    diag.warnings.push_back({settings.file, 0, what + " (ignored)"});
    return Unit{};
}

}  // namespace morphkit
