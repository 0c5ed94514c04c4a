// Indirect light: the bounces against closed forms, the adjoint against its
// definition and against finite differences, and determinism.
#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "finite_differences.h"
#include "mesh_builder.h"
#include "objective.h"
#include "radiance/source_average.h"

namespace lightopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

Settings bounces(int count) {
    Settings settings;
    settings.indirect = Toggle::On;
    settings.indirect_bounces = count;
    return settings;
}

// A closed room seen from inside with a floating block: every kind of
// transport (wall to wall, wall to block, block to wall, shadows between).
test::Mesh roomWithABlock(glm::vec3 albedo = {0.7f, 0.5f, 0.3f}) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 3, 2.5f}, 6, true, albedo);
    mesh.addBox({1.5f, 1.0f, 0.6f}, {2.5f, 2.0f, 1.2f}, 3, false, {0.4f, 0.6f, 0.8f});
    mesh.paintTarget({-0.01f, -0.01f, -0.01f}, {4.01f, 3.01f, 0.01f}, {0.05f, 0.04f, 0.03f});
    return mesh;
}

std::vector<glm::dvec3> randomField(size_t count, uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<glm::dvec3> field(count);
    for (glm::dvec3 &x : field) x = {unit(random), unit(random), unit(random)};
    return field;
}

double dot(const std::vector<glm::dvec3> &a, const std::vector<glm::dvec3> &b) {
    double sum = 0.0;
    for (size_t v = 0; v < a.size(); ++v) sum += glm::dot(a[v], b[v]);
    return sum;
}

TEST(Indirect, PullBackIsTheExactTransposeOfTheBounces) {
    const Scene scene = roomWithABlock().scene();
    const auto transport = std::make_shared<const Transport>(scene.geometry(), 32, 8);
    const IndirectLighting indirect(scene, transport, 5);
    const std::vector<glm::dvec3> x = randomField(scene.vertexCount(), 1);
    const std::vector<glm::dvec3> y = randomField(scene.vertexCount(), 2);
    std::vector<glm::dvec3> ax = x, aty = y;
    indirect.addBounces(ax);
    indirect.pullBack(aty);
    // <y, A x> = <A^T y, x> for the linear map A of the bounces.
    const double left = dot(y, ax), right = dot(aty, x);
    EXPECT_NEAR(left, right, 1e-12 * (std::abs(left) + dot(x, x)));
    EXPECT_GT(std::abs(left - dot(y, x)), 1e-3 * std::abs(left));  // the bounces did something
}

TEST(Indirect, GradientMatchesFiniteDifferencesWithBounces) {
    // A bare convex room: no light inside it casts a shadow, so the
    // objective is smooth in every parameter, bounces included.
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 3, 2.5f}, 8, true, {0.7f, 0.5f, 0.3f});
    mesh.paintTarget({-0.01f, -0.01f, -0.01f}, {4.01f, 3.01f, 0.01f}, {0.05f, 0.04f, 0.03f});
    mesh.paintTarget({3.99f, -0.01f, -0.01f}, {4.01f, 3.01f, 2.51f}, {0.02f, 0.03f, 0.04f});
    const Scene scene = mesh.scene();
    const LightSet lights = {Light{{1.2, 1.1, 2.0}, 25.0, {1.0, 0.8, 0.6}},
                             Light{{3.5, 2.2, 0.4}, 9.0, {0.5, 0.9, 1.0}}};
    test::expectGradientMatchesFiniteDifferences(scene, bounces(4), lights, 1e-5);
}

TEST(Indirect, GradientMatchesFiniteDifferencesAwayFromShadowEdges) {
    const Scene scene = roomWithABlock().scene();
    // Power and colour never move a shadow edge; a step of 1e-6 m carries
    // none across a vertex of these coarse grids.
    const LightSet lights = {Light{{0.9, 0.7, 2.1}, 20.0, {1.0, 0.7, 0.4}}};
    test::expectGradientMatchesFiniteDifferences(scene, bounces(3), lights, 1e-5);
}

