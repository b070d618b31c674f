// Tests for tools/headgen (procedural head + action units + expressions).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "head.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <set>
#include <sstream>
#include <string>
#include <utility>

using namespace morphkit::headgen;

namespace {

const HeadMesh& head() {
    static const HeadMesh mesh = generateHead();
    return mesh;
}

std::size_t skinCount(const HeadMesh& m) {
    std::size_t n = 0;
    for (Part p : m.part) n += p == Part::Skin ? 1 : 0;
    return n;
}

// Faces whose geometric normal turned around relative to the neutral mesh:
// a cheap proxy for folds / self-intersections introduced by a deformation.
std::size_t flippedFaces(const HeadMesh& m, const std::vector<Vec3>& pos) {
    std::size_t flipped = 0;
    for (const Face& f : m.faces) {
        auto normal = [&](const std::vector<Vec3>& p) {
            if (f.count == 4)
                return glm::cross(p[f.c[2].p] - p[f.c[0].p], p[f.c[3].p] - p[f.c[1].p]);
            return glm::cross(p[f.c[1].p] - p[f.c[0].p], p[f.c[2].p] - p[f.c[0].p]);
        };
        if (glm::dot(normal(m.positions), normal(pos)) < 0.0) ++flipped;
    }
    return flipped;
}

}  // namespace

TEST_CASE("generator is deterministic", "[headgen]") {
    const HeadMesh a = generateHead();
    const HeadMesh b = generateHead();
    REQUIRE(a.positions.size() == b.positions.size());
    REQUIRE(a.faces.size() == b.faces.size());
    CHECK(a.positions == b.positions);
    CHECK(a.texcoords == b.texcoords);
    for (std::size_t i = 0; i < a.faces.size(); ++i) {
        REQUIRE(a.faces[i].count == b.faces[i].count);
        REQUIRE(a.faces[i].material == b.faces[i].material);
        for (int k = 0; k < a.faces[i].count; ++k) {
            REQUIRE(a.faces[i].c[k].p == b.faces[i].c[k].p);
            REQUIRE(a.faces[i].c[k].t == b.faces[i].c[k].t);
        }
    }
    CHECK(toObj(a, a.positions, "neutral.mtl") == toObj(b, b.positions, "neutral.mtl"));
    CHECK(toMtl(a) == toMtl(b));
    const Expression& e = expressions().front();
    CHECK(toObj(a, expressionPositions(a, e), "neutral.mtl") ==
          toObj(b, expressionPositions(b, e), "neutral.mtl"));
}

TEST_CASE("mesh size, materials and structure", "[headgen]") {
    const HeadMesh& m = head();
    const std::size_t nv = m.positions.size();
    std::size_t quads = 0;
    for (const Face& f : m.faces) quads += f.count == 4 ? 1 : 0;
    std::printf("headgen: %zu vertices, %zu texcoords, %zu faces (%zu quads)\n", nv,
                m.texcoords.size(), m.faces.size(), quads);
    CHECK(nv >= 5000);
    CHECK(nv <= 20000);
    CHECK(quads * 10 >= m.faces.size() * 8);  // mostly quads
    CHECK(m.part.size() == nv);
    CHECK(m.lipSide.size() == nv);

    std::set<int> used;
    for (const Face& f : m.faces) {
        used.insert(f.material);
        for (int k = 0; k < f.count; ++k) {
            REQUIRE(f.c[k].p < nv);
            REQUIRE(f.c[k].t < m.texcoords.size());
        }
    }
    CHECK(used.size() >= 2);
    CHECK(used.count(kSkin) == 1);
    CHECK(used.count(kEyes) == 1);

    // Head is ~0.22 m from chin to crown: crown top and neck below.
    double top = -1, bottom = 1;
    for (const Vec3& p : m.positions) {
        top = std::max(top, p.y);
        bottom = std::min(bottom, p.y);
    }
    CHECK(top == Approx(0.113).margin(0.01));
    CHECK(m.landmarks.mouthY < 0.0);
    CHECK(bottom < -0.15);  // neck

    // Every vertex is used by some face.
    std::vector<char> usedV(nv, 0);
    for (const Face& f : m.faces)
        for (int k = 0; k < f.count; ++k) usedV[f.c[k].p] = 1;
    for (std::size_t i = 0; i < nv; ++i) REQUIRE(usedV[i] == 1);
}

