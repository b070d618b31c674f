// Internal to the rig stage (lib/src/rig): the operations' mathematics over plain data, and the
// plan that says which exported target comes from what. docs/rig.md has the formulas.
#pragma once

#include "morphkit/build.hpp"
#include "morphkit/rig.hpp"

#include <map>

namespace morphkit::rig {

// A target's deltas flattened over every primitive's vertices (primitive 0's first), output units.
struct Dense {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // empty when the mesh has no normals
};
Dense denseOf(const Target& target, const Mesh& mesh);
Target targetOf(const std::string& name, const std::string& sourceFile, const Dense& dense, const Mesh& mesh);

// --- split.cpp ---------------------------------------------------------------------------------
// The share of the positive side at signed distance d (output units): smoothstep over [-w/2, w/2];
// w = 0: 1 above the plane, 0 below, 1/2 on it.
double splitWeight(double d, double falloff);
// d split into a + b == d exactly (the larger part is d times its share, the smaller d minus it:
// Sterbenz's lemma makes that subtraction exact).
void splitValue(float d, double share, float& a, float& b);
// Positions: the mesh's, flattened like Dense. Fills left (into[0]) and right (into[1]).
void splitDense(const std::vector<glm::vec3>& positions, const Dense& from, const SplitOp& op, Dense& left,
                Dense& right);

// --- mirror.cpp --------------------------------------------------------------------------------
constexpr uint32_t kNoPartner = 0xffffffffu;
struct MirrorMap {
    std::vector<uint32_t> partner;   // per flattened vertex: its mirror vertex, or kNoPartner
    std::vector<uint32_t> unmatched; // the vertices without one, increasing
};
// Positions and normals flattened like Dense (normals may be empty). tolerance > 0, output units.
MirrorMap mirrorPartners(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals, int axis,
                         double center, double tolerance);
Dense mirrorDense(const Dense& from, const MirrorMap& map, int axis);

// --- corrective.cpp ----------------------------------------------------------------------------
// sculpt - sum of drivers, per component in double, rounded once.
Dense correctiveDense(const Dense& sculpt, const std::vector<const Dense*>& drivers);

// --- combine (rig_apply.cpp) -----------------------------------------------------------------------
// sum of weight x source, per component in double, rounded once.
Dense combineDense(const std::vector<std::pair<const Dense*, double>>& terms, size_t vertices, bool normals);

// --- rig_curves.cpp: clips as n columns of piecewise curves ------------------------------------
// Column i's value and derivative (weight per second) at t within segment k (t_k <= t <= t_k+1),
// evaluated as glTF 2.0 Appendix C does from the stored floats.
void segmentAt(const Clip& clip, size_t n, size_t k, size_t i, double t, double& value, double& slope);
// Keys added at `times` (float seconds; those at or outside existing keys' ends are skipped) for
// every column, without changing any curve: a linear segment split is exact, a step holds, a cubic
// segment is split exactly (a cubic is fixed by its end values and slopes, so the pieces' slopes per
// second at the new key are the derivative there).
void insertKeys(Clip& clip, size_t n, std::vector<float> times);
// Times strictly inside segment k where column i's curve (or, with j != i, column i minus column j)
// crosses `level`: linear: one solve; cubic: bisection on each monotone piece (between the roots of
// the derivative). Step curves never cross between keys.
std::vector<double> crossings(const Clip& clip, size_t n, size_t k, size_t i, size_t j, double level);
// All the crossing times of a column over the clip, as float key times.
std::vector<float> allCrossings(const Clip& clip, size_t n, size_t i, size_t j, const std::vector<double>& levels);

// --- inbetween.cpp -----------------------------------------------------------------------------
// Maya's in-between weights: nodes 0 = x_0 < x_1 < ... < x_M = 1; shape j (1..M) has weight 1 at x_j,
// 0 at the other nodes, linear between, the end pieces extended. Piece p covers [x_p, x_p+1].
size_t pieceOf(const std::vector<double>& nodes, double w);
// Shape j's weight as a + b * w on piece p.
void pieceLine(const std::vector<double>& nodes, size_t j, size_t p, double& a, double& b);
double inbetweenWeight(const std::vector<double>& nodes, size_t j, double w);

// --- rig_plan.cpp ------------------------------------------------------------------------------
enum class Kind { Plain, SplitPart, Mirrored, Corrective, Inbetween, Full, Combined };
struct Output {
    std::string name;
    Kind kind = Kind::Plain;
    size_t column = 0;                 // its control (Plain/SplitPart/Mirrored/Full/Inbetween: the driver)
    std::vector<double> nodes;         // Inbetween/Full: 0, the in-between weights, 1
    size_t node = 0;                   // Inbetween/Full: its node (1..M)
    size_t corrective = 0;             // Corrective: index into RigOperations::correctives
    std::vector<size_t> drivers;       // Corrective: its drivers' columns
    size_t combine = 0;                // Combined: index into Plan::combines
};
struct Plan {
    std::vector<std::string> controls; // the timeline's names: one weight column each
    std::vector<Output> outputs;       // the exported targets, in order
    std::vector<std::string> derivedOrder; // derived names, each after what it is made from
    std::map<std::string, size_t> fileTarget; // name -> index in BuildFileOptions::targets
    std::vector<std::string> hidden;   // file targets consumed by splits (not exported)
    std::vector<CombineOp> combines;   // RigOperations::combines with recipe names resolved to the rig's
    std::vector<Warning> notes;        // recipe terms the rig lacks (dropped), for the build's warnings
};
// Checks the names, weights and the derivation graph (duplicates, unknown names, cycles).
Result<Plan> makePlan(const std::vector<TargetInput>& targets, const RigOperations& ops);

// --- rig_apply.cpp -----------------------------------------------------------------------------
// The file targets (in BuildFileOptions order) -> the exported targets (plan order).
Result<std::vector<Target>> applyToTargets(std::vector<Target> fileTargets, const Mesh& mesh, const Plan& plan,
                                           const RigOperations& ops, Diagnostics& diag,
                                           std::vector<RigOpReport>& reports);
// The clips over the controls -> clips over the exported targets.
Result<std::vector<Clip>> applyToClips(std::vector<Clip> clips, const Plan& plan, const RigOperations& ops,
                                       std::vector<RigOpReport>& reports);

// JSON pointer helpers shared by the rig file and the plan.
std::string pointerToken(const std::string& s);

}  // namespace morphkit::rig
