// Rig operations (docs/rig.md): each one's mathematics on small data built here. Curves are checked
// as glTF samplers evaluate them (evaluateSampler, the evaluator of `morphkit sample`).
#include "fixtures.hpp"
#include "morphkit/build.hpp"
#include "rig/rig_ops.hpp"

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <filesystem>
#include <random>
#include <tuple>
#include "mesh/mesh.hpp"
#include "io/input.hpp"

using namespace morphkit;
using namespace morphkit::rig;

namespace {

using fixtures::modeOf;
using fixtures::samplerOutput;

double eval(const Clip& c, size_t n, size_t i, double t) {
    return evaluateSampler(c.times, samplerOutput(c, n), modeOf(c.interpolation), n, i, t);
}

// A clip of `n` columns with `keys` random keys (values in [-0.3, 1.3], tangents in [-4, 4] per second).
Clip randomClip(Interpolation mode, size_t n, size_t keys, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(-0.3f, 1.3f), slope(-4.0f, 4.0f), gap(0.1f, 0.7f);
    Clip c;
    c.name = "clip";
    c.interpolation = mode;
    float t = 0;
    for (size_t k = 0; k < keys; ++k, t += gap(rng)) {
        c.times.push_back(t);
        for (size_t i = 0; i < n; ++i) {
            c.values.push_back(value(rng));
            if (mode == Interpolation::CubicSpline) c.inTangents.push_back(slope(rng)), c.outTangents.push_back(slope(rng));
        }
    }
    return c;
}

std::vector<double> instants(const Clip& c, size_t count) {
    std::vector<double> out;
    for (size_t s = 0; s < count; ++s)
        out.push_back(double(c.times.front()) + (double(c.times.back()) - c.times.front()) * double(s) / double(count - 1));
    return out;
}

}  // namespace

TEST_CASE("split: the halves sum to the source exactly at every vertex, and the falloff is a smoothstep", "[rig]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> pos(-0.1f, 0.1f), delta(-0.01f, 0.01f);
    Dense from;
    std::vector<glm::vec3> positions;
    for (int v = 0; v < 5000; ++v) {
        positions.emplace_back(pos(rng), pos(rng), pos(rng));
        from.positions.emplace_back(delta(rng), delta(rng), delta(rng));
        from.normals.emplace_back(delta(rng), delta(rng), delta(rng));
    }
    SplitOp op;
    op.falloff = 0.05;
    Dense left, right;
    splitDense(positions, from, op, left, right);
    size_t blended = 0;
    for (size_t v = 0; v < positions.size(); ++v) {
        for (int c = 0; c < 3; ++c) {
            REQUIRE(left.positions[v][c] + right.positions[v][c] == from.positions[v][c]);
            REQUIRE(left.normals[v][c] + right.normals[v][c] == from.normals[v][c]);
        }
        const double x = positions[v].x;
        if (x > 0.025) REQUIRE(left.positions[v] == from.positions[v]);
        if (x < -0.025) REQUIRE(right.positions[v] == from.positions[v]);
        if (std::abs(x) < 0.02 && from.positions[v].x != 0) {
            ++blended;
            const double share = double(left.positions[v].x) / double(from.positions[v].x);
            const double t = x / 0.05 + 0.5;
            REQUIRE(share == Approx(t * t * (3 - 2 * t)).margin(1e-6));
        }
    }
    REQUIRE(blended > 100);
    REQUIRE(splitWeight(0, 0.05) == 0.5);
    REQUIRE(splitWeight(1, 0) == 1.0);
    REQUIRE(splitWeight(-1, 0) == 0.0);
}