Settings withGatherCuts(Settings settings, int cuts) {
    settings.indirect_gather_cuts = cuts;
    return settings;
}

Settings withSourceAverage(Settings settings, bool on) {
    settings.indirect_source_average = on;
    return settings;
}

TEST(Indirect, PullBackIsTheExactTransposeWithGatherPoints) {
    const Scene scene = roomWithABlock().scene();
    const auto transport = std::make_shared<const Transport>(scene.geometry(), 32, 8, RowSet{}, BuildProgress{}, 3);
    ASSERT_NE(transport->points(), nullptr);
    const size_t points = transport->points()->corners.size();
    ASSERT_GT(points, scene.vertexCount());
    const IndirectLighting indirect(scene, transport, 5);
    // The map (L_direct, E) -> L; its transpose y -> (dphi/dL_direct, dphi/dE).
    const std::vector<glm::dvec3> x = randomField(scene.vertexCount(), 1);
    std::vector<glm::dvec3> e = randomField(points, 3);
    std::fill(e.begin(), e.begin() + std::ptrdiff_t(scene.vertexCount()), glm::dvec3(0.0));  // not read
    const std::vector<glm::dvec3> y = randomField(scene.vertexCount(), 2);
    std::vector<glm::dvec3> ax = x, aty = y, ate;
    indirect.addBounces(ax, e);
    indirect.pullBack(aty, &ate);
    const double left = dot(y, ax), right = dot(aty, x) + dot(ate, e);
    EXPECT_NEAR(left, right, 1e-12 * (std::abs(left) + dot(x, x) + dot(e, e)));
    EXPECT_GT(std::abs(dot(ate, e)), 1e-3 * std::abs(left));  // the points' light counts
}

TEST(Indirect, GradientMatchesFiniteDifferencesWithGatherPoints) {
    const Scene scene = roomWithABlock().scene();
    const LightSet lights = {Light{{0.9, 0.7, 2.1}, 20.0, {1.0, 0.7, 0.4}}};
    test::expectGradientMatchesFiniteDifferences(scene, withGatherCuts(bounces(3), 3), lights, 1e-5);
}