TEST_CASE("UV seam and mouth slit present", "[headgen]") {
    const HeadMesh& m = head();
    std::map<std::uint32_t, std::set<std::uint32_t>> tcs;
    for (const Face& f : m.faces)
        for (int k = 0; k < f.count; ++k) tcs[f.c[k].p].insert(f.c[k].t);
    std::size_t seam = 0;
    for (const auto& kv : tcs) seam += kv.second.size() > 1 ? 1 : 0;
    INFO("positions with more than one texcoord: " << seam);
    CHECK(seam > 0);

    std::size_t upper = 0, lower = 0;
    for (LipSide s : m.lipSide) {
        upper += s == LipSide::Upper ? 1 : 0;
        lower += s == LipSide::Lower ? 1 : 0;
    }
    CHECK(upper == lower);
    CHECK(upper >= 5);
}

TEST_CASE("OBJ text: same face list for every shape, only v/vn lines differ", "[headgen]") {
    const HeadMesh& m = head();
    auto nonVertexLines = [](const std::string& text, std::size_t& vCount) {
        std::istringstream in(text);
        std::string line, rest;
        vCount = 0;
        while (std::getline(in, line)) {
            if (line.rfind("v ", 0) == 0) { ++vCount; continue; }
            if (line.rfind("vn ", 0) == 0) continue;
            rest += line;
            rest += '\n';
        }
        return rest;
    };
    std::size_t nv0 = 0;
    const std::string neutral = nonVertexLines(toObj(m, m.positions, "neutral.mtl"), nv0);
    CHECK(nv0 == m.positions.size());
    CHECK(neutral.find("mtllib neutral.mtl") != std::string::npos);
    CHECK(neutral.find("usemtl skin") != std::string::npos);
    CHECK(neutral.find("usemtl eyes") != std::string::npos);
    for (const Expression& e : expressions()) {
        std::size_t nv = 0;
        INFO(e.name);
        CHECK(nonVertexLines(toObj(m, expressionPositions(m, e), "neutral.mtl"), nv) == neutral);
        CHECK(nv == nv0);
    }
    for (const ActionUnitInfo& au : actionUnits()) {
        std::size_t nv = 0;
        INFO(au.fileStem);
        CHECK(nonVertexLines(toObj(m, actionUnitPositions(m, au.id), "neutral.mtl"), nv) ==
              neutral);
    }
}

TEST_CASE("action units are localised and plausible", "[headgen]") {
    const HeadMesh& m = head();
    const std::size_t nv = m.positions.size();
    for (const ActionUnitInfo& au : actionUnits()) {
        const auto pos = actionUnitPositions(m, au.id);
        const DisplacementStats s = displacementStats(m.positions, pos);
        std::printf("headgen: %-26s moved %5zu / %zu vertices, max %.2f mm\n", au.fileStem,
                    s.moved, nv, s.maxLength * 1000.0);
        INFO(au.fileStem << ": moved " << s.moved << ", max " << s.maxLength * 1000.0 << " mm");
        CHECK(s.moved > 0);
        CHECK(s.moved * 4 < nv);
        CHECK(s.maxLength >= 0.001);
        CHECK(s.maxLength <= 0.03);
        // Only skin (and the lower teeth with the jaw) moves; eyes, ears,
        // upper teeth and the mouth cavity are rigid.
        for (std::size_t i = 0; i < nv; ++i) {
            if (m.part[i] == Part::Skin) continue;
            if (m.part[i] == Part::TeethLower && au.id == ActionUnit::AU26) continue;
            REQUIRE(pos[i] == m.positions[i]);
        }
        CHECK(flippedFaces(m, pos) == 0);
    }
}

