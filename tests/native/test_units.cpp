// The relative preset (setting_units.h): the same room at any scale and any
// light level, run with the same (default) settings, gives the same
// normalised result and the same lights, scaled.
#include <cmath>

#include <gtest/gtest.h>

#include "dynamic/loop.h"
#include "scenes.h"

namespace lightopt {
namespace {

struct Variant {
    double length;  // the scene's positions times this
    double level;   // its targets times this
};

RunResult runScaled(const Variant &variant) {
    test::Mesh mesh = test::roomWithOneTable();
    mesh.scale(float(variant.length));
    for (float &t : mesh.target) t *= float(variant.level);
    const Scene scene = mesh.scene();
    Settings settings;  // the defaults, but for a shorter run
    settings.up = Axis::Z;
    settings.effective_iterations = 3;
    settings.adam_iterations = 30;
    return LightOptimization(scene, settings, {}).run({});
}

TEST(Units, TheSameRoomAtAnyScaleAndLightLevelGetsTheSameLightsScaled) {
    const RunResult reference = runScaled({1.0, 1.0});
    ASSERT_FALSE(reference.best.lights.empty());
    EXPECT_LT(reference.best.normalized, 0.5);
    for (const Variant variant : {Variant{1e-4, 1.0}, Variant{1e5, 1.0}, Variant{1.0, 1e-6}, Variant{1.0, 1e6},
                                  Variant{1e-4, 1e6}}) {
        SCOPED_TRACE(testing::Message() << "length x" << variant.length << ", level x" << variant.level);
        const RunResult run = runScaled(variant);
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
    }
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
    const RunResult result = run.run({});
    ASSERT_FALSE(result.events.empty());
    EXPECT_EQ(result.events[0].inserted_power, 3.14);  // the thesis's fixed insertion power
}

}  // namespace
}  // namespace lightopt
