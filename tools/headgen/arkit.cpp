// ARKit blend shapes of the generated head (see head.hpp), all 52: compact-support displacement
// fields like the action units, each after Apple's description of the shape; the brow, squint,
// wide, cheek-squint and sneer shapes are halves of the matching action units. Metres: the head is
// about 0.22 m from chin to crown, the mouth about 47 mm wide, so a lip moves a few millimetres at
// weight 1. Each _L field is written for the +x side (sx = +1); its _R is the same code with sx = -1.
#include "head.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace morphkit::headgen {
namespace {

using Field = std::function<std::vector<Vec3>(const HeadMesh&)>;

// Which lip a skin vertex belongs to: 1 above the slit (or its upper copy), 0 below; the two
// corners, on the slit line, are half of each.
double upperShare(const HeadMesh& m, std::size_t i) {
    if (m.lipSide[i] == LipSide::Upper) return 1.0;
    if (m.lipSide[i] == LipSide::Lower) return 0.0;
    const double dy = m.positions[i].y - m.landmarks.mouthY;
    return dy > 1e-9 ? 1.0 : dy < -1e-9 ? 0.0 : 0.5;
}

// Each skin vertex (or every vertex of `part`) moved by weight(i) * disp(i).
std::vector<Vec3> field(const HeadMesh& m, const std::function<double(std::size_t)>& weight,
                        const std::function<Vec3(std::size_t)>& disp, Part part = Part::Skin) {
    std::vector<Vec3> d(m.positions.size(), Vec3(0.0));
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        if (m.part[i] != part) continue;
        const double w = weight(i);
        if (w > 0.0) d[i] = w * disp(i);
    }
    return d;
}

// One side of the mouth: a bump at the +x corner (sx = 1) or its mirror, moving by `disp` (+x side).
Field cornerPull(double sx, const Vec3& offset, const Vec3& r, const Vec3& disp) {
    return [=](const HeadMesh& m) {
        const Landmarks& lm = m.landmarks;
        const Vec3 c(sx * (lm.mouthCornerX + offset.x), lm.mouthY + offset.y, lm.mouthCornerZ + offset.z);
        return field(m, [&](std::size_t i) { return bump(m.positions[i], c, r); },
                     [&](std::size_t) { return Vec3(sx * disp.x, disp.y, disp.z); });
    };
}

// The lips: a plateau across the mouth fading from 4 mm inside the corners to `reachX` past them,
// and from 0.4 x `reachY` to `reachY` above and below the slit; in front of the teeth.
double lipBand(const HeadMesh& m, std::size_t i, double reachY, double reachX = 0.008) {
    const Landmarks& lm = m.landmarks;
    const Vec3& p = m.positions[i];
    const double wx = 1.0 - smoothstep(lm.mouthCornerX - 0.004, lm.mouthCornerX + reachX, std::abs(p.x));
    const double wy = 1.0 - smoothstep(0.4 * reachY, reachY, std::abs(p.y - lm.mouthY));
    return wx * wy * smoothstep(0.062, 0.078, p.z);
}

// One lip (upper = true or lower), or one side of it (sx != 0: a bump 10 mm off the midline).
Field lipMove(bool upper, double sx, const Vec3& disp, double reachY = 0.012) {
    return [=](const HeadMesh& m) {
        const double ym = m.landmarks.mouthY;
        const Vec3 c(sx * 0.010, ym + (upper ? 0.004 : -0.004), 0.09);
        return field(
            m,
            [&](std::size_t i) {
                const double side = upper ? upperShare(m, i) : 1.0 - upperShare(m, i);
                const double w = sx == 0.0 ? lipBand(m, i, reachY)
                                           : bump(m.positions[i], c, Vec3(0.021, reachY + 0.002, 0.03));
                return side * w;
            },
            [&](std::size_t) { return Vec3(sx * disp.x, disp.y, disp.z); });
    };
}

// The whole jaw (its share of each vertex) moved rigidly by `disp`.
Field jawShift(const Vec3& disp) {
    return [=](const HeadMesh& m) {
        std::vector<Vec3> d(m.positions.size(), Vec3(0.0));
        for (std::size_t i = 0; i < m.positions.size(); ++i) d[i] = jawShare(m, i) * disp;
        return d;
    };
}

constexpr double kJawOpen = 0.30;    // radians (17 degrees): the mouth wide open
constexpr double kJawLift = 0.0025;  // metres: the upper lip's centre as the mouth opens

