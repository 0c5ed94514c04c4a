// Spot, area and IES lights (issue 14): their radiance against closed forms
// and Cycles' conventions, their exact gradients against central finite
// differences, and ADAM Dynamic inserting the types a run allows.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dynamic/loop.h"
#include "error.h"
#include "finite_differences.h"
#include "mesh_builder.h"
#include "objective.h"
#include "radiance/lights/ies.h"
#include "radiance/lights/projected_solid_angle.h"
#include "scenes.h"

namespace lightopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

test::Mesh floorMesh() {
    test::Mesh mesh;
    mesh.addGrid({-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, 40, 40, glm::vec3(0.8f));
    return mesh;
}

size_t nearestVertex(const test::Mesh &mesh, glm::dvec3 p) {
    size_t best = 0;
    double best_distance = INFINITY;
    for (size_t i = 0; i < mesh.vertexCount(); ++i) {
        const double d = glm::length(glm::dvec3(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]) - p);
        if (d < best_distance) best_distance = d, best = i;
    }
    return best;
}

std::vector<glm::dvec3> radianceOf(const Scene &scene, const LightSet &lights, Settings settings = {}) {
    settings.indirect = Toggle::Off;
    return Objective(scene, settings).evaluate(lights, false, true).radiance;
}

// A spot 2 m above the floor, aimed straight down (the identity: local -Z).
Light spotAbove(double size, double blend) {
    Light light = defaultLight(LightType::Spot);
    light.position = {0, 0, 2};
    light.power = 100.0;
    light.spot = {size, blend};
    return light;
}

TEST(SpotLight, InsideItsConeIsThePointLightAndFadesAsCyclesSmoothstep) {
    const test::Mesh mesh = floorMesh();
    const Scene scene = mesh.scene();
    const double size = 1.2, blend = 0.3;  // half angle 0.6 rad
    Light point = spotAbove(size, blend);
    point.type = LightType::Point;
    const auto spot = radianceOf(scene, {spotAbove(size, blend)}), bare = radianceOf(scene, {point});
    const double cos_half = std::cos(0.5 * size), width = (1.0 - cos_half) * blend;
    size_t inside = 0, faded = 0, dark = 0;
    for (size_t v = 0; v < mesh.vertexCount(); ++v) {
        const glm::dvec3 x(mesh.positions[3 * v], mesh.positions[3 * v + 1], 0.0);
        const double cosine = 2.0 / glm::length(glm::dvec3(0, 0, 2) - x);
        const double t = std::clamp((cosine - cos_half) / width, 0.0, 1.0);
        const double expected = bare[v].x * t * t * (3.0 - 2.0 * t);
        ASSERT_NEAR(spot[v].x, expected, 1e-9 * bare[v].x) << "vertex " << v;
        (t >= 1.0 ? inside : t > 0.0 ? faded : dark)++;
    }
    EXPECT_GT(inside, 10u);
    EXPECT_GT(faded, 10u);
    EXPECT_GT(dark, 10u);
    // Blend 0 is a hard edge.
    const auto hard = radianceOf(scene, {spotAbove(size, 0.0)});
    const size_t edge_in = nearestVertex(mesh, {2.0 * std::tan(0.55), 0, 0});
    const size_t edge_out = nearestVertex(mesh, {2.0 * std::tan(0.65), 0, 0});
    EXPECT_EQ(hard[edge_in].x, bare[edge_in].x);
    EXPECT_EQ(hard[edge_out].x, 0.0);
}

TEST(AreaLight, OnItsAxisADiskGivesTheClosedForm) {
    // A disk of radius R at height h facing the floor: E = pi L_e R^2 / (h^2 + R^2),
    // L_e = P / (4 A) (Cycles), so L = rho P / (4 pi (h^2 + R^2)) below its centre.
    const test::Mesh mesh = floorMesh();
    const Scene scene = mesh.scene();
    Settings fine;
    fine.area_points_per_axis = 32;
    fine.area_solid_angle = 1e-6;
    for (const double h : {0.5, 2.0}) {
        Light disk = defaultLight(LightType::Area);
        disk.area = {AreaShape::Disk, glm::dvec2(1.0)};
        disk.position = {0, 0, h};
        disk.power = 50.0;
        const auto radiance = radianceOf(scene, {disk}, fine);
        const double expected = 0.8 * disk.power / (4.0 * kPi * (h * h + 0.25));
        EXPECT_NEAR(radiance[nearestVertex(mesh, {0, 0, 0})].x, expected, 2e-3 * expected) << "h = " << h;
    }
}

