// Exact gradients against central finite differences, lights close to
// surfaces included.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "finite_differences.h"
#include "mesh_builder.h"
#include "objective.h"

namespace lightopt {
namespace {

// A floor and a tilted wall, both painted with a target, and no occluder:
// every pair is visible, so the objective is smooth in every parameter.
test::Mesh openScene() {
    test::Mesh mesh;
    mesh.addGrid({-2, -2, 0}, {4, 0, 0}, {0, 4, 0}, 16, 16, {0.7f, 0.5f, 0.3f}, {0.05f, 0.04f, 0.02f});
    mesh.addGrid({-2, 2.5f, 0}, {4, 0, 0}, {0, -0.5f, 2}, 8, 8, {0.3f, 0.6f, 0.9f}, {0.01f, 0.03f, 0.05f});
    return mesh;
}

TEST(Gradients, MatchFiniteDifferencesForLightsInTheOpen) {
    const Scene scene = openScene().scene();
    const LightSet lights = {Light{{0.3, -0.4, 1.2}, 15.0, {1.0, 0.8, 0.6}},
                             Light{{-1.0, 1.0, 0.8}, 7.0, {0.5, 0.9, 1.0}}};
    test::expectGradientMatchesFiniteDifferences(scene, Settings{}, lights, 1e-5);
}

TEST(Gradients, MatchFiniteDifferencesForLightsCloseToSurfaces) {
    const Scene scene = openScene().scene();
    for (const double height : {0.05, 0.01, 0.002}) {
        const LightSet lights = {Light{{0.11, 0.13, height}, 2.0, {1, 1, 1}}};
        test::expectGradientMatchesFiniteDifferences(scene, Settings{}, lights, 1e-5);
    }
}

TEST(Gradients, MatchFiniteDifferencesAwayFromShadowEdges) {
    test::Mesh mesh = openScene();
    mesh.addBox({-0.4f, -0.4f, 0.2f}, {0.4f, 0.4f, 0.6f}, 2, false);  // a floating block
    const Scene scene = mesh.scene();
    // Power and colour never move a shadow edge; a light's step of 1e-6 m
    // does not carry an edge across a vertex of this coarse grid.
    const LightSet lights = {Light{{0.05, 0.1, 1.5}, 12.0, {1, 0.7, 0.4}}};
    test::expectGradientMatchesFiniteDifferences(scene, Settings{}, lights, 1e-5);
}

TEST(Gradients, IncludeTheSoftConstraints) {
    const Scene scene = openScene().scene();
    Settings settings;
    settings.up = Axis::Z;
    settings.height_penalty = 0.3;
    settings.power_penalty = 0.002;
    const LightSet lights = {Light{{0.3, -0.4, 1.2}, 15.0, {1, 1, 1}},
                             Light{{-1.0, 1.0, 0.8}, 7.0, {1, 1, 1}},
                             Light{{1.0, 1.0, 1.7}, 9.0, {1, 1, 1}}};
    test::expectGradientMatchesFiniteDifferences(scene, settings, lights, 1e-5);
    settings.penalty_falloff = 1.5;
    test::expectGradientMatchesFiniteDifferences(scene, settings, lights, 1e-5);
}

// Float sums (setting "accumulate") trade digits for speed: on a floor of
// 160k vertices they must still give the gradient to float's precision, and
// not the bits of the double sums (else the setting would do nothing).
TEST(Gradients, FloatAccumulationStaysCloseToDouble) {
    test::Mesh mesh;
    mesh.addGrid({-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, 400, 400, {0.7f, 0.5f, 0.3f}, {0.05f, 0.04f, 0.02f});
    const Scene scene = mesh.scene();
    const LightSet lights = {Light{{0.3, -0.4, 1.2}, 15.0, {1.0, 0.8, 0.6}},
                             Light{{-1.0, 1.0, 0.8}, 7.0, {0.5, 0.9, 1.0}}};
    Settings as_double;
    as_double.indirect = Toggle::Off;  // the direct light's sums alone
    Settings as_float = as_double;
    as_float.accumulate = Precision::Float;
    const Evaluation exact = Objective(scene, as_double).evaluate(lights, true);
    const Evaluation rough = Objective(scene, as_float).evaluate(lights, true);
    EXPECT_EQ(exact.phi, rough.phi);  // phi and radiance stay in double
    bool any_bit_differs = false;
    for (size_t l = 0; l < lights.size(); ++l) {
        const LightGradient &a = exact.gradient[l], &b = rough.gradient[l];
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(b.position[k], a.position[k], 1e-4 * glm::length(a.position));
            EXPECT_NEAR(b.color[k], a.color[k], 1e-4 * glm::length(a.color));
            any_bit_differs |= a.position[k] != b.position[k] || a.color[k] != b.color[k];
        }
        EXPECT_NEAR(b.power, a.power, 1e-4 * std::abs(a.power));
    }
    EXPECT_TRUE(any_bit_differs);
}

}  // namespace
}  // namespace lightopt
