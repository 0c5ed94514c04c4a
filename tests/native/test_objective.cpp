// The objective phi = 1/2 sum_v w_v A_v |L_v - T_v|^2 and its normalisation.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "mesh_builder.h"
#include "objective.h"

namespace lightopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One right triangle of area 1/2 in the z = 0 plane: each vertex carries 1/6.
test::Mesh oneTriangle() {
    test::Mesh mesh;
    mesh.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    mesh.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    mesh.albedo = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
    mesh.target = {0.1f, 0.2f, 0.3f, 0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f};
    mesh.weight = {1.0f, 2.0f, 0.5f};
    mesh.triangles = {0, 1, 2};
    return mesh;
}

TEST(Objective, VertexAreasAreAThirdOfTheAdjacentTriangles) {
    const Scene scene = oneTriangle().scene();
    for (const double area : scene.area()) EXPECT_DOUBLE_EQ(area, 1.0 / 6.0);
}

TEST(Objective, DarkObjectiveOfAHandComputedCase) {
    const test::Mesh mesh = oneTriangle();
    const Scene scene = mesh.scene();
    Objective objective(scene, Settings{});
    const double a = 1.0 / 6.0;
    const double r = 0.1f, g = 0.2f, b = 0.3f;  // the targets as the scene stores them
    const double t0 = r * r + g * g + b * b;
    const double expected = 0.5 * (1.0 * a * t0 + 2.0 * a * 0.0 + 0.5 * a * 3.0);
    EXPECT_NEAR(objective.darkObjective(), expected, 1e-15);
    const Evaluation dark = objective.evaluate({}, true);
    EXPECT_NEAR(dark.phi, expected, 1e-15);
    EXPECT_DOUBLE_EQ(dark.normalized(), 1.0);
}

TEST(Objective, LitObjectiveOfAHandComputedCase) {
    const test::Mesh mesh = oneTriangle();
    const Scene scene = mesh.scene();
    Objective objective(scene, Settings{});
    const glm::dvec3 p(0.25, 0.25, 1.0);
    const double power = 20.0;
    const Evaluation lit = objective.evaluate({Light{p, power, {1, 1, 1}}}, false, true);
    double expected = 0.0;
    for (int v = 0; v < 3; ++v) {
        const glm::dvec3 x(mesh.positions[3 * v], mesh.positions[3 * v + 1], 0.0);
        const glm::dvec3 d = p - x;
        const double r2 = glm::dot(d, d);
        const double radiance = 0.5 / kPi * power / (4 * kPi) * (d.z / std::sqrt(r2)) / r2;
        for (int k = 0; k < 3; ++k) {
            const double residual = radiance - mesh.target[3 * v + k];
            expected += 0.5 * mesh.weight[v] * (1.0 / 6.0) * residual * residual;
            EXPECT_NEAR(lit.radiance[v][k], radiance, 1e-9 * radiance);
        }
    }
    EXPECT_NEAR(lit.phi, expected, 1e-9 * expected);
    EXPECT_NEAR(lit.normalized(), expected / objective.darkObjective(), 1e-9);
}

TEST(Objective, ZeroWeightsLeaveNothingToNormaliseBy) {
    test::Mesh mesh = oneTriangle();
    mesh.weight = {0, 0, 0};
    const Scene scene = mesh.scene();
    Objective objective(scene, Settings{});
    const Evaluation e = objective.evaluate({Light{{0, 0, 1}, 5.0, {1, 1, 1}}}, true);
    EXPECT_EQ(e.phi0, 0.0);
    EXPECT_EQ(e.phi, 0.0);
    EXPECT_EQ(e.normalized(), 0.0);
    EXPECT_EQ(e.gradient[0].power, 0.0);
}

}  // namespace
}  // namespace lightopt
