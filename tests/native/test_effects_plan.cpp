// The effects plan: each decision, its reason, what it guarantees when it
// leaves an effect out, and that the user can force every effect.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "error.h"
#include "mesh_builder.h"
#include "objective.h"

namespace lightopt {
namespace {

test::Mesh bareRoom(float albedo = 0.6f) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {4, 3, 2.5f}, 8, true, glm::vec3(albedo));
    mesh.paintTarget({-0.01f, -0.01f, -0.01f}, {4.01f, 3.01f, 0.01f}, glm::vec3(0.1f));
    return mesh;
}

const LightSet kTwoLights = {Light{{1.0, 1.0, 2.0}, 20.0, {1, 1, 1}},
                             Light{{3.0, 2.0, 1.5}, 10.0, {1.0, 0.8, 0.6}}};

Settings with(std::initializer_list<std::pair<const char *, const char *>> options) {
    Settings settings;
    for (const auto &[name, value] : options) setOption(settings, name, value);
    return settings;
}

Evaluation evaluateAll(const Scene &scene, const Settings &settings, const LightSet &lights,
                       uint64_t *shadow_rays = nullptr) {
    Objective objective(scene, settings);
    Evaluation e = objective.evaluate(lights, true, true);
    if (shadow_rays) *shadow_rays = objective.direct().shadowRaysTraced();
    return e;
}

double largestDifference(const std::vector<glm::dvec3> &a, const std::vector<glm::dvec3> &b) {
    double largest = 0.0;
    for (size_t v = 0; v < a.size(); ++v)
        for (int k = 0; k < 3; ++k) largest = std::max(largest, std::abs(a[v][k] - b[v][k]));
    return largest;
}

double brightest(const std::vector<glm::dvec3> &radiance) {
    double largest = 0.0;
    for (const glm::dvec3 &l : radiance) largest = std::max({largest, l.x, l.y, l.z});
    return largest;
}

// What a radiance error of at most epsilon per vertex and channel can do to
// phi = 1/2 sum_v m_v |r_v|^2, given the residuals r of one side.
double objectiveChangeBound(const Scene &scene, const std::vector<glm::dvec3> &radiance, double epsilon) {
    double bound = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const double mass = double(scene.weight()[v]) * scene.area()[v];
        const glm::dvec3 r = radiance[v] - glm::dvec3(scene.target()[v]);
        bound += mass * ((std::abs(r.x) + std::abs(r.y) + std::abs(r.z)) * epsilon + 1.5 * epsilon * epsilon);
    }
    return bound;
}

TEST(EffectsPlan, ABareConvexRoomNeedsNoShadowRay) {
    const Scene scene = bareRoom().scene();
    Objective objective(scene, Settings{});
    objective.completePlan(kTwoLights);
    ASSERT_FALSE(objective.plan().shadows.on) << objective.plan().shadows.reason;
    ASSERT_NE(objective.plan().clear_region, nullptr);
    EXPECT_EQ(objective.plan().clear_region->planeCount(), 6u);
    uint64_t planned_rays = 0, forced_rays = 0;
    const Evaluation planned = evaluateAll(scene, Settings{}, kTwoLights, &planned_rays);
    const Evaluation forced = evaluateAll(scene, with({{"shadows", "on"}}), kTwoLights, &forced_rays);
    EXPECT_EQ(planned_rays, 0u);
    EXPECT_GT(forced_rays, scene.vertexCount());
    // Exact, not merely within the tolerance: no ray could have been blocked.
    EXPECT_EQ(planned.phi, forced.phi);
    EXPECT_EQ(largestDifference(planned.radiance, forced.radiance), 0.0);
}

TEST(EffectsPlan, ALightOutsideTheConvexRoomIsStillShadowed) {
    const Scene scene = bareRoom().scene();
    const LightSet lights = {Light{{2.0, 1.5, 2.4}, 20.0, {1, 1, 1}},   // inside
                             Light{{2.0, 1.5, 3.5}, 20.0, {1, 1, 1}}};  // above the ceiling
    uint64_t planned_rays = 0;
    const Evaluation planned = evaluateAll(scene, with({{"indirect", "off"}}), lights, &planned_rays);
    const Evaluation forced = evaluateAll(scene, with({{"indirect", "off"}, {"shadows", "on"}}), lights);
    EXPECT_GT(planned_rays, 0u);
    EXPECT_EQ(largestDifference(planned.radiance, forced.radiance), 0.0);
    // The ceiling faces away from the outside light, the walls do not: their
    // rays are blocked by the ceiling, as they must be.
    const Evaluation inside_only = evaluateAll(scene, with({{"indirect", "off"}}), {lights[0]});
    EXPECT_EQ(largestDifference(planned.radiance, inside_only.radiance), 0.0);
}

