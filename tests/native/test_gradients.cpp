// Exact gradients against central finite differences, lights close to
// surfaces included.
#include <cmath>
#include <functional>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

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

using Parameter = std::function<double &(LightSet &)>;

struct Case {
    const char *name;
    Parameter parameter;
    std::function<double(const std::vector<LightGradient> &)> analytic;
};

std::vector<Case> casesForLight(size_t l) {
    std::vector<Case> cases;
    for (int k = 0; k < 3; ++k) {
        cases.push_back({"position", [=](LightSet &s) -> double & { return s[l].position[k]; },
                         [=](const auto &g) { return g[l].position[k]; }});
        cases.push_back({"color", [=](LightSet &s) -> double & { return s[l].color[k]; },
                         [=](const auto &g) { return g[l].color[k]; }});
    }
    cases.push_back({"power", [=](LightSet &s) -> double & { return s[l].power; },
                     [=](const auto &g) { return g[l].power; }});
    return cases;
}

void expectGradientMatchesFiniteDifferences(const Scene &scene, const Settings &settings,
                                            const LightSet &lights, double tolerance) {
    Objective objective(scene, settings);
    const Evaluation at = objective.evaluate(lights, true);
    for (size_t l = 0; l < lights.size(); ++l)
        for (const Case &c : casesForLight(l)) {
            LightSet probe = lights;
            const double x = c.parameter(probe);
            const double h = 1e-6 * std::max(1.0, std::abs(x));
            c.parameter(probe) = x + h;
            const double up = objective.evaluate(probe, false).total();
            c.parameter(probe) = x - h;
            const double down = objective.evaluate(probe, false).total();
            const double numeric = (up - down) / (2 * h);
            const double analytic = c.analytic(at.gradient);
            const double scale = std::max(std::abs(numeric), 1e-9 * std::abs(at.total()));
            EXPECT_NEAR(analytic, numeric, tolerance * scale)
                << c.name << " of light " << l << " at " << lights[l].position.x << ", "
                << lights[l].position.y << ", " << lights[l].position.z;
        }
}

TEST(Gradients, MatchFiniteDifferencesForLightsInTheOpen) {
    const Scene scene = openScene().scene();
    const LightSet lights = {Light{{0.3, -0.4, 1.2}, 15.0, {1.0, 0.8, 0.6}},
                             Light{{-1.0, 1.0, 0.8}, 7.0, {0.5, 0.9, 1.0}}};
    expectGradientMatchesFiniteDifferences(scene, Settings{}, lights, 1e-5);
}

TEST(Gradients, MatchFiniteDifferencesForLightsCloseToSurfaces) {
    const Scene scene = openScene().scene();
    for (const double height : {0.05, 0.01, 0.002}) {
        const LightSet lights = {Light{{0.11, 0.13, height}, 2.0, {1, 1, 1}}};
        expectGradientMatchesFiniteDifferences(scene, Settings{}, lights, 1e-5);
    }
}

TEST(Gradients, MatchFiniteDifferencesAwayFromShadowEdges) {
    test::Mesh mesh = openScene();
    mesh.addBox({-0.4f, -0.4f, 0.2f}, {0.4f, 0.4f, 0.6f}, 2, false);  // a floating block
    const Scene scene = mesh.scene();
    // Power and colour never move a shadow edge; a light's step of 1e-6 m
    // does not carry an edge across a vertex of this coarse grid.
    const LightSet lights = {Light{{0.05, 0.1, 1.5}, 12.0, {1, 0.7, 0.4}}};
    expectGradientMatchesFiniteDifferences(scene, Settings{}, lights, 1e-5);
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
    expectGradientMatchesFiniteDifferences(scene, settings, lights, 1e-5);
    settings.penalty_falloff = 1.5;
    expectGradientMatchesFiniteDifferences(scene, settings, lights, 1e-5);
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
    Settings as_float;
    as_float.accumulate = Precision::Float;
    const Evaluation exact = Objective(scene, Settings{}).evaluate(lights, true);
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
