// Stage 1b: MTL text -> materials, one `newmtl` block at a time through tinyobjloader's LoadMtl.
// LoadMtl over the whole text keeps a 1.9 KB material_t (about 40 strings) per material until the
// end: a million materials took 79 s and 2 GB. Block by block, each material_t is converted to an
// ObjMaterial (~150 bytes) at once and dropped; the result is LoadMtl's, material for material
// (tests/obj_reader_test.cpp compares them).
#include "obj_parse.hpp"

#include <tiny_obj_loader.h>

#include <cstring>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace morphkit::obj {
namespace {

bool isBlank(char c) { return c == ' ' || c == '\t'; }

// Whether the line [s, e) (leading blanks skipped) starts with `word` and a blank, as LoadMtl tests.
bool starts(const char* s, const char* e, const char* word) {
    while (s < e && isBlank(*s)) ++s;
    while (e > s && isBlank(e[-1])) --e;  // LoadMtl trims trailing blanks first
    const size_t n = std::strlen(word);
    return size_t(e - s) > n && std::memcmp(s, word, n) == 0 && isBlank(s[n]);
}

ObjMaterial convert(const tinyobj::material_t& m, const std::string& textureDir) {
    ObjMaterial o;
    o.name = m.name;
    // tinyobjloader folds `Tr` into dissolve (1 - Tr) when `d` is absent.
    o.baseColor = {m.diffuse[0], m.diffuse[1], m.diffuse[2], m.dissolve};
    o.textureName = m.diffuse_texname;
    if (!m.diffuse_texname.empty())
        o.texturePath = (fs::path(textureDir) / m.diffuse_texname).lexically_normal().string();
    return o;
}

void addWarnings(const std::string& text, const std::string& file, Diagnostics& diag) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) diag.warnings.push_back({file, 0, line});
}

struct Reader {
    const std::string& textureDir;
    const std::string& path;
    Diagnostics& diag;
    MtlTable table;
    bool sawKd = false;  // LoadMtl never resets its has_kd: a Kd anywhere before keeps map_Kd's 0.6 away

    // One block: LoadMtl over it, every material it yields appended (the first of a name wins).
    void block(const char* s, const char* e) {
        std::string text = sawKd ? "Kd 0 0 0\n" : "";  // lands on the unnamed material before newmtl
        text.append(s, e);
        std::istringstream in(std::move(text));
        std::map<std::string, int> names;
        std::vector<tinyobj::material_t> materials;
        std::string warn, err;
        tinyobj::LoadMtl(&names, &materials, &in, &warn, &err);
        addWarnings(warn, path, diag);
        for (const auto& m : materials) {
            table.byName.emplace(m.name, int(table.materials.size()));
            table.materials.push_back(convert(m, textureDir));
        }
    }
};

}  // namespace

MtlTable readMaterials(const std::string& text, const std::string& textureDir, const std::string& path,
                       Diagnostics& diag) {
    Reader r{textureDir, path, diag, {}};
    const char* p = text.data();
    const char* const end = p + text.size();
    const char* blockStart = nullptr;  // the current block's `newmtl` line; none before the first
    bool blockKd = false;
    while (p < end) {
        const char* eol = p;
        while (eol < end && *eol != '\n' && *eol != '\r') ++eol;
        if (starts(p, eol, "newmtl")) {
            if (blockStart) r.block(blockStart, p);
            r.sawKd |= blockKd;
            blockStart = p;
            blockKd = false;
        }
        blockKd |= starts(p, eol, "Kd");
        p = eol;
        if (p < end) p += (*p == '\r' && p + 1 < end && p[1] == '\n') ? 2 : 1;
    }
    // The last block; with no `newmtl` at all, LoadMtl's one unnamed default material.
    r.block(blockStart ? blockStart : text.data(), end);
    return std::move(r.table);
}

}  // namespace morphkit::obj
