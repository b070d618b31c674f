// The streaming target reader (parseTargetObj: faces checked as read, text in 1 MiB blocks) against
// the full path it replaces (parseObjFile GeometryOnly + checkCorrespondence + computeTarget): the
// same deltas, the same warnings, and on every kind of bad target the same error, file and line.
#include "fixtures.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <unistd.h>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

fs::path scratchDir() {
    const fs::path dir = fs::temp_directory_path() / ("morphkit-target-reader-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

fs::path writeFile(const std::string& name, const std::string& text) {
    const fs::path p = scratchDir() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

struct Outcome {
    bool ok = false;
    Error error;
    std::vector<Warning> warnings;
    std::vector<std::vector<glm::vec3>> positions, normals;  // dense, per primitive
};

Outcome fromTarget(Result<Target> t, Diagnostics diag) {
    Outcome o;
    o.warnings = diag.warnings;
    o.ok = t.ok();
    if (!o.ok) {
        o.error = t.error();
        return o;
    }
    for (const auto& d : t.value().positionDeltas) o.positions.push_back(expandDeltas(d));
    for (const auto& d : t.value().normalDeltas) o.normals.push_back(expandDeltas(d));
    return o;
}

// Both readers over the same target file; `reuse` carries one scratch across calls, as a worker does.
// `streamed`: whether the streaming pass must have accepted the file by itself (no full re-read).
void requireSame(const std::string& neutralPath, const std::string& targetPath, ObjScratch& reuse,
                 std::optional<bool> streamed = std::nullopt) {
    Diagnostics nd;
    auto neutral = parseObjFile(neutralPath, nd);
    REQUIRE(neutral.ok());
    const BuildOptions options;
    auto mesh = buildMesh(neutral.value(), options, nd);
    REQUIRE(mesh.ok());
    const MorphBasis basis = makeMorphBasis(neutral.value(), mesh.value());

    Diagnostics oldDiag;
    Outcome old;
    if (auto obj = parseObjFile(targetPath, oldDiag, ObjRead::GeometryOnly); !obj) {
        old.error = obj.error();
        old.warnings = oldDiag.warnings;
    } else {
        old = fromTarget(computeTarget("t", neutral.value(), obj.value(), mesh.value(), basis, options, oldDiag),
                         oldDiag);
    }
    Diagnostics newDiag;
    Outcome now;
    if (auto read = parseTargetObj(targetPath, neutral.value(), newDiag, Limits{}, reuse); !read) {
        now.error = read.error();
        now.warnings = newDiag.warnings;
    } else {
        now = fromTarget(computeTarget("t", neutral.value(), reuse.view(), mesh.value(), basis, options, newDiag),
                         newDiag);
    }
    INFO(targetPath);
    if (streamed) CHECK(reuse.fullRead == !*streamed);
    REQUIRE(now.ok == old.ok);
    CHECK(now.error.file == old.error.file);
    CHECK(now.error.line == old.error.line);
    CHECK(now.error.message == old.error.message);
    REQUIRE(now.warnings.size() == old.warnings.size());
    for (size_t i = 0; i < now.warnings.size(); ++i) {
        CHECK(now.warnings[i].line == old.warnings[i].line);
        CHECK(now.warnings[i].message == old.warnings[i].message);
    }
    REQUIRE(now.positions.size() == old.positions.size());
    for (size_t p = 0; p < now.positions.size(); ++p) CHECK(now.positions[p] == old.positions[p]);
    REQUIRE(now.normals.size() == old.normals.size());
    for (size_t p = 0; p < now.normals.size(); ++p) CHECK(now.normals[p] == old.normals[p]);
}

// A grid of quads with v/vt/vn, large enough to span several 1 MiB blocks; `lift` moves vertex 5.
std::string grid(int side, float lift, const std::string& eol = "\n") {
    std::ostringstream s;
    s.precision(7);
    for (int y = 0; y <= side; ++y)
        for (int x = 0; x <= side; ++x) s << "v " << x * 0.01 << ' ' << y * 0.01 << ' ' << ((x == 5 && y == 0) ? lift : 0.0f) << eol;
    for (int y = 0; y <= side; ++y)
        for (int x = 0; x <= side; ++x) s << "vt " << x / double(side) << ' ' << y / double(side) << eol;
    s << "vn 0 0 1" << eol;
    const int w = side + 1;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            const int a = y * w + x + 1, b = a + 1, c = a + w + 1, d = a + w;
            s << "f " << a << '/' << a << "/1 " << b << '/' << b << "/1 " << c << '/' << c << "/1 " << d << '/' << d
              << "/1" << eol;
        }
    return s.str();
}

}  // namespace

TEST_CASE("streamed targets: the same deltas as the full reader, buffers reused across targets") {
    const auto neutral = writeFile("neutral.obj", fixtures::seamStrip());
    ObjScratch scratch;
    requireSame(neutral.string(), writeFile("up.obj", fixtures::seamStrip(0.5f)).string(), scratch, true);
    requireSame(neutral.string(), writeFile("same.obj", fixtures::seamStrip()).string(), scratch, true);
    // Line ends: \r\n and a lone \r are lines too; no final newline.
    std::string crlf = fixtures::seamStrip(0.25f), cr = crlf;
    for (size_t i = crlf.find('\n'); i != std::string::npos; i = crlf.find('\n', i + 2)) crlf.replace(i, 1, "\r\n");
    for (auto& c : cr) c = c == '\n' ? '\r' : c;
    requireSame(neutral.string(), writeFile("crlf.obj", crlf).string(), scratch, true);
    requireSame(neutral.string(), writeFile("cr.obj", cr).string(), scratch, true);
    std::string noEol = fixtures::seamStrip(0.75f);
    noEol.pop_back();
    requireSame(neutral.string(), writeFile("noeol.obj", noEol).string(), scratch, true);
}

TEST_CASE("streamed targets: files over several blocks, lines across block boundaries") {
    const std::string base = grid(300, 0.0f);
    REQUIRE(base.size() > 3u * 1024 * 1024);
    const auto neutral = writeFile("grid.obj", base);
    ObjScratch scratch;
    requireSame(neutral.string(), writeFile("grid-up.obj", grid(300, 0.5f)).string(), scratch, true);
    requireSame(neutral.string(), writeFile("grid-crlf.obj", grid(300, 0.5f, "\r\n")).string(), scratch, true);
    // A NUL in a late block: the full reader's "binary file" error, not a parse error.
    std::string binary = grid(300, 0.5f);
    binary[binary.size() - 100] = '\0';
    requireSame(neutral.string(), writeFile("grid-nul.obj", binary).string(), scratch, false);
    // A bad face line in the last block.
    std::string bad = grid(300, 0.5f);
    bad += "f 1/1/1 2/2/1 x\n";
    requireSame(neutral.string(), writeFile("grid-bad.obj", bad).string(), scratch, false);
}

TEST_CASE("streamed targets: every correspondence error is the full reader's") {
    const auto neutral = writeFile("n.obj", fixtures::seamStrip());
    ObjScratch scratch;
    const std::string ok = fixtures::seamStrip(0.5f);
    auto variant = [&](const std::string& name, const std::string& text) {  // each one is read in full
        requireSame(neutral.string(), writeFile(name, text).string(), scratch, false);
    };
    variant("fewer-vertices.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    std::string other = ok;
    other.replace(other.find("f 2/5 3/6 6/8 5/7"), 17, "f 2/5 3/6 6/8 4/7");
    variant("other-vertex.obj", other);
    std::string triangle = ok;
    triangle.replace(triangle.find("f 2/5 3/6 6/8 5/7"), 17, "f 2/5 3/6 6/8");
    variant("fewer-corners.obj", triangle);
    variant("extra-face.obj", ok + "f 1 2 3\n");
    variant("missing-face.obj", ok.substr(0, ok.find("f 2/5")));
    variant("two-corner-face.obj", ok + "f 1 2\n");                 // dropped with a warning: it corresponds
    variant("mismatch-then-error.obj", other + "v 1 2 nope\n");     // the parse error wins, as before
    variant("index-past-end.obj", ok.substr(0, ok.find("f 2/5")) + "f 2/5 3/6 6/8 9/7\n");
    // Negative indices that name the neutral's vertices correspond: streamed, no full read.
    requireSame(neutral.string(),
                writeFile("negative.obj", ok.substr(0, ok.find("f 1/1")) + "f -6/1 -5/2 -2/4 -3/3\nf -5/5 -4/6 -1/8 -2/7\n")
                    .string(),
                scratch, true);
    variant("no-faces.obj", "v 0 0 0\n");
    variant("empty.obj", "");
}

TEST_CASE("streamed targets: every OBJ we have, read as a target of itself and of the ICT neutral") {
    const fs::path src = fixtures::kSourceDir;  // the repository
    const fs::path ict = src.parent_path() / "shared/data/ict-facekit";
    std::vector<std::pair<fs::path, fs::path>> pairs;  // neutral, target
    for (const fs::path& dir : {src / "samples/head", src / "samples/head/au", ict, fs::path("/usr/share/assimp/models/OBJ")}) {
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.path().extension() == ".obj") pairs.push_back({e.path(), e.path()});
    }
    if (fs::exists(ict / "generic_neutral_mesh.obj")) {
        for (const auto& e : fs::directory_iterator(ict))
            if (e.path().extension() == ".obj") pairs.push_back({ict / "generic_neutral_mesh.obj", e.path()});
    } else {
        WARN("ICT FaceKit not found at " << ict << ": its expressions are skipped");
    }
    size_t checked = 0, streamedCount = 0;
    ObjScratch scratch;
    for (const auto& [neutral, target] : pairs) {
        Diagnostics diag;
        auto n = parseObjFile(neutral.string(), diag);
        if (!n || !buildMesh(n.value(), BuildOptions{}, diag)) continue;  // not a mesh we build from
        requireSame(neutral.string(), target.string(), scratch);
        checked += 1;
        streamedCount += scratch.fullRead ? 0 : 1;
    }
    CHECK(checked >= 10);
    CHECK(streamedCount >= checked / 2);  // most real files are read in one streaming pass
}

TEST_CASE("streamed targets: face lines written as the neutral's are taken without parsing, exactly") {
    const std::string text = fixtures::seamStrip();
    const auto neutralPath = writeFile("kept.obj", text);
    Diagnostics diag;
    auto neutral = parseObjFile(neutralPath.string(), diag);
    REQUIRE(neutral.ok());
    // The neutral keeps its `f` records as written, one slice per face.
    const ObjFile& n = neutral.value();
    REQUIRE(n.faceTextStart.size() == n.faceStart.size());
    std::string faces;
    for (size_t at = text.find("\nf "); at != std::string::npos; at = text.find("\nf ", at + 1))
        faces += text.substr(at + 3, text.find('\n', at + 1) - at - 3);
    CHECK(n.faceText == faces);
    // A target read (GeometryOnly) keeps none.
    auto asTarget = parseObjFile(neutralPath.string(), diag, ObjRead::GeometryOnly);
    REQUIRE(asTarget.ok());
    CHECK(asTarget.value().faceText.empty());
    CHECK(asTarget.value().faceTextStart.empty());

    ObjScratch scratch;
    const std::string up = fixtures::seamStrip(0.5f);
    requireSame(neutralPath.string(), writeFile("kept-up.obj", up).string(), scratch, true);
    // The same faces written differently (blanks, a '+' sign): parsed, still the same target.
    std::string spaced = up;
    spaced.replace(spaced.find("f 2/5 3/6 6/8 5/7"), 17, "f  2/5\t3/6 6/8 +5/7 ");
    requireSame(neutralPath.string(), writeFile("kept-spaced.obj", spaced).string(), scratch, true);
    // Identical face text but a vertex short: the full reader's error.
    std::string shortV = up;
    shortV.erase(shortV.find("v "), shortV.find('\n', shortV.find("v ")) + 1 - shortV.find("v "));
    requireSame(neutralPath.string(), writeFile("kept-short.obj", shortV).string(), scratch, false);

    // A neutral with a relative index keeps no face text: the same bytes could name other corners
    // in a target with other counts. Targets still read (by parsing) as before.
    std::string relative = text;
    relative.replace(relative.find("f 2/5 3/6 6/8 5/7"), 17, "f 2/5 3/6 -1/8 5/7");
    const auto relPath = writeFile("relative.obj", relative);
    auto rel = parseObjFile(relPath.string(), diag);
    REQUIRE(rel.ok());
    CHECK(rel.value().faceText.empty());
    requireSame(relPath.string(), writeFile("relative-t.obj", relative).string(), scratch, true);

    // Over the 8 MiB budget: none kept, targets parsed.
    const std::string big = grid(450, 0.0f);
    const auto bigPath = writeFile("big.obj", big);
    auto b = parseObjFile(bigPath.string(), diag);
    REQUIRE(b.ok());
    CHECK(b.value().faceText.empty());
    CHECK(b.value().faceTextStart.empty());
    requireSame(bigPath.string(), writeFile("big-up.obj", grid(450, 0.5f)).string(), scratch, true);
}