// Phi at a receiver facing a parallel x by y rectangle at height h, under
// one of its corners (pi times the view factor of a differential area to it).
double underACorner(double x, double y, double h) {
    const double hx = std::hypot(x, h), hy = std::hypot(y, h);
    return 0.5 * (x / hx * std::atan(y / hx) + y / hy * std::atan(x / hy));
}

TEST(AreaLight, ARectangleUnshadowedIsLambertsClosedForm) {
    // L = rho / pi * P / (4 A) * Phi, Phi the sum of the four rectangles the
    // receiver's foot cuts the lamp into; exact whatever the number of points.
    const test::Mesh mesh = floorMesh();
    const Scene scene = mesh.scene();
    const double a = 1.2, b = 0.6;
    for (const double h : {0.5, 2.0})
        for (const glm::dvec3 foot : {glm::dvec3(0.0), glm::dvec3(0.5, 0.25, 0.0)}) {
            Light panel = defaultLight(LightType::Area);
            panel.area.size = {a, b};
            panel.position = {0, 0, h};
            panel.power = 50.0;
            const size_t v = nearestVertex(mesh, foot);
            ASSERT_EQ(glm::length(glm::dvec3(mesh.positions[3 * v], mesh.positions[3 * v + 1], 0.0) - foot), 0.0);
            double phi = 0.0;
            for (const double x : {a / 2 - foot.x, a / 2 + foot.x})
                for (const double y : {b / 2 - foot.y, b / 2 + foot.y}) phi += underACorner(x, y, h);
            const double expected = double(0.8f) / kPi * panel.power / (4.0 * a * b) * phi;  // the albedo is a float
            const double relative = radianceOf(scene, {panel})[v].x / expected - 1.0;
            EXPECT_LT(std::abs(relative), 1e-12) << "h = " << h << " x " << foot.x;
            std::printf("rectangle h = %g, foot x = %g: relative error %.2e\n", h, foot.x, relative);
        }
}

// Phi by brute force: the midpoint rule on an m x m grid over the quad.
double projectedSolidAngleByQuadrature(const Quad &q, const glm::dvec3 &n, int m) {
    const glm::dvec3 u = q[1] - q[0], v = q[3] - q[0];
    const glm::dvec3 normal = glm::cross(u, v);
    double sum = 0.0;
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
            const glm::dvec3 p = q[0] + (i + 0.5) / m * u + (j + 0.5) / m * v;
            const double r2 = glm::dot(p, p);
            sum += std::max(0.0, glm::dot(n, p)) * std::abs(glm::dot(normal, p)) / (r2 * r2);
        }
    return sum / (double(m) * m);
}

TEST(AreaLight, ProjectedSolidAngleClipsAtTheHorizonAndHasItsDerivative) {
    // A square tilted across the receiver's horizon (n . p < 0 for two corners).
    const glm::dvec3 n = glm::normalize(glm::dvec3(0.1, 0.2, 1.0));
    const Quad quad = {glm::dvec3{-0.6, -0.5, -0.3}, {0.7, -0.4, -0.2}, {0.8, 0.5, 0.9}, {-0.5, 0.4, 0.8}};
    int below = 0;
    for (const glm::dvec3 &c : quad) below += glm::dot(n, c) < 0.0;
    ASSERT_EQ(below, 2);
    Quad d;
    const double phi = projectedSolidAngle(quad, n, d);
    EXPECT_NEAR(phi, projectedSolidAngle(quad, n), 1e-14 * phi);
    const double brute = projectedSolidAngleByQuadrature(quad, n, 2000);
    EXPECT_NEAR(phi, brute, 1e-5 * phi);
    std::printf("clipped quad: Phi %.10f, midpoint rule %.10f\n", phi, brute);
    const double step = 1e-6;
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) {
            Quad up = quad, down = quad;
            up[i][k] += step;
            down[i][k] -= step;
            const double numeric = (projectedSolidAngle(up, n) - projectedSolidAngle(down, n)) / (2 * step);
            EXPECT_NEAR(d[i][k], numeric, 1e-7 * std::max(1.0, std::abs(numeric))) << "corner " << i << " axis " << k;
        }
}

