// The singular corners of lighting optimisation, each run through the
// optimiser (ADAM Dynamic and the ADAM and L-BFGS baselines), not only the
// radiance: 1/r^2 next to a surface, vanishing gradients at zero power, shadow
// edges, degenerate meshes, extreme scales and powers, ties, failed line
// searches and non-finite gradients.
//
// Every run is checked by expectHealthyRun: no NaN or Inf in the lights, the
// radiance, the objective or the gradient of the result; the best objective
// is no worse than any checkpoint; the run stays within its iteration caps and
// its light budget; every light of the result and the checkpoints is in free
// space and lights a target (directly or through bounces, as the model
// sees it); and the same seed gives bit-identical lights.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dynamic/candidates.h"
#include "dynamic/loop.h"
#include "dynamic/removal.h"
#include "error.h"
#include "free_space.h"
#include "light_grid.h"
#include "objective.h"
#include "scenes.h"
#include "setting_units.h"

namespace lightopt {
namespace {

using test::Mesh;

// Short runs: three effective iterations of 20 ADAM steps, 30 baseline steps.
Settings quickSettings(Method method = Method::Dynamic) {
    Settings settings;
    settings.method = method;
    settings.up = Axis::Z;
    settings.insert_threshold = 0.01;  // the 500 lx tables of scenes.h
    settings.effective_iterations = 3;
    settings.adam_iterations = 20;
    settings.iterations = 30;
    settings.candidate_count = 256;
    return settings;
}

// A 4 x 3 x 2.5 m room with a 500 lx table.
Mesh smallRoom() {
    Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 3, 2.5f}, 6, true, glm::vec3(0.6f));
    test::addTable(mesh, {1.5f, 1.0f, 0.70f}, {2.5f, 2.0f, 0.75f});
    return mesh;
}

// The most evaluations a run may make: the start; per effective iteration the
// insertion, phase 1 (L-BFGS: its first evaluation plus every line-search
// step), phase 2, the checkpoint's evaluation, a merge and a removal, all
// twice when settling.
size_t evaluationCap(const Settings &s) {
    const size_t lbfgs_phase = 1 + size_t(s.lbfgs_iterations) * size_t(s.lbfgs_max_linesearch + 1);
    if (s.method == Method::Adam) return 1 + size_t(s.iterations) + 1;
    if (s.method == Method::Lbfgs)
        return 1 + 1 + size_t(s.iterations) * size_t(s.lbfgs_max_linesearch + 1) + 1;
    const size_t clean_up = (s.settle ? 2 : 1) * (size_t(s.adam_iterations) + 3);
    const size_t iterations = size_t(std::max(s.effective_iterations, 1));
    return 1 + iterations * (1 + lbfgs_phase + clean_up);
}

struct Outcome {
    RunResult result;
    std::vector<LogRow> log;
};

Outcome runOnce(const Scene &scene, const Settings &settings, const LightSet &start,
                const EvaluationFilter &filter) {
    LightOptimization optimization(scene, settings, start);
    optimization.setEvaluationFilter(filter);
    Outcome outcome{optimization.run({}), {}};
    outcome.log = optimization.log();
    return outcome;
}