TEST(EffectsPlan, FurnitureMakesShadowsNecessary) {
    test::Mesh mesh = bareRoom();
    mesh.addBox({1.5f, 1.0f, 0.0f}, {2.5f, 2.0f, 0.7f}, 2, false);
    const Scene scene = mesh.scene();
    Objective objective(scene, Settings{});
    objective.completePlan(kTwoLights);
    EXPECT_TRUE(objective.plan().shadows.on);
    EXPECT_EQ(objective.plan().clear_region, nullptr);
    EXPECT_NE(objective.plan().shadows.reason.find("behind the plane of triangle"), std::string::npos)
        << objective.plan().shadows.reason;
}

// A long hall lit from one end, with pillars between: far pairs are tiny
// against the target, and a coarse tolerance leaves their rays untraced.
TEST(EffectsPlan, UntracedNegligibleShadowRaysStayWithinTheTolerance) {
    test::Mesh mesh;
    mesh.addGrid({0, 0, 0}, {40, 0, 0}, {0, 4, 0}, 80, 8, glm::vec3(0.5f));
    for (int i = 1; i < 8; ++i)
        mesh.addBox({5.0f * float(i), 1.5f, 0.0f}, {5.0f * float(i) + 0.4f, 2.5f, 2.0f}, 1, false);
    mesh.paintTarget({-0.01f, -0.01f, -0.01f}, {40.01f, 4.01f, 0.01f}, glm::vec3(0.02f));
    const Scene scene = mesh.scene();
    const LightSet lights = {Light{{1.0, 2.0, 2.5}, 60.0, {1, 1, 1}}};
    const Settings coarse = with({{"effects.tolerance", "0.2"}});
    Objective objective(scene, coarse);
    objective.completePlan(kTwoLights);
    const double epsilon = 0.2 * double(0.02f);  // the tolerance times the largest target
    EXPECT_NEAR(objective.plan().negligible_radiance * objective.plan().bounce_gain, epsilon, 1e-12);
    uint64_t planned_rays = 0, forced_rays = 0;
    const Evaluation planned = evaluateAll(scene, coarse, lights, &planned_rays);
    const Evaluation forced =
        evaluateAll(scene, with({{"effects.tolerance", "0.2"}, {"shadows", "on"}}), lights, &forced_rays);
    EXPECT_LT(planned_rays, forced_rays / 2);
    EXPECT_LE(largestDifference(planned.radiance, forced.radiance), epsilon);
    EXPECT_LE(std::abs(planned.phi - forced.phi), objectiveChangeBound(scene, forced.radiance, epsilon));
    EXPECT_GT(largestDifference(planned.radiance, forced.radiance), 0.0);  // some shadow was skipped
}

TEST(EffectsPlan, ADarkRoomSkipsTheBouncesWithinTheTolerance) {
    const Scene scene = bareRoom(0.005f).scene();
    Objective objective(scene, Settings{});
    objective.completePlan(kTwoLights);
    EXPECT_FALSE(objective.plan().indirect.on) << objective.plan().indirect.reason;
    EXPECT_EQ(objective.plan().bounces, 0);
    EXPECT_LE(objective.plan().bounce_tail, objective.plan().tolerance);
    const Evaluation planned = evaluateAll(scene, Settings{}, kTwoLights);
    const Evaluation forced = evaluateAll(scene, with({{"indirect", "on"}, {"indirect.bounces", "8"}}), kTwoLights);
    const double epsilon = objective.plan().tolerance * brightest(planned.radiance);
    EXPECT_LE(largestDifference(planned.radiance, forced.radiance), epsilon);
    EXPECT_GT(largestDifference(planned.radiance, forced.radiance), 0.0);
    EXPECT_LE(std::abs(planned.phi - forced.phi), objectiveChangeBound(scene, planned.radiance, epsilon));
}