TEST(AreaLight, IsOneSidedAndSoftensShadows) {
    const test::Mesh bare = floorMesh();
    test::Mesh mesh = bare;
    mesh.addBox({-0.3f, -0.3f, 0.5f}, {0.3f, 0.3f, 0.6f}, 2, false);  // a tile floating over the centre
    const Scene scene = mesh.scene();
    Light panel = defaultLight(LightType::Area);
    panel.area.size = glm::dvec2(3.0);  // its outer points see under the tile
    panel.position = {0, 0, 1.5};
    panel.power = 80.0;
    const auto down = radianceOf(scene, {panel});
    // Under the tile's centre: in the umbra of a small light, in the penumbra of this one.
    const size_t below = nearestVertex(bare, {0, 0, 0});
    const double centre = down[below].x, open = radianceOf(bare.scene(), {panel})[below].x;
    EXPECT_GT(centre, 0.0);
    EXPECT_LT(centre, open);  // a penumbra: lit, less than unshadowed
    panel.orientation = glm::dquat(0.0, 1.0, 0.0, 0.0);  // half a turn: shining up
    for (const glm::dvec3 &l : radianceOf(scene, {panel})) EXPECT_EQ(l.x, 0.0);
}

// A floor and a tilted wall, both painted with a target, no occluder.
test::Mesh openScene() {
    test::Mesh mesh;
    mesh.addGrid({-2, -2, 0}, {4, 0, 0}, {0, 4, 0}, 16, 16, {0.7f, 0.5f, 0.3f}, {0.05f, 0.04f, 0.02f});
    mesh.addGrid({-2, 2.5f, 0}, {4, 0, 0}, {0, -0.5f, 2}, 8, 8, {0.3f, 0.6f, 0.9f}, {0.01f, 0.03f, 0.05f});
    return mesh;
}

glm::dquat tilted() { return glm::normalize(glm::dquat(0.95, 0.2, -0.15, 0.1)); }

TEST(LightTypeGradients, SpotMatchesFiniteDifferences) {
    const Scene scene = openScene().scene();
    Light spot = defaultLight(LightType::Spot);
    spot.position = {0.3, -0.4, 1.2};
    spot.orientation = tilted();
    spot.power = 15.0;
    spot.color = {1.0, 0.8, 0.6};
    spot.spot = {1.4, 0.6};  // wide and soft: most vertices in the smooth edge or inside
    test::expectGradientMatchesFiniteDifferences(scene, Settings{}, {spot}, 1e-5);
}

TEST(LightTypeGradients, AreaMatchesFiniteDifferencesForBothShapes) {
    const Scene scene = openScene().scene();
    for (const AreaShape shape : {AreaShape::Rectangle, AreaShape::Disk}) {
        Light area = defaultLight(LightType::Area);
        area.position = {-0.2, 0.3, 1.1};
        area.orientation = tilted();
        area.power = 25.0;
        area.color = {0.6, 0.9, 1.0};
        area.area = {shape, {0.6, 0.3}};
        test::expectGradientMatchesFiniteDifferences(scene, Settings{}, {area}, 1e-5);
    }
}

TEST(LightTypeGradients, PartlyShadowedRectangleMatchesFiniteDifferences) {
    // The ratio estimator's gradient: the points' terms where some are hidden.
    test::Mesh mesh = openScene();
    mesh.addBox({-0.3f, -0.3f, 0.5f}, {0.3f, 0.3f, 0.6f}, 2, false);  // a tile over the floor's centre
    const Scene scene = mesh.scene();
    Light panel = defaultLight(LightType::Area);
    panel.position = {0.05, -0.1, 1.4};
    panel.orientation = glm::normalize(glm::dquat(0.99, 0.05, -0.04, 0.02));
    panel.power = 30.0;
    panel.color = {0.9, 0.7, 1.0};
    panel.area = {AreaShape::Rectangle, {1.5, 1.0}};
    const auto shadowed = radianceOf(scene, {panel}), open = radianceOf(openScene().scene(), {panel});
    size_t penumbra = 0;
    for (size_t v = 0; v < open.size(); ++v) penumbra += shadowed[v].x > 0.0 && shadowed[v].x < 0.99 * open[v].x;
    ASSERT_GT(penumbra, 10u);
    test::expectGradientMatchesFiniteDifferences(scene, Settings{}, {panel}, 1e-5);
}

