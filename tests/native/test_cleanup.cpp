// Merging (thesis eq. 3.9-3.11) and removal (3.4.2), with the thesis's
// absolute numbers (the thesis preset: 10 W, 3.14 W, metres).
#include <limits>

#include <gtest/gtest.h>

#include "dynamic/merge.h"
#include "dynamic/removal.h"
#include "scenes.h"

namespace lightopt {
namespace {

// A floor far below the lights: nothing between them stops a merge.
const Scene &farFloor() {
    static const Scene scene = [] {
        test::Mesh floor;
        floor.addGrid({-20, -20, -10}, {40, 0, 0}, {0, 40, 0}, 2, 2, glm::vec3(0.5f), glm::vec3(0.1f), 1.0f);
        return Scene(floor.arrays());
    }();
    return scene;
}

Settings thesis() {
    Settings settings;
    settings.preset = Preset::Thesis;
    return settings;
}

TEST(Merge, InterpolatesPositionByPowerAndSumsPower) {
    Settings settings = thesis();
    settings.merge_range = 0.0;
    LightSet lights = {Light{{0, 0, 2}, 30.0, {1, 1, 1}}, Light{{1, 0, 2}, 6.0, {1, 0, 0}}};
    EXPECT_EQ(mergeDimLights(lights, farFloor(), settings), 1u);
    ASSERT_EQ(lights.size(), 1u);
    const double r = 30.0 / 36.0;  // eq. 3.9
    EXPECT_DOUBLE_EQ(lights[0].position.x, r * 0.0 + (1 - r) * 1.0);  // eq. 3.10
    EXPECT_DOUBLE_EQ(lights[0].power, 36.0);                            // eq. 3.11
    // Each channel's intensity c * P is kept: red 30 + 6, green and blue 30.
    EXPECT_DOUBLE_EQ(lights[0].color.x * lights[0].power, 36.0);
    EXPECT_DOUBLE_EQ(lights[0].color.y * lights[0].power, 30.0);
}

TEST(Merge, PicksTheNearestBrightLightWithinRange) {
    Settings settings = thesis();
    settings.merge_range = 2.0;
    LightSet lights = {Light{{0, 0, 0}, 20.0, {1, 1, 1}}, Light{{5, 0, 0}, 20.0, {1, 1, 1}},
                       Light{{4, 0, 0}, 5.0, {1, 1, 1}}, Light{{10, 0, 0}, 5.0, {1, 1, 1}}};
    EXPECT_EQ(mergeDimLights(lights, farFloor(), settings), 1u);  // the one at 10 m has nothing within 2 m
    ASSERT_EQ(lights.size(), 3u);
    EXPECT_DOUBLE_EQ(lights[1].power, 25.0);
    EXPECT_DOUBLE_EQ(lights[0].power, 20.0);
}

TEST(Merge, LeavesKeptLightsAlone) {
    Settings settings = thesis();
    LightSet lights = {Light{{0, 0, 0}, 20.0, {1, 1, 1}}, Light{{0.5, 0, 0}, 5.0, {1, 1, 1}}};
    lights[1].flags |= LO_LIGHT_KEEP;
    EXPECT_EQ(mergeDimLights(lights, farFloor(), settings), 0u);
    lights[1].flags &= ~LO_LIGHT_KEEP;
    lights[0].flags |= LO_LIGHT_KEEP;  // nor does a kept light absorb
    EXPECT_EQ(mergeDimLights(lights, farFloor(), settings), 0u);
}

class Removal : public ::testing::Test {
protected:
    void SetUp() override {
        mesh = test::roomWithOneTable();
        mesh.addBox({0.5f, 0.5f, 0.0f}, {1.0f, 1.0f, 0.5f}, 2, false);  // a closed crate
        scene = std::make_unique<Scene>(mesh.arrays());
        settings.preset = Preset::Thesis;
        settings.up = Axis::Z;
    }

    RemovalCounts remove(LightSet &lights) {
        Objective objective(*scene, settings);
        const Evaluation at = objective.evaluate(lights, true);
        return removeLights(lights, at, *scene, settings, objective);
    }