TEST_CASE("expressions move enough but stay local", "[headgen]") {
    const HeadMesh& m = head();
    const std::size_t nv = m.positions.size();
    const double diag = boundingBoxDiagonal(m.positions);
    REQUIRE(expressions().size() == 6);
    for (const Expression& e : expressions()) {
        const auto pos = expressionPositions(m, e);
        const DisplacementStats s = displacementStats(m.positions, pos);
        std::printf("headgen: %-26s moved %5zu / %zu vertices, max %.2f mm (1%% diag = %.2f mm)\n",
                    e.name, s.moved, nv, s.maxLength * 1000.0, diag * 10.0);
        INFO(e.name << ": moved " << s.moved << ", max " << s.maxLength * 1000.0 << " mm");
        CHECK(s.maxLength >= 0.01 * diag);
        CHECK(s.moved * 10 < nv * 6);
        CHECK(flippedFaces(m, pos) == 0);
        // The lips never cross: each upper-lip slit vertex stays above its
        // lower-lip twin (twins are created in the same order).
        std::vector<std::size_t> up, lo;
        for (std::size_t i = 0; i < nv; ++i) {
            if (m.lipSide[i] == LipSide::Upper) up.push_back(i);
            if (m.lipSide[i] == LipSide::Lower) lo.push_back(i);
        }
        REQUIRE(up.size() == lo.size());
        for (std::size_t k = 0; k < up.size(); ++k) CHECK(pos[up[k]].y >= pos[lo[k]].y - 1e-9);
    }
    (void)skinCount;
}

TEST_CASE("happiness lifts the mouth corners, surprise drops the jaw", "[headgen]") {
    const HeadMesh& m = head();
    const Landmarks& lm = m.landmarks;
    auto nearest = [&](const Vec3& target) {
        std::size_t best = 0;
        double bd = 1e9;
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            if (m.part[i] != Part::Skin) continue;
            const double d = glm::length(m.positions[i] - target);
            if (d < bd) { bd = d; best = i; }
        }
        return best;
    };
    const std::size_t corner = nearest(Vec3(lm.mouthCornerX, lm.mouthY, lm.mouthCornerZ));
    std::size_t chin = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i)  // lowest front-most skin point
        if (m.part[i] == Part::Skin && m.positions[i].z > 0.06 &&
            m.positions[i].y < m.positions[chin].y)
            chin = i;
    for (const Expression& e : expressions()) {
        const auto pos = expressionPositions(m, e);
        if (std::string(e.name) == "happiness") CHECK(pos[corner].y > m.positions[corner].y + 0.003);
        if (std::string(e.name) == "sadness") CHECK(pos[corner].y < m.positions[corner].y - 0.003);
        if (std::string(e.name) == "surprise") CHECK(pos[chin].y < m.positions[chin].y - 0.01);
    }
}