TEST(AreaLight, ItsPointCountStaysAsTheRunMovesIt) {
    // A 1 m disk at height z: n = ceil(sqrt((pi/4) / z^2 / 0.02)) drops from
    // 4 to 3 at z = 2.089. Within a run (the light has an id) the count is the
    // one chosen where it was first evaluated, and the objective is smooth
    // across that height; outside one (id 0) it follows the distance and steps.
    const Scene scene = floorMesh().scene();
    Settings settings;
    settings.indirect = Toggle::Off;
    const auto phiAt = [&](Objective &objective, double z, uint64_t id) {
        Light disk = defaultLight(LightType::Area);
        disk.area = {AreaShape::Disk, glm::dvec2(1.0)};
        disk.position = {0.0, 0.0, z};
        disk.power = 50.0;
        disk.id = id;
        return objective.evaluate({disk}, false).phi;
    };
    for (const uint64_t id : {uint64_t(1), uint64_t(0)}) {
        Objective objective(scene, settings);
        const double below = phiAt(objective, 2.07, id), at = phiAt(objective, 2.08, id),
                     across = phiAt(objective, 2.09, id);
        // Smooth, the second difference is (k + 1) 0.01 / 2 of the first for
        // phi ~ z^-k (k about 4): a few per cent.
        const double first = at - below, second = across - 2.0 * at + below;
        if (id != 0) EXPECT_LT(std::abs(second), 0.1 * std::abs(first));
        else EXPECT_GT(std::abs(second), 0.3 * std::abs(first));
        std::printf("points kept: %s: first difference %.4g, second %.4g\n", id ? "yes" : "no", first, second);
    }
}

// A type C profile, symmetric about its axis: 10 vertical angles, brighter
// straight down than sideways, dark above the horizon.
const char *const kProfile =
    "IESNA:LM-63-2002\n[TEST] lightopt\nTILT=NONE\n"
    "1 1000 1 10 1 1 2 0.5 0.5 0.1\n"
    "1 1 60\n"
    "0 10 20 30 40 50 60 70 80 90\n"
    "0\n"
    "900 880 820 730 610 480 340 210 100 20\n";

TEST(IesProfile, ScalesAPointLightAsCyclesIesNode) {
    const IesProfile profile(kProfile);
    // Straight down (local -Z): 900 cd * 4 pi / 177.83, but in Cycles 4.x: its
    // one column, closed at 360 degrees, reads 0 past the unwrapped seam, so
    // Catmull-Rom gives 9/8 of it halfway, at 180 degrees (where atan2 puts
    // the axis).
    for (const IesInterpolation cycles : {IesInterpolation::Cycles5, IesInterpolation::Cycles3})
        EXPECT_NEAR(profile.value({0, 0, -1}, cycles, nullptr), 900.0 * 0.0706650768394, 1e-9);
    EXPECT_NEAR(profile.value({0, 0, -1}, IesInterpolation::Cycles4, nullptr), 1.125 * 900.0 * 0.0706650768394, 1e-9);
    EXPECT_EQ(profile.value({0, 0, 1}, IesInterpolation::Cycles4, nullptr), 0.0);  // above the horizon: outside the file
    test::Mesh mesh = floorMesh();
    Scene scene = mesh.scene();
    const uint32_t number = scene.addIesProfile(std::make_shared<const IesProfile>(kProfile));
    Light lamp{{0, 0, 2}, 10.0, {1, 1, 1}};
    lamp.ies = number;
    Light bare = lamp;
    bare.ies = 0;
    const auto with = radianceOf(scene, {lamp}), without = radianceOf(scene, {bare});
    const size_t below = nearestVertex(mesh, {0, 0, 0});
    EXPECT_NEAR(with[below].x, without[below].x * profile.value({0, 0, -1}, IesInterpolation::Cycles4, nullptr), 1e-9 * with[below].x);
}