// The indirect light of an 8 x 8 floor 2 m square under a ceiling of
// ceiling_cells x ceiling_cells cells 1 m above it, lit by one lamp, under
// settings (one bounce), per floor vertex (red channel).
std::vector<double> floorIndirect(int ceiling_cells, const Settings &settings, const glm::dvec3 &lamp) {
    test::Mesh mesh;
    mesh.addGrid({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 8, 8, glm::vec3(0.5f), glm::vec3(0.1f), 1.0f);  // up
    const size_t floor = mesh.vertexCount();
    mesh.addGrid({-1, -1, 1}, {0, 2, 0}, {2, 0, 0}, ceiling_cells, ceiling_cells, glm::vec3(0.8f),
                 glm::vec3(0.0f), 0.0f);  // down
    const Scene scene = mesh.scene();
    const LightSet lights = {Light{lamp, 20.0, {1, 1, 1}}};
    Settings direct_only;
    direct_only.indirect = Toggle::Off;
    const auto all = Objective(scene, settings).evaluate(lights, false).radiance;
    const auto direct = Objective(scene, direct_only).evaluate(lights, false).radiance;
    std::vector<double> out;
    for (size_t v = 0; v < floor; ++v) out.push_back(all[v].x - direct[v].x);
    return out;
}

// sum |test - reference| / sum reference.
double relativeError(const std::vector<double> &test, const std::vector<double> &reference) {
    double difference = 0.0, total = 0.0;
    for (size_t v = 0; v < test.size(); ++v) {
        difference += std::abs(test[v] - reference[v]);
        total += reference[v];
    }
    return difference / total;
}

// A lamp 0.3 m under the middle of a 2 m square ceiling of one quad: its hot
// spot lies between the ceiling's vertices, which see little of it. The floor
// below gathers it: the gather's points bring it within a third of the old
// error of the vertices alone, against the same ceiling cut 32 times per side.
// The bounces start from the vertices' own direct light (no source average).
TEST(Indirect, GatherPointsSeeAHotSpotBetweenTheVertices) {
    const glm::dvec3 lamp(0.1, -0.05, 0.7);
    auto at = [&](int ceiling_cells, int cuts) {
        return floorIndirect(ceiling_cells, withSourceAverage(withGatherCuts(bounces(1), cuts), false), lamp);
    };
    const std::vector<double> reference = at(32, 1);
    const double vertices = relativeError(at(1, 1), reference), points = relativeError(at(1, 4), reference);
    EXPECT_GT(vertices, 0.3);
    EXPECT_LT(points, vertices / 3.0) << "vertices alone " << vertices;
}

TEST(Indirect, PullBackIsTheExactTransposeWithASourceAverage) {
    const Scene scene = roomWithABlock().scene();
    const auto transport = std::make_shared<const Transport>(scene.geometry(), 32, 8);
    const auto source = std::make_shared<const SourceAverage>(scene.geometry());
    const size_t points = source->points().corners.size();
    ASSERT_GT(points, scene.vertexCount());
    const IndirectLighting indirect(scene, transport, 5, RowSet{}, source);
    // The map (L_direct, E) -> L; its transpose y -> (dphi/dL_direct, dphi/dE).
    const std::vector<glm::dvec3> x = randomField(scene.vertexCount(), 1);
    std::vector<glm::dvec3> e = randomField(points, 3);
    std::fill(e.begin(), e.begin() + std::ptrdiff_t(scene.vertexCount()), glm::dvec3(0.0));  // not read
    const std::vector<glm::dvec3> y = randomField(scene.vertexCount(), 2);
    std::vector<glm::dvec3> ax = x, aty = y, ate;
    indirect.addBounces(ax, {}, e);
    indirect.pullBack(aty, nullptr, &ate);
    const double left = dot(y, ax), right = dot(aty, x) + dot(ate, e);
    EXPECT_NEAR(left, right, 1e-12 * (std::abs(left) + dot(x, x) + dot(e, e)));
    EXPECT_GT(std::abs(dot(ate, e)), 1e-3 * std::abs(left));  // the points' light counts
}

// The average is a projection that keeps the surface's power: the vertices'
// averages weighted by their areas sum to each triangle's light integrated
// by the corners-and-centroid rule (A/12 per corner, 3A/4 at the centroid).
TEST(Indirect, ASourceAverageKeepsTheLightTheSurfaceReceives) {
    const Scene scene = roomWithABlock().scene();
    const SourceAverage source(scene.geometry());
    const TargetSampling &points = source.points();
    const size_t n = scene.vertexCount();
    ASSERT_EQ(points.corners.size(), n + scene.geometry().triangleCount());
    std::vector<glm::dvec3> e = randomField(points.corners.size(), 5);
    for (glm::dvec3 &x : e) x = glm::abs(x);
    const std::vector<glm::dvec3> vertex_direct(e.begin(), e.begin() + std::ptrdiff_t(n));
    std::vector<glm::dvec3> s = source.average(vertex_direct, e);
    glm::dvec3 averaged(0.0), received(0.0);
    for (size_t v = 0; v < n; ++v) averaged += scene.geometry().area()[v] * s[v];
    for (size_t t = 0; t < scene.geometry().triangleCount(); ++t) {
        const glm::uvec3 &tri = scene.geometry().triangles()[t];
        const glm::dvec3 a = scene.positions()[tri.x], b = scene.positions()[tri.y], c = scene.positions()[tri.z];
        const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
        received += area / 12.0 * (e[tri.x] + e[tri.y] + e[tri.z]) + 0.75 * area * e[n + t];
    }
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(averaged[k], received[k], 1e-9 * received[k]);
    // A constant light averages to itself.
    s = source.average(std::vector<glm::dvec3>(n, glm::dvec3(2.0)), std::vector<glm::dvec3>(e.size(), glm::dvec3(2.0)));
    for (const glm::dvec3 &x : s) ASSERT_NEAR(x.y, 2.0, 1e-12);
}

TEST(Indirect, GradientMatchesFiniteDifferencesWithASourceAverage) {
    const Scene scene = roomWithABlock().scene();
    const LightSet lights = {Light{{0.9, 0.7, 2.1}, 20.0, {1.0, 0.7, 0.4}}};
    test::expectGradientMatchesFiniteDifferences(scene, withSourceAverage(bounces(3), true), lights, 1e-5);
}

// A lamp 0.1 m under a vertex of a coarse ceiling (0.5 m cells): read at the
// vertices, its hot spot is spread over the four cells around, and the floor
// below gathers several times the light the ceiling reflects; averaged, the
// source brings the floor's indirect light within a fifth of that error,
// against a ceiling of 128 x 128 cells.
TEST(Indirect, ASourceAverageKeepsAHotSpotUnderAVertexToItsPower) {
    const glm::dvec3 lamp(0.0, 0.0, 0.9);
    auto at = [&](int ceiling_cells, bool average) {
        return floorIndirect(ceiling_cells, withSourceAverage(bounces(1), average), lamp);
    };
    const std::vector<double> reference = at(128, false);
    const double vertices = relativeError(at(4, false), reference), averaged = relativeError(at(4, true), reference);
    EXPECT_GT(vertices, 0.5);
    EXPECT_LT(averaged, vertices / 5.0) << "vertices alone " << vertices;
}

// In a closed room seen from inside, every ray hits the lit side of a wall,
// so T 1 = 1 and a uniform radiance c comes back as c sum_b a^b.
TEST(Indirect, AClosedBoxSumsTheGeometricSeries) {
    const double a = 0.6f;  // as the scene stores it
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {3, 2, 2.5f}, 8, true, glm::vec3(float(a)));
    const Scene scene = mesh.scene();
    const auto transport = std::make_shared<const Transport>(scene.geometry(), 64, 16);
    const int count = 7;
    const IndirectLighting indirect(scene, transport, count);
    std::vector<glm::dvec3> radiance(scene.vertexCount(), glm::dvec3(0.25));
    indirect.addBounces(radiance);
    const double series = 0.25 * (1.0 - std::pow(a, count + 1)) / (1.0 - a);
    for (const glm::dvec3 &l : radiance)
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(l[k], series, 1e-12 * series);

    // The plan's bounds are the same powers, so its bound is exactly the tail
    // a^{B+1} / (1 - a), and B is the first to bring it within tolerance.
    const double tolerance = 0.01;
    const BounceBounds bounds = boundBounces(scene, *transport, 64, tolerance);
    for (int b = 0; b <= bounds.bounces() + 1; ++b)
        EXPECT_NEAR(bounds.norm(b), std::pow(a, b), 1e-12);
    const int expected = int(std::ceil(std::log(tolerance * (1.0 - a)) / std::log(a))) - 1;
    EXPECT_EQ(bounds.bounces(), expected);
    EXPECT_NEAR(bounds.tail(), std::pow(a, expected + 1) / (1.0 - a), 1e-12);
    EXPECT_GT(std::pow(a, expected) / (1.0 - a), tolerance);
}