TEST(EffectsPlan, AGreyRoomGetsBouncesUntilTheRestIsWithinTheTolerance) {
    const Scene scene = bareRoom(0.5f).scene();
    Objective objective(scene, Settings{});
    objective.completePlan(kTwoLights);
    const EffectsPlan &plan = objective.plan();
    ASSERT_TRUE(plan.indirect.on) << plan.indirect.reason;
    // The closed room's norms are 0.5^b: the fewest bounces with
    // 0.5^{B+1} / 0.5 <= tolerance.
    EXPECT_EQ(plan.bounces, int(std::ceil(std::log2(1.0 / (0.5 * plan.tolerance)))) - 1);
    EXPECT_LE(plan.bounce_tail, plan.tolerance);
    Settings direct_only = with({{"indirect", "off"}});
    const double epsilon = plan.tolerance * brightest(evaluateAll(scene, direct_only, kTwoLights).radiance);
    const Evaluation planned = evaluateAll(scene, Settings{}, kTwoLights);
    const Evaluation converged = evaluateAll(scene, with({{"indirect", "on"}, {"indirect.bounces", "60"}}), kTwoLights);
    EXPECT_LE(largestDifference(planned.radiance, converged.radiance), epsilon);
}

TEST(EffectsPlan, BlackWallsGetNoBounce) {
    const Scene scene = bareRoom(0.0f).scene();
    EXPECT_FALSE(mayNeedTransport(scene, Settings{}));
    const EffectsPlan plan = planEffects(scene, Settings{}, kTwoLights);
    EXPECT_FALSE(plan.indirect.on);
    EXPECT_EQ(plan.bounces, 0);
    EXPECT_EQ(plan.indirect.reason, "every albedo is black: surfaces reflect nothing");
    // Even forced on: there is nothing to reflect.
    EXPECT_FALSE(planEffects(scene, with({{"indirect", "on"}}), kTwoLights).indirect.on);
}

TEST(EffectsPlan, AFloorAloneReflectsNothingOntoItself) {
    test::Mesh mesh;
    mesh.addGrid({0, 0, 0}, {4, 0, 0}, {0, 4, 0}, 8, 8, glm::vec3(0.8f));
    const Scene scene = mesh.scene();
    const EffectsPlan plan = planEffects(scene, Settings{}, kTwoLights);
    EXPECT_FALSE(plan.indirect.on);
    EXPECT_EQ(plan.bounce_norms.at(1), 0.0);
    EXPECT_NE(plan.indirect.reason.find("no sample ray"), std::string::npos) << plan.indirect.reason;
    EXPECT_FALSE(plan.shadows.on);  // a plane bounds a convex region: nothing to block light above it
}

TEST(EffectsPlan, EveryEffectCanBeForced) {
    test::Mesh mesh = bareRoom();
    mesh.addBox({1.5f, 1.0f, 0.0f}, {2.5f, 2.0f, 0.7f}, 2, false);
    const Scene scene = mesh.scene();
    const EffectsPlan off = planEffects(scene, with({{"shadows", "off"}, {"indirect", "off"}, {"color", "off"}}), kTwoLights);
    EXPECT_FALSE(off.shadows.on);
    EXPECT_FALSE(off.indirect.on);
    EXPECT_FALSE(off.color.on);
    EXPECT_EQ(off.shadows.reason, "forced off: nothing casts a shadow");
    const EffectsPlan on = planEffects(scene, with({{"shadows", "on"}, {"indirect", "on"},
                                                    {"indirect.bounces", "5"}, {"color", "on"}}),
                                        kTwoLights);
    EXPECT_TRUE(on.shadows.on);
    EXPECT_TRUE(on.indirect.on);
    EXPECT_EQ(on.bounces, 5);
    EXPECT_TRUE(on.color.on);
    EXPECT_FALSE(planEffects(scene, with({{"indirect.bounces", "0"}}), kTwoLights).indirect.on);

    // Shadows off: the floor under the box is lit as if the box were not there.
    uint64_t rays = 0;
    const Evaluation unshadowed =
        evaluateAll(scene, with({{"shadows", "off"}, {"indirect", "off"}}), kTwoLights, &rays);
    const Evaluation shadowed = evaluateAll(scene, with({{"indirect", "off"}}), kTwoLights);
    EXPECT_EQ(rays, 0u);
    EXPECT_GT(unshadowed.phi, 0.0);
    EXPECT_GT(largestDifference(unshadowed.radiance, shadowed.radiance), 0.0);
}

