// OBJ import and triangulation: what tinyobjloader gives us, plus what we add on top.
#include "fixtures.hpp"
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"

using namespace morphkit;
using fixtures::parse;

TEST_CASE("a triangle file parses with its face line") {
    auto obj = parse("# comment\nv 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 3\n");
    CHECK(obj.positions.size() == 3);
    REQUIRE(obj.faceLine.size() == 1);
    CHECK(obj.faceLine[0] == 6);
    CHECK(obj.faceStart == std::vector<uint32_t>{0, 3});
}

TEST_CASE("negative (relative) indices resolve to the preceding vertices") {
    auto obj = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -4 -3 -1\n");
    REQUIRE(obj.corners.size() == 6);
    CHECK(obj.corners[0].position == 0);
    CHECK(obj.corners[2].position == 2);
    CHECK(obj.corners[5].position == 3);
}

TEST_CASE("quads become two triangles split on the shorter diagonal") {
    // A kite: diagonal 1-3 (length 1) is shorter than 0-2 (length 3).
    auto m = fixtures::mesh(parse("v 0 0 0\nv 1 -0.5 0\nv 3 0 0\nv 1 0.5 0\nf 1 2 3 4\n"));
    REQUIRE(m.primitives.size() == 1);
    std::vector<uint32_t> corners;
    for (uint32_t i : m.primitives[0].indices) corners.push_back(m.primitives[0].objPosition[i]);
    CHECK(corners == std::vector<uint32_t>{0, 1, 3, 1, 2, 3});
}