// A type B profile (angles 0-90 both ways) and the type C profile Cycles'
// process_type_b turns it into, worked by hand: the angles swapped, each
// range mirrored about 90 degrees, the horizontal one closed at 360.
const char *const kTypeB =
    "IESNA:LM-63-2002\nTILT=NONE\n"
    "1 1000 1 3 2 2 2 0.5 0.5 0.1\n"
    "1 1 60\n"
    "0 45 90\n"
    "0 90\n"
    "100 80 40\n"
    "60 50 20\n";
const char *const kTypeBAsCycles =
    "IESNA:LM-63-2002\nTILT=NONE\n"
    "1 1000 1 3 6 1 2 0.5 0.5 0.1\n"
    "1 1 60\n"
    "0 90 180\n"
    "0 45 90 135 180 360\n"
    "40 40 20\n80 80 50\n100 100 60\n80 80 50\n40 40 20\n40 40 20\n";

TEST(IesProfile, ReadsTypeBAsCyclesAndRefusesTypeA) {
    const IesProfile b(kTypeB), c(kTypeBAsCycles);
    int lit = 0;
    for (const glm::dvec3 &l : {glm::dvec3(0, 0, -1), glm::dvec3(0.3, -0.2, -0.9), glm::dvec3(-0.6, 0.5, -0.4),
                                glm::dvec3(0.7, 0.1, 0.2), glm::dvec3(-0.1, -0.8, 0.5)}) {
        const glm::dvec3 unit = glm::normalize(l);
        for (const IesInterpolation cycles :
             {IesInterpolation::Cycles5, IesInterpolation::Cycles4, IesInterpolation::Cycles3}) {
            glm::dvec3 d_b, d_c;
            EXPECT_EQ(b.value(unit, cycles, &d_b), c.value(unit, cycles, &d_c))
                << unit.x << " " << unit.y << " " << unit.z;
            EXPECT_EQ(d_b, d_c);
        }
        lit += c.value(unit, IesInterpolation::Cycles4, nullptr) > 0.0;
    }
    EXPECT_GE(lit, 4);
    std::string type_a = kTypeB;
    type_a.replace(type_a.find("1 1000 1 3 2 2"), 14, "1 1000 1 3 2 3");
    try {
        IesProfile{type_a};
        ADD_FAILURE() << "type A was read";
    } catch (const Error &error) {
        EXPECT_NE(std::string(error.what()).find("photometric type 3 is neither C (1) nor B (2)"), std::string::npos)
            << error.what();
    }
}

// Four quadrants of different widths, 0-180 and 0-360 degrees: the
// horizontal seam at 0/360 is where Cycles 3.x wraps and 4.x does not.
const char *const kQuadrants =
    "IESNA:LM-63-2002\nTILT=NONE\n"
    "1 -1 1 5 5 1 2 0.0 0.0 0.0\n"
    "1 1 100\n"
    "0 45 90 135 180\n"
    "0 90 180 270 360\n"
    "900 700 270 60 0\n900 500 150 40 0\n900 600 220 50 0\n900 400 110 30 0\n900 700 270 60 0\n";

// The direction at vertical angle v and horizontal angle h (degrees), as
// IesProfile::value reads them.
glm::dvec3 iesDirection(double v, double h) {
    constexpr double kPi = 3.14159265358979323846, kDegree = kPi / 180.0;
    const double vr = v * kDegree, hr = h * kDegree - kPi;
    return {std::sin(vr) * std::sin(hr), std::sin(vr) * std::cos(hr), -std::cos(vr)};
}

