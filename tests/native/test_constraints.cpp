// Soft constraints (thesis 3.5): the O(N) form against the pairwise sum.
#include <gtest/gtest.h>

#include "constraints.h"

namespace lightopt {
namespace {

LightSet someLights() {
    return {Light{{0.0, 0.0, 2.0}, 10.0, {1, 1, 1}}, Light{{3.0, 1.0, 2.6}, 25.0, {1, 1, 1}},
            Light{{-1.0, 4.0, 1.9}, 4.0, {1, 1, 1}}, Light{{2.0, -2.0, 3.1}, 40.0, {1, 1, 1}}};
}

double pairwiseByHand(const LightSet &lights, double alpha_height, double alpha_power) {
    double total = 0.0;
    for (size_t i = 0; i < lights.size(); ++i)
        for (size_t j = i + 1; j < lights.size(); ++j) {
            const double dz = lights[i].position.z - lights[j].position.z;
            const double dp = lights[i].power - lights[j].power;
            total += 0.5 * alpha_height * dz * dz + 0.5 * alpha_power * dp * dp;
        }
    return total;
}

TEST(Constraints, CentredFormEqualsThePairwiseSum) {
    Settings settings;
    settings.up = Axis::Z;
    settings.height_penalty = 3.0;
    settings.power_penalty = 0.01;
    const LightSet lights = someLights();
    EXPECT_NEAR(softConstraintPenalty(lights, settings, nullptr), pairwiseByHand(lights, 3.0, 0.01), 1e-12);
}

TEST(Constraints, AVeryWideFalloffIsTheUnweightedPenalty) {
    Settings settings;
    settings.up = Axis::Z;
    settings.height_penalty = 3.0;
    settings.power_penalty = 0.01;
    const LightSet lights = someLights();
    std::vector<LightGradient> centred(lights.size()), weighted(lights.size());
    const double unweighted = softConstraintPenalty(lights, settings, &centred);
    settings.penalty_falloff = 1e9;
    EXPECT_NEAR(softConstraintPenalty(lights, settings, &weighted), unweighted, 1e-9);
    for (size_t i = 0; i < lights.size(); ++i) {
        EXPECT_NEAR(weighted[i].position.z, centred[i].position.z, 1e-9);
        EXPECT_NEAR(weighted[i].power, centred[i].power, 1e-9);
    }
}

TEST(Constraints, FalloffReleasesDistantPairs) {
    Settings settings;
    settings.up = Axis::Z;
    settings.height_penalty = 1.0;
    settings.penalty_falloff = 1.0;
    // Two lights 100 m apart horizontally: their pair no longer counts.
    const LightSet lights = {Light{{0, 0, 2}, 10, {1, 1, 1}}, Light{{100, 0, 5}, 10, {1, 1, 1}}};
    EXPECT_LT(softConstraintPenalty(lights, settings, nullptr), 1e-300);
}

TEST(Constraints, OneLightHasNoPenalty) {
    Settings settings;
    settings.height_penalty = 5.0;
    settings.power_penalty = 5.0;
    EXPECT_EQ(softConstraintPenalty({Light{{1, 2, 3}, 9, {1, 1, 1}}}, settings, nullptr), 0.0);
}

}  // namespace
}  // namespace lightopt