TEST_CASE("n-gons, including concave ones, triangulate into n-2 triangles inside the outline") {
    // An L-shaped hexagon (concave at corner 4).
    std::vector<glm::vec3> poly{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    auto tris = triangulatePolygon(poly);
    REQUIRE(tris.size() == 4);
    double area = 0;
    for (const auto& t : tris) {
        const glm::vec3 a = poly[t[0]], b = poly[t[1]], c = poly[t[2]];
        const double z = double((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
        CHECK(z > 0);  // winding preserved, no flipped triangle
        area += z / 2;
    }
    CHECK(area == Approx(3.0));  // the L's area: nothing outside the outline, nothing missing
}

TEST_CASE("faces with more than 255 corners keep all their corners") {
    std::string text;
    const int n = 300;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * 3.14159265358979 * i / n;
        text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
    }
    text += "f";
    for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
    text += "\n";
    auto obj = parse(text);
    CHECK(obj.corners.size() == size_t(n));
    auto m = fixtures::mesh(obj);
    CHECK(m.primitives[0].indices.size() == size_t(3 * (n - 2)));
}

TEST_CASE("UV seams split glTF vertices, positions stay shared by index") {
    auto m = fixtures::mesh(parse(fixtures::seamStrip()));
    REQUIRE(m.primitives.size() == 1);
    const auto& p = m.primitives[0];
    CHECK(p.positions.size() == 8);  // 6 positions, 2 of them on the seam with two UVs each
    size_t onSeam = 0;
    for (uint32_t op : p.objPosition) onSeam += (op == 1 || op == 4);
    CHECK(onSeam == 4);
    CHECK(p.texcoords.size() == 8);
    CHECK(p.texcoords[0] == glm::vec2(0, 1));  // OBJ v = 0 is glTF v = 1
}

TEST_CASE("materials: one primitive per material, Kd and d read, in order of first use") {
    const std::string mtl = "newmtl skin\nKd 0.8 0.6 0.5\nnewmtl glass\nKd 0 0 1\nd 0.25\n";
    auto obj = parse("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl glass\nf 1 2 3\nusemtl skin\nf 2 4 3\n", mtl);
    auto m = fixtures::mesh(obj);
    REQUIRE(m.primitives.size() == 2);
    CHECK(m.materials[size_t(m.primitives[0].material)].name == "glass");
    CHECK(m.materials[size_t(m.primitives[0].material)].baseColor.a == Approx(0.25));
    CHECK(m.materials[size_t(m.primitives[1].material)].baseColor.r == Approx(0.8));
}

TEST_CASE("merging materials: materials written the same share a primitive, names kept, shared vertices weld") {
    // "left" and "right" have the same colour (Ks differs, which glTF output does not carry);
    // "red" differs. The left and right faces share the edge 2-3.
    const std::string mtl = "newmtl left\nKd 0.5 0.5 0.5\nKs 1 1 1\nnewmtl red\nKd 1 0 0\n"
                            "newmtl right\nKd 0.5 0.5 0.5\n";
    const std::string text = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 2 0\n"
                             "usemtl left\nf 1 2 3\nusemtl red\nf 3 4 5\nusemtl right\nf 2 4 3\n";
    auto obj = parse(text, mtl);
    const Mesh apart = fixtures::mesh(obj);
    REQUIRE(apart.primitives.size() == 3);
    BuildOptions options;
    options.mergeMaterials = true;
    Diagnostics diag;
    auto merged = buildMesh(obj, options, diag);
    REQUIRE(merged.ok());
    const Mesh& m = merged.value();
    REQUIRE(m.primitives.size() == 2);
    CHECK(m.materials[0].name == "left");
    CHECK(m.materials[0].mergedFrom == std::vector<std::string>{"right"});
    CHECK(m.materials[1].name == "red");
    CHECK(m.materials[1].mergedFrom.empty());
    CHECK(m.primitives[0].indices.size() == 6);   // both faces
    CHECK(m.primitives[0].positions.size() == 4); // 3 + 3 corners, the shared edge welded
    REQUIRE(diag.warnings.size() == 1);
    CHECK_THAT(diag.warnings[0].message, Catch::Contains("'right' into 'left'"));
    CHECK_THAT(diag.warnings[0].message, Catch::Contains("2 vertices they shared welded"));
    Diagnostics quiet;
    REQUIRE(buildMesh(obj, BuildOptions{}, quiet).value().primitives.size() == 3);  // off by default
    CHECK(quiet.warnings.empty());
}

TEST_CASE("a missing texture is a warning naming it, the material keeps its colour") {
    Diagnostics diag;
    auto obj = parseObjText("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n",
                            "newmtl m\nKd 1 0 0\nmap_Kd nowhere.png\n", "t.obj", "/nonexistent", diag);
    REQUIRE(obj.ok());
    auto m = buildMesh(obj.value(), BuildOptions{}, diag);
    REQUIRE(m.ok());
    CHECK(m.value().materials[0].textureBytes.empty());
    REQUIRE(diag.warnings.size() == 1);
    CHECK_THAT(diag.warnings[0].message, Catch::Contains("nowhere.png"));
}

TEST_CASE("garbage and empty input are errors, not empty meshes") {
    Diagnostics diag;
    auto r = parseObjText("this is not an obj file\nat all\n", "", "junk.obj", ".", diag);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().file == "junk.obj");
    CHECK_THAT(r.error().message, Catch::Contains("no mesh"));
}

TEST_CASE("a face index past the vertex list names the face's line") {
    Diagnostics diag;
    auto r = parseObjText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n", "", "bad.obj", ".", diag);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().line == 5);
}

TEST_CASE("a missing file is an input error naming the path") {
    Diagnostics diag;
    auto r = parseObjFile("/nonexistent/neutral.obj", diag);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().kind == ErrorKind::Input);
    CHECK(r.error().file == "/nonexistent/neutral.obj");
}

TEST_CASE("faces with fewer than three corners are dropped with a warning") {
    Diagnostics diag;
    auto r = parseObjText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nf 1 2 3\n", "", "t.obj", ".", diag);
    REQUIRE(r.ok());
    CHECK(r.value().faceLine == std::vector<int>{5});
    REQUIRE_FALSE(diag.warnings.empty());
    CHECK(diag.warnings[0].line == 4);
}

TEST_CASE("Latin-1 material names become UTF-8 with a warning") {
    Diagnostics diag;
    auto obj = parseObjText("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Terraind\xe6k\nf 1 2 3\n",
                            "newmtl Terraind\xe6k\nKd 1 1 1\n", "t.obj", ".", diag);
    REQUIRE(obj.ok());
    auto m = buildMesh(obj.value(), BuildOptions{}, diag);
    REQUIRE(m.ok());
    CHECK(m.value().materials[0].name == "Terraind\xc3\xa6k");
    REQUIRE(diag.warnings.size() == 1);
    CHECK_THAT(diag.warnings[0].message, Catch::Contains("Latin-1"));
}