TEST_CASE("ARKit shapes: all 52, each in its region, each _R the mirror of its _L", "[headgen]") {
    const HeadMesh& m = head();
    const std::size_t nv = m.positions.size();
    REQUIRE(arkitShapes().size() == 52);
    // Mirror twin of each vertex: the same part, x negated (the generator builds the halves symmetric).
    std::map<std::tuple<long, long, long, int>, std::size_t> at;
    auto key = [](const Vec3& p, Part part) {
        return std::make_tuple(std::lround(p.x * 1e7), std::lround(p.y * 1e7), std::lround(p.z * 1e7), int(part));
    };
    for (std::size_t i = 0; i < nv; ++i)
        if (m.lipSide[i] != LipSide::Lower) at[key(m.positions[i], m.part[i])] = i;
    std::set<std::string> names;
    for (const ArkitShapeInfo& a : arkitShapes()) {
        names.insert(a.name);
        const auto d = arkitDisplacement(m, a.name);
        REQUIRE(d.size() == nv);
        const DisplacementStats s = displacementStats(m.positions, arkitPositions(m, a.name));
        std::printf("headgen: %-26s moved %5zu / %zu vertices, max %.2f mm, %zu faces turned over\n", a.name.c_str(),
                    s.moved, nv, s.maxLength * 1000.0, flippedFaces(m, arkitPositions(m, a.name)));
        INFO(a.name << ": moved " << s.moved << ", max " << s.maxLength * 1000.0 << " mm");
        CHECK(s.moved > 0);
        CHECK(s.moved * 4 < nv);
        CHECK(s.maxLength >= 0.001);
        CHECK(s.maxLength <= 0.045);
        // Unlike the action units, a few faces may turn over: a rolled lip and a closing lid fold
        // their surface in (the lip's red rolls behind the teeth); jawOpen opens further than AU26.
        const std::size_t flipped = flippedFaces(m, arkitPositions(m, a.name));
        INFO("flipped faces " << flipped);
        CHECK(flipped * 300 < m.faces.size());
        // The mouth's shapes move only what is below the nose's base (mouth, jaw, chin, the mouth
        // cavity and the lower teeth); the eyes' and brows' only what is above it.
        const std::string n = a.name;
        const bool lower = n.rfind("jaw", 0) == 0 || n.rfind("mouth", 0) == 0 || n.rfind("tongue", 0) == 0;
        const bool upper = n.rfind("eye", 0) == 0 || n.rfind("brow", 0) == 0;
        for (std::size_t i = 0; i < nv; ++i) {
            if (glm::length(d[i]) == 0.0) continue;
            const Vec3& p = m.positions[i];
            if (lower) REQUIRE(p.y < -0.03);
            if (upper) REQUIRE(p.y > -0.03);
            const bool eyeball = m.part[i] == Part::EyeLeft || m.part[i] == Part::EyeRight;
            REQUIRE((m.part[i] == Part::Skin || m.part[i] == Part::TeethLower || m.part[i] == Part::MouthInterior ||
                     (eyeball && n.rfind("eyeLook", 0) == 0)));
        }
        if (n.size() > 2 && n.compare(n.size() - 2, 2, "_L") == 0) {
            const auto r = arkitDisplacement(m, n.substr(0, n.size() - 2) + "_R");
            REQUIRE(r.size() == nv);
            std::size_t compared = 0;
            for (std::size_t i = 0; i < nv; ++i) {
                if (m.lipSide[i] == LipSide::Lower) continue;
                const Vec3& p = m.positions[i];
                const auto twin = at.find(key(Vec3(-p.x, p.y, p.z), m.part[i]));
                if (twin == at.end()) continue;
                const Vec3 mirrored(-d[twin->second].x, d[twin->second].y, d[twin->second].z);
                REQUIRE(glm::length(r[i] - mirrored) < 1e-9);
                ++compared;
            }
            CHECK(compared * 10 > nv * 9);
        }
    }
    // What the Oculus viseme recipe (docs/speech.md) and the talking sample need.
    for (const char* need : {"jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthSmile_L", "mouthSmile_R",
                             "mouthStretch_L", "mouthStretch_R", "mouthRollLower", "mouthRollUpper", "mouthShrugUpper",
                             "mouthShrugLower", "mouthPress_L", "mouthPress_R", "mouthLowerDown_L", "mouthLowerDown_R",
                             "mouthUpperUp_L", "mouthUpperUp_R", "tongueOut", "eyeBlink_L", "eyeBlink_R"})
        CHECK(names.count(need) == 1);
    // The halves of an action unit add up to it: browDown_L + browDown_R is AU04, and so on.
    for (const auto& [l, au] : std::vector<std::pair<std::string, ActionUnit>>{
             {"browDown", ActionUnit::AU04}, {"browOuterUp", ActionUnit::AU02}, {"eyeWide", ActionUnit::AU05},
             {"eyeSquint", ActionUnit::AU07}, {"cheekSquint", ActionUnit::AU06}, {"noseSneer", ActionUnit::AU09}}) {
        const auto whole = actionUnitDisplacement(m, au);
        const auto left = arkitDisplacement(m, l + "_L"), right = arkitDisplacement(m, l + "_R");
        for (std::size_t i = 0; i < nv; ++i) REQUIRE(glm::length(left[i] + right[i] - whole[i]) < 1e-12);
    }
    // jawOpen is AU26's rotation, further: the chin drops; mouthClose brings the lower lip back up.
    const auto open = arkitPositions(m, "jawOpen");
    std::vector<Vec3> both = open;
    const auto close = arkitDisplacement(m, "mouthClose");
    for (std::size_t i = 0; i < nv; ++i) both[i] += close[i];
    for (std::size_t i = 0; i < nv; ++i)
        if (m.lipSide[i] == LipSide::Lower && std::abs(m.positions[i].x) < 0.5 * m.landmarks.mouthCornerX) {
            CHECK(open[i].y < m.positions[i].y - 0.005);
            CHECK(std::abs(both[i].y - m.positions[i].y) < 0.001);
        }
}