bool finite(const glm::dvec3 &v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Physical, within the count the method allows, and each in free space
// lighting some target (the check every result and checkpoint passes).
void expectValidLights(const Scene &scene, const LightSet &lights, const Settings &settings,
                       size_t start_count, const std::string &where) {
    LightSet checked = lights;  // validateLights normalises the orientations it checks
    EXPECT_NO_THROW(validateLights(checked)) << where;
    for (const Light &light : lights)
        EXPECT_TRUE(finite(light.position) && std::isfinite(light.power) && finite(light.color)) << where;
    if (settings.method == Method::Dynamic)
        EXPECT_LE(lights.size(), size_t(settings.max_lights)) << where;
    else
        EXPECT_LE(lights.size(), start_count) << where << ": a baseline adds no light";
    const FreeSpace space(scene);
    const Settings resolved = resolveUnits(scene, settings);
    Objective objective(scene, resolved);
    for (const Light &light : lights) {
        EXPECT_TRUE(space.contains(light.position)) << where << ": a light outside free space";
        EXPECT_GE(modelledContribution(light, objective, scene), 1e-6 * resolved.units.radiance)
            << where << ": a light that lights nothing";
    }
}

struct RunChecks {
    // Rows the filter made non-finite on purpose are not held against the log.
    bool log_finite = true;
};

// Runs twice and checks everything listed at the top of this file; returns
// the first run.
Outcome expectHealthyRun(const Scene &scene, const Settings &settings, const LightSet &start = {},
                         const EvaluationFilter &filter = {}, RunChecks checks = {}) {
    SCOPED_TRACE(std::string("method ") + methodName(settings.method));
    const Outcome first = runOnce(scene, settings, start, filter);
    const RunResult &r = first.result;
    EXPECT_FALSE(r.cancelled);

    expectValidLights(scene, r.best.lights, settings, start.size(), "result");
    EXPECT_TRUE(std::isfinite(r.best.phi) && std::isfinite(r.best.penalty) && std::isfinite(r.best.normalized))
        << "phi " << r.best.phi << " penalty " << r.best.penalty << " normalised " << r.best.normalized;
    EXPECT_FALSE(r.checkpoints.empty());
    for (size_t c = 0; c < r.checkpoints.size(); ++c) {
        const Snapshot &checkpoint = r.checkpoints[c];
        expectValidLights(scene, checkpoint.lights, settings, start.size(), "checkpoint " + std::to_string(c));
        EXPECT_TRUE(std::isfinite(checkpoint.total())) << "checkpoint " << c;
        // The result is the best checkpoint, then leveled (dynamic/level.h).
        EXPECT_LE(r.fittedTotal(), checkpoint.total())
            << "the best rose above checkpoint " << c;
    }

    const int iteration_cap = settings.method == Method::Dynamic ? std::max(settings.effective_iterations, 1) : 1;
    EXPECT_LE(r.effective_iterations, iteration_cap);
    EXPECT_LE(first.log.size(), evaluationCap(settings));
    if (checks.log_finite)
        for (const LogRow &row : first.log)
            EXPECT_TRUE(std::isfinite(row.objective) && std::isfinite(row.normalized))
                << "evaluation " << row.evaluation << " phase " << int(row.phase);

    // The result evaluated afresh, every vertex, with its gradient, on the
    // targets the run weighs (free_space.h, reachableGoal).
    const std::unique_ptr<Scene> goal = reachableGoal(scene, settings);
    Objective objective(goal ? *goal : scene, settings);
    const Evaluation fresh = objective.evaluate(r.best.lights, true, true);
    for (size_t v = 0; v < fresh.radiance.size(); ++v)
        if (!finite(fresh.radiance[v])) {
            ADD_FAILURE() << "radiance of vertex " << v << " is not finite";
            break;
        }
    for (size_t l = 0; l < fresh.gradient.size(); ++l) {
        const LightGradient &g = fresh.gradient[l];
        EXPECT_TRUE(finite(g.position) && std::isfinite(g.power) && finite(g.color)) << "gradient of light " << l;
    }
    EXPECT_TRUE(std::isfinite(fresh.phi) && std::isfinite(fresh.phi0));
    EXPECT_DOUBLE_EQ(fresh.phi, r.best.phi) << "the result's objective is not what its lights score";

    const Outcome second = runOnce(scene, settings, start, filter);
    EXPECT_EQ(second.log.size(), first.log.size());
    EXPECT_EQ(second.result.best.phi, r.best.phi);
    EXPECT_EQ(second.result.best.lights.size(), r.best.lights.size());
    for (size_t i = 0; i < std::min(second.result.best.lights.size(), r.best.lights.size()); ++i) {
        EXPECT_EQ(second.result.best.lights[i].position, r.best.lights[i].position) << "light " << i;
        EXPECT_EQ(second.result.best.lights[i].power, r.best.lights[i].power) << "light " << i;
        EXPECT_EQ(second.result.best.lights[i].color, r.best.lights[i].color) << "light " << i;
    }
    return first;
}

// Dynamic from the given lights, and both baselines from them when there are any.
void expectHealthyUnderEveryMethod(const Scene &scene, const LightSet &start, Settings settings = quickSettings()) {
    for (const Method method : {Method::Dynamic, Method::Adam, Method::Lbfgs}) {
        if (method != Method::Dynamic && start.empty()) continue;
        settings.method = method;
        expectHealthyRun(scene, settings, start);
    }
}

Light whiteLight(glm::dvec3 position, double power) { return Light{position, power, glm::dvec3(1.0)}; }

// ---- lights next to surfaces --------------------------------------------

TEST(HardCases, ALightTouchingASurface) {
    const Scene scene = smallRoom().scene();
    // Exactly on a floor vertex (2, 1.5, 0) and exactly on the table top.
    for (const glm::dvec3 position : {glm::dvec3(2.0, 1.5, 0.0), glm::dvec3(2.0, 1.5, 0.75)}) {
        SCOPED_TRACE(position.z);
        expectHealthyUnderEveryMethod(scene, {whiteLight(position, 20.0)});
    }
}

TEST(HardCases, ALightAMillionthOfTheSceneAboveASurface) {
    const Scene scene = smallRoom().scene();
    const double gap = 1e-6 * scene.lengthScale();
    const LightSet start = {whiteLight({2.0, 1.5, 0.75 + gap}, 20.0)};  // over the table's centre
    Objective objective(scene, quickSettings());
    EXPECT_GT(objective.evaluate(start, false).normalized(), 1.0);  // the spot under it is far too bright
    expectHealthyUnderEveryMethod(scene, start);
}

TEST(HardCases, ALightInsideAClosedMeshIsRemovedAndTheRunGoesOn) {
    Mesh mesh = smallRoom();
    mesh.addBox({0.4f, 0.4f, 0.0f}, {1.0f, 1.0f, 0.6f}, 2, false);  // a closed crate
    const Scene scene = mesh.scene();
    const LightSet start = {whiteLight({0.7, 0.7, 0.3}, 30.0)};
    expectHealthyUnderEveryMethod(scene, start);
    const Outcome dynamic = expectHealthyRun(scene, quickSettings(), start);
    for (const Light &light : dynamic.result.best.lights)
        EXPECT_FALSE(light.position.x < 1.0 && light.position.y < 1.0 && light.position.z < 0.6)
            << "the light in the crate survived";
    EXPECT_LT(dynamic.result.best.normalized, 0.5);
}

TEST(HardCases, ALightExactlyOnAShadowEdge) {
    const Scene scene = smallRoom().scene();
    // In the plane of the table top and of its side x = 1.5: the table's edge
    // (1.5, y, 0.75) is the edge of its own shadow, and rays from the light to
    // the top graze it.
    expectHealthyUnderEveryMethod(scene, {whiteLight({1.5, 0.5, 0.75}, 20.0)});
}

// A line search's trial point can be as far as its longest step (LBFGS++
// allows 1e20 of it); the lights of the C ABI are checked, an optimiser's
// trial points are not. Such a light lights nothing, and Embree never sees it.
TEST(HardCases, ALightBeyondTheTraceableRangeLightsNothing) {
    const Scene scene = smallRoom().scene();
    Objective objective(scene, quickSettings());
    const LightSet far = {whiteLight({3e20, 1.5, 2.0}, 20.0), whiteLight({2.0, 1.5, 2.0}, 20.0)};
    const Evaluation both = objective.evaluate(far, true, true);
    const Evaluation near = objective.evaluate({far[1]}, true, true);
    EXPECT_EQ(both.phi, near.phi);
    for (const glm::dvec3 &g : {both.gradient[0].position, both.gradient[0].color})
        EXPECT_EQ(g, glm::dvec3(0.0));
    EXPECT_EQ(both.gradient[0].power, 0.0);
}

// ---- powers and targets -------------------------------------------------

void expectHealthyFromPower(double power) {
    const Scene scene = smallRoom().scene();
    expectHealthyUnderEveryMethod(scene, {whiteLight({2.0, 1.5, 2.0}, power)});
}

TEST(HardCases, PowerZero) { expectHealthyFromPower(0.0); }
TEST(HardCases, PowerOneNanowatt) { expectHealthyFromPower(1e-9); }
TEST(HardCases, PowerOneMegawatt) { expectHealthyFromPower(1e6); }

TEST(HardCases, TargetsSpanningTenDecadesInOneScene) {
    Mesh mesh = smallRoom();
    size_t painted = 0;
    for (size_t v = 0; v < mesh.vertexCount(); ++v) {
        if (mesh.positions[3 * v + 2] != 0.0f) continue;  // the floor
        const float target = std::pow(10.0f, -6.0f + 10.0f * float(painted % 11) / 10.0f);
        for (int k = 0; k < 3; ++k) mesh.target[3 * v + k] = target;
        mesh.weight[v] = 1.0f;
        ++painted;
    }
    ASSERT_GE(painted, 11u);
    const Scene scene = mesh.scene();
    expectHealthyUnderEveryMethod(scene, {whiteLight({2.0, 1.5, 2.0}, 30.0)});
    const Outcome dynamic = expectHealthyRun(scene, quickSettings());
    EXPECT_LT(dynamic.result.best.normalized, 1.0);  // it does light the floor
}

TEST(HardCases, AnAllDarkTarget) {
    Mesh mesh = smallRoom();
    std::fill(mesh.target.begin(), mesh.target.end(), 0.0f);
    std::fill(mesh.weight.begin(), mesh.weight.end(), 1.0f);
    const Scene scene = mesh.scene();
    const LightSet start = gridLights(scene, Axis::Z, 2, 2, 30.0);
    expectHealthyUnderEveryMethod(scene, start);
    // phi_0 = 0: darkness is the optimum and no light may be inserted.
    const Outcome dynamic = expectHealthyRun(scene, quickSettings());
    EXPECT_TRUE(dynamic.result.best.lights.empty());
    EXPECT_EQ(dynamic.result.best.phi, 0.0);
    const Outcome from_grid = expectHealthyRun(scene, quickSettings(), start);
    Objective objective(scene, quickSettings());
    EXPECT_LT(from_grid.result.best.phi, objective.evaluate(start, false).phi);
}

TEST(HardCases, AllWeightsZero) {
    Mesh mesh = smallRoom();
    std::fill(mesh.weight.begin(), mesh.weight.end(), 0.0f);
    const Scene scene = mesh.scene();
    expectHealthyUnderEveryMethod(scene, gridLights(scene, Axis::Z, 2, 2, 30.0));
    const Outcome dynamic = expectHealthyRun(scene, quickSettings());
    EXPECT_TRUE(dynamic.result.best.lights.empty());  // nothing asks for light
    EXPECT_EQ(dynamic.result.best.phi, 0.0);
}

TEST(HardCases, ASingleLitVertex) {
    Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 3, 2.5f}, 6, true, glm::vec3(0.6f));
    // The floor's centre vertex (2, 1.5, 0) alone carries weight.
    size_t lit = mesh.vertexCount();
    for (size_t v = 0; v < mesh.vertexCount(); ++v)
        if (mesh.positions[3 * v] == 2.0f && mesh.positions[3 * v + 1] == 1.5f && mesh.positions[3 * v + 2] == 0.0f)
            lit = v;
    ASSERT_LT(lit, mesh.vertexCount());
    for (int k = 0; k < 3; ++k) mesh.target[3 * lit + k] = 0.2f;
    mesh.weight[lit] = 1.0f;
    const Scene scene = mesh.scene();
    expectHealthyUnderEveryMethod(scene, {whiteLight({1.0, 1.0, 2.0}, 10.0)});
    const Outcome dynamic = expectHealthyRun(scene, quickSettings());
    ASSERT_FALSE(dynamic.result.best.lights.empty());
    EXPECT_LT(dynamic.result.best.normalized, 0.05);
}