TEST_CASE("mirror: a mirror of a mirror is the identity on a symmetric mesh; a lone vertex is listed", "[rig]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> pos(0.001f, 0.1f), delta(-0.01f, 0.01f);
    std::vector<glm::vec3> positions, normals;
    Dense d;
    for (int v = 0; v < 2000; ++v) {
        const glm::vec3 p(pos(rng), pos(rng) - 0.05f, pos(rng));
        const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f));
        positions.push_back(p), normals.push_back(n);
        positions.emplace_back(-p.x, p.y, p.z), normals.emplace_back(-n.x, n.y, n.z);
        positions.emplace_back(0.0f, p.y, p.z), normals.emplace_back(0.0f, n.y, n.z);  // on the plane
    }
    for (size_t v = 0; v < positions.size(); ++v)
        d.positions.emplace_back(delta(rng), delta(rng), delta(rng)), d.normals.emplace_back(delta(rng), delta(rng), delta(rng));
    const MirrorMap map = mirrorPartners(positions, normals, 0, 0.0, 1e-6);
    REQUIRE(map.unmatched.empty());
    REQUIRE(map.partner[0] == 1);
    REQUIRE(map.partner[1] == 0);
    REQUIRE(map.partner[2] == 2);
    const Dense once = mirrorDense(d, map, 0), twice = mirrorDense(once, map, 0);
    REQUIRE(once.positions[1] == glm::vec3(-d.positions[0].x, d.positions[0].y, d.positions[0].z));
    REQUIRE(twice.positions == d.positions);
    REQUIRE(twice.normals == d.normals);

    positions.emplace_back(0.5f, 0.0f, 0.0f), normals.emplace_back(1.0f, 0.0f, 0.0f);
    const MirrorMap lone = mirrorPartners(positions, normals, 0, 0.0, 1e-6);
    REQUIRE(lone.unmatched == std::vector<uint32_t>{uint32_t(positions.size() - 1)});
}

TEST_CASE("mirror: a tolerance far below the float resolution or a far plane stays defined (no int64 overflow)", "[rig]") {
    // 1e-30 used to make cell coordinates of 1e29, beyond int64 (UBSan: signed overflow).
    std::vector<glm::vec3> positions{{0.25f, 1, 2}, {-0.25f, 1, 2}, {0, 3e38f, -3e38f}, {1e-20f, 0, 0}};
    const MirrorMap exact = mirrorPartners(positions, {}, 0, 0.0, 1e-30);
    REQUIRE(exact.partner[0] == 1);
    REQUIRE(exact.partner[1] == 0);
    REQUIRE(exact.partner[2] == 2);
    REQUIRE(exact.unmatched == std::vector<uint32_t>{3});  // its mirror is 2e-20 away: more than 1e-30
    // A plane at the float limit: reflections reach 6.8e38 (a double), and nothing matches.
    const MirrorMap far = mirrorPartners(positions, {}, 0, 3.4e38, 1e-6);
    REQUIRE(far.unmatched.size() == positions.size());

    RigOperations ops;
    ops.enabled = true, ops.file = "rig.json";
    for (const auto& [center, tolerance, pointer] :
         {std::tuple{1e308, 0.0, "/operations/0/mirror/center"}, std::tuple{double(NAN), 0.0, "/operations/0/mirror/center"},
          std::tuple{0.0, double(INFINITY), "/operations/0/mirror/tolerance"},
          std::tuple{0.0, 1e300, "/operations/0/mirror/tolerance"}}) {
        ops.mirrors = {MirrorOp{"a", "b", 0, center, tolerance, false, "/operations/0/mirror"}};
        auto plan = makePlan({{"a", "a.obj"}}, ops);
        REQUIRE_FALSE(plan);
        REQUIRE(plan.error().kind == ErrorKind::Input);
        REQUIRE_THAT(plan.error().message, Catch::StartsWith(pointer));
    }
    ops.file.clear();  // from the command line (--mirror): a usage error
    ops.mirrors = {MirrorOp{"a", "b", 0, 1e308, 0.0, false, "/operations/0/mirror"}};
    REQUIRE(makePlan({{"a", "a.obj"}}, ops).error().kind == ErrorKind::Usage);
}

