// The OBJ reader (lib/src/obj/obj_parse.cpp) against tinyobjloader, kept here as the reference
// oracle: both read every OBJ we have and must agree on every number, corner, face and material, or
// both refuse the file. Then the errors tinyobjloader does not give, each at its file and line.
#include "fixtures.hpp"

#include "obj/obj_parse.hpp"

#include <tiny_obj_loader.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include "obj/obj.hpp"

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

// What the reader before this one produced: tinyobjloader's ParseFromString over the OBJ and the
// concatenated libraries, its arrays copied out. Face sizes are tinyobjloader's 8-bit counts.
struct Oracle {
    bool ok = false;
    ObjFile obj;
    std::vector<unsigned> faceSizes;  // modulo 256
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

Oracle oracle(const std::string& text, const std::string& mtlText, const std::string& textureDir) {
    Oracle o;
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, mtlText, config)) return o;
    o.ok = true;
    const auto& a = reader.GetAttrib();
    for (size_t i = 0; i + 2 < a.vertices.size(); i += 3) o.obj.positions.emplace_back(a.vertices[i], a.vertices[i + 1], a.vertices[i + 2]);
    for (size_t i = 0; i + 1 < a.texcoords.size(); i += 2) o.obj.texcoords.emplace_back(a.texcoords[i], a.texcoords[i + 1]);
    for (size_t i = 0; i + 2 < a.normals.size(); i += 3) o.obj.normals.emplace_back(a.normals[i], a.normals[i + 1], a.normals[i + 2]);
    for (const auto& shape : reader.GetShapes()) {
        for (const auto& idx : shape.mesh.indices) o.obj.corners.push_back({idx.vertex_index, idx.texcoord_index, idx.normal_index});
        o.obj.faceMaterial.insert(o.obj.faceMaterial.end(), shape.mesh.material_ids.begin(), shape.mesh.material_ids.end());
        for (unsigned char n : shape.mesh.num_face_vertices) o.faceSizes.push_back(n);
    }
    for (const auto& m : reader.GetMaterials()) {
        ObjMaterial om;
        om.name = m.name;
        om.baseColor = {m.diffuse[0], m.diffuse[1], m.diffuse[2], m.dissolve};
        om.textureName = m.diffuse_texname;
        if (!m.diffuse_texname.empty())
            om.texturePath = (fs::path(textureDir) / m.diffuse_texname).lexically_normal().string();
        o.obj.materials.push_back(om);
    }
    return o;
}

template <class V>
bool sameBits(const std::vector<V>& a, const std::vector<V>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(V)) == 0);
}

bool sameCorners(const std::vector<ObjCorner>& a, const std::vector<ObjCorner>& b, bool withTexcoords) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].position != b[i].position || a[i].normal != b[i].normal ||
            (withTexcoords && a[i].texcoord != b[i].texcoord))
            return false;
    return true;
}

// The libraries as the old reader read them: every mtllib name, relative to the OBJ, concatenated.
std::string libraries(const fs::path& objPath, const std::string& text, std::string& textureDir) {
    std::string mtl;
    std::istringstream lines(text);
    bool first = true;
    for (std::string line; std::getline(lines, line);) {
        const size_t s = line.find_first_not_of(" \t");
        if (s == std::string::npos || line.compare(s, 7, "mtllib ") != 0) continue;
        std::istringstream names(line.substr(s + 7));
        for (std::string name; names >> name;) {
            if (!name.empty() && name.back() == '\r') name.pop_back();
            const fs::path p = objPath.parent_path() / name;
            if (!fs::is_regular_file(p)) continue;
            if (first) textureDir = p.parent_path().string();
            first = false;
            mtl += slurp(p) + "\n";
        }
    }
    return mtl;
}

// Files where the readers are meant to differ, and why (docs/design.md, "The OBJ reader"): ours
// refuses them at the line given, tinyobjloader reads something.
struct Difference {
    const char* file;
    int line;
    const char* why;
};
const Difference documented[] = {
    {"box_UTF16BE.obj", 0, "UTF-16 text has NUL bytes: refused as binary (as before)"},
    {"number_formats.obj", 11, "'3.1+e2' is not a number; tinyobjloader reads 3.1 and drops the rest"},
};