// ---- scale ----------------------------------------------------------------

// The same room scaled by s = 1e-3 (4 mm across), 1 and 1e4 (40 km).
// Radiance L ~ P / r^2 is unchanged when every length goes with s and every
// power with s^2, so the problem is similar when the settings follow:
//  - with s: adam.step and lbfgs.step (their position parts are metres; their
//    power parts are sqrt(W), as P ~ u^2, see optim/parameter_space.h),
//    merge.range, penalty.falloff;
//  - with s^2: insert.power, merge.threshold, the grid's and the start
//    lights' power;
//  - unchanged: insert.threshold (a radiance), candidates.distance_factor,
//    penalty.height, and the tolerances, which act on the normalised
//    objective in units of the step (lbfgs.epsilon, lbfgs.delta,
//    adam.epsilon) or are dimensionless (remove.stuck_gradient);
//  - penalty.power would go with 1/s^2 (not used here).
// Inside the library every tolerance is relative to the scene (lengthScale)
// or to the step; this test is what found that ADAM's epsilon was not.
TEST(HardCases, ScaledRoomsGiveTheSameNormalisedResult) {
    struct Scaled {
        double s;
        Outcome outcome;
    };
    std::vector<Scaled> runs;
    for (const double s : {1e-3, 1.0, 1e4}) {
        Mesh mesh = smallRoom();
        mesh.scale(float(s));
        const Scene scene = mesh.scene();
        Settings settings = quickSettings();
        settings.preset = Preset::Thesis;  // absolute numbers, scaled here by hand
        settings.adam_step *= s;
        settings.lbfgs_step *= s;
        settings.merge_range *= s;
        settings.insert_power *= s * s;
        settings.merge_threshold *= s * s;
        settings.light_clearance *= s;
        // Not at y = 1: with the floor vertices there, its shadow rays would
        // run inside the plane of the table's side, where a ray tracer's
        // answer is rounding and changes with the scale (indirect light
        // makes those unweighted vertices count).
        const LightSet start = {whiteLight(glm::dvec3(1.013, 1.027, 2.0) * s, 20.0 * s * s)};
        SCOPED_TRACE(s);
        runs.push_back({s, expectHealthyRun(scene, settings, start)});
    }
    const Scaled &reference = runs[1];
    for (const Scaled &run : runs) {
        SCOPED_TRACE(run.s);
        const RunResult &r = run.outcome.result;
        const RunResult &ref = reference.outcome.result;
        EXPECT_NEAR(r.best.normalized, ref.best.normalized, 1e-3 * ref.best.normalized);
        ASSERT_EQ(r.best.lights.size(), ref.best.lights.size());
        for (size_t i = 0; i < r.best.lights.size(); ++i) {
            EXPECT_LT(glm::distance(r.best.lights[i].position / run.s, ref.best.lights[i].position), 1e-3);
            EXPECT_NEAR(r.best.lights[i].power / (run.s * run.s), ref.best.lights[i].power,
                        1e-3 * ref.best.lights[i].power);
        }
        EXPECT_EQ(run.outcome.log.size(), reference.outcome.log.size());
    }
}

