// The level step (dynamic/level.h): a run's result gives the targets, on
// average, what was painted; `level off` keeps least squares' powers, which
// leave a target that cannot be lit evenly below it on average.
#include <gtest/gtest.h>

#include "dynamic/explanation.h"
#include "dynamic/loop.h"
#include "free_space.h"
#include "scenes.h"
#include "uniformity.h"

namespace lightopt {
namespace {

// The room's floor painted whole, lit by one lamp whose position is locked:
// no power of it lights the floor evenly (bright below, dim in the corners).
test::Mesh roomWithItsFloorPainted() {
    test::Mesh mesh = test::roomWithOneTable();
    mesh.paintTarget({0.0f, 0.0f, -1e-4f}, {6.0f, 4.0f, 1e-4f}, glm::vec3(test::kTableTarget), {0, 0, 1});
    return mesh;
}

Light lampAt(glm::dvec3 position, uint32_t flags) {
    Light light{position, 0.5, {1, 1, 1}};
    light.flags = flags;
    return light;
}

// L-BFGS on the power of the lamps given.
Settings powerFit(Level level) {
    Settings settings;
    settings.up = Axis::Z;
    settings.method = Method::Lbfgs;
    settings.iterations = 50;
    settings.level = level;
    return settings;
}

double meanOf(const Scene &scene, const Settings &settings, const LightSet &lights) {
    Objective objective(scene, settings);
    return meanShare(scene, objective.evaluate(lights, false).radiance);
}

TEST(Level, TheResultGivesTheTargetsTheirMeanWhereLeastSquaresFallsShort) {
    const test::Mesh mesh = roomWithItsFloorPainted();
    const Scene scene = mesh.scene();
    const LightSet lamp = {lampAt({3.0, 2.0, 2.5}, LO_LIGHT_FREE_POWER)};
    const RunResult fitted = LightOptimization(scene, powerFit(Level::Off), lamp).run({});
    const RunResult leveled = LightOptimization(scene, powerFit(Level::Mean), lamp).run({});
    ASSERT_EQ(fitted.best.lights.size(), 1u);
    EXPECT_FALSE(fitted.level);
    const double fitted_mean = meanOf(scene, powerFit(Level::Off), fitted.best.lights);
    EXPECT_LT(fitted_mean, 0.9);  // least squares falls short
    ASSERT_TRUE(leveled.level);
    ASSERT_EQ(leveled.best.lights.size(), 1u);
    EXPECT_NEAR(meanOf(scene, powerFit(Level::Mean), leveled.best.lights), 1.0, 1e-6);
    EXPECT_NEAR(leveled.level->mean_after, 1.0, 1e-6);
    EXPECT_NEAR(leveled.level->mean_before, fitted_mean, 1e-9);
    // The same run up to the last step, then one factor on the power.
    EXPECT_NEAR(leveled.best.lights[0].power, leveled.level->factor * fitted.best.lights[0].power,
                1e-9 * leveled.best.lights[0].power);
    EXPECT_GT(leveled.best.normalized, fitted.best.normalized);  // the price, in least squares
    bool said = false;
    for (const std::string &line : iterationLines(leveled)) said |= line.rfind("level: every lamp's power x", 0) == 0;
    EXPECT_TRUE(said);
}

// The progress line's "best" is what the report states, leveled or not.
TEST(Level, TheLastProgressReportHoldsTheLeveledResult) {
    const test::Mesh mesh = roomWithItsFloorPainted();
    const Scene scene = mesh.scene();
    const LightSet lamp = {lampAt({3.0, 2.0, 2.5}, LO_LIGHT_FREE_POWER)};
    lo_progress last{};
    const RunResult leveled = LightOptimization(scene, powerFit(Level::Mean), lamp).run([&](const lo_progress &p) {
        last = p;
        return false;
    });
    ASSERT_TRUE(leveled.level);
    EXPECT_GT(leveled.best.normalized, leveled.level->normalized_before);
    EXPECT_DOUBLE_EQ(last.best_normalized_objective, leveled.best.normalized);
    EXPECT_DOUBLE_EQ(last.normalized_objective, leveled.best.normalized);
}

// Targets painted to two levels, as a table at 300 lx beside a sofa at 100
// lx: the level gives them in all the light painted (sum of weight x area x
// radiance), so the brighter target weighs three times per square metre;
// the mean of shares, which weighs them alike, ends elsewhere.
TEST(Level, TargetsPaintedToTwoLevelsGetTheLightPaintedInAll) {
    test::Mesh mesh = test::roomWithOneTable();
    const glm::vec3 bright(test::kTableTarget), dim = bright / 3.0f;
    mesh.paintTarget({0.0f, 0.0f, -1e-4f}, {3.0f, 4.0f, 1e-4f}, bright, {0, 0, 1});
    mesh.paintTarget({3.0f, 0.0f, -1e-4f}, {6.0f, 4.0f, 1e-4f}, dim, {0, 0, 1});
    const Scene scene = mesh.scene();
    Settings settings = powerFit(Level::Mean);
    settings.iterations = 0;  // the lamp as given, then leveled
    const LightSet lamp = {lampAt({4.5, 2.0, 2.5}, LO_LIGHT_FREE_POWER)};  // over the dim half
    const RunResult result = LightOptimization(scene, settings, lamp).run({});
    ASSERT_TRUE(result.level);
    Objective objective(scene, settings);
    const std::vector<glm::dvec3> radiance = objective.evaluate(result.best.lights, false).radiance;
    double delivered = 0.0, painted = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const double m = double(scene.weight()[v]) * scene.area()[v];
        delivered += m * (radiance[v].x + radiance[v].y + radiance[v].z);
        const glm::vec3 &t = scene.target()[v];
        painted += m * (double(t.x) + t.y + t.z);
    }
    EXPECT_NEAR(delivered / painted, 1.0, 1e-6);
    EXPECT_NEAR(result.level->mean_after, 1.0, 1e-6);
    // The lamp over the dim half lights it more than its share: by the mean
    // of shares it would be dimmed further.
    EXPECT_GT(meanShare(scene, radiance), 1.05);
}

TEST(Level, ALampWhosePowerIsLockedKeepsItAndTheOthersMakeUpTheMean) {
    const test::Mesh mesh = roomWithItsFloorPainted();
    const Scene scene = mesh.scene();
    Settings settings = powerFit(Level::Mean);
    settings.iterations = 0;  // the result is the lamps as given, then leveled
    const LightSet lamps = {lampAt({2.0, 2.0, 2.5}, LO_LIGHT_FREE_ALL & ~LO_LIGHT_FREE_POWER),
                            lampAt({4.0, 2.0, 2.5}, LO_LIGHT_FREE_ALL)};
    const RunResult result = LightOptimization(scene, settings, lamps).run({});
    ASSERT_EQ(result.best.lights.size(), 2u);
    EXPECT_EQ(result.best.lights[0].power, 0.5);
    EXPECT_GT(result.best.lights[1].power, 0.5);
    EXPECT_NEAR(meanOf(scene, settings, result.best.lights), 1.0, 1e-6);
}

TEST(Run, LeavesTargetsNoLightCanReachOutOfItsObjective) {
    test::Mesh mesh = test::roomWithOneTable();
    // A crate on the floor, painted whole: its bottom lies on the floor.
    mesh.addBox({0.5f, 0.5f, 0.0f}, {1.0f, 1.0f, 0.5f}, 2, false, glm::vec3(0.5f));
    mesh.paintTarget({0.5f, 0.5f, 0.0f}, {1.0f, 1.0f, 0.5f}, glm::vec3(test::kTableTarget));
    const Scene scene = mesh.scene();
    const UnlitTargets unlit = FreeSpace(scene).unlitTargets();
    ASSERT_GT(unlit.count(), 0u);
    Settings settings;
    settings.up = Axis::Z;
    settings.effective_iterations = 3;
    settings.adam_iterations = 30;
    const RunResult result = LightOptimization(scene, settings, {}).run({});
    ASSERT_FALSE(result.best.lights.empty());
    const double phi0 = result.best.phi / result.best.normalized;
    EXPECT_NEAR(phi0, darkObjective(*withoutTargets(scene, unlit)), 1e-9 * phi0);
    EXPECT_LT(phi0, 0.999 * darkObjective(scene));
}

}  // namespace
}  // namespace lightopt