// The form factor from a point to a parallel rectangle of sides a, b whose
// corner lies straight above it at height h (the standard closed form).
double cornerFormFactor(double a, double b, double h) {
    const double x = a / h, y = b / h;
    const double sx = std::sqrt(1.0 + x * x), sy = std::sqrt(1.0 + y * y);
    return (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2.0 * kPi);
}

// A point below the square [-s, s]^2 at height h: four corner rectangles.
double squareFormFactor(double px, double py, double s, double h) {
    double f = 0.0;
    for (const double a : {s - px, s + px})
        for (const double b : {s - py, s + py}) f += cornerFormFactor(a, b, h);
    return f;
}

// Two parallel squares facing each other, nothing else: with the upper one
// at radiance 1, one bounce gives each lower vertex rho times its form
// factor to the upper square, whatever the one-vertex spreading picks.
TEST(Indirect, TwoFacingSquaresMatchTheFormFactor) {
    const float s = 1.0f, h = 0.8f;
    const double rho = 0.5;
    test::Mesh mesh;
    mesh.addGrid({-s, -s, 0}, {2 * s, 0, 0}, {0, 2 * s, 0}, 16, 16, glm::vec3(float(rho)));  // up
    const size_t lower = mesh.vertexCount();  // vertices of the lower square
    mesh.addGrid({-s, -s, h}, {0, 2 * s, 0}, {2 * s, 0, 0}, 16, 16, glm::vec3(0.5f));  // down
    const Scene scene = mesh.scene();
    const int samples = 256;
    const auto transport = std::make_shared<const Transport>(scene.geometry(), samples, samples);
    const IndirectLighting indirect(scene, transport, 1);
    std::vector<glm::dvec3> radiance(scene.vertexCount(), glm::dvec3(0.0));
    for (size_t v = lower; v < scene.vertexCount(); ++v) radiance[v] = glm::dvec3(1.0);  // upper
    indirect.addBounces(radiance);
    double error = 0.0, variance = 0.0;
    for (size_t v = 0; v < lower; ++v) {
        const glm::vec3 p = scene.positions()[v];
        const double exact = squareFormFactor(p.x, p.y, s, h);
        error += radiance[v].x / rho - exact;
        variance += exact * (1.0 - exact) / samples;  // independent samples; stratified do better
    }
    const double mean_error = error / double(lower);
    const double sigma = std::sqrt(variance) / double(lower);
    EXPECT_LT(std::abs(mean_error), 4.0 * sigma) << "sigma " << sigma;
}