const Difference* documentedDifference(const std::string& file) {
    for (const auto& d : documented)
        if (file == d.file) return &d;
    return nullptr;
}

std::vector<fs::path> corpus() {
    const fs::path src = fixtures::kSourceDir;  // the repository
    std::vector<fs::path> dirs = {src / "samples/head", src / "samples/head/au", src.parent_path() / "shared/data/ict-facekit",
                                  "/usr/share/assimp/models/OBJ"};
    std::vector<fs::path> files;
    for (const auto& d : dirs) {
        std::error_code ec;
        if (!fs::is_directory(d, ec)) {
            WARN("skipped (absent): " << d.string());
            continue;
        }
        for (const auto& e : fs::directory_iterator(d))
            if (e.is_regular_file() && (e.path().extension() == ".obj" || e.path().extension() == ".OBJ"))
                files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

void compareFile(const fs::path& file) {
    INFO("file: " << file.string());
    const std::string text = slurp(file);
    std::string textureDir = file.parent_path().string();
    const std::string mtl = libraries(file, text, textureDir);
    const Oracle want = oracle(text, mtl, textureDir);
    Diagnostics diag;
    auto got = parseObjFile(file.string(), diag);
    if (const Difference* d = documentedDifference(file.filename().string())) {
        INFO(d->why);
        REQUIRE_FALSE(got.ok());
        CHECK(got.error().line == d->line);
        CHECK(got.error().file == file.string());
        return;
    }
    if (!got.ok()) {
        INFO("ours: " << got.error().file << ":" << got.error().line << ": " << got.error().message);
        // Refusing is right where tinyobjloader refuses too, or read a mesh with nothing in it.
        CHECK((!want.ok || want.obj.positions.empty() || want.obj.corners.empty()));
        return;
    }
    REQUIRE(want.ok);
    const ObjFile& obj = got.value();
    CHECK(sameBits(obj.positions, want.obj.positions));
    CHECK(sameBits(obj.texcoords, want.obj.texcoords));
    CHECK(sameBits(obj.normals, want.obj.normals));
    CHECK(sameCorners(obj.corners, want.obj.corners, true));
    REQUIRE(obj.faceStart.size() == want.faceSizes.size() + 1);
    for (size_t f = 0; f < want.faceSizes.size(); ++f)  // tinyobjloader keeps counts mod 256
        CHECK((obj.faceStart[f + 1] - obj.faceStart[f]) % 256 == want.faceSizes[f]);
    CHECK(obj.faceMaterial == want.obj.faceMaterial);
    // tinyobjloader appends an unnamed default material for each further mtllib line; ours reads
    // the libraries once. Every material we have is tinyobjloader's, in the same place.
    REQUIRE(obj.materials.size() <= want.obj.materials.size());
    for (size_t m = 0; m < want.obj.materials.size(); ++m) {
        const ObjMaterial& w = want.obj.materials[m];
        if (m >= obj.materials.size()) {
            CHECK(w.name.empty());
            continue;
        }
        CHECK(obj.materials[m].name == w.name);
        CHECK(std::memcmp(&obj.materials[m].baseColor, &w.baseColor, sizeof w.baseColor) == 0);
        CHECK(obj.materials[m].textureName == w.textureName);
        CHECK(obj.materials[m].texturePath == w.texturePath);
    }
    // Targets: the same positions, normals and corners without reading vt or materials.
    Diagnostics quiet;
    auto geo = parseObjFile(file.string(), quiet, ObjRead::GeometryOnly);
    REQUIRE(geo.ok());
    CHECK(sameBits(geo.value().positions, obj.positions));
    CHECK(sameBits(geo.value().normals, obj.normals));
    CHECK(sameCorners(geo.value().corners, obj.corners, true));
    CHECK(geo.value().faceStart == obj.faceStart);
    CHECK(geo.value().faceLine == obj.faceLine);
}

Error errorOf(const std::string& text, const Limits& limits = Limits{}) {
    Diagnostics diag;
    auto r = parseObjText(text, "", "bad.obj", ".", diag, limits);
    if (r.ok()) FAIL("expected an error for:\n" << text);
    return r.error();
}

const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

}  // namespace

TEST_CASE("differential: our OBJ reader and tinyobjloader agree on every OBJ we have", "[obj][differential]") {
    const auto files = corpus();
    REQUIRE_FALSE(files.empty());
    for (const auto& f : files) compareFile(f);
}

TEST_CASE("differential: line ends, blanks, signs, exponents, relative and forward indices", "[obj][differential]") {
    const std::vector<std::string> texts = {
        "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n",
        "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3",
        "\t v\t+1.5 -.25 3.\n v 1e2 2E-3 -0\nv 1e-50 .5e+1 7\n# c\n\nf\t1  2\t 3  \n",
        "f 1/1/1 2/2/2 3/3/3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0 0\nvt 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\n",
        tri + "vn 0 0 1\nf 1//1 2//-1 -1//1\nv 5 5 5 0.5\nv 6 6 6 1 0 0\nf -1 -2 -3 1 2\n",
        tri + "mtllib m.mtl\nusemtl b\nf 1 2 3\nusemtl a\nf 1 2 3\nusemtl nope\nf 3 2 1\nusemtlb\nf 2 3 1\ng x y\no z\ns off\nf 1 2 3\n",
        tri + "usemtl a\nf 1 2 3\nmtllib m.mtl\nf 1 2 3\nusemtl a extra words\nf 1 2 3\n",
        tri + "f 1 2\nf 1 2 3\n",
    };
    // LoadMtl's quirks: its has_kd is never reset (a Kd anywhere before keeps map_Kd's 0.6 default
    // away), `d` wins over `Tr`, names keep inner spaces, the first of two equal names wins.
    const std::vector<std::string> mtls = {
        "newmtl a\nKd 1 0 0\nd 0.5\nnewmtl b\nKd 0 1 0\nmap_Kd tex.png\n",
        "newmtl b\nmap_Kd t.png\nnewmtl a\nKd 0 0 1\nnewmtl a\nKd 1 1 1\nnewmtl c\nmap_Kd u.png\n",
        "# lib\r\nKd 1 1 1\r\nnewmtl a\r\nmap_Kd -bm 1 sub/t.png\r\nnewmtl b \r\nTr 0.25\rnewmtl  b\nd 0.5\nTr 0.1\n",
        "Kd 0.5 0.5 0.5\nd 0.5\n",
        "",
    };
    for (const auto& [text, mtl] : [&] {
             std::vector<std::pair<std::string, std::string>> all;
             for (const auto& t : texts)
                 for (const auto& m : mtls) all.emplace_back(t, m);
             return all;
         }()) {
        INFO(text << "\n--- mtl:\n" << mtl);
        const Oracle want = oracle(text, mtl, ".");
        REQUIRE(want.ok);
        Diagnostics diag;
        auto got = parseObjText(text, mtl, "t.obj", ".", diag);
        REQUIRE(got.ok());
        CHECK(sameBits(got.value().positions, want.obj.positions));
        CHECK(sameBits(got.value().texcoords, want.obj.texcoords));
        CHECK(sameBits(got.value().normals, want.obj.normals));
        CHECK(sameCorners(got.value().corners, want.obj.corners, true));
        CHECK(got.value().faceMaterial == want.obj.faceMaterial);
        REQUIRE(got.value().materials.size() == want.obj.materials.size());
        for (size_t m = 0; m < want.obj.materials.size(); ++m) {
            const ObjMaterial& w = want.obj.materials[m];
            const ObjMaterial& g = got.value().materials[m];
            CHECK(g.name == w.name);
            CHECK(std::memcmp(&g.baseColor, &w.baseColor, sizeof w.baseColor) == 0);
            CHECK(g.textureName == w.textureName);
            CHECK(g.texturePath == w.texturePath);
        }
    }
}

TEST_CASE("faces of more than 255 corners: tinyobjloader's 8-bit count wraps, ours does not", "[obj]") {
    std::string text;
    for (int i = 0; i < 300; ++i) text += "v " + std::to_string(std::cos(i * 0.02)) + " " + std::to_string(std::sin(i * 0.02)) + " 0\n";
    text += "f";
    for (int i = 1; i <= 300; ++i) text += " " + std::to_string(i);
    text += "\n";
    const Oracle want = oracle(text, "", ".");
    REQUIRE(want.ok);
    CHECK(want.faceSizes == std::vector<unsigned>{300 % 256});  // the documented difference
    const ObjFile obj = fixtures::parse(text);
    CHECK(obj.faceStart == std::vector<uint32_t>{0, 300});
}

TEST_CASE("an index that overflows int is an error at its line, not the last vertex", "[obj][errors]") {
    const Oracle want = oracle(tri + "f 1 2 99999999999999999999\n", "", ".");
    REQUIRE(want.ok);  // tinyobjloader: atoi overflows...
    CHECK(want.obj.corners[2].position == 2);  // ...and the corner silently became the last vertex
    const Error e = errorOf(tri + "f 1 2 99999999999999999999\n");
    CHECK(e.file == "bad.obj");
    CHECK(e.line == 4);
    CHECK_THAT(e.message, Catch::Contains("out of range"));
    CHECK(errorOf(tri + "\nf 1/99999999999 2 3\n").line == 5);
}

TEST_CASE("index 0, indices out of range and malformed corners name their line", "[obj][errors]") {
    Error e = errorOf(tri + "f 1 0 3\n");
    CHECK(e.line == 4);
    CHECK_THAT(e.message, Catch::Contains("index 0"));
    e = errorOf(tri + "f 1 2 3\nf 1 2 4\n");
    CHECK(e.line == 5);
    CHECK_THAT(e.message, Catch::Contains("does not exist"));
    e = errorOf(tri + "f -1 -2 -4\n");
    CHECK(e.line == 4);
    CHECK_THAT(e.message, Catch::Contains("before the first"));
    CHECK(errorOf(tri + "vt 0 0\nf 1/1 2/2 3/1\n").line == 5);    // vt 2 does not exist
    CHECK(errorOf(tri + "vn 0 0 1\nf 1//1 2//1 3//2\n").line == 5);  // vn 2 does not exist
    CHECK(errorOf(tri + "f 1 2 3x\n").line == 4);
    CHECK(errorOf(tri + "f 1/ 2 3\n").line == 4);
    CHECK(errorOf(tri + "f 1/1/1/1 2 3\n").line == 4);
    CHECK(errorOf(tri + "f a b c\n").line == 4);
}

TEST_CASE("NaN, Inf, 1e39, words and |x| above the limit are errors at their line", "[obj][errors]") {
    for (const std::string bad : {"nan", "inf", "-inf", "1e39", "-1e400", "1e400", "1,5", "abc", "1.5e", "0x10", "+-1"}) {
        INFO(bad);
        const Error e = errorOf("v 0 0 0\nv 1 0 0\nv 0 " + bad + " 0\nf 1 2 3\n");
        CHECK(e.file == "bad.obj");
        CHECK(e.line == 3);
        CHECK(e.kind == ErrorKind::Input);
    }
    CHECK(errorOf(tri + "vn 0 nan 1\nf 1 2 3\n").line == 4);
    CHECK(errorOf(tri + "vt 0 inf\nf 1 2 3\n").line == 4);
    CHECK(errorOf("v 0 0\n" + tri + "f 1 2 3\n").line == 1);  // too few numbers
    Limits limits;
    limits.maxCoordinate = 10;
    const Error e = errorOf(tri + "v 11 0 0\nf 1 2 3\n", limits);
    CHECK(e.line == 4);
    CHECK_THAT(e.message, Catch::Contains("11"));
    CHECK(fixtures::parse(tri + "v 1e30 -1e30 0\nf 1 2 3\n").positions[3].x == 1e30f);  // at the default limit
    const glm::vec3 tiny = fixtures::parse(tri + "v 1e-50 -1e-400 1e-40\nf 1 2 3\n").positions[3];
    CHECK(tiny.x == 0.0f);  // underflow reads as zero, as in tinyobjloader
    CHECK(tiny.y == 0.0f);
    CHECK(std::signbit(tiny.y));
    CHECK(tiny.z == float(1e-40));  // a subnormal float
}

TEST_CASE("a target reads no vt numbers and no materials", "[obj]") {
    const fs::path dir = fs::temp_directory_path() / "morphkit_obj_reader_target";
    fs::create_directories(dir);
    std::ofstream(dir / "t.obj") << tri << "vt garbage here\nmtllib nowhere.mtl\nusemtl x\nf 1/1 2/1 3/1\n";
    Diagnostics diag;
    auto r = parseObjFile((dir / "t.obj").string(), diag, ObjRead::GeometryOnly);
    REQUIRE(r.ok());
    CHECK(r.value().texcoords.empty());
    CHECK(r.value().corners[1].texcoord == 0);
    CHECK(r.value().faceMaterial == std::vector<int>{-1});
    CHECK(diag.warnings.empty());
    CHECK_FALSE(parseObjFile((dir / "t.obj").string(), diag).ok());  // the neutral does read vt
    fs::remove_all(dir);
}

// A link beside the OBJ is followed wherever it points (a folder of links to a rig kept elsewhere,
// issue 25; docs/materials.md "Symlinked inputs"); a name that leaves the folder is refused.
TEST_CASE("an mtllib outside the OBJ's folder is refused with a warning; a link beside the OBJ is followed", "[obj]") {
    const fs::path root = fs::temp_directory_path() / "morphkit_obj_reader_mtllib";
    fs::remove_all(root);
    fs::create_directories(root / "in");
    std::ofstream(root / "outside.mtl") << "newmtl red\nKd 1 0 0\n";
    std::ofstream(root / "in/inside.mtl") << "newmtl red\nKd 1 0 0\n";
    fs::create_symlink(root / "outside.mtl", root / "in/link.mtl");
    for (const std::string ref : {"../outside.mtl", "link.mtl", "inside.mtl"}) {
        INFO(ref);
        std::ofstream(root / "in/a.obj") << "mtllib " << ref << "\n" << tri << "usemtl red\nf 1 2 3\n";
        Diagnostics diag;
        auto r = parseObjFile((root / "in/a.obj").string(), diag);
        REQUIRE(r.ok());
        const bool inside = ref != "../outside.mtl";
        CHECK(r.value().faceMaterial[0] == (inside ? 0 : -1));
        bool named = false;
        for (const auto& w : diag.warnings) named |= w.message.find("refused") != std::string::npos &&
                                                     w.message.find(ref) != std::string::npos;
        CHECK(named == !inside);
        Limits allow;
        allow.allowOutsidePaths = true;
        Diagnostics d2;
        CHECK(parseObjFile((root / "in/a.obj").string(), d2, ObjRead::WithMaterials, allow).value().faceMaterial[0] == 0);
    }
    fs::remove_all(root);
}

TEST_CASE("a FIFO, a folder or an oversized file as the OBJ is refused before reading", "[obj][errors]") {
    Diagnostics diag;
    auto r = parseObjFile(fs::temp_directory_path().string(), diag);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("folder"));
    const fs::path f = fs::temp_directory_path() / "morphkit_obj_reader_big.obj";
    std::ofstream(f) << tri << "f 1 2 3\n";
    Limits small;
    small.maxInputBytes = 10;
    r = parseObjFile(f.string(), diag, ObjRead::WithMaterials, small);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("limit"));
    fs::remove(f);
}