// ---- degenerate geometry --------------------------------------------------

TEST(HardCases, ZeroAreaTriangles) {
    Mesh mesh = smallRoom();
    const uint32_t first = uint32_t(mesh.vertexCount());
    // Three collinear vertices over the table, and triangles that repeat an index.
    for (const float x : {1.8f, 2.0f, 2.2f}) {
        mesh.positions.insert(mesh.positions.end(), {x, 1.5f, 1.2f});
        mesh.normals.insert(mesh.normals.end(), {0, 0, 0});
        mesh.albedo.insert(mesh.albedo.end(), {0.5f, 0.5f, 0.5f});
        mesh.target.insert(mesh.target.end(), {0.1f, 0.1f, 0.1f});
        mesh.weight.push_back(1.0f);
    }
    mesh.triangles.insert(mesh.triangles.end(), {first, first + 1, first + 2, first, first, first + 1, 0, 0, 0});
    const Scene scene = mesh.scene();
    for (uint32_t v = first; v < first + 3; ++v) EXPECT_EQ(scene.area()[v], 0.0);
    expectHealthyUnderEveryMethod(scene, {whiteLight({2.0, 1.5, 2.0}, 20.0)});
}

TEST(HardCases, DuplicateVertices) {
    Mesh mesh = smallRoom();
    // A second, coincident copy of the table top with its own vertices.
    mesh.addGrid({1.5f, 1.0f, 0.75f}, {1.0f, 0, 0}, {0, 1.0f, 0}, 8, 8, glm::vec3(0.7f),
                 glm::vec3(test::kTableTarget), 1.0f);
    expectHealthyUnderEveryMethod(mesh.scene(), {whiteLight({2.0, 1.5, 2.0}, 20.0)});
}

