// Mounting (mounting.h) and the per-lamp and per-run limits (lamp_limits.h)
// of issue 13, on the room with one table: lights kept exactly on the
// ceiling, a wall or a region after every evaluation of every method; locks
// and power limits through merge and removal; contradictory input refused.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "dynamic/explanation.h"
#include "dynamic/loop.h"
#include "dynamic/merge.h"
#include "dynamic/removal.h"
#include "error.h"
#include "lamp_limits.h"
#include "light_grid.h"
#include "optim/parameter_space.h"
#include "scenes.h"
#include "setting_units.h"

namespace lightopt {
namespace {

constexpr double kCeiling = 3.0;  // the room is [0, 6] x [0, 4] x [0, 3]

Settings roomSettings(Method method = Method::Dynamic) {
    Settings settings;
    settings.up = Axis::Z;
    settings.insert_threshold = 0.01;
    settings.method = method;
    settings.effective_iterations = 4;
    settings.iterations = 40;
    return settings;
}

// One byte per triangle: kind where every corner passes `on`.
std::vector<uint8_t> maskWhere(const Scene &scene, MountKind kind, const std::function<bool(glm::vec3)> &on) {
    std::vector<uint8_t> mask(scene.triangleCount(), 0);
    for (size_t t = 0; t < mask.size(); ++t) {
        const glm::uvec3 tri = scene.triangles()[t];
        if (on(scene.positions()[tri.x]) && on(scene.positions()[tri.y]) && on(scene.positions()[tri.z]))
            mask[t] = uint8_t(kind);
    }
    return mask;
}

Scene ceilingMountedRoom() {
    Scene scene = test::roomWithOneTable().scene();
    const auto mask = maskWhere(scene, MountKind::Ceiling, [](glm::vec3 p) { return p.z > 2.999f; });
    scene.setMounting(makeMountingGoal(scene.geometry(), mask.data(), 0, nullptr));
    return scene;
}

// Runs and calls check on the lights of every evaluation.
RunResult runChecking(const Scene &scene, const Settings &settings, LightSet start,
                      const std::function<void(const Light &)> &check) {
    LightOptimization optimization(scene, settings, std::move(start));
    size_t evaluations = 0;
    optimization.setEvaluationFilter([&](Evaluation &, lo_phase) {
        ++evaluations;
        for (const Light &light : optimization.currentLights()) check(light);
    });
    RunResult result = optimization.run({});
    EXPECT_GT(evaluations, 10u);
    for (const Light &light : result.best.lights) check(light);
    return result;
}

LightSet gridStart(const Scene &scene, const Settings &settings) {
    const Mounting mounting = mountingFor(scene, settings);
    return gridLights(scene, settings.up, 2, 2, 20.0, &mounting);
}

TEST(Mounting, EveryMethodKeepsEveryLightOnTheCeilingAtTheHangDistance) {
    const Scene scene = ceilingMountedRoom();
    for (const Method method : {Method::Dynamic, Method::Adam, Method::Lbfgs}) {
        Settings settings = roomSettings(method);
        settings.mounting_hang = 0.1;
        const LightSet start = method == Method::Dynamic ? LightSet{} : gridStart(scene, settings);
        const RunResult result = runChecking(scene, settings, start, [&](const Light &light) {
            ASSERT_NEAR(light.position.z, kCeiling - 0.1, 1e-9) << methodName(method);
        });
        EXPECT_GE(result.best.lights.size(), 1u) << methodName(method);
        EXPECT_LT(result.best.normalized, 0.5) << methodName(method);
    }
}

// A spot or area light is placed by its type's own rule, not on the
// candidate's position: it is mounted on insertion like any light.
TEST(Mounting, SpotAndAreaLightsAreInsertedOnTheCeiling) {
    const Scene scene = ceilingMountedRoom();
    for (const LightTypes types : {LightTypes::Spot, LightTypes::Area}) {
        Settings settings = roomSettings();
        settings.light_types = types;
        settings.mounting_hang = 0.1;
        const RunResult result = runChecking(scene, settings, {}, [&](const Light &light) {
            ASSERT_NEAR(light.position.z, kCeiling - 0.1, 1e-9) << int(types);
        });
        EXPECT_GE(result.best.lights.size(), 1u) << int(types);
    }
}

TEST(Mounting, AWallMountedLightStaysOnTheWall) {
    Scene scene = test::roomWithOneTable().scene();
    const auto mask = maskWhere(scene, MountKind::Wall, [](glm::vec3 p) { return p.x < 1e-4f; });
    scene.setMounting(makeMountingGoal(scene.geometry(), mask.data(), 0, nullptr));
    Settings settings = roomSettings();
    settings.mounting_hang = 0.25;
    const RunResult result = runChecking(scene, settings, {}, [](const Light &light) {
        ASSERT_NEAR(light.position.x, 0.25, 1e-9);  // the wall's normal faces +x, into the room
    });
    EXPECT_GE(result.best.lights.size(), 1u);
}

TEST(Mounting, ARegionHoldsEveryLightInsideItsBox) {
    Scene scene = test::roomWithOneTable().scene();
    const double box[6] = {1.0, 1.0, 2.0, 2.0, 3.0, 2.5};
    scene.setMounting(makeMountingGoal(scene.geometry(), nullptr, 1, box));
    for (const Method method : {Method::Dynamic, Method::Adam, Method::Lbfgs}) {
        const Settings settings = roomSettings(method);
        const LightSet start = method == Method::Dynamic ? LightSet{} : gridStart(scene, settings);
        runChecking(scene, settings, start, [&](const Light &light) {
            for (int k = 0; k < 3; ++k) {
                ASSERT_GE(light.position[k], box[k]) << methodName(method);
                ASSERT_LE(light.position[k], box[3 + k]) << methodName(method);
            }
        });
    }
}

TEST(Mounting, TheGradientLosesItsNormalPartOnTheCeilingAndIsCutAtABoxFace) {
    const Scene scene = ceilingMountedRoom();
    const Mounting ceiling = mountingFor(scene, roomSettings());
    const glm::dvec3 on = ceiling.project({3.0, 2.0, 1.0});
    EXPECT_NEAR(on.z, kCeiling - 0.1, 1e-12);
    const glm::dvec3 g = ceiling.tangent(on, {0.3, -0.2, 5.0});
    EXPECT_DOUBLE_EQ(g.x, 0.3);
    EXPECT_DOUBLE_EQ(g.y, -0.2);
    EXPECT_NEAR(g.z, 0.0, 1e-15);

    Scene boxed = test::roomWithOneTable().scene();
    const double box[6] = {1.0, 1.0, 1.0, 2.0, 2.0, 2.0};
    boxed.setMounting(makeMountingGoal(boxed.geometry(), nullptr, 1, box));
    const Mounting region = mountingFor(boxed, roomSettings());
    const glm::dvec3 corner = region.project({5.0, 0.0, 1.5});
    EXPECT_EQ(corner, glm::dvec3(2.0, 1.0, 1.5));
    // Descent (-g) toward +x and -y would leave the box: cut; along z it may go.
    EXPECT_EQ(region.tangent(corner, {-1.0, 1.0, -1.0}), glm::dvec3(0.0, 0.0, -1.0));
    EXPECT_EQ(region.tangent(corner, {1.0, -1.0, 1.0}), glm::dvec3(1.0, -1.0, 1.0));
}

TEST(Mounting, TheParameterSpaceProjectsTheGradientAndEveryStep) {
    const Scene scene = ceilingMountedRoom();
    const Settings settings = resolveUnits(scene, roomSettings());
    const Mounting mounting = mountingFor(scene, settings);
    const LightSet lights = {Light{{3.0, 2.0, 2.9}, 20.0}};
    const ParameterSpace space(lights, freeFlags(lights, LO_LIGHT_FREE_ALL), settings, nullptr, &mounting);
    const Eigen::VectorXd x = space.pack(lights);
    std::vector<LightGradient> gradient(1);
    gradient[0].position = {1.0, 2.0, 3.0};
    const Eigen::VectorXd g = space.chain(x, gradient);
    EXPECT_NEAR(g[2], 0.0, 1e-15);  // z: the ceiling's normal
    Eigen::VectorXd off = x;
    off[2] -= 0.5;  // half a unit below the ceiling's plane
    LightSet stepped = lights;
    space.unpack(space.constrainStep(x, off), stepped);
    EXPECT_NEAR(stepped[0].position.z, kCeiling - 0.1, 1e-12);
}

TEST(Mounting, AMergedLightLandsOnTheCeiling) {
    const Scene scene = ceilingMountedRoom();
    Settings settings = roomSettings();
    settings.preset = Preset::Thesis;
    settings.merge_range = 0.0;
    LightSet lights = {Light{{1.0, 1.0, 2.9}, 40.0}, Light{{4.0, 3.0, 2.9}, 5.0}};
    ASSERT_EQ(mergeDimLights(lights, scene, settings), 1u);
    EXPECT_NEAR(lights[0].position.z, kCeiling - 0.1, 1e-9);
}

TEST(LampLimits, ALockedDimLampIsNeitherMergedNorRemoved) {
    const Scene scene = test::roomWithOneTable().scene();
    Settings settings = roomSettings();
    settings.preset = Preset::Thesis;
    settings.merge_range = 0.0;
    const Light locked{{1.0, 1.0, 2.5}, 0.5, glm::dvec3(1.0), LO_LIGHT_FREE_POWER | LO_LIGHT_FREE_COLOR};
    LightSet lights = {Light{{3.0, 2.0, 2.5}, 40.0}, locked};
    EXPECT_EQ(mergeDimLights(lights, scene, settings), 0u);
    Objective objective(scene, resolveUnits(scene, settings));
    const Evaluation evaluation = objective.evaluate(lights, true);
    removeLights(lights, evaluation, scene, resolveUnits(scene, settings), objective);
    ASSERT_EQ(lights.size(), 2u);
    EXPECT_EQ(lights[1].position, locked.position);
    EXPECT_EQ(lights[1].power, locked.power);
}

TEST(LampLimits, ARunHoldsLockedLampsAndEveryPowerLimitThroughMergeAndRemoval) {
    const Scene scene = test::roomWithOneTable().scene();
    Settings settings = roomSettings();
    settings.power_max = 30.0;
    settings.power_min = 4.0;
    Light position_locked{{1.0, 1.0, 2.5}, 10.0, glm::dvec3(1.0), LO_LIGHT_FREE_POWER | LO_LIGHT_FREE_COLOR};
    position_locked.max_power = 12.0;  // its own, below the run's
    const Light power_locked{{5.0, 3.0, 2.5}, 100.0, glm::dvec3(1.0), LO_LIGHT_FREE_POSITION | LO_LIGHT_FREE_COLOR};
    const LightSet start = {position_locked, power_locked, Light{{3.0, 2.0, 2.0}, 50.0}};
    LightOptimization optimization(scene, settings, start);
    optimization.setEvaluationFilter([&](Evaluation &, lo_phase) {
        for (const Light &light : optimization.currentLights()) {
            if (!light.has(LO_LIGHT_FREE_POWER)) continue;
            ASSERT_GE(light.power, 4.0 * (1 - 1e-12));
            ASSERT_LE(light.power, powerRange(light, settings).hi * (1 + 1e-12));
            ASSERT_LE(powerRange(light, settings).hi, 30.0);
        }
    });
    const RunResult result = optimization.run({});
    int found_position = 0, found_power = 0;
    for (const Light &light : result.best.lights) {
        if (light.position == position_locked.position) {
            ++found_position;
            EXPECT_LE(light.power, 12.0 * (1 + 1e-12));
        }
        if (!light.has(LO_LIGHT_FREE_POWER)) {
            ++found_power;
            EXPECT_EQ(light.power, 100.0);  // a locked power is the caller's, above power.max or not
        }
    }
    EXPECT_EQ(found_position, 1);
    EXPECT_EQ(found_power, 1);
    EXPECT_NE(explanation(result, optimization.settings()).find("Locked: 1 lamp position and 1 lamp power"),
              std::string::npos);
}

TEST(LampLimits, ACostPerLightTradesLightsForAccuracy) {
    const Scene scene = test::twoRoomsWithADoor().scene();
    Settings settings = roomSettings();
    settings.indirect = Toggle::Off;
    settings.effective_iterations = 6;
    const RunResult free = LightOptimization(scene, settings, {}).run({});
    settings.light_cost = 0.5;  // no light is worth half the dark objective here
    const RunResult costly = LightOptimization(scene, settings, {}).run({});
    EXPECT_LT(costly.best.lights.size(), free.best.lights.size());
    EXPECT_GT(costly.best.normalized, free.best.normalized);
}

void expectRefused(const std::function<void()> &body, const std::string &message) {
    try {
        body();
        ADD_FAILURE() << "not refused: " << message;
    } catch (const Error &error) {
        EXPECT_EQ(error.what(), message);
    }
}

TEST(LampLimits, ContradictoryInputIsRefusedWithAMessage) {
    const Scene scene = test::roomWithOneTable().scene();
    std::vector<uint8_t> mask(scene.triangleCount(), 0);
    mask[5] = 7;
    expectRefused([&] { makeMountingGoal(scene.geometry(), mask.data(), 0, nullptr); },
                  "mounting[5] = 7 is not 0 (none), 1 (ceiling) or 2 (wall)");
    const double empty[6] = {0, 0, 2, 1, 1, 1};
    expectRefused([&] { makeMountingGoal(scene.geometry(), nullptr, 1, empty); },
                  "mounting regions[0] is empty: min.z = 2 > max.z = 1");
    Settings settings = roomSettings();
    settings.power_min = 50.0;
    settings.power_max = 20.0;
    expectRefused([&] { LightOptimization(scene, settings, {}); }, "power.min = 50 W is above power.max = 20 W");
    Light lamp{{3.0, 2.0, 2.0}, 10.0};
    lamp.min_power = 8.0;
    lamp.max_power = 6.0;
    LightSet lamps = {lamp};
    expectRefused([&] { validateLights(lamps); }, "lights[0].min_power = 8 W is above its max_power = 6 W");
    lamp.min_power = 0.0;
    lamp.max_power = 6.0;
    settings.power_max = 0.0;
    settings.power_min = 7.0;
    expectRefused([&] { LightOptimization(scene, settings, {lamp}); },
                  "lights[0]: its power limits [0, 6] W and the run's power.min = 7 W / power.max = 0 W leave "
                  "no power to choose");
    expectRefused([&] { setOption(settings, "max_lights", "0"); },
                  "option max_lights: '0' is not an integer in [1, 1073741824]");
    settings = roomSettings();
    settings.max_lights = 1;
    const Light locked{{3.0, 2.0, 2.0}, 10.0, glm::dvec3(1.0), LO_LIGHT_KEEP};
    expectRefused([&] { LightOptimization(scene, settings, {locked, locked}); },
                  "the run starts with 2 lights, more than max_lights = 1");
}

TEST(Mounting, MarkedTrianglesOfZeroAreaAreNoSurface) {
    test::Mesh mesh = test::roomWithOneTable();
    const uint32_t v = uint32_t(mesh.vertexCount());
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) mesh.positions.push_back(1.0f);
        for (int k = 0; k < 3; ++k) mesh.albedo.push_back(0.5f);
        for (int k = 0; k < 3; ++k) mesh.target.push_back(0.0f);
        mesh.weight.push_back(0.0f);
        if (!mesh.normals.empty())
            for (int k = 0; k < 3; ++k) mesh.normals.push_back(k == 2 ? 1.0f : 0.0f);
    }
    mesh.triangles.insert(mesh.triangles.end(), {v, v + 1, v + 2});
    const Scene scene = mesh.scene();
    std::vector<uint8_t> mask(scene.triangleCount(), 0);
    mask.back() = 1;
    expectRefused([&] { makeMountingGoal(scene.geometry(), mask.data(), 0, nullptr); },
                  "mounting: the 1 triangles marked as ceiling or wall all have zero area: no surface to mount on");
}

}  // namespace
}  // namespace lightopt