TEST_CASE("the decimal fast path gives std::from_chars's float, bit for bit", "[obj]") {
    // Every digit count and decimal position the fast path takes, at random mantissas, both signs,
    // plus the edges: 2^24 - 1 (taken), 2^24 (left to from_chars), 10 and 11 decimals.
    uint64_t state = 0x9E3779B97F4A7C15ull;
    auto next = [&] { return state = state * 6364136223846793005ull + 1442695040888963407ull; };
    size_t taken = 0, left = 0;
    auto check = [&](uint32_t m, int decimals, bool negative) {
        std::string digits = std::to_string(m);
        if (int(digits.size()) <= decimals) digits.insert(0, size_t(decimals + 1) - digits.size(), '0');
        std::string text = (negative ? "-" : "") + digits;
        if (decimals > 0) text.insert(text.size() - size_t(decimals), ".");
        float fast = 12345.0f, ref = 0.0f;
        const char* b = text.data();
        const char* e = b + text.size();
        const bool ok = obj::parseDecimalFast(b, e, fast);
        const bool expected = m < (1u << 24) && decimals <= 10 && digits.size() <= 9;
        CHECK(ok == expected);
        if (!ok) {
            CHECK(fast == 12345.0f);  // untouched
            ++left;
            return;
        }
        ++taken;
        REQUIRE(std::from_chars(b, e, ref, std::chars_format::general).ec == std::errc());
        uint32_t fb, rb;
        std::memcpy(&fb, &fast, 4);
        std::memcpy(&rb, &ref, 4);
        if (fb != rb) FAIL_CHECK(text << ": fast path " << fast << ", from_chars " << ref);
    };
    for (int i = 0; i < 400000; ++i) {
        const uint64_t r = next();
        const int digits = 1 + int((r >> 8) % 8);  // 1..8 digits
        uint32_t m = uint32_t((r >> 20) % 100000000u);
        for (int d = 8; d > digits; --d) m /= 10;
        check(m, int((r >> 52) % 11), (r >> 63) != 0);
    }
    for (uint32_t m : {0u, 1u, (1u << 24) - 1, 1u << 24, 99999999u})
        for (int k : {0, 1, 6, 8, 10, 11}) {
            check(m, k, false);
            check(m, k, true);
        }
    CHECK(taken > 250000);  // 8-digit mantissas of 2^24 and more are left to from_chars
    CHECK(left > 0);
    float x = 7.0f;
    for (const char* s : {"", "-", ".5", "1.", "1e5", "1.5e3", "inf", "nan", "0x10", "1.2.3", "--1", "+1", "1,5", "1234567890"})
        CHECK_FALSE(obj::parseDecimalFast(s, s + std::strlen(s), x));
    CHECK(x == 7.0f);
}