TEST_CASE("mirror in a build: an asymmetric mesh is an error naming the count and the first vertices, or a warning", "[rig]") {
    Mesh mesh;
    Primitive p;
    p.positions = {{0.1f, 0, 0}, {-0.1f, 0, 0}, {0.2f, 0.1f, 0}, {0.3f, 0.1f, 0}};
    p.indices = {0, 1, 2, 1, 2, 3};
    mesh.primitives.push_back(p);
    Target src = targetOf("smile_L", "a.obj", Dense{{{0.01f, 0, 0}, {0, 0, 0}, {0.02f, 0, 0}, {0, 0.01f, 0}}, {}}, mesh);
    RigOperations ops;
    ops.enabled = true, ops.file = "rig.json";
    MirrorOp m;
    m.from = "smile_L", m.to = "smile_R", m.pointer = "/operations/0/mirror";
    ops.mirrors.push_back(m);
    auto plan = makePlan({{"smile_L", "a.obj"}}, ops);
    REQUIRE(plan);
    REQUIRE(plan.value().controls == std::vector<std::string>{"smile_L", "smile_R"});
    Diagnostics diag;
    std::vector<RigOpReport> reports;
    auto bad = applyToTargets({src}, mesh, plan.value(), ops, diag, reports);
    REQUIRE_FALSE(bad);
    REQUIRE(bad.error().file == "rig.json");
    REQUIRE_THAT(bad.error().message, Catch::Contains("/operations/0/mirror") && Catch::Contains("2 of 4 vertices") &&
                                          Catch::Contains("vertex 2 at (0.2, 0.1, 0)"));
    ops.mirrors[0].zeroUnmatched = true;
    auto ok = applyToTargets({src}, mesh, plan.value(), ops, diag, reports);
    REQUIRE(ok);
    REQUIRE(diag.warnings.size() == 1);
    const auto mirrored = expandDeltas(ok.value()[1].positionDeltas[0]);
    REQUIRE(mirrored[1] == glm::vec3(-0.01f, 0, 0));  // vertex 1 mirrors vertex 0
    REQUIRE(mirrored[2] == glm::vec3(0));             // no partner: no delta
}

TEST_CASE("corrective: delta = sculpt - (neutral + sum of driver deltas)", "[rig]") {
    Dense sculpt{{{1.0f, 2.0f, 3.0f}, {0.5f, 0, 0}}, {}}, a{{{0.25f, 1.0f, 0}, {0.5f, 0, 0}}, {}},
        b{{{0.5f, 0.5f, 1.0f}, {0, 0, 0.125f}}, {}};
    const Dense c = correctiveDense(sculpt, {&a, &b});
    REQUIRE(c.positions[0] == glm::vec3(0.25f, 0.5f, 2.0f));
    REQUIRE(c.positions[1] == glm::vec3(0, 0, -0.125f));
}

TEST_CASE("cubic split: keys inserted into CUBICSPLINE, LINEAR and STEP clips leave the curve unchanged", "[rig]") {
    for (auto mode : {Interpolation::CubicSpline, Interpolation::Linear, Interpolation::Step}) {
        const Clip c = randomClip(mode, 3, 8, 5);
        Clip split = c;
        std::vector<float> times;
        for (double t : instants(c, 37)) times.push_back(float(t) + 0.013f);
        insertKeys(split, 3, times);
        REQUIRE(split.times.size() > c.times.size() + 30);
        for (size_t k = 1; k < split.times.size(); ++k) REQUIRE(split.times[k] > split.times[k - 1]);
        double worst = 0;
        for (double t : instants(c, 1000))
            for (size_t i = 0; i < 3; ++i) worst = std::max(worst, std::abs(eval(split, 3, i, t) - eval(c, 3, i, t)));
        INFO("mode " << int(mode));
        REQUIRE(worst < 2e-6);
    }
}

