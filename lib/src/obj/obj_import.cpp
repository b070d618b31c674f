// Stage 1: OBJ text -> ObjFile (polygons as written, faces in file order, line numbers kept).
// tinyobjloader does the parsing; we add what it does not keep: each face's line, faces with more
// than 255 corners (its per-face count is an unsigned char), and materials read from every mtllib.
#include "morphkit/morphkit.hpp"

#include <tiny_obj_loader.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace morphkit {
namespace {

struct LineScan {
    std::vector<int> faceLine;      // per kept face (3+ corners): its 1-based line
    std::vector<int> faceCorners;   // per kept face: number of corners
    std::vector<std::string> mtllibs;
    std::vector<std::pair<int, int>> shortFaces;  // (line, corners) of faces tinyobjloader drops
    size_t vertexLines = 0;
};

bool isSpace(char c) { return c == ' ' || c == '\t'; }

// One pass over the text, splitting lines the way tinyobjloader does (\n, \r\n or \r).
LineScan scanLines(const std::string& text) {
    LineScan scan;
    const char* p = text.data();
    const char* end = p + text.size();
    int line = 0;
    while (p < end) {
        ++line;
        const char* eol = p;
        while (eol < end && *eol != '\n' && *eol != '\r') ++eol;
        const char* s = p;
        while (s < eol && isSpace(*s)) ++s;
        if (eol - s >= 2 && s[0] == 'f' && isSpace(s[1])) {
            int corners = 0;
            for (const char* q = s + 1; q < eol;) {
                while (q < eol && isSpace(*q)) ++q;
                if (q >= eol) break;
                ++corners;
                while (q < eol && !isSpace(*q)) ++q;
            }
            if (corners >= 3) {
                scan.faceLine.push_back(line);
                scan.faceCorners.push_back(corners);
            } else {
                scan.shortFaces.emplace_back(line, corners);
            }
        } else if (eol - s >= 2 && s[0] == 'v' && isSpace(s[1])) {
            ++scan.vertexLines;
        } else if (eol - s > 7 && std::strncmp(s, "mtllib", 6) == 0 && isSpace(s[6])) {
            std::istringstream names(std::string(s + 7, eol));  // one or more file names
            for (std::string name; names >> name;) scan.mtllibs.push_back(name);
        }
        p = eol;
        if (p < end && *p == '\r') ++p;
        if (p < end && *p == '\n') ++p;
    }
    return scan;
}

Error inputError(const std::string& file, int line, std::string message, std::string advice = {}) {
    return Error{ErrorKind::Input, file, line, std::move(message), std::move(advice)};
}

// tinyobjloader reports problems as newline-separated text; keep each as a warning.
void addWarnings(const std::string& text, const std::string& file, Diagnostics& diag) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) diag.warnings.push_back({file, 0, line});
}

std::vector<ObjMaterial> convertMaterials(const std::vector<tinyobj::material_t>& in,
                                          const std::string& textureDir) {
    std::vector<ObjMaterial> out;
    out.reserve(in.size());
    for (const auto& m : in) {
        ObjMaterial o;
        o.name = m.name;
        // tinyobjloader folds `Tr` into dissolve (1 - Tr) when `d` is absent.
        o.baseColor = {m.diffuse[0], m.diffuse[1], m.diffuse[2], m.dissolve};
        o.textureName = m.diffuse_texname;
        if (!m.diffuse_texname.empty())
            o.texturePath = (fs::path(textureDir) / m.diffuse_texname).lexically_normal().string();
        out.push_back(std::move(o));
    }
    return out;
}

}  // namespace