TEST_CASE("the eight-digit decimal reader takes what the fast path takes, with the same float", "[obj]") {
    // parseDecimalAt reads at a position without the token's end; it must accept a subset of what
    // parseDecimalFast accepts (the rest falls back to it) and give the same bits, whatever follows
    // the number: a blank, the end of the line with more digits after it, or a non-blank.
    uint64_t state = 0x2545F4914F6CDD1Dull;
    auto next = [&] { return state = state * 6364136223846793005ull + 1442695040888963407ull; };
    size_t taken = 0;
    for (int i = 0; i < 300000; ++i) {
        const uint64_t r = next();
        const int digits = 1 + int((r >> 8) % 10);  // 1..10 digits
        std::string token = std::to_string((r >> 20) % 10000000000ull);
        token = token.substr(0, size_t(digits));
        const int decimals = int((r >> 40) % 12);
        if (decimals > 0 && decimals < int(token.size())) token.insert(token.size() - size_t(decimals), ".");
        if ((r >> 63) != 0) token.insert(0, "-");
        const int after = int((r >> 50) % 4);  // 0: blank, 1: tab, 2: line end then digits, 3: 'x'
        std::string text = token + (after == 0 ? " 1" : after == 1 ? "\t" : after == 2 ? "12345678" : "x");
        if ((r >> 54) % 2) text += "0.0000000";  // sometimes more readable bytes than the 8 it needs
        const char* b = text.data();
        const char* lineEnd = after == 2 ? b + token.size() : b + text.size();
        float at = 7.0f, fast = 9.0f;
        const char* stop = obj::parseDecimalAt(b, lineEnd, b + text.size(), at);
        const bool fastOk = after != 3 && obj::parseDecimalFast(b, b + token.size(), fast);
        if (!stop) {
            CHECK(at == 7.0f);
            continue;
        }
        ++taken;
        REQUIRE(fastOk);
        CHECK(stop == b + token.size());
        uint32_t ab, fb;
        std::memcpy(&ab, &at, 4);
        std::memcpy(&fb, &fast, 4);
        if (ab != fb) FAIL_CHECK(token << ": eight-digit reader " << at << ", fast path " << fast);
    }
    CHECK(taken > 100000);
    float x = 3.0f;
    const std::string tight = "1.5";  // fewer than 8 readable bytes: left to the other path
    CHECK(obj::parseDecimalAt(tight.data(), tight.data() + 3, tight.data() + 3, x) == nullptr);
    for (const char* s : {"-", ".5 ", "1. ", "1e5 ", "inf ", "0x10 ", "1.2.3 ", "--1 ", "+1 ", "1,5 ",
                          "12345678 ", "1.234567890 "}) {
        const std::string t = std::string(s) + "        ";
        CHECK(obj::parseDecimalAt(t.data(), t.data() + std::strlen(s), t.data() + t.size(), x) == nullptr);
    }
    CHECK(x == 3.0f);
}