TEST(HardCases, FlippedAndZeroNormals) {
    for (const float factor : {-1.0f, 0.0f}) {
        SCOPED_TRACE(factor);
        Mesh mesh = smallRoom();
        for (float &n : mesh.normals) n *= factor;  // flipped: the table top faces down
        const Scene scene = mesh.scene();
        expectHealthyUnderEveryMethod(scene, {whiteLight({2.0, 1.5, 2.0}, 20.0)});
        if (factor == 0.0f) {  // derived from the faces: as good as given
            const Outcome dynamic = expectHealthyRun(scene, quickSettings());
            EXPECT_LT(dynamic.result.best.normalized, 0.2);
        }
    }
}

TEST(HardCases, ANonManifoldMesh) {
    Mesh mesh = smallRoom();
    // Three fins sharing one edge (x = 1, y = 1.5, 0 <= z <= 1): the edge has
    // six faces, none of them a manifold neighbour.
    const uint32_t a = uint32_t(mesh.vertexCount());
    const float fin[5][3] = {{1, 1.5f, 0}, {1, 1.5f, 1}, {1.5f, 1.5f, 0.5f}, {0.6f, 1.9f, 0.5f}, {0.6f, 1.1f, 0.5f}};
    for (const auto &p : fin) {
        mesh.positions.insert(mesh.positions.end(), {p[0], p[1], p[2]});
        mesh.albedo.insert(mesh.albedo.end(), {0.5f, 0.5f, 0.5f});
        mesh.target.insert(mesh.target.end(), {0.1f, 0.1f, 0.1f});
        mesh.weight.push_back(1.0f);
    }
    mesh.normals.clear();  // derived
    mesh.triangles.insert(mesh.triangles.end(), {a, a + 1, a + 2, a, a + 1, a + 3, a, a + 1, a + 4,
                                                 a + 1, a, a + 2});  // and one face twice, reversed
    expectHealthyUnderEveryMethod(mesh.scene(), {whiteLight({2.0, 1.5, 2.0}, 20.0)});
}