namespace {

Result<ObjFile> parseScanned(const std::string& text, const LineScan& scan, const std::string& mtlText,
                             const std::string& path, const std::string& textureDir, Diagnostics& diag) {
    for (auto [line, corners] : scan.shortFaces)
        diag.warnings.push_back({path, line,
                                 "face with " + std::to_string(corners) +
                                     " corner(s) ignored: a face needs at least 3"});

    tinyobj::ObjReaderConfig config;
    config.triangulate = false;  // we triangulate once, from the neutral, for every target
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, mtlText, config)) {
        std::string err = reader.Error();
        while (!err.empty() && err.back() == '\n') err.pop_back();
        return inputError(path, 0, "cannot parse OBJ: " + err,
                          "check that the file is a Wavefront OBJ text file");
    }
    addWarnings(reader.Warning(), path, diag);

    const auto& attrib = reader.GetAttrib();
    ObjFile obj;
    obj.path = path;
    obj.positions.resize(attrib.vertices.size() / 3);
    std::memcpy(obj.positions.data(), attrib.vertices.data(), obj.positions.size() * sizeof(glm::vec3));
    obj.texcoords.resize(attrib.texcoords.size() / 2);
    std::memcpy(obj.texcoords.data(), attrib.texcoords.data(), obj.texcoords.size() * sizeof(glm::vec2));
    obj.normals.resize(attrib.normals.size() / 3);
    std::memcpy(obj.normals.data(), attrib.normals.data(), obj.normals.size() * sizeof(glm::vec3));

    for (const auto& shape : reader.GetShapes()) {
        for (const auto& idx : shape.mesh.indices)
            obj.corners.push_back({idx.vertex_index, idx.texcoord_index, idx.normal_index});
        obj.faceMaterial.insert(obj.faceMaterial.end(), shape.mesh.material_ids.begin(),
                                shape.mesh.material_ids.end());
    }
    // Face sizes come from our own scan: tinyobjloader stores them in 8 bits.
    size_t total = 0;
    for (int c : scan.faceCorners) total += size_t(c);
    if (total != obj.corners.size() || scan.faceCorners.size() != obj.faceMaterial.size())
        return inputError(path, 0,
                          "face list could not be read consistently (" + std::to_string(total) +
                              " corners on 'f' lines, " + std::to_string(obj.corners.size()) +
                              " parsed)",
                          "check for line continuations or unusual 'f' syntax");
    obj.faceStart.reserve(scan.faceCorners.size() + 1);
    obj.faceStart.push_back(0);
    for (int c : scan.faceCorners) obj.faceStart.push_back(obj.faceStart.back() + uint32_t(c));
    obj.faceLine = scan.faceLine;
    obj.materials = convertMaterials(reader.GetMaterials(), textureDir);

    if (obj.positions.empty() || obj.faceLine.empty())
        return inputError(path, 0,
                          "no mesh found (" + std::to_string(obj.positions.size()) + " 'v' lines, " +
                              std::to_string(obj.faceLine.size()) + " faces)",
                          "pass a Wavefront OBJ file with vertices and faces");
    for (size_t f = 0; f + 1 < obj.faceStart.size(); ++f)
        for (uint32_t c = obj.faceStart[f]; c < obj.faceStart[f + 1]; ++c)
            if (obj.corners[c].position < 0 || size_t(obj.corners[c].position) >= obj.positions.size())
                return inputError(path, obj.faceLine[f], "face refers to a vertex that does not exist",
                                  "indices must be between 1 and the number of 'v' lines");
    return obj;
}

}  // namespace

Result<ObjFile> parseObjText(const std::string& text, const std::string& mtlText, const std::string& path,
                             const std::string& textureDir, Diagnostics& diag) {
    return parseScanned(text, scanLines(text), mtlText, path, textureDir, diag);
}

Result<std::string> readTextFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{ErrorKind::Input, path, 0, "cannot open file: " + std::string(std::strerror(errno)),
                     "check the path"};
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) return Error{ErrorKind::Input, path, 0, "cannot read file", ""};
    return ss.str();
}

Result<ObjFile> parseObjFile(const std::string& path, Diagnostics& diag, ObjRead read) {
    std::error_code ec;
    if (fs::is_directory(path, ec))
        return inputError(path, 0, "is a folder, not an OBJ file", "pass the .obj file itself");
    auto text = readTextFile(path);
    if (!text) return text.error();
    if (text.value().find('\0') != std::string::npos)
        return inputError(path, 0, "is a binary file, not an OBJ text file",
                          "pass a Wavefront OBJ (text) file");
    const LineScan scan = scanLines(text.value());
    const fs::path dir = fs::path(path).parent_path();
    std::string mtlText;
    std::string textureDir = dir.string();
    if (read == ObjRead::GeometryOnly) {
        // A target's materials are the neutral's: tinyobjloader would only warn about each usemtl.
        Diagnostics ignored;
        auto obj = parseScanned(text.value(), scan, mtlText, path, textureDir, ignored);
        for (auto& w : ignored.warnings)
            if (w.message.find("not found in .mtl") == std::string::npos) diag.warnings.push_back(std::move(w));
        return obj;
    }
    for (size_t i = 0; i < scan.mtllibs.size(); ++i) {
        const fs::path mtlPath = dir / scan.mtllibs[i];
        auto mtl = readTextFile(mtlPath.string());
        if (!mtl) {
            diag.warnings.push_back({path, 0, "material library '" + scan.mtllibs[i] +
                                                  "' not found; its materials are white"});
            continue;
        }
        if (i == 0) textureDir = mtlPath.parent_path().string();  // map_Kd is relative to the .mtl
        mtlText += mtl.value();
        mtlText += '\n';
    }
    return parseScanned(text.value(), scan, mtlText, path, textureDir, diag);
}

}  // namespace morphkit