// Only the floor under a plate is weighted, and the plate hides the light
// from it: all its light comes from the unweighted walls, so their direct
// light must be computed too.
TEST(Indirect, UnweightedWallsLightTheWeightedVertices) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 4, 3}, 8, true, glm::vec3(0.6f));
    mesh.addGrid({1.5f, 1.5f, 0.5f}, {0, 1, 0}, {1, 0, 0}, 2, 2);  // facing the floor
    mesh.paintTarget({1.6f, 1.6f, -0.01f}, {2.4f, 2.4f, 0.01f}, glm::vec3(0.1f));
    const Scene scene = mesh.scene();
    Objective objective(scene, bounces(3));
    const LightSet lights = {Light{{2.0, 2.0, 1.5}, 30.0, {1, 1, 1}}};
    const Evaluation weighted = objective.evaluate(lights, false, false);
    const Evaluation all = objective.evaluate(lights, false, true);
    Settings direct_only;
    direct_only.indirect = Toggle::Off;
    const Evaluation direct = Objective(scene, direct_only).evaluate(lights, false, true);
    size_t under_the_plate = 0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        if (scene.weight()[v] == 0.0f) continue;
        ++under_the_plate;
        EXPECT_EQ(direct.radiance[v], glm::dvec3(0.0));
        EXPECT_GT(weighted.radiance[v].x, 0.0);
        EXPECT_EQ(weighted.radiance[v], all.radiance[v]);
    }
    EXPECT_GT(under_the_plate, 0u);
    EXPECT_EQ(weighted.phi, all.phi);
}

