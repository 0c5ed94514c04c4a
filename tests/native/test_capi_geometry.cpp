// A geometry apart from the goal through the C ABI: reference counts, goals
// updated in place, and the errors of bad goals.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "abi_lights.h"
#include "capi_fixture.h"
#include "scenes.h"

namespace {

using lightopt::test::Mesh;

class CapiGeometry : public ::testing::Test {
protected:
    void SetUp() override {
        mesh = lightopt::test::roomWithOneTable();
        ASSERT_EQ(lo_context_create(&ctx), LO_OK);
        ASSERT_EQ(lo_options_create(ctx, &options), LO_OK);
        for (const auto &[name, value] : {std::pair{"up", "z"}, {"insert.threshold", "0.01"},
                                          {"dynamic.iterations", "2"}, {"adam.iterations", "20"}})
            ASSERT_EQ(lo_options_set(options, name, value), LO_OK);
        ASSERT_EQ(lo_geometry_create(ctx, mesh.vertexCount(), mesh.positions.data(), mesh.normals.data(),
                                     mesh.albedo.data(), mesh.triangles.size() / 3, mesh.triangles.data(),
                                     &geometry),
                  LO_OK)
            << lo_last_error(ctx);
    }
    void TearDown() override {
        lo_geometry_release(geometry);
        lo_options_destroy(options);
        lo_context_destroy(ctx);
    }

    lo_scene *sceneOn(const std::vector<float> &target, const std::vector<float> &weight) {
        lo_scene *scene = nullptr;
        EXPECT_EQ(lo_scene_create_on_geometry(ctx, geometry, target.data(), weight.data(), &scene), LO_OK)
            << lo_last_error(ctx);
        return scene;
    }
    lo_scene *freshScene(const std::vector<float> &target, const std::vector<float> &weight) {
        lo_scene *scene = nullptr;
        EXPECT_EQ(lo_scene_create(ctx, mesh.vertexCount(), mesh.positions.data(), mesh.normals.data(),
                                  mesh.albedo.data(), target.data(), weight.data(), mesh.triangles.size() / 3,
                                  mesh.triangles.data(), &scene),
                  LO_OK);
        return scene;
    }
    // The lights of a short ADAM Dynamic run from no light.
    std::vector<lo_light> runLights(lo_scene *scene) {
        lo_run *run = nullptr;
        EXPECT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK) << lo_last_error(ctx);
        EXPECT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK) << lo_last_error(ctx);
        size_t count = 0;
        EXPECT_EQ(lo_run_lights(run, 0, nullptr, &count), LO_OK);
        std::vector<lo_light> lights = lightopt::test::blankLights(count);
        EXPECT_EQ(lo_run_lights(run, count, lights.data(), &count), LO_OK);
        lo_run_destroy(run);
        return lights;
    }
    double objectiveOf(lo_scene *scene, const lo_light &light) {
        lo_evaluation evaluation{};
        EXPECT_EQ(lo_scene_evaluate(scene, options, 1, &light, nullptr, &evaluation, nullptr), LO_OK)
            << lo_last_error(ctx);
        return evaluation.objective;
    }

    Mesh mesh;
    lo_context *ctx = nullptr;
    lo_options *options = nullptr;
    lo_geometry *geometry = nullptr;
    const lo_light lamp = lightopt::test::pointLight({3.0, 2.0, 2.5}, 40.0);
};

TEST_F(CapiGeometry, AScenePlusItsRunKeepTheGeometryAliveAfterTheCallerReleasesIt) {
    lo_scene *scene = sceneOn(mesh.target, mesh.weight);
    lo_geometry *held = nullptr;
    ASSERT_EQ(lo_scene_geometry(scene, &held), LO_OK);
    EXPECT_EQ(held, geometry);
    lo_geometry_release(geometry);  // the scene's reference remains
    geometry = nullptr;
    lo_run *run = nullptr;
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK);
    lo_scene_destroy(scene);  // the run holds the geometry and its own goal
    ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK) << lo_last_error(ctx);
    lo_run_summary summary{};
    ASSERT_EQ(lo_run_summary_get(run, &summary), LO_OK);
    EXPECT_GT(summary.light_count, 0u);
    lo_run_destroy(run);
}