TEST_CASE("crossings: every time a cubic or linear curve crosses a level is found", "[rig]") {
    for (auto mode : {Interpolation::CubicSpline, Interpolation::Linear}) {
        const Clip c = randomClip(mode, 1, 30, 9);
        for (double level : {0.25, 0.5, 0.8}) {
            // Count sign changes on a fine grid and compare with the crossings found.
            size_t expected = 0;
            const auto ts = instants(c, 200001);
            for (size_t s = 1; s < ts.size(); ++s)
                if ((eval(c, 1, 0, ts[s - 1]) - level) * (eval(c, 1, 0, ts[s]) - level) < 0) ++expected;
            size_t found = 0;
            for (size_t k = 0; k + 1 < c.times.size(); ++k)
                for (double t : crossings(c, 1, k, 0, 0, level)) {
                    ++found;
                    double v, m;
                    segmentAt(c, 1, k, 0, t, v, m);
                    REQUIRE(std::abs(v - level) < 1e-9);
                }
            REQUIRE(found == expected);
        }
    }
}

TEST_CASE("in-betweens: each exported weight is Maya's piecewise-linear function of the driver, within 1e-5", "[rig]") {
    RigOperations ops;
    ops.enabled = true;
    auto plan = makePlan({{"smile", "s.obj"}, {"smile@0.3", "s3.obj"}, {"smile@0.7", "s7.obj"}, {"blink", "b.obj"}}, ops);
    REQUIRE(plan);
    const Plan& p = plan.value();
    REQUIRE(p.controls == std::vector<std::string>{"smile", "blink"});
    REQUIRE(p.outputs.size() == 4);
    REQUIRE(p.outputs[0].name == "smile@0.3");
    REQUIRE(p.outputs[2].name == "smile");
    for (auto mode : {Interpolation::CubicSpline, Interpolation::Linear, Interpolation::Step}) {
        const Clip authored = randomClip(mode, 2, 12, 21);
        std::vector<RigOpReport> reports;
        auto clips = applyToClips({authored}, p, ops, reports);
        REQUIRE(clips);
        const Clip& out = clips.value()[0];
        double worst = 0;
        for (double t : instants(authored, 1000)) {
            const double w = eval(authored, 2, 0, t);
            for (size_t j = 0; j < 3; ++j)
                worst = std::max(worst, std::abs(eval(out, 4, j, t) - inbetweenWeight(p.outputs[j].nodes, j + 1, w)));
            worst = std::max(worst, std::abs(eval(out, 4, 3, t) - eval(authored, 2, 1, t)));
        }
        INFO("mode " << int(mode) << ", keys " << authored.times.size() << " -> " << out.times.size());
        REQUIRE(worst < 1e-5);
        REQUIRE(reports.size() == 1);
        REQUIRE(reports[0].maxError < 1e-5);
        if (mode != Interpolation::Step) REQUIRE(out.times.size() > authored.times.size());
    }
    REQUIRE(inbetweenWeight({0, 0.5, 1}, 1, 0.25) == 0.5);
    REQUIRE(inbetweenWeight({0, 0.5, 1}, 1, 0.75) == 0.5);
    REQUIRE(inbetweenWeight({0, 0.5, 1}, 2, 0.75) == 0.5);
    REQUIRE(inbetweenWeight({0, 0.5, 1}, 2, 1.5) == 2.0);  // the last piece extended
}

