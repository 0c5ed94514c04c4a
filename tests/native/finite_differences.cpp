#include "finite_differences.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "objective.h"

namespace lightopt::test {

namespace {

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

}  // namespace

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

}  // namespace lightopt::test