// A box closed on every side outside the room: no sample ray of the room
// reaches it, so its vertices only occlude. Its shadow rays are not traced,
// and the weighted vertices' radiance, phi and the gradient keep every bit.
TEST(Indirect, VerticesWhoseLightReachesNoWeightedOneTraceNoShadowRay) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 4, 3}, 8, true, glm::vec3(0.6f));
    mesh.paintTarget({0.5f, 0.5f, -0.01f}, {3.5f, 3.5f, 0.01f}, glm::vec3(0.1f), {0, 0, 1});
    mesh.addBox({6, 0, 0}, {8, 2, 2}, 12, false, glm::vec3(0.6f));  // outside, out of sight
    const Scene scene = mesh.scene();
    const LightSet lights = {Light{{2.0, 2.0, 2.5}, 30.0, {1, 1, 1}}, Light{{7.0, 1.0, 3.0}, 30.0, {1, 1, 1}}};
    Objective needed(scene, bounces(3));
    const Evaluation planned = needed.evaluate(lights, true);
    Objective every(scene, bounces(3));
    const Evaluation all = every.evaluate(lights, true, true);
    ASSERT_TRUE(needed.plan().indirect.on);
    EXPECT_LT(needed.direct().shadowRaysTraced(), every.direct().shadowRaysTraced() * 3 / 4);
    EXPECT_EQ(planned.phi, all.phi);
    for (size_t v = 0; v < scene.vertexCount(); ++v)
        if (scene.weight()[v] > 0.0f) ASSERT_EQ(planned.radiance[v], all.radiance[v]) << "vertex " << v;
    for (size_t l = 0; l < lights.size(); ++l) {
        EXPECT_EQ(planned.gradient[l].position, all.gradient[l].position);
        EXPECT_EQ(planned.gradient[l].power, all.gradient[l].power);
    }
}

TEST(Indirect, TheSameSceneGivesTheSameBitsTwiceAndForAnyThreadCount) {
    const test::Mesh mesh = roomWithABlock();
    const LightSet lights = {Light{{0.9, 0.7, 2.1}, 20.0, {1.0, 0.7, 0.4}},
                             Light{{3.1, 2.2, 1.9}, 12.0, {0.6, 0.8, 1.0}}};
    auto evaluate = [&] {
        const Scene scene = mesh.scene();  // a new geometry: its own transport is traced
        Objective objective(scene, Settings{});
        Evaluation evaluation = objective.evaluate(lights, true, true);
        EXPECT_TRUE(objective.plan().indirect.on);
        return evaluation;
    };
    const Evaluation first = evaluate();
    const Evaluation again = evaluate();
    const Evaluation serial = [&] {
        tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
        return evaluate();
    }();
    for (const Evaluation *other : {&again, &serial}) {
        EXPECT_EQ(other->phi, first.phi);
        ASSERT_EQ(other->radiance.size(), first.radiance.size());
        for (size_t v = 0; v < first.radiance.size(); ++v) ASSERT_EQ(other->radiance[v], first.radiance[v]);
        for (size_t l = 0; l < lights.size(); ++l) {
            EXPECT_EQ(other->gradient[l].position, first.gradient[l].position);
            EXPECT_EQ(other->gradient[l].power, first.gradient[l].power);
            EXPECT_EQ(other->gradient[l].color, first.gradient[l].color);
        }
    }
}

