// Tiny meshes built in code for the unit tests.
#pragma once

#include "morphkit/morphkit.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"

namespace fixtures {

// The repository (tests/CMakeLists.txt defines it), so the tests find samples/ and schema/ from any
// working directory; a relative __FILE__ (a compiler cache's base_dir) did not.
inline const std::filesystem::path kSourceDir = MORPHKIT_TEST_SOURCE_DIR;

// An asset of one unit quad (two triangles, one material) and no targets: the smallest mesh
// encodeAsset takes; each test adds its own targets and clips.
inline morphkit::Asset quadAsset() {
    morphkit::Asset a;
    a.mesh.name = "quad";
    a.mesh.materials.push_back(morphkit::Material{});
    morphkit::Primitive p;
    p.material = 0;
    p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    p.objPosition = p.objCorner = {0, 1, 2, 3};
    p.indices = {0, 1, 3, 0, 3, 2};
    a.mesh.primitives.push_back(p);
    return a;
}

// Bytes as base64, for data: URIs of glTF files built in a test.
inline std::string base64(const std::vector<uint8_t>& b) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < b.size(); i += 3) {
        uint32_t v = uint32_t(b[i]) << 16 | (i + 1 < b.size() ? uint32_t(b[i + 1]) << 8 : 0) |
                     (i + 2 < b.size() ? b[i + 2] : 0);
        out += t[v >> 18 & 63];
        out += t[v >> 12 & 63];
        out += i + 1 < b.size() ? t[v >> 6 & 63] : '=';
        out += i + 2 < b.size() ? t[v & 63] : '=';
    }
    return out;
}

// The sampler mode of an exported clip's interpolation.
inline morphkit::SamplerMode modeOf(morphkit::Interpolation i) {
    using morphkit::Interpolation;
    using morphkit::SamplerMode;
    return i == Interpolation::Step ? SamplerMode::Step
           : i == Interpolation::Linear ? SamplerMode::Linear : SamplerMode::CubicSpline;
}

// The exported clip as a glTF sampler stores it (CUBICSPLINE: a, v, b per key).
inline std::vector<float> samplerOutput(const morphkit::Clip& c, size_t n) {
    if (c.interpolation != morphkit::Interpolation::CubicSpline) return c.values;
    std::vector<float> out;
    for (size_t k = 0; k < c.times.size(); ++k)
        for (const auto* v : {&c.inTangents, &c.values, &c.outTangents})
            out.insert(out.end(), v->begin() + long(k * n), v->begin() + long((k + 1) * n));
    return out;
}

// A unit quad (4 positions, 4 UVs, one face) or its moved copy.
inline std::string quad(float lift = 0.0f) {
    return "v 0 0 0\nv 1 0 0\nv 1 1 " + std::to_string(lift) +
           "\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";
}

// Two quads sharing an edge whose UVs are split along it: a UV seam (positions 2 and 5 reused).
inline std::string seamStrip(float lift = 0.0f) {
    return "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 " + std::to_string(lift) +
           "\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
           "f 1/1 2/2 5/4 4/3\nf 2/5 3/6 6/8 5/7\n";
}

inline morphkit::ObjFile parse(const std::string& text, const std::string& mtl = "",
                               const std::string& path = "mem.obj") {
    morphkit::Diagnostics diag;
    auto obj = morphkit::parseObjText(text, mtl, path, ".", diag);
    if (!obj) FAIL("parse failed: " << obj.error().message);
    return obj.value();
}

inline morphkit::Mesh mesh(const morphkit::ObjFile& obj, morphkit::BuildOptions options = {}) {
    morphkit::Diagnostics diag;
    auto m = morphkit::buildMesh(obj, options, diag);
    if (!m) FAIL("buildMesh failed: " << m.error().message);
    return m.value();
}

}  // namespace fixtures
