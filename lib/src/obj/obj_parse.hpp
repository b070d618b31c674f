// The OBJ text scanner (obj_parse.cpp): one pass over the bytes, no copies of the text.
// Internal to lib/src/obj; obj_import.cpp turns its result and the MTL files into an ObjFile.
#pragma once

#include "morphkit/morphkit.hpp"

#include <cstddef>
#include <map>
#include <string>
#include <vector>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"
#include "io/input.hpp"

namespace morphkit::obj {

// What the text says beyond ObjFile's geometry: material libraries and `usemtl` switches.
struct ObjScan {
    std::vector<std::string> mtllibs;  // every name on every `mtllib` line, in file order
    int firstMtllibLine = 0;           // 1-based; 0 when there is none (materials are bound from it on)
    struct UseMtl {
        size_t face;   // index of the first face it applies to
        int line;      // 1-based
        std::string name;
    };
    std::vector<UseMtl> useMtl;
};

struct ScanOptions {
    bool geometryOnly = false;  // targets: `vt` lines counted, not parsed; no `usemtl` kept
    double maxCoordinate = 1e30;  // |x| above this, or non-finite, is an error (Limits::maxCoordinate)
    bool keepFaceText = false;    // the neutral: fill ObjFile::faceText (within kFaceTextBudget)
};

// Parses `size` bytes of OBJ text into `out` (positions, texcoords, normals, corners, faceStart,
// faceLine; faceMaterial and materials are left empty). Errors name `path` and the line.
Result<ObjScan> scanObj(const char* data, size_t size, const std::string& path, const ScanOptions& options,
                        ObjFile& out, Diagnostics& diag);

// The same from `file`, read in blocks of about 1 MiB through `buffer`: the text is never held whole.
Result<ObjScan> scanObjFile(InputFile& file, const std::string& path, const ScanOptions& options,
                            std::string& buffer, ObjFile& out, Diagnostics& diag);

// A target, streamed from `file` in blocks through `buffer` (reused), against the neutral: `v` and
// `vn` lines into out.positions/normals, each corner's `vn` index into cornerNormal (left empty when
// every corner's is the neutral's: TargetView::neutralCornerNormals), and every face
// compared with the neutral's as it is read (nothing else stored). True when the file has the
// neutral's vertex count and faces, corner for corner; false at the first difference, the first
// line that fails to parse, or anything the full reader would warn about: the caller then reads
// the file in full, so every message is the one it always was. An error only when reading fails.
Result<bool> scanTargetAgainst(InputFile& file, const std::string& path, const ObjFile& neutral,
                               const ScanOptions& options, std::string& buffer, ObjFile& out,
                               std::vector<int>& cornerNormal, Diagnostics& diag);

// parseObjFile, choosing whether a WithMaterials read keeps ObjFile::faceText (the public one does):
// importRig keeps it only when targets follow, since a single mesh would hold it for nothing.
Result<ObjFile> parseObjFile(const std::string& path, Diagnostics& diag, ObjRead read, const Limits& limits,
                             bool keepFaceText);

// A plain decimal ([-]digits[.digits], under 2^24 as one integer, at most 10 decimals) as the float
// std::from_chars gives; false (x untouched) for anything else, which from_chars then reads.
bool parseDecimalFast(const char* b, const char* e, float& x);
// The same at p, without knowing the token's end: a plain decimal of at most 9 digits (at most 7
// before the point) ending at a blank or at `end`. Returns the end of the number, or nullptr (x
// untouched) for anything else. Bytes up to `readable` (>= end) may be loaded, never used.
const char* parseDecimalAt(const char* p, const char* end, const char* readable, float& x);

// mtl_read.cpp: every material of the (concatenated) MTL text, as tinyobjloader's LoadMtl reads
// them, with map_Kd resolved lexically against `textureDir`; `byName`: the first of each name.
struct MtlTable {
    std::vector<ObjMaterial> materials;
    std::map<std::string, int> byName;
};
MtlTable readMaterials(const std::string& text, const std::string& textureDir, const std::string& path,
                       Diagnostics& diag);

}  // namespace morphkit::obj