TEST(HardCases, AMeshWithOneTriangle) {
    Mesh mesh;
    mesh.positions = {0, 0, 0, 2, 0, 0, 0, 2, 0};
    mesh.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    mesh.albedo.assign(9, 0.5f);
    mesh.target.assign(9, 0.1f);
    mesh.weight.assign(3, 1.0f);
    mesh.triangles = {0, 1, 2};
    const Scene scene = mesh.scene();
    expectHealthyUnderEveryMethod(scene, {whiteLight({0.5, 0.5, 1.0}, 5.0)});
    // A flat scene has no box to leave upwards: its lights must survive.
    const Outcome dynamic = expectHealthyRun(scene, quickSettings());
    ASSERT_FALSE(dynamic.result.best.lights.empty());
    EXPECT_LT(dynamic.result.best.normalized, 0.5);
}

// ---- many lights, many ties -----------------------------------------------

TEST(HardCases, AThousandLights) {
    const Scene scene = smallRoom().scene();
    const LightSet start = gridLights(scene, Axis::Z, 40, 25, 0.05);
    Settings settings = quickSettings();
    settings.iterations = 10;
    settings.adam_iterations = 10;
    settings.lbfgs_iterations = 2;
    settings.effective_iterations = 2;
    settings.max_lights = 1000;
    expectHealthyUnderEveryMethod(scene, start, settings);
    // A run that starts full cannot insert; it still optimises and cleans up.
    const Outcome full = expectHealthyRun(scene, settings, start);
    EXPECT_GT(full.log.size(), size_t(settings.adam_iterations));
    EXPECT_EQ(full.result.checkpoints.size(), 2u);  // the start and the plain ADAM's
    // More start lights than the budget is an error that says so.
    settings.max_lights = 999;
    try {
        LightOptimization too_many(scene, settings, start);
        ADD_FAILURE() << "1000 start lights were accepted with max_lights = 999";
    } catch (const Error &error) {
        EXPECT_EQ(std::string(error.what()),
                  "the run starts with 1000 lights, more than max_lights = 999");
    }
}

TEST(HardCases, EqualDeltasInADarkRoomAreBrokenByVertexIndex) {
    Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 3, 2.5f}, 6, true, glm::vec3(0.6f));
    mesh.addGrid({0.5f, 0.5f, 0.01f}, {3, 0, 0}, {0, 2, 0}, 20, 20, glm::vec3(0.6f), glm::vec3(0.1f), 1.0f);
    const Scene scene = mesh.scene();
    Settings settings = quickSettings();
    settings.candidate_count = 16;  // far fewer than the 441 tied vertices
    Random random(settings.seed);
    const CandidateSearch search =
        findCandidates(scene, std::vector<glm::dvec3>(scene.vertexCount()), settings, random);
    ASSERT_EQ(search.candidates.size(), 16u);
    const uint32_t first_tied = 6 * 49;  // the painted grid follows the room's six faces
    for (size_t i = 0; i < search.candidates.size(); ++i) {
        EXPECT_EQ(search.candidates[i].vertex, first_tied + i);
        EXPECT_EQ(search.candidates[i].delta, search.candidates[0].delta);
    }
    for (const Selection selection : {Selection::Roulette, Selection::Best}) {
        settings.selection = selection;
        const Outcome outcome = expectHealthyRun(scene, settings);
        EXPECT_LT(outcome.result.best.normalized, 1.0);
    }
}