// Lips rounded and pushed out: the opening narrows (x pulled in) and the lips part into an oval
// (funnel) or press together (pucker).
Field rounding(double narrow, double part, double forward) {
    return [=](const HeadMesh& m) {
        const Landmarks& lm = m.landmarks;
        return field(m, [&](std::size_t i) { return lipBand(m, i, 0.02, 0.016); },
                     [&](std::size_t i) {
                         const Vec3& p = m.positions[i];
                         const double q = std::min(1.0, std::pow(p.x / lm.mouthCornerX, 2.0));
                         const double sgn = 2.0 * upperShare(m, i) - 1.0;  // +1 upper lip, -1 lower
                         return Vec3(-narrow * p.x, part > 0.0 ? sgn * part * (1.0 - q) : part * (p.y - lm.mouthY),
                                     forward);
                     });
    };
}

// Upper lid of the +x (sx = 1) eye down over the eyeball to the lower lid: the lid's skin between
// the margin (about 8 mm above the eye's centre) and the crease (20 mm) is stretched down to 7 mm
// below the centre, and kept 1.5 mm outside the eyeball (the chord of a half-closed lid would
// otherwise cut into it).
Field eyeBlink(double sx) {
    return [=](const HeadMesh& m) {
        const Landmarks& lm = m.landmarks;
        const Vec3 eye(sx * lm.eyeCenter.x, lm.eyeCenter.y, lm.eyeCenter.z);
        const double margin = 0.0075, crease = 0.020, closed = -0.0072;
        std::vector<Vec3> d(m.positions.size(), Vec3(0.0));
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            if (m.part[i] != Part::Skin) continue;
            const Vec3& p = m.positions[i];
            const double s = p.y - eye.y;  // height above the eye's centre
            if (s <= 0.0 || s >= crease || p.z < eye.z) continue;
            const double wx = 1.0 - smoothstep(0.8, 1.2, std::abs(p.x - eye.x) / 0.019);
            if (wx <= 0.0) continue;
            const double t = std::max(0.0, s - margin) / (crease - margin);
            const double target = closed + t * (crease - closed);
            Vec3 q(p.x, p.y + wx * (target - s), p.z);
            const Vec3 u = (q - eye) / (lm.eyeRadii + Vec3(0.0015));
            const double inside = 1.0 - glm::dot(u, u);
            if (inside > 0.0) {  // push out along z to the padded eyeball's surface
                const double uz = std::sqrt(std::max(0.0, 1.0 - u.x * u.x - u.y * u.y));
                q.z = std::max(q.z, eye.z + uz * (lm.eyeRadii.z + 0.0015));
            }
            d[i] = q - p;
        }
        return d;
    };
}

// The +x half (sx = 1) or the -x half of the face, with a 12 mm crossfade at the midline: the two
// halves sum to 1 everywhere, so a shape's _L and _R add up to its two-sided action unit.
double half(const Vec3& p, double sx) { return smoothstep(-0.006, 0.006, sx * p.x); }

// One half of an action unit (sx = 0: all of it).
Field actionUnitHalf(ActionUnit au, double sx) {
    return [=](const HeadMesh& m) {
        auto d = actionUnitDisplacement(m, au);
        if (sx != 0.0)
            for (std::size_t i = 0; i < d.size(); ++i) d[i] *= half(m.positions[i], sx);
        return d;
    };
}

// The +x (sx = 1) eyeball turned rigidly about its centre: `up` and `out` in radians (out: away
// from the nose). The generator's Part names the eyes as seen by the viewer: +x is Part::EyeRight.
Field eyeLook(double sx, double up, double out) {
    return [=](const HeadMesh& m) {
        const Landmarks& lm = m.landmarks;
        const Vec3 c(sx * lm.eyeCenter.x, lm.eyeCenter.y, lm.eyeCenter.z);
        const Part part = sx > 0.0 ? Part::EyeRight : Part::EyeLeft;
        const double yaw = sx * out;  // about +y: the pupil (+z) towards +x
        std::vector<Vec3> d(m.positions.size(), Vec3(0.0));
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            if (m.part[i] != part) continue;
            const Vec3 v = m.positions[i] - c;
            const Vec3 a(v.x, v.y * std::cos(up) + v.z * std::sin(up), v.z * std::cos(up) - v.y * std::sin(up));
            const Vec3 b(a.x * std::cos(yaw) + a.z * std::sin(yaw), a.y, a.z * std::cos(yaw) - a.x * std::sin(yaw));
            d[i] = c + b - m.positions[i];
        }
        return d;
    };
}

constexpr double kEyeTurn = 0.40;  // radians (23 degrees): an eyeLook shape at weight 1