TEST_CASE("corrective curves: exact with one changing driver, min exact, product fitted within tolerance", "[rig]") {
    RigOperations ops;
    ops.enabled = true;
    CorrectiveOp c;
    c.shape = "fix", c.drivers = {"jaw", "smile"}, c.pointer = "/operations/0/corrective";
    ops.correctives.push_back(c);
    auto plan = makePlan({{"jaw", "j.obj"}, {"smile", "s.obj"}, {"fix", "f.obj"}}, ops);
    REQUIRE(plan);
    REQUIRE(plan.value().controls.size() == 2);
    for (auto mode : {Interpolation::CubicSpline, Interpolation::Linear}) {
        for (int variant = 0; variant < 3; ++variant) {
            Clip authored = randomClip(mode, 2, 10, 3);
            if (variant == 0)  // jaw held at 0.6: the product is smile scaled, exact
                for (size_t k = 0; k < authored.times.size(); ++k) {
                    authored.values[k * 2] = 0.6f;
                    if (mode == Interpolation::CubicSpline) authored.inTangents[k * 2] = authored.outTangents[k * 2] = 0;
                }
            ops.correctives[0].useMin = variant == 2;
            std::vector<RigOpReport> reports;
            auto clips = applyToClips({authored}, plan.value(), ops, reports);
            REQUIRE(clips);
            const Clip& out = clips.value()[0];
            double worst = 0;
            for (double t : instants(authored, 1000)) {
                const double a = eval(authored, 2, 0, t), b = eval(authored, 2, 1, t);
                const double want = variant == 2 ? std::min(a, b) : a * b;
                worst = std::max(worst, std::abs(eval(out, 3, 2, t) - want));
            }
            INFO("mode " << int(mode) << " variant " << variant << " keys " << out.times.size());
            REQUIRE(reports.size() == 1);
            REQUIRE(reports[0].fitted == (variant == 1));
            REQUIRE(worst <= (variant == 1 ? 1e-4 : 1e-5));
            REQUIRE(reports[0].maxError <= (variant == 1 ? 1e-4 : 1e-5));
        }
    }
}

TEST_CASE("rig plan errors name the JSON pointer", "[rig]") {
    RigOperations ops;
    ops.enabled = true, ops.file = "rig.json";
    ops.targetPointers = {"/targets/0", "/targets/1", "/targets/2"};
    auto msg = [&](const std::vector<TargetInput>& t) {
        auto p = makePlan(t, ops);
        REQUIRE_FALSE(p);
        return p.error().message;
    };
    REQUIRE_THAT(msg({{"smile", "a"}, {"smile@1.5", "b"}}), Catch::StartsWith("/targets/1: ") && Catch::Contains("not inside (0, 1)"));
    REQUIRE_THAT(msg({{"smile", "a"}, {"smile@0.5", "b"}, {"smile@0.50", "c"}}),
                 Catch::StartsWith("/targets/2: ") && Catch::Contains("duplicates 'smile@0.5'"));
    REQUIRE_THAT(msg({{"smile@0.5", "b"}}), Catch::StartsWith("/targets/0: ") && Catch::Contains("unknown target 'smile'"));
    ops.mirrors = {MirrorOp{"a", "b", 0, 0, 0, false, "/operations/0/mirror"},
                   MirrorOp{"b", "a", 0, 0, 0, false, "/operations/1/mirror"}};
    REQUIRE_THAT(msg({{"x", "x.obj"}}), Catch::Contains("cycle of derived targets"));
    ops.mirrors = {MirrorOp{"nope", "b", 0, 0, 0, false, "/operations/0/mirror"}};
    REQUIRE_THAT(msg({{"x", "x.obj"}}), Catch::StartsWith("/operations/0/mirror/from: unknown target 'nope'"));
    ops.mirrors.clear();
    ops.correctives = {CorrectiveOp{"fix", {"x"}, false, 1e-4, "/operations/0/corrective"}};
    REQUIRE_THAT(msg({{"x", "x.obj"}, {"fix", "f.obj"}}),
                 Catch::StartsWith("/operations/0/corrective/drivers: ") && Catch::Contains("at least 2"));
}