TEST_F(CapiGeometry, RetainAndReleasePairUp) {
    lo_geometry_retain(geometry);
    lo_geometry_release(geometry);
    size_t vertices = 0, triangles = 0;
    ASSERT_EQ(lo_geometry_counts(geometry, &vertices, &triangles), LO_OK);
    EXPECT_EQ(vertices, mesh.vertexCount());
    EXPECT_EQ(triangles, mesh.triangles.size() / 3);
}

TEST_F(CapiGeometry, AGoalUpdatedInPlaceGivesWhatAFreshSceneGives) {
    std::vector<float> brighter = mesh.target;
    for (float &t : brighter) t *= 2.0f;
    lo_scene *updated = sceneOn(mesh.target, mesh.weight);
    const double before = objectiveOf(updated, lamp);
    ASSERT_EQ(lo_scene_set_goal(updated, brighter.data(), mesh.weight.data()), LO_OK) << lo_last_error(ctx);
    lo_scene *fresh = freshScene(brighter, mesh.weight);
    EXPECT_NE(objectiveOf(updated, lamp), before);
    EXPECT_EQ(objectiveOf(updated, lamp), objectiveOf(fresh, lamp));
    const std::vector<lo_light> a = runLights(updated), b = runLights(fresh);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_FALSE(a.empty());
    for (size_t i = 0; i < a.size(); ++i) {
        for (int k = 0; k < 3; ++k) EXPECT_EQ(a[i].position[k], b[i].position[k]) << "light " << i;
        EXPECT_EQ(a[i].power, b[i].power) << "light " << i;
    }
    lo_scene_destroy(updated);
    lo_scene_destroy(fresh);
}

TEST_F(CapiGeometry, ARunKeepsTheGoalItWasCreatedWith) {
    lo_scene *scene = sceneOn(mesh.target, mesh.weight);
    lo_scene *reference = sceneOn(mesh.target, mesh.weight);
    lo_run *run = nullptr;
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK);
    const std::vector<float> dark(mesh.target.size(), 0.0f);
    ASSERT_EQ(lo_scene_set_goal(scene, dark.data(), mesh.weight.data()), LO_OK);
    ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK) << lo_last_error(ctx);
    size_t count = 0;
    ASSERT_EQ(lo_run_lights(run, 0, nullptr, &count), LO_OK);
    EXPECT_EQ(count, runLights(reference).size());  // a dark goal would insert no light
    lo_run_destroy(run);
    lo_scene_destroy(scene);
    lo_scene_destroy(reference);
}

