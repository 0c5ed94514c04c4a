// The relative preset (setting_units.h): the same room at any scale and any
// light level, run with the same (default) settings, gives the same
// normalised result and the same lights, scaled.
#include <cmath>

#include <gtest/gtest.h>

#include "dynamic/loop.h"
#include "scaled_rooms.h"

namespace lightopt {
namespace {

using test::kVariants;
using test::Variant;

// The defaults, but for a shorter run.
Settings shortRun() {
    Settings settings;
    settings.up = Axis::Z;
    settings.effective_iterations = 3;
    settings.adam_iterations = 30;
    return settings;
}

// lights: at the reference scale; scaled with the room (positions with its
// length, powers with its light level and the square of its length).
RunResult runScaled(const Variant &variant, const Settings &settings, LightSet lights = {}) {
    const Scene scene = test::scaledRoom(variant).scene();
    for (Light &light : lights) {
        light.position *= variant.length;
        light.power *= variant.level * variant.length * variant.length;
    }
    return LightOptimization(scene, settings, lights).run({});
}

void expectTheSameLightsScaled(const Settings &settings, const LightSet &lights = {}) {
    const RunResult reference = runScaled({1.0, 1.0}, settings, lights);
    ASSERT_FALSE(reference.best.lights.empty());
    EXPECT_LT(reference.best.normalized, 0.5);
    for (const Variant variant : kVariants) {
        SCOPED_TRACE(testing::Message() << "length x" << variant.length << ", level x" << variant.level);
        const RunResult run = runScaled(variant, settings, lights);
        EXPECT_NEAR(run.best.normalized, reference.best.normalized, 1e-3 * reference.best.normalized);
        ASSERT_EQ(run.best.lights.size(), reference.best.lights.size());
        // Power goes with the light level and the square of the length.
        const double power_scale = variant.level * variant.length * variant.length;
        for (size_t l = 0; l < run.best.lights.size(); ++l) {
            const Light &a = run.best.lights[l], &b = reference.best.lights[l];
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(a.position[k] / variant.length, b.position[k], 1e-3) << "light " << l;
            EXPECT_NEAR(a.power / power_scale, b.power, 1e-3 * b.power) << "light " << l;
        }
        EXPECT_NEAR(run.best.penalty / run.best.phi, reference.best.penalty / reference.best.phi,
                    1e-3 * reference.best.penalty / reference.best.phi);
    }
}

TEST(Units, TheSameRoomAtAnyScaleAndLightLevelGetsTheSameLightsScaled) { expectTheSameLightsScaled(shortRun()); }

// penalty.height and penalty.power are per squared length and power unit, on
// the dark scene's objective: two lamps of ADAM's are pulled as hard at every
// scale.
TEST(Units, TheSoftConstraintsPullAsHardAtAnyScaleAndLightLevel) {
    Settings settings = shortRun();
    settings.method = Method::Adam;
    settings.iterations = 60;
    const LightSet lamps = {Light{{2.0, 2.0, 2.5}, 1.0, {1, 1, 1}}, Light{{4.0, 2.0, 1.8}, 3.0, {1, 1, 1}}};
    const RunResult free = runScaled({1.0, 1.0}, settings, lamps);
    settings.height_penalty = settings.power_penalty = 0.05;
    const RunResult pulled = runScaled({1.0, 1.0}, settings, lamps);
    ASSERT_EQ(pulled.best.lights.size(), 2u);
    EXPECT_GT(pulled.best.penalty, 1e-3 * pulled.best.phi);  // they bite
    EXPECT_NE(pulled.best.normalized, free.best.normalized);
    expectTheSameLightsScaled(settings, lamps);
}

TEST(Units, TheThesisPresetKeepsTheThesisNumbers) {
    test::Mesh mesh = test::roomWithOneTable();
    const Scene scene = mesh.scene();
    Settings settings;
    settings.preset = Preset::Thesis;
    settings.effective_iterations = 1;
    settings.adam_iterations = 0;
    settings.lbfgs_iterations = 1;
    settings.remove_dim = false;
    LightOptimization run(scene, settings, {});
    EXPECT_EQ(run.settings().insert_threshold, 0.15);
    EXPECT_EQ(run.settings().merge_threshold, 10.0);
    EXPECT_EQ(run.settings().merge_range, 1.0);
    EXPECT_EQ(run.settings().grid_power, 0.5);
    const RunResult result = run.run({});
    ASSERT_FALSE(result.events.empty());
    EXPECT_EQ(result.events[0].inserted_power, 3.14);  // the thesis's fixed insertion power
}

}  // namespace
}  // namespace lightopt
