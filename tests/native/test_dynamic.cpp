// ADAM Dynamic (thesis 3.3, Algorithm 4.1) on rooms with table targets.
#include <cmath>

#include <glm/vec2.hpp>
#include <gtest/gtest.h>

#include "dynamic/loop.h"
#include "dynamic/merge.h"
#include "light_grid.h"
#include "scenes.h"
#include "setting_units.h"

namespace lightopt {
namespace {

// The targets here are 500 lx tables (L = 0.163); the thesis's threshold of
// 0.15 was for brighter targets and would call a light barely missing here.
Settings roomSettings() {
    Settings settings;
    settings.up = Axis::Z;
    settings.insert_threshold = 0.01;
    return settings;
}

RunResult optimize(const Scene &scene, const Settings &settings, LightSet start = {}) {
    LightOptimization optimization(scene, settings, std::move(start));
    return optimization.run({});
}

double horizontalDistance(const Light &light, glm::dvec2 point) {
    return std::hypot(light.position.x - point.x, light.position.y - point.y);
}

TEST(AdamDynamic, DarkRoomWithOneTableGetsLitFromNoLight) {
    const Scene scene = test::roomWithOneTable().scene();
    const RunResult result = optimize(scene, roomSettings());
    EXPECT_GE(result.best.lights.size(), 1u);
    EXPECT_LT(result.best.normalized, 0.05);
    EXPECT_EQ(result.checkpoints.front().normalized, 1.0);  // dark at the start
}

TEST(AdamDynamic, TwoRoomsJoinedByADoorGetALightOverEachTable) {
    const Scene scene = test::twoRoomsWithADoor().scene();
    // Direct light only: "a light over each table" is what direct light asks
    // for; with the walls' bounce two lights flanking a table, 1.4 m off,
    // light it as well (0.10% against 0.17%), depending on the transport's
    // sample directions.
    Settings settings = roomSettings();
    settings.indirect = Toggle::Off;
    const RunResult result = optimize(scene, settings);
    ASSERT_GE(result.best.lights.size(), 2u);
    for (const glm::dvec2 table : {glm::dvec2(2.0, 2.0), glm::dvec2(6.0, 2.0)}) {
        int over = 0;
        for (const Light &light : result.best.lights)
            if (horizontalDistance(light, table) < 1.0) ++over;
        EXPECT_GE(over, 1) << "no light over the table at x = " << table.x;
    }
    EXPECT_LT(result.best.normalized, 0.05);
}

// Merging takes a dim light into a bright one near it; lights that stay
// bright are kept, so two lamps' light may end as a few bright lights near
// each (how many depends on the path: 3 to 6 with the transport's sample
// count from 128 to 1024). What merging promises is checked: most of the
// grid goes, no dim light is left next to a bright one, and the result is
// no worse than ADAM's with all 25.
TEST(AdamDynamic, MergingShrinksAnOverfullGridWithoutLosingToAdam) {
    const Scene scene = test::roomLitByTwoLamps().scene();
    Settings settings = roomSettings();
    const LightSet grid = gridLights(scene, Axis::Z, 5, 5, 2.0);
    const RunResult dynamic = optimize(scene, settings, grid);
    settings.method = Method::Adam;
    const RunResult adam = optimize(scene, settings, grid);
    EXPECT_EQ(adam.best.lights.size(), 25u);
    EXPECT_LT(dynamic.best.lights.size(), grid.size() / 2);
    LightSet merged = dynamic.best.lights;
    EXPECT_EQ(mergeDimLights(merged, scene, resolveUnits(scene, roomSettings())), 0u);
    EXPECT_LE(dynamic.best.normalized, adam.best.normalized);
}

TEST(AdamDynamic, ALightInsideAClosedBoxIsRemoved) {
    test::Mesh mesh = test::roomWithOneTable();
    mesh.addBox({0.5f, 0.5f, 0.0f}, {1.0f, 1.0f, 0.5f}, 2, false);  // a closed crate
    const Scene scene = mesh.scene();
    const LightSet start = {Light{{3.0, 2.0, 2.8}, 45.0, {1, 1, 1}}, Light{{0.75, 0.75, 0.25}, 30.0, {1, 1, 1}}};
    const RunResult result = optimize(scene, roomSettings(), start);
    for (const Light &light : result.best.lights)
        EXPECT_FALSE(light.position.x < 1.0 && light.position.y < 1.0 && light.position.z < 0.5)
            << "the light in the crate survived";
    EXPECT_GE(result.best.lights.size(), 1u);
}

TEST(AdamDynamic, AZeroPowerLightIsNotStuckAtTheBoundary) {
    const Scene scene = test::roomWithOneTable().scene();
    Settings settings = roomSettings();
    settings.method = Method::Adam;
    const RunResult result = optimize(scene, settings, {Light{{3.0, 2.0, 2.5}, 0.0, {1, 1, 1}}});
    ASSERT_EQ(result.best.lights.size(), 1u);
    EXPECT_GT(result.best.lights[0].power, 10.0);
    EXPECT_LT(result.best.normalized, 0.5);
}

TEST(AdamDynamic, TheSameSeedGivesTheSameLights) {
    const Scene scene = test::twoRoomsWithADoor().scene();
    Settings settings = roomSettings();
    settings.seed = 7;
    const RunResult first = optimize(scene, settings);
    const RunResult second = optimize(scene, settings);
    ASSERT_EQ(first.best.lights.size(), second.best.lights.size());
    for (size_t i = 0; i < first.best.lights.size(); ++i) {
        EXPECT_EQ(first.best.lights[i].position, second.best.lights[i].position);
        EXPECT_EQ(first.best.lights[i].power, second.best.lights[i].power);
    }
    EXPECT_EQ(first.best.phi, second.best.phi);
}

TEST(AdamDynamic, ACancelledRunReturnsItsBestLightsPromptly) {
    const Scene scene = test::twoRoomsWithADoor().scene();
    LightOptimization optimization(scene, roomSettings(), {});
    uint64_t seen = 0;
    const RunResult result = optimization.run([&](const lo_progress &progress) {
        seen = progress.evaluations;
        return progress.evaluations >= 150;  // cancel midway through the second iteration
    });
    EXPECT_TRUE(result.cancelled);
    EXPECT_EQ(seen, 150u);
    EXPECT_EQ(optimization.log().size(), 150u);
    // The best light set evaluated so far, not the dark start.
    double best_logged = 1.0;
    for (const LogRow &row : optimization.log()) best_logged = std::min(best_logged, row.normalized);
    EXPECT_LT(result.best.normalized, 0.5);
    EXPECT_LE(result.best.normalized, best_logged + 1e-12);
    EXPECT_FALSE(result.best.lights.empty());
}

TEST(AdamDynamic, TheBestCheckpointNeverRises) {
    const Scene scene = test::twoRoomsWithADoor().scene();
    const RunResult result = optimize(scene, roomSettings());
    // The result is the best checkpoint, then leveled (dynamic/level.h).
    for (const Snapshot &checkpoint : result.checkpoints) EXPECT_LE(result.fittedTotal(), checkpoint.total());
}

}  // namespace
}  // namespace lightopt