// A z-up model and its y-up glTF: the same floats, turned by a quarter about
// x. The transport's directions turn with the mesh: the same rays, with one
// bounce the same radiance.
TEST(Indirect, TheSampleDirectionsTurnWithTheScene) {
    const test::Mesh z_up = roomWithABlock();
    test::Mesh y_up = z_up;
    for (std::vector<float> *xyz : {&y_up.positions, &y_up.normals})
        for (size_t i = 0; i < y_up.vertexCount(); ++i) {
            const float y = (*xyz)[3 * i + 1], z = (*xyz)[3 * i + 2];
            (*xyz)[3 * i + 1] = z;
            (*xyz)[3 * i + 2] = -y;
        }
    const Scene a = z_up.scene(), b = y_up.scene();
    LightSet lights_a = {Light{{0.93, 0.71, 2.13}, 20.0, {1.0, 0.7, 0.4}}};
    LightSet lights_b = lights_a;
    for (Light &light : lights_b) light.position = {light.position.x, light.position.z, -light.position.y};
    const Evaluation ea = Objective(a, bounces(1)).evaluate(lights_a, false, true);
    const Evaluation eb = Objective(b, bounces(1)).evaluate(lights_b, false, true);
    // The same rays, but for float rounding: the two BVHs and the
    // permuted sums may tip a ray that grazes an edge onto the neighbouring
    // triangle, which moves one sample of that vertex's gather (seen with
    // Embree's AVX2 kernels, not its AVX-512 ones). One bounce keeps such a
    // flip on its own vertex (4 of 390 vertices differ on an AMD EPYC).
    // Directions that did not turn (Duff's frame alone) give a third of the
    // vertices other light (134 of 390).
    size_t differ = 0;
    for (size_t v = 0; v < ea.radiance.size(); ++v)
        differ += glm::length(eb.radiance[v] - ea.radiance[v]) > 1e-9 * glm::length(ea.radiance[v]);
    EXPECT_LE(differ, ea.radiance.size() / 10) << differ << " of " << ea.radiance.size() << " vertices differ";
}

TEST(Indirect, BlackVerticesGatherNothing) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {3, 2, 2.5f}, 4, true, glm::vec3(0.5f));
    const size_t first_black = mesh.vertexCount();
    mesh.addBox({1, 0.5f, 0.5f}, {2, 1.5f, 1.5f}, 2, false, glm::vec3(0.0f));
    const Scene scene = mesh.scene();
    const TransportMatrix t(scene.geometry(), 16);
    std::vector<glm::dvec3> ones(scene.vertexCount(), glm::dvec3(1.0)), gathered;
    t.apply(ones, gathered);
    for (size_t v = first_black; v < scene.vertexCount(); ++v) ASSERT_EQ(gathered[v], glm::dvec3(0.0));
    for (size_t v = 0; v < first_black; ++v) ASSERT_GT(gathered[v].x, 0.0);
}

// The gather traced for some rows (the weighted vertices) holds exactly the
// full estimate's entries in those rows and nothing in the others; extended
// to every row it is the full estimate, tracing only the rows it lacked.
TEST(Indirect, AnEstimateOfSomeRowsIsTheFullOneInThoseRows) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {3, 2, 2.5f}, 4, true, glm::vec3(0.5f));
    mesh.addBox({1, 0.5f, 0.5f}, {2, 1.5f, 1.5f}, 2, false, glm::vec3(0.6f));
    const Scene scene = mesh.scene();
    RowSet rows(scene.vertexCount(), 0);
    size_t flagged = 0;
    for (size_t v = 0; v < rows.size(); v += 3) rows[v] = 1, ++flagged;
    const TransportMatrix full(scene.geometry(), 32), some(scene.geometry(), 32, rows);
    EXPECT_EQ(some.raysTraced(), flagged * 32);
    std::vector<glm::dvec3> x(scene.vertexCount()), from_full, from_some, from_extended;
    for (size_t v = 0; v < x.size(); ++v) x[v] = glm::dvec3(1.0 + double(v % 7), 0.5, double(v % 3));
    full.apply(x, from_full);
    some.apply(x, from_some);
    for (size_t v = 0; v < x.size(); ++v) ASSERT_EQ(from_some[v], rows[v] ? from_full[v] : glm::dvec3(0.0)) << v;
    EXPECT_TRUE(some.holds(rows));
    EXPECT_FALSE(some.holds({}));

    const TransportMatrix extended(scene.geometry(), 32, {}, {}, &some);
    EXPECT_EQ(extended.raysTraced(), (scene.vertexCount() - flagged) * 32);
    extended.applyTransposed(x, from_extended);
    full.applyTransposed(x, from_full);
    for (size_t v = 0; v < x.size(); ++v) ASSERT_EQ(from_extended[v], from_full[v]) << v;
}

}  // namespace
}  // namespace lightopt