TEST_F(CapiGeometry, ABadGoalIsNamedAndLeavesTheOldOne) {
    lo_scene *scene = sceneOn(mesh.target, mesh.weight);
    const double before = objectiveOf(scene, lamp);
    std::vector<float> target = mesh.target;
    target[3 * 5 + 1] = NAN;
    EXPECT_EQ(lo_scene_set_goal(scene, target.data(), mesh.weight.data()), LO_ERROR_INVALID_SCENE);
    EXPECT_STREQ(lo_last_error(ctx), "target[5].g is NaN");
    std::vector<float> weight = mesh.weight;
    weight[7] = -1.0f;
    EXPECT_EQ(lo_scene_set_goal(scene, mesh.target.data(), weight.data()), LO_ERROR_INVALID_SCENE);
    EXPECT_STREQ(lo_last_error(ctx), "weight[7] = -1 is negative");
    EXPECT_EQ(lo_scene_set_goal(scene, nullptr, mesh.weight.data()), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_STREQ(lo_last_error(ctx), "target is NULL");
    EXPECT_EQ(objectiveOf(scene, lamp), before);
    lo_scene_destroy(scene);
}

TEST_F(CapiGeometry, BadGeometriesAndMissingHandlesAreNamed) {
    lo_scene *scene = nullptr;
    EXPECT_EQ(lo_scene_create_on_geometry(ctx, nullptr, mesh.target.data(), mesh.weight.data(), &scene),
              LO_ERROR_INVALID_ARGUMENT);
    EXPECT_STREQ(lo_last_error(ctx), "geometry is NULL");
    EXPECT_EQ(scene, nullptr);
    std::vector<float> positions = mesh.positions;
    positions[3 * 2] = INFINITY;
    lo_geometry *bad = nullptr;
    EXPECT_EQ(lo_geometry_create(ctx, mesh.vertexCount(), positions.data(), nullptr, mesh.albedo.data(),
                                 mesh.triangles.size() / 3, mesh.triangles.data(), &bad),
              LO_ERROR_INVALID_SCENE);
    EXPECT_STREQ(lo_last_error(ctx), "positions[2].x is infinite");
    EXPECT_EQ(bad, nullptr);
    EXPECT_EQ(lo_geometry_create(ctx, mesh.vertexCount(), mesh.positions.data(), nullptr, nullptr,
                                 mesh.triangles.size() / 3, mesh.triangles.data(), &bad),
              LO_ERROR_INVALID_ARGUMENT);
    EXPECT_STREQ(lo_last_error(ctx), "albedo is NULL");
    lo_geometry_release(nullptr);  // as free(NULL): nothing
}

using lightopt::test::logProgress;
using lightopt::test::ProgressLog;

// A build big enough for Embree's builder to report between its ends.
class CapiGeometryBuild : public CapiGeometry {
protected:
    void SetUp() override {
        CapiGeometry::SetUp();
        big.addGrid({0, 0, 0}, {40, 0, 0}, {0, 40, 0}, 400, 400);
    }
    lo_status build(ProgressLog &log, lo_geometry **out) {
        return lo_geometry_create_with_progress(ctx, big.vertexCount(), big.positions.data(), big.normals.data(),
                                                big.albedo.data(), big.triangles.size() / 3,
                                                big.triangles.data(), logProgress, &log, out);
    }
    Mesh big;
};

TEST_F(CapiGeometryBuild, TheBvhBuildReportsItsProgressFromZeroToOne) {
    ProgressLog log;
    lo_geometry *built = nullptr;
    ASSERT_EQ(build(log, &built), LO_OK) << lo_last_error(ctx);
    size_t vertices = 0;
    EXPECT_EQ(lo_geometry_counts(built, &vertices, nullptr), LO_OK);
    EXPECT_EQ(vertices, big.vertexCount());
    lo_geometry_release(built);
    ASSERT_GT(log.fractions.size(), 3u) << "no report between the build's ends";
    EXPECT_EQ(log.fractions.front(), 0.0);
    EXPECT_EQ(log.fractions.back(), 1.0);
    for (size_t i = 1; i < log.fractions.size(); ++i) EXPECT_GE(log.fractions[i], log.fractions[i - 1]) << i;
}

TEST_F(CapiGeometryBuild, ACancelDuringTheBvhBuildStopsItAndKeepsNothing) {
    ProgressLog log;
    log.cancel_above = 0.0;  // the first report after the start
    lo_geometry *built = reinterpret_cast<lo_geometry *>(&log);
    EXPECT_EQ(build(log, &built), LO_CANCELLED);
    EXPECT_EQ(built, nullptr);
    ASSERT_GE(log.fractions.size(), 2u);
    EXPECT_LT(log.fractions.back(), 1.0) << "the build ran to its end before it stopped";
    EXPECT_NE(std::string(lo_last_error(ctx)).find("cancelled with"), std::string::npos) << lo_last_error(ctx);
    // The context works on: the next build, not cancelled, succeeds.
    ProgressLog again;
    ASSERT_EQ(build(again, &built), LO_OK) << lo_last_error(ctx);
    lo_geometry_release(built);
}

TEST_F(CapiGeometryBuild, AWatchHoldsTheFractionAndTakesTheCancel) {
    lo_build_watch watch{-1.0, 0};
    lo_geometry *built = nullptr;
    const auto create = [&] {
        return lo_geometry_create_with_progress(ctx, big.vertexCount(), big.positions.data(), big.normals.data(),
                                                big.albedo.data(), big.triangles.size() / 3,
                                                big.triangles.data(), lo_build_watch_progress, &watch, &built);
    };
    ASSERT_EQ(create(), LO_OK) << lo_last_error(ctx);
    EXPECT_EQ(watch.fraction, 1.0);
    lo_geometry_release(built);
    watch = {-1.0, 1};
    EXPECT_EQ(create(), LO_CANCELLED);
    EXPECT_EQ(watch.fraction, 0.0);  // stopped at its first report
    EXPECT_EQ(built, nullptr);
    EXPECT_EQ(lo_build_watch_progress(0.5, nullptr), 0);
}

TEST_F(CapiGeometryBuild, ACancelBeforeTheBvhIsStartedIsHonoured) {
    ProgressLog log;
    log.cancel_above = -1.0;
    lo_geometry *built = nullptr;
    EXPECT_EQ(build(log, &built), LO_CANCELLED);
    EXPECT_EQ(log.fractions, std::vector<double>{0.0});
    EXPECT_EQ(built, nullptr);
}

}  // namespace
