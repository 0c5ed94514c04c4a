// Free space (free_space.h): which points a light may occupy, segments that
// stop at surfaces, and the target vertices no light can reach, on real
// Embree rays through closed and open meshes.
#include <cmath>

#include <gtest/gtest.h>

#include "dynamic/candidates.h"
#include "free_space.h"
#include "light_grid.h"
#include "scenes.h"

namespace lightopt {
namespace {

// The one-table room with a sofa (a closed box standing on the floor, painted
// all over, bottom included, and the floor under it with it) and a crate shut
// inside a larger closed box.
test::Mesh furnishedRoom() {
    test::Mesh mesh = test::roomWithOneTable();
    mesh.addBox({0.5f, 2.8f, 0.0f}, {2.5f, 3.6f, 0.8f}, 4, false, glm::vec3(0.5f));  // the sofa
    mesh.paintTarget({0.5f, 2.8f, 0.0f}, {2.5f, 3.6f, 0.8f}, glm::vec3(0.1f));
    mesh.addBox({4.5f, 0.3f, 0.0f}, {5.5f, 1.3f, 1.0f}, 2, false, glm::vec3(0.5f));    // a cupboard
    mesh.addBox({4.7f, 0.5f, 0.2f}, {5.3f, 1.1f, 0.6f}, 2, false, glm::vec3(0.5f));    // shut in it
    mesh.paintTarget({4.7f, 0.5f, 0.2f}, {5.3f, 1.1f, 0.6f}, glm::vec3(0.1f));
    return mesh;
}

TEST(FreeSpace, TellsTheRoomFromSolidAndOutside) {
    const Scene scene = furnishedRoom().scene();
    const FreeSpace space(scene);
    EXPECT_TRUE(space.contains({3.0, 2.0, 2.0}));    // in the room
    EXPECT_TRUE(space.contains({3.0, 2.0, 0.4}));    // under the table
    EXPECT_FALSE(space.contains({1.5, 3.2, 0.4}));   // inside the sofa
    EXPECT_FALSE(space.contains({5.0, 0.8, 0.4}));   // inside the crate inside the cupboard
    EXPECT_FALSE(space.contains({5.0, 0.8, 0.8}));   // inside the cupboard, above the crate
    EXPECT_FALSE(space.contains({3.0, 2.0, 3.2}));   // above the ceiling
    EXPECT_FALSE(space.contains({3.0, 2.0, 30.0}));  // far outside
}

TEST(FreeSpace, AStepThroughASurfaceStopsBeforeIt) {
    const Scene scene = furnishedRoom().scene();
    const FreeSpace space(scene);
    const glm::dvec3 stop = space.stopAtSurface({3.0, 2.0, 2.0}, {3.0, 2.0, 4.0});  // through the ceiling
    EXPECT_NEAR(stop.z, 3.0 - space.clearance(), 2.0 * scene.rayOffset());
    EXPECT_TRUE(space.contains(stop));
    const glm::dvec3 free_step{3.5, 2.0, 2.2};
    EXPECT_EQ(space.stopAtSurface({3.0, 2.0, 2.0}, free_step), free_step);
    // A run's steps keep lights.clearance, in length units (an eighth of
    // the room's diagonal).
    const FreeSpace run_space(scene, Settings{});
    const double clearance = Settings{}.light_clearance * std::sqrt(6.0 * 6.0 + 4.0 * 4.0 + 3.0 * 3.0) / 8.0;
    EXPECT_NEAR(run_space.clearance(), clearance, 1e-3 * clearance);
    EXPECT_NEAR(run_space.stopAtSurface({3.0, 2.0, 2.0}, {3.0, 2.0, 4.0}).z, 3.0 - clearance,
                2.0 * scene.rayOffset());
}

// No point on a surface or just behind it is clear, although the ray tracer
// passes over a back face next to a probe's origin; so a step that ends on
// the ceiling, just short of it or just past it stops clear of it. In the
// living room an ADAM step one clearance straight down ended on the floor
// (the trace to the step's end missed the hit at its end), the probes took
// the floor for clear, the next step halved its way under it, and the lamp
// lit the room through the floor.
TEST(FreeSpace, NoPointOnOrJustBehindASurfaceIsClear) {
    const Scene scene = furnishedRoom().scene();
    const FreeSpace space(scene, Settings{});
    const double clearance = space.clearance();
    for (const double z : {3.0, 3.0 - 0.5 * scene.nearDistance(), 3.0 + 0.5 * scene.nearDistance()})
        EXPECT_FALSE(space.clear({3.0, 2.0, z})) << "z = " << z << ", the ceiling at 3";
    EXPECT_TRUE(space.clear({3.0, 2.0, 3.0 - 1.01 * clearance}));
    EXPECT_FALSE(space.clear({3.0, 2.0, 3.0 - 0.99 * clearance}));
    for (const double end : {3.0, 3.0 - 0.5 * clearance, 3.0 + 0.5 * scene.nearDistance()}) {
        const glm::dvec3 stop = space.stopAtSurface({3.0, 2.0, 2.0}, {3.0, 2.0, end});
        EXPECT_TRUE(space.clear(stop) && stop.z > 2.0 && stop.z <= 3.0 - clearance + scene.rayOffset())
            << "a step ending at z = " << end << " stopped at z = " << stop.z;
    }
}

// A cabinet standing 5 cm from the wall, painted whole: its back faces a
// slot no lamp belongs in. At the default clearance (4.9 cm here) the back
// is reported TooClose with the slot's width, at any scale; with a clearance
// of 1 cm it is lit through the slot. No candidate goes into the slot.
test::Mesh cabinetBeforeAWall(float scale = 1.0f) {
    test::Mesh mesh = test::roomWithOneTable();
    mesh.addBox({4.5f, 3.55f, 0.0f}, {5.5f, 3.95f, 0.8f}, 4, false, glm::vec3(0.5f));
    mesh.paintTarget({4.49f, 3.54f, -0.01f}, {5.51f, 3.96f, 0.81f}, glm::vec3(0.1f));
    mesh.scale(scale);
    return mesh;
}

bool facesTheWall(const Scene &scene, size_t v) {
    return scene.weight()[v] > 0.0f && scene.normals()[v].y > 0.9f;
}

TEST(FreeSpace, AFaceInASlotNarrowerThanTwiceTheClearanceCannotBeLit) {
    const Scene scene = cabinetBeforeAWall().scene();
    const UnlitTargets unlit = FreeSpace(scene, Settings{}).unlitTargets();
    size_t back = 0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        if (!facesTheWall(scene, v)) continue;
        EXPECT_EQ(unlit.reason[v], Unlit::TooClose) << "vertex " << v;
        EXPECT_NEAR(unlit.gap[v], 0.05f, 1e-3f) << "vertex " << v;
        ++back;
    }
    EXPECT_GT(back, 10u);
    Settings narrow;
    setOption(narrow, "lights.clearance", "0.01");
    const UnlitTargets through = FreeSpace(scene, narrow).unlitTargets();
    for (size_t v = 0; v < scene.vertexCount(); ++v)
        if (facesTheWall(scene, v)) EXPECT_EQ(through.reason[v], Unlit::Lightable) << "vertex " << v;
    for (const float scale : {1e-4f, 1e5f}) {
        const Scene scaled = cabinetBeforeAWall(scale).scene();
        EXPECT_EQ(FreeSpace(scaled, Settings{}).unlitTargets().reason, unlit.reason) << "at scale " << scale;
    }
}

TEST(FreeSpace, NoCandidateGoesIntoASlot) {
    const Scene scene = cabinetBeforeAWall().scene();
    Settings settings;
    settings.up = Axis::Z;
    settings.keep_unlit_targets = true;  // the back's vertices stay candidates
    Random random(1);
    const CandidateSearch search =
        findCandidates(scene, std::vector<glm::dvec3>(scene.vertexCount()), settings, random);
    ASSERT_FALSE(search.candidates.empty());
    const FreeSpace space(scene, settings);
    for (const Candidate &c : search.candidates) {
        const glm::dvec3 p = c.light_position;
        EXPECT_FALSE(p.y > 3.95 && p.x > 4.4 && p.x < 5.6 && p.z < 0.85) << p.x << " " << p.y << " " << p.z;
        EXPECT_LE(p.y, 4.0 - space.clearance() + 1e-6);
        EXPECT_GE(p.z, space.clearance() - 1e-6);
    }
}

// Rooms of 4 x 4 m, their ceilings from 0.3 to 1.5 m high, the floor painted:
// where the ceiling lies just past the distance eq. 3.4 gives (about 0.5 m
// here), the candidate keeps the clearance below it rather than being
// dropped (a furnished floor of 100k vertices had no candidate at all: every
// desk top's came within the clearance of the ceiling).
TEST(FreeSpace, ACandidateKeepsTheClearanceFromTheSurfaceItFaces) {
    Settings settings;
    settings.up = Axis::Z;
    for (int k = 0; k <= 120; ++k) {
        const float height = 0.3f + 0.01f * float(k);
        test::Mesh mesh;
        mesh.addBox({0.0f, 0.0f, 0.0f}, {4.0f, 4.0f, height}, 4, true, glm::vec3(0.5f));
        mesh.paintTarget({0.0f, 0.0f, -0.01f}, {4.0f, 4.0f, 0.01f}, glm::vec3(0.2f));
        const Scene scene = mesh.scene();
        Random random(1);
        const CandidateSearch search =
            findCandidates(scene, std::vector<glm::dvec3>(scene.vertexCount()), settings, random);
        ASSERT_FALSE(search.candidates.empty()) << "ceiling at " << height << " m";
        const FreeSpace space(scene, settings);
        for (const Candidate &c : search.candidates) ASSERT_TRUE(space.clear(c.light_position)) << height;
    }
}

TEST(FreeSpace, FindsTheTargetsNoLightCanReach) {
    const test::Mesh mesh = furnishedRoom();
    const Scene scene = mesh.scene();
    const UnlitTargets unlit = FreeSpace(scene).unlitTargets();
    size_t bottom = 0, shut = 0, lit_sofa = 0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const glm::vec3 p = scene.positions()[v], n = scene.normals()[v];
        if (!(scene.weight()[v] > 0.0f)) {
            EXPECT_EQ(unlit.reason[v], Unlit::Lightable) << "unweighted vertex " << v;
            continue;
        }
        const bool in_cupboard = p.x > 4.6f && p.x < 5.4f;
        if (in_cupboard) {
            EXPECT_EQ(unlit.reason[v], Unlit::Enclosed) << "vertex " << v;
            ++shut;
        } else if (n.z < -0.5f) {  // the sofa's bottom, on the floor
            EXPECT_EQ(unlit.reason[v], Unlit::TooClose) << "vertex " << v;
            EXPECT_LT(unlit.gap[v], 1e-3f) << "vertex " << v;
            ++bottom;
        } else if (n.z > 0.5f && p.z < 0.01f) {  // the floor under the sofa
            const bool under = p.x > 0.51f && p.x < 2.49f && p.y > 2.81f && p.y < 3.59f;
            if (under) EXPECT_NE(unlit.reason[v], Unlit::Lightable) << "vertex " << v;
        } else if (n.z > 0.5f || std::abs(p.z - 0.4f) < 0.05f) {  // its top, and its sides half-way up
            EXPECT_EQ(unlit.reason[v], Unlit::Lightable) << "vertex " << v;
            ++lit_sofa;
        }
    }
    EXPECT_GT(bottom, 0u);
    EXPECT_GT(shut, 0u);
    EXPECT_GT(lit_sofa, 0u);
    EXPECT_EQ(unlit.count(), size_t(std::count_if(unlit.reason.begin(), unlit.reason.end(),
                                                  [](Unlit r) { return r != Unlit::Lightable; })));
}

// The baselines start in free space with every cell of their grid: a cell
// whose centre lies in a pillar at every height gets its light beside it.
TEST(LightGrid, ACellWhoseCentreIsSolidAtEveryHeightGetsALightBesideIt) {
    test::Mesh mesh;
    mesh.addBox({0, 0, 0}, {6, 4, 3}, 12, true, glm::vec3(0.6f));
    mesh.addBox({2.0f, 1.0f, 0.0f}, {4.0f, 3.0f, 3.0f}, 4, false, glm::vec3(0.6f));  // holds (3, 2, z)
    mesh.paintTarget({0, 0, -1e-4f}, {6, 4, 1e-4f}, glm::vec3(0.1f), {0, 0, 1});
    const Scene scene = mesh.scene();
    const LightSet grid = gridLights(scene, Axis::Z, 1, 1, 1.0);
    ASSERT_EQ(grid.size(), 1u);
    const FreeSpace space(scene);
    EXPECT_TRUE(space.contains(grid[0].position));
    EXPECT_TRUE(space.lightsAnyTarget(grid[0].position));
}

}  // namespace
}  // namespace lightopt
