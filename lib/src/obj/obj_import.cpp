// Stage 1: OBJ file -> ObjFile (polygons as written, faces in file order, line numbers kept).
// obj_parse.cpp reads the geometry in one pass, mtl_read.cpp the material libraries; they are
// bound to faces the way tinyobjloader's LoadObj binds them: from the first `mtllib` line on, by
// name, unknown names white with a warning.
#include "morphkit/morphkit.hpp"
#include "obj_parse.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

Error inputError(const std::string& file, int line, std::string message, std::string advice = {}) {
    return Error{ErrorKind::Input, file, line, std::move(message), std::move(advice)};
}

// Every face's material: the `usemtl` in force when it was read. Names are looked up only from
// the first `mtllib` line on (tinyobjloader loads the libraries there).
void bindMaterials(const obj::ObjScan& scan, const std::map<std::string, int>& byName, ObjFile& obj,
                   Diagnostics& diag) {
    obj.faceMaterial.assign(obj.faceLine.size(), -1);
    int current = -1;
    size_t from = 0;
    for (const auto& u : scan.useMtl) {
        std::fill(obj.faceMaterial.begin() + long(from), obj.faceMaterial.begin() + long(u.face), current);
        from = u.face;
        const bool loaded = scan.firstMtllibLine != 0 && u.line > scan.firstMtllibLine;
        const auto it = loaded ? byName.find(u.name) : byName.end();
        current = it == byName.end() ? -1 : it->second;
        if (it == byName.end())
            diag.warnings.push_back({obj.path, u.line, "material [ '" + u.name + "' ] not found in .mtl"});
    }
    std::fill(obj.faceMaterial.begin() + long(from), obj.faceMaterial.end(), current);
}

// Options the scanner takes from the read mode and the limits.
obj::ScanOptions scanOptions(ObjRead read, const Limits& limits, bool keepFaceText = false) {
    obj::ScanOptions options;
    options.geometryOnly = read == ObjRead::GeometryOnly;
    options.maxCoordinate = limits.maxCoordinate;
    options.keepFaceText = keepFaceText && read == ObjRead::WithMaterials;
    return options;
}

Result<ObjFile> parseGeometry(const std::string& text, const std::string& path, ObjRead read,
                              const Limits& limits, obj::ObjScan& scan, Diagnostics& diag) {
    if (std::memchr(text.data(), '\0', text.size()))
        return inputError(path, 0, "is a binary file, not an OBJ text file", "pass a Wavefront OBJ (text) file");
    ObjFile obj;
    obj.path = path;
    const obj::ScanOptions options = scanOptions(read, limits, read == ObjRead::WithMaterials);
    auto scanned = obj::scanObj(text.data(), text.size(), path, options, obj, diag);
    if (!scanned) return scanned.error();
    scan = std::move(scanned.value());
    return obj;
}

void addMaterials(const obj::ObjScan& scan, const std::string& mtlText, const std::string& textureDir,
                  ObjFile& obj, Diagnostics& diag) {
    obj::MtlTable table;
    if (scan.firstMtllibLine != 0) table = obj::readMaterials(mtlText, textureDir, obj.path, diag);
    obj.materials = std::move(table.materials);
    bindMaterials(scan, table.byName, obj, diag);
}

// Every mtllib, each resolved inside the OBJ's folder tree (unless allowed outside) and read with
// the side-file size limit; one that cannot be used is a warning and its materials are white.
// `read` gets the resolved path of every library read (for the input-as-output check).
std::string readMaterialLibraries(const obj::ObjScan& scan, const std::string& path, const Limits& limits,
                                  std::string& textureDir, std::vector<std::string>& read, Diagnostics& diag) {
    const fs::path dir = fs::path(path).parent_path();
    std::string mtlText;
    for (size_t i = 0; i < scan.mtllibs.size(); ++i) {
        const std::string& name = scan.mtllibs[i];
        auto resolved = resolveNamedBeside(name, dir.string(), limits.allowOutsidePaths, path);
        if (!resolved) {
            diag.warnings.push_back({path, scan.firstMtllibLine, "material library refused: " +
                                                                     resolved.error().message +
                                                                     "; its materials are white"});
            continue;
        }
        auto mtl = readInputText(resolved.value(), limits.maxSideFileBytes);
        if (!mtl) {
            const bool missing = !fs::exists(fs::path(resolved.value()));
            diag.warnings.push_back(
                {path, scan.firstMtllibLine, "material library '" + name + "' (" + resolved.value() + ") " +
                              (missing ? std::string("not found") : "not read (" + mtl.error().message + ")") +
                              "; its materials are white"});
            continue;
        }
        if (i == 0) textureDir = (dir / name).parent_path().string();  // map_Kd is relative to the .mtl
        read.push_back(resolved.value());
        mtlText += mtl.value();
        mtlText += '\n';
    }
    return mtlText;
}

}  // namespace