TEST_CASE("rig files: schema errors carry the pointer; a build's rig file reads back the same", "[rig]") {
    auto bad = parseRigText(R"({"neutral": "n.obj", "operations": [{"split": {"from": "a", "into": ["b"]}}]})",
                            "dir/rig.json");
    REQUIRE_FALSE(bad);
    REQUIRE(bad.error().file == "dir/rig.json");
    REQUIRE_THAT(bad.error().message, Catch::StartsWith("/operations/0/split/into: does not match the rig schema"));
    auto ok = parseRigText(R"({"neutral": "n.obj", "targets": ["t/smile.obj", {"name": "smile@0.5", "path": "h.obj"}],
        "options": {"scale": 0.01, "sparse": "never"}, "animation": {"frames": 12, "interpolation": "hermite"},
        "operations": [{"mirror": {"from": "smile", "to": "smile_R", "unmatched": "zero"}},
                       {"split": {"from": "smile_R", "into": ["a", "b"], "falloff": 0.02}}]})",
                           "dir/rig.json");
    REQUIRE(ok);
    const BuildFileOptions& o = ok.value();
    REQUIRE(o.neutral == "dir/n.obj");
    REQUIRE(o.targets.size() == 2);
    REQUIRE(o.targets[0].name == "smile");
    REQUIRE(o.targets[0].path == "dir/t/smile.obj");
    REQUIRE(o.build.scale == 0.01f);
    REQUIRE(o.build.sparse == SparseMode::Never);
    REQUIRE(o.clips.animation.frames == 12);
    REQUIRE(o.rig.mirrors.size() == 1);
    REQUIRE(o.rig.mirrors[0].zeroUnmatched);
    REQUIRE(o.rig.splits[0].falloff == 0.02);
    auto text = rigFileText(o, "dir/rig.json");
    REQUIRE(text);
    auto again = parseRigText(text.value(), "dir/rig.json");
    REQUIRE(again);
    REQUIRE(again.value().targets[1].name == "smile@0.5");
    REQUIRE(again.value().targets[1].path == "dir/h.obj");
    REQUIRE(rigFileText(again.value(), "dir/rig.json").value() == text.value());
}

TEST_CASE("the embedded rig schema is schema/rig.schema.json, and the sample rig reads and plans", "[rig]") {
    const std::filesystem::path root = fixtures::kSourceDir;
    auto text = readInputText((root / "schema" / "rig.schema.json").string(), 1 << 20);
    REQUIRE(text);
    CHECK(std::string(rigSchemaText()) == text.value());
    auto rig = loadRigFile((root / "samples" / "rigs" / "head.rig.json").string());
    REQUIRE(rig);
    auto plan = makePlan(rig.value().targets, rig.value().rig);
    REQUIRE(plan);
    CHECK(plan.value().outputs.size() == 14);
}

TEST_CASE("rig plan: a derived target at most 64 chained operations from its file; many operations plan linearly", "[rig]") {
    RigOperations ops;
    ops.enabled = true, ops.file = "rig.json";
    auto chain = [&](size_t n) {
        ops.splits.clear();
        std::string from = "smile";
        for (size_t i = 0; i < n; ++i) {
            SplitOp op;
            op.from = from, op.into[0] = "s" + std::to_string(i) + "_L", op.into[1] = "s" + std::to_string(i) + "_R";
            op.pointer = "/operations/" + std::to_string(i) + "/split";
            ops.splits.push_back(op);
            from = op.into[0];
        }
        return makePlan({{"smile", "smile.obj"}}, ops);
    };
    REQUIRE(chain(64).ok());
    // 100,000 chained splits overflowed the stack of the graph walk (signal 11).
    for (size_t n : {65, 100000}) {
        auto p = chain(n);
        REQUIRE_FALSE(p);
        CHECK(p.error().kind == ErrorKind::Input);
        CHECK_THAT(p.error().message, Catch::StartsWith("/operations/") && Catch::Contains("more than 64 chained operations"));
    }
    // 20,000 independent splits: every exported half is planned, in order.
    ops.splits.clear();
    std::vector<TargetInput> targets;
    for (size_t i = 0; i < 20000; ++i) {
        const std::string name = "t" + std::to_string(i);
        targets.push_back({name, name + ".obj"});
        SplitOp op;
        op.from = name, op.into[0] = name + "_L", op.into[1] = name + "_R", op.pointer = "/operations/" + std::to_string(i) + "/split";
        ops.splits.push_back(op);
    }
    auto p = makePlan(targets, ops);
    REQUIRE(p.ok());
    REQUIRE(p.value().outputs.size() == 40000);
    CHECK(p.value().outputs[1].name == "t0_R");
    CHECK(p.value().outputs[39999].name == "t19999_R");
}