    test::Mesh mesh;
    std::unique_ptr<Scene> scene;
    Settings settings;
};

// Direct light only: the lamp under the table lights no target at all.
TEST_F(Removal, TakesOutDimDeadAndOutsideLights) {
    settings.indirect = Toggle::Off;
    LightSet lights = {Light{{3.0, 2.0, 2.5}, 40.0, {1, 1, 1}},    // useful
                       Light{{2.0, 2.0, 2.5}, 3.14, {1, 1, 1}},    // never got going
                       Light{{0.75, 0.75, 0.25}, 30.0, {1, 1, 1}},  // inside the crate
                       Light{{3.0, 2.0, 3.5}, 30.0, {1, 1, 1}},    // above the ceiling
                       Light{{3.0, 2.0, 0.3}, 30.0, {1, 1, 1}}};   // under the table: lights no target
    const RemovalCounts counts = remove(lights);
    EXPECT_EQ(counts.dim, 1u);
    EXPECT_EQ(counts.outside, 2u);
    EXPECT_EQ(counts.dead, 1u);
    EXPECT_EQ(counts.stuck, 0u);
    ASSERT_EQ(lights.size(), 1u);
    EXPECT_EQ(lights[0].position, glm::dvec3(3.0, 2.0, 2.5));
}

// With indirect light the lamp under the table lights the table top after
// a bounce off the floor and walls: no direct light reaches a target, the
// model's light does, so it is kept (dead only with indirect light off).
TEST_F(Removal, KeepsALampThatLightsTheTargetsOnlyThroughBounces) {
    settings.indirect = Toggle::On;
    const Light under_table{{3.0, 2.0, 0.3}, 30.0, {1, 1, 1}};
    Objective objective(*scene, settings);
    EXPECT_EQ(largestContribution(under_table, *scene), 0.0);
    EXPECT_GT(modelledContribution(under_table, objective, *scene), 1e-6 * settings.units.radiance);
    LightSet lights = {under_table};
    EXPECT_EQ(remove(lights).total(), 0u);
    ASSERT_EQ(lights.size(), 1u);

    settings.indirect = Toggle::Off;
    EXPECT_EQ(remove(lights).dead, 1u);
    EXPECT_TRUE(lights.empty());
}

TEST_F(Removal, NeverTouchesKeptLights) {
    LightSet lights = {Light{{2.0, 2.0, 2.5}, 1.0, {1, 1, 1}}, Light{{0.75, 0.75, 0.25}, 30.0, {1, 1, 1}}};
    for (Light &light : lights) light.flags |= LO_LIGHT_KEEP;
    EXPECT_EQ(remove(lights).total(), 0u);
    EXPECT_EQ(lights.size(), 2u);
}

TEST_F(Removal, ADerivativeThatIsNotANumberDoesNotMakeALightStuck) {
    LightSet lights = {Light{{3.0, 2.0, 2.5}, 40.0, {1, 1, 1}}};
    Objective objective(*scene, settings);
    Evaluation at = objective.evaluate(lights, true);
    at.gradient[0].power = std::numeric_limits<double>::quiet_NaN();
    at.gradient[0].position = glm::dvec3(std::numeric_limits<double>::quiet_NaN());
    EXPECT_EQ(removeLights(lights, at, *scene, settings, objective).total(), 0u);
    EXPECT_EQ(lights.size(), 1u);
}

TEST_F(Removal, AFlatSceneKeepsTheLightsOverIt) {
    test::Mesh floor;
    floor.addGrid({0, 0, 0}, {4, 0, 0}, {0, 3, 0}, 4, 4, glm::vec3(0.5f), glm::vec3(0.1f), 1.0f);
    scene = std::make_unique<Scene>(floor.arrays());
    LightSet lights = {Light{{2.0, 1.5, 2.0}, 30.0, {1, 1, 1}},   // over it
                       Light{{2.0, 1.5, 9.0}, 30.0, {1, 1, 1}},   // beyond one scene size
                       Light{{5.0, 1.5, 1.0}, 30.0, {1, 1, 1}}};  // off its side
    const RemovalCounts counts = remove(lights);
    EXPECT_EQ(counts.outside, 2u);
    ASSERT_EQ(lights.size(), 1u);
    EXPECT_EQ(lights[0].position.z, 2.0);
}

TEST_F(Removal, StuckMeansTheSameAtEveryScale) {
    // The crate light in a model a thousand times smaller, with powers scaled
    // by 1e-6 to light it the same: still stuck, and the useful light not
    // (judged by its derivatives alone: the free-space test would take it out
    // first as inside solid).
    mesh.scale(1e-3f);
    scene = std::make_unique<Scene>(mesh.arrays());
    settings.insert_power *= 1e-6;
    settings.remove_out_of_bounds = false;
    LightSet lights = {Light{{3e-3, 2e-3, 2.5e-3}, 40e-6, {1, 1, 1}},
                       Light{{0.75e-3, 0.75e-3, 0.25e-3}, 30e-6, {1, 1, 1}}};
    const RemovalCounts counts = remove(lights);
    EXPECT_EQ(counts.stuck, 1u);
    EXPECT_EQ(counts.total(), 1u);
}

}  // namespace
}  // namespace lightopt
