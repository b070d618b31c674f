// morphkit-headgen: deterministic procedural generic human head.
//
// Plain data + pure functions, no I/O and no printing. Units are metres,
// Y up, the face looks down +Z (glTF conventions). The head is about 0.22 m
// from chin to crown; a neck continues below it.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace morphkit::headgen {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;

/// Which shell a vertex belongs to. Only `Skin` vertices are deformed (and
/// the lower teeth, which follow the jaw drop rigidly).
enum class Part : std::uint8_t {
    Skin, Ear, EyeLeft, EyeRight, MouthInterior, TeethUpper, TeethLower
};

/// Vertices along the mouth slit exist twice (same neutral position):
/// one copy belongs to the upper lip, the other one to the lower lip.
enum class LipSide : std::uint8_t { None, Upper, Lower };

/// Material ids (index into HeadMesh::materials).
enum Material : std::uint8_t { kSkin = 0, kLips = 1, kEyes = 2, kMouth = 3, kTeeth = 4 };
/// The eyes material's map_Kd (render.hpp's eyeTexture()), written beside each neutral.mtl.
inline constexpr const char* kEyeTextureFile = "eyes.png";

struct Corner {
    std::uint32_t p = 0;  ///< position index (also the normal index)
    std::uint32_t t = 0;  ///< texcoord index
};

struct Face {
    std::array<Corner, 4> c{};
    std::uint8_t count = 4;  ///< 3 or 4
    std::uint8_t material = kSkin;
};

/// Anatomical reference points used by the action-unit fields.
struct Landmarks {
    double mouthY = 0;        ///< height of the mouth slit
    double mouthCornerX = 0;  ///< |x| of the mouth corners
    double mouthCornerZ = 0;  ///< z of the mouth corners
    Vec3 eyeCenter{};         ///< centre of the right-side (+x) eyeball
    Vec3 eyeRadii{};          ///< radii of the eyeball ellipsoid
    Vec3 jawHinge{};          ///< point on the jaw hinge axis (axis is along X)
};

struct HeadMesh {
    std::vector<Vec3> positions;
    std::vector<Vec2> texcoords;
    std::vector<Face> faces;  ///< sorted by material
    std::vector<std::string> materials;
    std::vector<Vec3> materialColors;  ///< diffuse colour per material (for .mtl)
    std::vector<Part> part;            ///< per position
    std::vector<LipSide> lipSide;      ///< per position
    Landmarks landmarks;
};

enum class ActionUnit : std::uint8_t {
    AU01, AU02, AU04, AU05, AU06, AU07, AU09, AU12, AU15, AU20, AU23, AU26
};

struct ActionUnitInfo {
    ActionUnit id;
    int facsNumber;        ///< FACS number, e.g. 12
    const char* fileStem;  ///< e.g. "AU12_lip_corner_pull"
    const char* description;
};

/// All action units, in FACS order.
const std::vector<ActionUnitInfo>& actionUnits();
const ActionUnitInfo& actionUnitInfo(ActionUnit au);

struct Expression {
    const char* name;  ///< file stem, e.g. "happiness"
    std::vector<ActionUnit> units;
};

/// The six Ekman & Friesen prototypes, alphabetical.
const std::vector<Expression>& expressions();

/// Builds the neutral head. Deterministic: every call returns the same mesh.
HeadMesh generateHead();

/// Per-vertex displacement of one action unit at weight 1. Exactly zero
/// outside the unit's region (compact support).
std::vector<Vec3> actionUnitDisplacement(const HeadMesh& mesh, ActionUnit au);

/// The 52 ARKit blend shapes (Apple's ARFaceAnchor.BlendShapeLocation) for the talking sample: what
/// the Oculus viseme recipe mixes and Azure's blend-shape frames drive. `_L` is the face's own
/// left, +x (ARKit's and the ICT rig's convention); each `_R` is its `_L` mirrored in x.
struct ArkitShapeInfo {
    std::string name;         ///< file stem and target name, e.g. "mouthSmile_L"
    const char* description;  ///< what moves, after Apple's description
};
/// All 52, grouped: eyes, jaw, mouth, brows, cheeks, nose, tongue.
const std::vector<ArkitShapeInfo>& arkitShapes();
/// Per-vertex displacement of the named ARKit shape at weight 1 (metres); empty for an unknown name.
std::vector<Vec3> arkitDisplacement(const HeadMesh& mesh, const std::string& name);
std::vector<Vec3> arkitPositions(const HeadMesh& mesh, const std::string& name);

// Fields shared by the action units and the ARKit shapes.
/// Hermite smoothstep of x over [e0, e1]: 0 below, 1 above.
double smoothstep(double e0, double e1, double x);
/// Compact-support falloff: (1 - d^2)^2 inside the ellipsoid (centre c, radii r), exactly 0 outside.
double bump(const Vec3& p, const Vec3& c, const Vec3& r);
/// The jaw's share (0..1) of vertex i: 1 on the lower teeth and the chin, 0 above the mouth slit.
double jawShare(const HeadMesh& mesh, std::size_t i);
/// The jaw rotated down by `angle` radians about the hinge axis (each vertex by angle x its share),
/// the upper lip's centre lifted by `lift` metres: AU26 and jawOpen.
std::vector<Vec3> jawDrop(const HeadMesh& mesh, double angle, double lift);

/// neutral + sum of the displacements of the expression's units.
std::vector<Vec3> expressionPositions(const HeadMesh& mesh, const Expression& e);
std::vector<Vec3> actionUnitPositions(const HeadMesh& mesh, ActionUnit au);

/// Smooth, area-weighted vertex normals (one per position).
std::vector<Vec3> computeNormals(const HeadMesh& mesh, const std::vector<Vec3>& positions);

/// Wavefront OBJ text. `f p/t/n` with n == p. Positions printed with %.5f,
/// texcoords and normals with %.4f, so the text is byte-identical every run.
std::string toObj(const HeadMesh& mesh, const std::vector<Vec3>& positions,
                  const std::string& mtlFileName);
std::string toMtl(const HeadMesh& mesh);

struct DisplacementStats {
    std::size_t moved = 0;   ///< vertices with non-zero displacement
    double maxLength = 0.0;  ///< metres
};
DisplacementStats displacementStats(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

/// Diagonal of the axis-aligned bounding box.
double boundingBoxDiagonal(const std::vector<Vec3>& positions);

}  // namespace morphkit::headgen
