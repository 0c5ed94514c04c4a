// The geometry shared by scenes: its transport is traced once, only when a
// light needs it, and a build can be watched and cancelled.
#include <memory>

#include <gtest/gtest.h>

#include "dynamic/loop.h"
#include "objective.h"
#include "radiance/transport.h"
#include "scenes.h"

namespace lightopt {
namespace {

const Settings kDefaults;
const LightSet kLamp = {Light{{3.0, 2.0, 2.5}, 40.0, {1, 1, 1}, LO_LIGHT_FREE_ALL}};

std::shared_ptr<const Transport> keptTransport(const Scene &scene) {
    return scene.geometry().transports().find(kDefaults.indirect_samples, kDefaults.indirect_bounce_samples,
                                              kDefaults.indirect_gather_cuts, kDefaults.indirect_edge_samples);
}

TEST(Geometry, ASceneWithNoLightTracesNoTransport) {
    const Scene scene = test::roomWithOneTable().scene();
    Objective objective(scene, kDefaults);
    const Evaluation dark = objective.evaluate({}, true, true);
    EXPECT_EQ(keptTransport(scene), nullptr);
    EXPECT_FALSE(objective.plan().complete);
    EXPECT_EQ(dark.phi, dark.phi0);
    objective.evaluate(kLamp, true);
    EXPECT_NE(keptTransport(scene), nullptr);
    ASSERT_TRUE(objective.plan().complete);
    EXPECT_TRUE(objective.plan().indirect.on) << objective.plan().indirect.reason;
}

TEST(Geometry, ScenesOnOneGeometryShareItsTransport) {
    const Scene first = test::roomWithOneTable().scene();
    Objective(first, kDefaults).evaluate(kLamp, false);
    const auto traced = keptTransport(first);
    ASSERT_NE(traced, nullptr);
    // Another target on the same weighted vertices: the same operator, not
    // traced again.
    const std::vector<float> target(3 * first.vertexCount(), 0.05f);
    const Scene second(first.sharedGeometry(), target.data(), first.weight().data());
    const Evaluation evaluation = Objective(second, kDefaults).evaluate(kLamp, false);
    EXPECT_EQ(keptTransport(second), traced);
    EXPECT_NE(evaluation.phi, Objective(first, kDefaults).evaluate(kLamp, false).phi);
}

TEST(Geometry, AGoalWithMoreWeightedVerticesExtendsTheGatherAndKeepsTheBounce) {
    const Scene first = test::roomWithOneTable().scene();
    Objective(first, kDefaults).evaluate(kLamp, false);
    const auto traced = keptTransport(first);
    ASSERT_NE(traced, nullptr);
    size_t weighted = 0;
    for (const float w : first.weight()) weighted += w > 0.0f;
    ASSERT_LT(weighted, first.vertexCount());
    EXPECT_EQ(traced->gather().raysTraced(), weighted * size_t(kDefaults.indirect_samples));

    const std::vector<float> target(3 * first.vertexCount(), 0.05f), weight(first.vertexCount(), 1.0f);
    const Scene every(first.sharedGeometry(), target.data(), weight.data());
    Objective(every, kDefaults).evaluate(kLamp, false);
    const auto extended = keptTransport(every);
    ASSERT_NE(extended, nullptr);
    EXPECT_EQ(&extended->bounce(), &traced->bounce());  // shared, not traced again
    // Only the rows not traced before are traced now.
    EXPECT_EQ(extended->gather().raysTraced(), (first.vertexCount() - weighted) * size_t(kDefaults.indirect_samples));
    EXPECT_TRUE(extended->gathers({}));
}

TEST(Geometry, ARunReportsTheBuildAndACancelInItKeepsNoTransport) {
    const Scene scene = test::roomWithOneTable().scene();
    LightOptimization run(scene, kDefaults, kLamp);
    int build_reports = 0;
    double last_fraction = -1.0;
    const RunResult result = run.run([&](const lo_progress &p) {
        if (p.phase != LO_PHASE_BUILD) return false;
        EXPECT_GT(p.build_fraction, last_fraction);
        last_fraction = p.build_fraction;
        return ++build_reports == 2;  // cancel inside the build
    });
    EXPECT_TRUE(result.cancelled);
    EXPECT_EQ(build_reports, 2);
    EXPECT_TRUE(run.log().empty());  // stopped before the first evaluation finished
    EXPECT_EQ(keptTransport(scene), nullptr);
    Objective(scene, kDefaults).evaluate(kLamp, false);  // a later use traces it whole
    EXPECT_NE(keptTransport(scene), nullptr);
}

}  // namespace
}  // namespace lightopt