Result<ObjFile> parseObjText(const std::string& text, const std::string& mtlText, const std::string& path,
                             const std::string& textureDir, Diagnostics& diag, const Limits& limits) {
    obj::ObjScan scan;
    auto obj = parseGeometry(text, path, ObjRead::WithMaterials, limits, scan, diag);
    if (!obj) return obj;
    addMaterials(scan, mtlText, textureDir, obj.value(), diag);
    return obj;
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

Result<Unit> parseTargetObj(const std::string& path, const ObjFile& neutral, Diagnostics& diag,
                            const Limits& limits, ObjScratch& scratch) {
    auto file = InputFile::open(path, limits.maxInputBytes);
    if (!file) return file.error();
    Diagnostics fast;
    auto same = obj::scanTargetAgainst(file.value(), path, neutral, scanOptions(ObjRead::GeometryOnly, limits),
                                       scratch.text, scratch.obj,
                                       scratch.cornerNormal, fast);
    if (!same) return same.error();
    scratch.fullRead = !same.value();
    scratch.neutralCornerNormals = same.value() && scratch.cornerNormal.empty();
    if (same.value()) {
        diag.warnings.insert(diag.warnings.end(), fast.warnings.begin(), fast.warnings.end());
        return Unit{};
    }
    auto full = parseObjFile(path, diag, ObjRead::GeometryOnly, limits);
    if (!full) return full.error();
    if (auto ok = checkCorrespondence(neutral, full.value()); !ok) return ok.error();
    // It corresponds after all (a face of fewer than 3 corners, dropped with a warning, say).
    ObjFile& f = full.value();
    scratch.cornerNormal.resize(f.corners.size());
    for (size_t c = 0; c < f.corners.size(); ++c) scratch.cornerNormal[c] = f.corners[c].normal;
    scratch.obj = std::move(f);
    return Unit{};
}

Result<ObjFile> parseObjFile(const std::string& path, Diagnostics& diag, ObjRead read, const Limits& limits) {
    return obj::parseObjFile(path, diag, read, limits, read == ObjRead::WithMaterials);
}

Result<ObjFile> obj::parseObjFile(const std::string& path, Diagnostics& diag, ObjRead read, const Limits& limits,
                                  bool keepFaceText) {
    auto file = InputFile::open(path, limits.maxInputBytes);
    if (!file) return file.error();
    Result<ObjFile> obj = ObjFile{};
    obj.value().path = path;
    std::string buffer;  // one block: the text is never held whole (a 32 MB neutral: 1 MiB)
    const obj::ScanOptions options = scanOptions(read, limits, keepFaceText);
    auto scanned = obj::scanObjFile(file.value(), path, options, buffer, obj.value(), diag);
    if (!scanned) obj = scanned.error();
    const obj::ObjScan scan = scanned ? std::move(scanned.value()) : obj::ObjScan{};
    if (!obj || read == ObjRead::GeometryOnly) {
        // A target's materials are the neutral's: every face -1, no library read.
        if (obj) obj.value().faceMaterial.assign(obj.value().faceLine.size(), -1);
        return obj;
    }
    std::string textureDir = fs::path(path).parent_path().string();
    const std::string mtlText =
        readMaterialLibraries(scan, path, limits, textureDir, obj.value().materialLibraries, diag);
    addMaterials(scan, mtlText, textureDir, obj.value(), diag);
    return obj;
}

}  // namespace morphkit