TEST(EffectsPlan, RendersAsLinesAndAsJson) {
    const Scene scene = bareRoom().scene();
    const EffectsPlan plan = planEffects(scene, with({{"light.types", "point+area"}}), kTwoLights);
    const std::vector<std::string> lines = planLines(plan);
    ASSERT_EQ(lines.size(), 6u);
    EXPECT_EQ(lines[0].rfind("color: off - ", 0), 0u) << lines[0];
    EXPECT_EQ(lines[1].rfind("shadows: off - ", 0), 0u) << lines[1];
    // The bare room is convex: area lights inside it are traced without shadow rays.
    EXPECT_EQ(lines[2].rfind("soft shadows: on - an area light shines from one fixed point per 0.02 sr", 0), 0u)
        << lines[2];
    EXPECT_EQ(lines[3].rfind("indirect light: on, " + std::to_string(plan.bounces) + " bounces", 0), 0u)
        << lines[3];
    EXPECT_EQ(lines[4], "target samples: off - on the mesh's " + std::to_string(scene.vertexCount()) +
                            " vertices (targets.spacing 0)");
    EXPECT_EQ(lines[5], "uniformity goal: off - no goal (uniformity.goal 0)");
    const nlohmann::json json = planJson(plan);
    EXPECT_EQ(json["lines"].get<std::vector<std::string>>(), lines);
    EXPECT_EQ(json["indirect"]["bounces"], plan.bounces);
    EXPECT_EQ(json["indirect"]["on"], true);
    EXPECT_EQ(json["shadows"]["clear_region_planes"], 6);
    EXPECT_EQ(json["tolerance"], plan.tolerance);
    EXPECT_EQ(json["indirect"]["bounce_norms"].size(), plan.bounce_norms.size());
}

// Only an area light has a penumbra: a run that can hold none says soft
// shadows are off, and why, whatever the shadows.
TEST(EffectsPlan, SoftShadowsOnlyWhereAnAreaLightCanBe) {
    test::Mesh mesh = bareRoom();
    mesh.addBox({1.5f, 1.0f, 0.0f}, {2.5f, 2.0f, 0.7f}, 2, false);
    const Scene scene = mesh.scene();
    const EffectsPlan points = planEffects(scene, Settings{}, kTwoLights);
    EXPECT_TRUE(points.shadows.on);
    EXPECT_FALSE(points.soft_shadows.on);
    EXPECT_EQ(points.soft_shadows.reason,
              "no light of the run can be an area light (none it starts from is one, and light.types "
              "inserts none): point and spot lights cast hard shadows");
    // ADAM inserts nothing: the area lights light.types allows do not come.
    const EffectsPlan adam = planEffects(scene, with({{"method", "adam"}, {"light.types", "area"}}), kTwoLights);
    EXPECT_FALSE(adam.soft_shadows.on);
    EXPECT_EQ(adam.soft_shadows.reason,
              "no light of the run can be an area light (none it starts from is one): point and spot "
              "lights cast hard shadows");
    LightSet with_panel = kTwoLights;
    with_panel.push_back(defaultLight(LightType::Area));
    EXPECT_TRUE(planEffects(scene, with({{"method", "adam"}}), with_panel).soft_shadows.on);
    EXPECT_TRUE(planEffects(scene, with({{"light.types", "point+area"}}), kTwoLights).soft_shadows.on);
    // A run's own plan follows the lights it starts from.
    Objective objective(scene, with({{"method", "adam"}}));
    objective.evaluate(kTwoLights, false);
    EXPECT_FALSE(objective.plan().soft_shadows.on);
}

TEST(EffectsPlan, OptionsNameWhatIsWrong) {
    Settings settings;
    try {
        setOption(settings, "shadows", "sometimes");
        FAIL() << "no error";
    } catch (const Error &error) {
        EXPECT_EQ(std::string(error.what()), "option shadows: 'sometimes' is not one of auto on off");
    }
    EXPECT_THROW(setOption(settings, "indirect.samples", "0"), Error);
    EXPECT_THROW(setOption(settings, "effects.tolerance", "-1"), Error);
    setOption(settings, "indirect.bounce_samples", "4");
    EXPECT_EQ(getOption(settings, "indirect.bounce_samples"), "4");
}

}  // namespace
}  // namespace lightopt