namespace lightopt {
namespace {

// A room of 0.5 m cells with a pillar standing on its floor (outward faces,
// floor to ceiling): the floor and ceiling vertices under the pillar are
// covered, every other vertex is not, a room's edges and corners included.
TEST(Indirect, TheVerticesUnderAnObjectRestingOnAFaceAreCovered) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 3, 2.5f}, 8, true, glm::vec3(0.7f));
    const size_t room = mesh.vertexCount();
    mesh.addBox({1.2f, 1.2f, 0}, {2.3f, 2.3f, 2.5f}, 4, false, glm::vec3(0.6f));
    const Scene scene = mesh.scene();
    const std::vector<uint8_t> covered = coveredVertices(scene.geometry());
    size_t under = 0;
    for (size_t v = 0; v < room; ++v) {
        const glm::vec3 p = scene.positions()[v];
        const bool flat = p.z < 1e-4f || p.z > 2.5f - 1e-4f;
        const bool inside = p.x > 1.2f && p.x < 2.3f && p.y > 1.2f && p.y < 2.3f;
        EXPECT_EQ(bool(covered[v]), flat && inside) << "vertex " << v << " at " << p.x << ", " << p.y << ", " << p.z;
        under += flat && inside;
    }
    EXPECT_EQ(under, 12u);  // x 1.5 and 2, y 1.5, 1.875 and 2.25, on the floor and the ceiling
    for (size_t v = room; v < scene.vertexCount(); ++v) EXPECT_FALSE(covered[v]) << "pillar vertex " << v;
}

// The vertices on a room's concave edges read the face across the edge at
// their own position with half their rays: with the bounce's 16 directions
// alone their indirect light is off by several times what it is with the
// edge's 128, against 512 directions everywhere.
TEST(Indirect, EdgeSamplesTakeTheNoiseOutOfTheVerticesOnAConcaveEdge) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 3, 2.5f}, 8, true, glm::vec3(0.7f));
    const Scene scene = mesh.scene();
    const LightSet lights = {Light{{1.2, 1.1, 2.2}, 20.0, {1, 1, 1}}};
    auto indirect = [&](int bounce_samples, int edge_samples) {
        const auto transport = std::make_shared<const Transport>(scene.geometry(), 512, bounce_samples, RowSet{},
                                                                 BuildProgress{}, 1, edge_samples);
        std::vector<glm::dvec3> radiance = Objective(scene, bounces(0)).evaluate(lights, false, true).radiance;
        const std::vector<glm::dvec3> direct = radiance;
        IndirectLighting(scene, transport, 12).addBounces(radiance);
        for (size_t v = 0; v < radiance.size(); ++v) radiance[v] -= direct[v];
        return radiance;
    };
    const auto reference = indirect(512, 512), few = indirect(16, 16), edges = indirect(16, 128);
    auto onEdge = [&](size_t v) {
        const glm::vec3 p = scene.positions()[v];
        int planes = 0;
        for (int k = 0; k < 3; ++k) {
            const float hi = k == 0 ? 4.0f : k == 1 ? 3.0f : 2.5f;
            planes += std::abs(p[k]) < 1e-4f || std::abs(p[k] - hi) < 1e-4f;
        }
        return planes >= 2;
    };
    auto edgeError = [&](const std::vector<glm::dvec3> &test) {
        double error = 0.0, total = 0.0;
        for (size_t v = 0; v < test.size(); ++v)
            if (onEdge(v)) {
                error += std::abs(test[v].x - reference[v].x);
                total += reference[v].x;
            }
        return error / total;
    };
    EXPECT_LT(edgeError(edges), edgeError(few) / 2.0) << "16 directions: " << edgeError(few);
}

}  // namespace
}  // namespace lightopt