// ---- failures inside a run ---------------------------------------------------

// Every L-BFGS evaluation away from the point its minimisation started at
// scores +inf: each line search fails (LBFGS++ throws), a restart from the
// best point (the start) fails alike and gains nothing, so L-BFGS gives up.
// Phase 1 must end with the light as inserted and phase 2 must go on; the
// baseline must hand back its start.
TEST(HardCases, AFailedLineSearchInsideARun) {
    const Scene scene = smallRoom().scene();
    const Settings settings = quickSettings();
    // Per unbroken stretch of L-BFGS evaluations (one minimisation, then the
    // baseline's final evaluation): the first one's objective is the start's.
    auto make_filter = [](int &lbfgs_evaluations) {
        return [&lbfgs_evaluations, first = 0.0, stretch = 0](Evaluation &e, lo_phase phase) mutable {
            stretch = phase == LO_PHASE_LBFGS ? stretch + 1 : 0;
            if (phase != LO_PHASE_LBFGS) return;
            ++lbfgs_evaluations;
            if (stretch == 1) first = e.phi;
            else if (e.phi != first) e.phi = std::numeric_limits<double>::infinity();
        };
    };
    int lbfgs_evaluations = 0;
    const Outcome outcome = expectHealthyRun(scene, settings, {}, make_filter(lbfgs_evaluations), {false});
    const RunResult &r = outcome.result;
    ASSERT_EQ(r.effective_iterations, settings.effective_iterations);
    for (const IterationEvents &e : r.events) {
        EXPECT_NEAR(e.phase1_power, e.inserted_power, 1e-9 * e.inserted_power) << "iteration " << e.iteration;
        EXPECT_NE(e.lbfgs_stop.find("line search failed"), std::string::npos) << e.lbfgs_stop;
    }
    // At most the first try and one restart per phase 1, each its first
    // evaluation and its line search's steps (the filter counted both runs).
    EXPECT_LE(lbfgs_evaluations, 2 * r.effective_iterations * 2 * (1 + settings.lbfgs_max_linesearch));
    // After every phase 1 comes phase 2, and the run lights the table.
    for (size_t i = 1; i < outcome.log.size(); ++i)
        if (outcome.log[i - 1].phase == LO_PHASE_LBFGS && outcome.log[i].phase != LO_PHASE_LBFGS)
            EXPECT_EQ(outcome.log[i].phase, LO_PHASE_ADAM);
    EXPECT_LT(r.best.normalized, 0.5);

    int baseline_evaluations = 0;
    Settings fitted = quickSettings(Method::Lbfgs);
    fitted.level = Level::Off;  // the power L-BFGS leaves, not the leveled one
    const Outcome baseline = expectHealthyRun(scene, fitted, {whiteLight({2.0, 1.5, 2.0}, 3.0)},
                                              make_filter(baseline_evaluations), {false});
    EXPECT_LE(baseline_evaluations, 2 * (2 * (1 + settings.lbfgs_max_linesearch) + 1));
    EXPECT_NEAR(baseline.result.best.lights[0].power, 3.0, 1e-12);  // the start is the best it saw
}

// Every fifth evaluation hands the optimiser a NaN and an infinite derivative.
TEST(HardCases, AnInjectedNonFiniteGradientInsideARun) {
    const Scene scene = smallRoom().scene();
    const EvaluationFilter filter = [count = 0](Evaluation &e, lo_phase) mutable {
        if (++count % 5 != 0 || e.gradient.empty()) return;
        e.gradient[0].position.x = std::numeric_limits<double>::quiet_NaN();
        e.gradient[0].power = std::numeric_limits<double>::infinity();
    };
    const LightSet start = {whiteLight({1.0, 1.0, 2.0}, 10.0)};
    for (const Method method : {Method::Dynamic, Method::Adam, Method::Lbfgs}) {
        const Outcome outcome = expectHealthyRun(scene, quickSettings(method), start, filter);
        EXPECT_LT(outcome.result.best.normalized, 0.5) << methodName(method);
    }
}

}  // namespace
}  // namespace lightopt