// Both lips moved sideways by `dx` metres (mouthLeft, mouthRight).
Field mouthShift(double dx) {
    return [=](const HeadMesh& m) {
        const Vec3 c(0.0, m.landmarks.mouthY, 0.09), r(0.040, 0.024, 0.036);
        return field(m, [&](std::size_t i) { return bump(m.positions[i], c, r); },
                     [&](std::size_t) { return Vec3(dx, 0.0, 0.0); });
    };
}

// The lips squeezed towards the slit (thinner) and back, on the +x side (sx = 1).
Field lipPress(double sx) {
    return [=](const HeadMesh& m) {
        const double ym = m.landmarks.mouthY;
        const Vec3 c(sx * 0.011, ym, 0.09), r(0.02, 0.014, 0.03);
        return field(m, [&](std::size_t i) { return bump(m.positions[i], c, r); },
                     [&](std::size_t i) { return Vec3(0.0, -0.4 * (m.positions[i].y - ym), -0.0015); });
    };
}

// Both cheeks pushed out 9 mm, between the mouth corners and the cheekbones.
std::vector<Vec3> cheekPuff(const HeadMesh& m) {
    std::vector<Vec3> d(m.positions.size(), Vec3(0.0));
    for (double sx : {1.0, -1.0}) {
        const Vec3 c(sx * 0.043, -0.056, 0.055), r(0.022, 0.022, 0.03);
        const auto one = field(m, [&](std::size_t i) { return bump(m.positions[i], c, r); },
                               [&](std::size_t) { return Vec3(sx * 0.009, 0.0, 0.003); });
        for (std::size_t i = 0; i < d.size(); ++i) d[i] += one[i];
    }
    return d;
}

// The head has no tongue: the mouth cavity's lower front is pushed 24 mm forward, between the lips.
std::vector<Vec3> tongueOut(const HeadMesh& m) {
    const Vec3 c(0.0, m.landmarks.mouthY - 0.006, 0.079), r(0.016, 0.012, 0.02);
    return field(m, [&](std::size_t i) { return bump(m.positions[i], c, r); },
                 [](std::size_t) { return Vec3(0.0, -0.002, 0.024); }, Part::MouthInterior);
}

struct Shape {
    ArkitShapeInfo info;
    Field make;
};
using Shapes = std::vector<Shape>;

void one(Shapes& s, const char* name, const char* what, Field f) { s.push_back({{name, what}, std::move(f)}); }

// NAME_L (the +x side, sx = 1) and NAME_R (its mirror, sx = -1).
void both(Shapes& s, const std::string& name, const char* what, const std::function<Field(double)>& f) {
    s.push_back({{name + "_L", what}, f(1.0)});
    s.push_back({{name + "_R", what}, f(-1.0)});
}

std::function<Field(double)> halfOf(ActionUnit au) {
    return [au](double sx) { return actionUnitHalf(au, sx); };
}

void eyeShapes(Shapes& s) {
    both(s, "eyeBlink", "upper eyelid closed over the eye", eyeBlink);
    both(s, "eyeLookDown", "eye turned down", [](double sx) { return eyeLook(sx, -kEyeTurn, 0.0); });
    both(s, "eyeLookIn", "eye turned towards the nose", [](double sx) { return eyeLook(sx, 0.0, -kEyeTurn); });
    both(s, "eyeLookOut", "eye turned away from the nose", [](double sx) { return eyeLook(sx, 0.0, kEyeTurn); });
    both(s, "eyeLookUp", "eye turned up", [](double sx) { return eyeLook(sx, kEyeTurn, 0.0); });
    both(s, "eyeSquint", "lower lid raised, lids narrowed (AU07's half)", halfOf(ActionUnit::AU07));
    both(s, "eyeWide", "upper lid raised (AU05's half)", halfOf(ActionUnit::AU05));
}

void jawShapes(Shapes& s) {
    one(s, "jawForward", "jaw pushed forward", jawShift(Vec3(0.0, 0.0, 0.006)));
    one(s, "jawLeft", "jaw moved to the face's left", jawShift(Vec3(0.006, 0.0, 0.0)));
    one(s, "jawRight", "jaw moved to the face's right", jawShift(Vec3(-0.006, 0.0, 0.0)));
    one(s, "jawOpen", "jaw rotated down, mouth open", [](const HeadMesh& m) { return jawDrop(m, kJawOpen, kJawLift); });
}