TEST(IesProfile, CyclesFourAndFiveDoNotWrapTheSeamThreeDoes) {
    const IesProfile profile(kQuadrants);
    const auto value = [&](IesInterpolation cycles, double v, double h) {
        return profile.value(iesDirection(v, h), cycles, nullptr);
    };
    // Between 90 and 270 degrees every sample lies inside the range: the same.
    for (const double h : {100.0, 180.0, 260.0})
        for (const double v : {5.0, 40.0, 100.0}) {
            const double three = value(IesInterpolation::Cycles3, v, h);
            EXPECT_EQ(value(IesInterpolation::Cycles4, v, h), three) << v << " " << h;
            EXPECT_EQ(value(IesInterpolation::Cycles5, v, h), three) << v << " " << h;
        }
    // In the seam's segments 3.x reads across the seam, 4.x reads 0 and 5.x
    // the segment's first column there; toward the axis, where every column
    // is 900 cd, the difference fades.
    for (const double h : {45.0, 315.0})
        for (const double v : {40.0, 100.0}) {
            const double three = value(IesInterpolation::Cycles3, v, h),
                         four = value(IesInterpolation::Cycles4, v, h),
                         five = value(IesInterpolation::Cycles5, v, h);
            EXPECT_GT(std::abs(four - three), 0.005 * three) << v << " " << h;
            EXPECT_GT(std::abs(five - three), 0.005 * three) << v << " " << h;
            EXPECT_GT(std::abs(five - four), 0.005 * three) << v << " " << h;
            std::printf("v %.0f h %.0f: Cycles 3.x %.5g, 4.x %+.2f%%, 5.x %+.2f%%\n", v, h, three,
                        100.0 * (four / three - 1.0), 100.0 * (five / three - 1.0));
        }
    for (const IesInterpolation cycles : {IesInterpolation::Cycles4, IesInterpolation::Cycles5})
        EXPECT_NEAR(value(cycles, 0.0, 45.0), value(IesInterpolation::Cycles3, 0.0, 45.0), 1e-12);
}

TEST(LightTypeGradients, IesPointAndSpotMatchFiniteDifferences) {
    test::Mesh mesh = openScene();
    Scene scene = mesh.scene();
    const uint32_t number = scene.addIesProfile(std::make_shared<const IesProfile>(kProfile));
    Light point{{0.3, -0.4, 1.2}, 15.0, {1.0, 0.8, 0.6}};
    point.orientation = tilted();
    point.ies = number;
    Light spot = point;
    spot.type = LightType::Spot;
    spot.spot = {2.0, 0.5};
    test::expectGradientMatchesFiniteDifferences(scene, Settings{}, {point}, 1e-5);
    test::expectGradientMatchesFiniteDifferences(scene, Settings{}, {spot}, 1e-5);
}

TEST(LightTypeGradients, MixedSetsAwayFromShadowEdges) {
    test::Mesh mesh = openScene();
    mesh.addBox({-0.4f, -0.4f, 0.2f}, {0.4f, 0.4f, 0.6f}, 2, false);  // a floating block
    const Scene scene = mesh.scene();
    Light spot = defaultLight(LightType::Spot);
    spot.position = {0.05, 0.1, 1.5};
    spot.power = 12.0;
    spot.spot = {1.6, 0.8};
    Light area = defaultLight(LightType::Area);
    area.position = {-1.0, 1.0, 1.3};
    area.orientation = tilted();
    area.power = 20.0;
    test::expectGradientMatchesFiniteDifferences(scene, Settings{}, {spot, area, Light{{0.1, -0.05, 1.8}, 5.0, {1, 1, 1}}},
                                                 1e-5);
}

TEST(AdamDynamic, InsertsOnlyTheLightTypesTheRunAllows) {
    const Scene scene = test::roomWithOneTable().scene();
    for (const auto &[types, allowed] : std::vector<std::pair<LightTypes, std::vector<LightType>>>{
             {LightTypes::Spot, {LightType::Spot}}, {LightTypes::SpotArea, {LightType::Spot, LightType::Area}}}) {
        Settings settings;
        settings.up = Axis::Z;
        settings.light_types = types;
        settings.effective_iterations = 3;
        settings.adam_iterations = 20;
        LightOptimization run(scene, settings, {});
        const RunResult result = run.run({});
        ASSERT_FALSE(result.best.lights.empty());
        EXPECT_LT(result.best.normalized, 0.5);
        for (const Light &light : result.best.lights) {
            EXPECT_NE(std::find(allowed.begin(), allowed.end(), light.type), allowed.end());
            // Above the table (z 0.75 m), under the 3 m ceiling, shining down.
            EXPECT_GT(light.position.z, 1.5);
            EXPECT_LT(light.direction().z, -0.5);
        }
    }
}

}  // namespace
}  // namespace lightopt