void mouthShapes(Shapes& s) {
    one(s, "mouthClose", "lips closed whatever the jaw (the lips' part of jawOpen undone)", [](const HeadMesh& m) {
        const auto open = jawDrop(m, kJawOpen, kJawLift);
        return field(m, [&](std::size_t i) { return lipBand(m, i, 0.018); }, [&](std::size_t i) { return -open[i]; });
    });
    one(s, "mouthFunnel", "lips rounded into an open funnel", rounding(0.22, 0.0035, 0.0055));
    one(s, "mouthPucker", "lips pushed out, narrowed and closed", rounding(0.38, -0.25, 0.0075));
    one(s, "mouthLeft", "both lips moved to the face's left", mouthShift(0.0065));
    one(s, "mouthRight", "both lips moved to the face's right", mouthShift(-0.0065));
    // cornerPull(sx, offset from the corner, radii, displacement), metres.
    both(s, "mouthSmile", "mouth corner up and out", [](double sx) {
        return cornerPull(sx, Vec3(0.0), Vec3(0.022, 0.020, 0.03), Vec3(0.0045, 0.0060, -0.0025));
    });
    both(s, "mouthFrown", "mouth corner down", [](double sx) {
        return cornerPull(sx, Vec3(0.0, -0.003, 0.0), Vec3(0.02, 0.02, 0.03), Vec3(0.0008, -0.0058, 0.0));
    });
    both(s, "mouthDimple", "mouth corner back and out", [](double sx) {
        return cornerPull(sx, Vec3(0.0), Vec3(0.018, 0.016, 0.03), Vec3(0.0025, 0.0005, -0.0045));
    });
    both(s, "mouthStretch", "mouth corner sideways and down", [](double sx) {
        return cornerPull(sx, Vec3(0.0), Vec3(0.024, 0.018, 0.03), Vec3(0.0056, -0.0025, -0.0018));
    });
    // lipMove(upper lip?, side (0: the whole lip), displacement, vertical reach), metres.
    one(s, "mouthRollLower", "lower lip rolled in over the teeth",
        lipMove(false, 0.0, Vec3(0.0, 0.0025, -0.006), 0.011));
    one(s, "mouthRollUpper", "upper lip rolled in under the teeth",
        lipMove(true, 0.0, Vec3(0.0, -0.0025, -0.006), 0.011));
    one(s, "mouthShrugLower", "lower lip and chin pushed up", lipMove(false, 0.0, Vec3(0.0, 0.0035, 0.0015), 0.022));
    one(s, "mouthShrugUpper", "upper lip pushed up and out", lipMove(true, 0.0, Vec3(0.0, 0.0025, 0.0012), 0.014));
    both(s, "mouthPress", "lips pressed together on one side", lipPress);
    both(s, "mouthLowerDown", "lower lip pulled down on one side",
         [](double sx) { return lipMove(false, sx, Vec3(0.0, -0.0045, 0.0006)); });
    both(s, "mouthUpperUp", "upper lip raised on one side",
         [](double sx) { return lipMove(true, sx, Vec3(0.0, 0.0045, 0.0006)); });
}

void faceShapes(Shapes& s) {
    both(s, "browDown", "brow lowered (AU04's half)", halfOf(ActionUnit::AU04));
    one(s, "browInnerUp", "inner brows raised (AU01)", actionUnitHalf(ActionUnit::AU01, 0.0));
    both(s, "browOuterUp", "outer brow raised (AU02's half)", halfOf(ActionUnit::AU02));
    one(s, "cheekPuff", "both cheeks puffed out", cheekPuff);
    both(s, "cheekSquint", "cheek raised (AU06's half)", halfOf(ActionUnit::AU06));
    both(s, "noseSneer", "nose wrinkled, its wing raised (AU09's half)", halfOf(ActionUnit::AU09));
    one(s, "tongueOut", "tongue out (the mouth cavity's front pushed forward: the head has no tongue)", tongueOut);
}

const Shapes& shapes() {
    static const Shapes kShapes = [] {
        Shapes s;
        eyeShapes(s);
        jawShapes(s);
        mouthShapes(s);
        faceShapes(s);
        return s;
    }();
    return kShapes;
}

}  // namespace

const std::vector<ArkitShapeInfo>& arkitShapes() {
    static const std::vector<ArkitShapeInfo> kInfo = [] {
        std::vector<ArkitShapeInfo> v;
        for (const Shape& s : shapes()) v.push_back(s.info);
        return v;
    }();
    return kInfo;
}

std::vector<Vec3> arkitDisplacement(const HeadMesh& mesh, const std::string& name) {
    for (const Shape& s : shapes())
        if (name == s.info.name) return s.make(mesh);
    return {};
}

std::vector<Vec3> arkitPositions(const HeadMesh& mesh, const std::string& name) {
    std::vector<Vec3> p = mesh.positions;
    const auto d = arkitDisplacement(mesh, name);
    for (std::size_t i = 0; i < p.size() && i < d.size(); ++i) p[i] += d[i];
    return p;
}

}  // namespace morphkit::headgen
