// The relative preset through the C ABI (setting_units.h): the option
// grid.power, handed to lo_scene_grid_lights as the CLI and the add-on hand
// it, gives the same starting grid at any scale and light level.
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "abi_lights.h"
#include "lightopt.h"
#include "scaled_rooms.h"

namespace lightopt {
namespace {

using test::kVariants;
using test::Variant;

// grid.power is in power units: lo_scene_grid_lights gives the same grid,
// its watts going with the light level and the square of the length.
TEST(Units, TheStartingGridsPowerFollowsTheScene) {
    auto gridOf = [](const Variant &variant) {
        const test::Mesh mesh = test::scaledRoom(variant);
        lo_context *ctx = nullptr;
        lo_scene *scene = nullptr;
        lo_options *options = nullptr;
        EXPECT_EQ(lo_context_create(&ctx), LO_OK);
        EXPECT_EQ(lo_scene_create(ctx, mesh.vertexCount(), mesh.positions.data(), mesh.normals.data(),
                                  mesh.albedo.data(), mesh.target.data(), mesh.weight.data(),
                                  mesh.triangles.size() / 3, mesh.triangles.data(), &scene),
                  LO_OK);
        EXPECT_EQ(lo_options_create(ctx, &options), LO_OK);
        EXPECT_EQ(lo_options_set(options, "up", "z"), LO_OK);
        std::vector<lo_light> lights = test::blankLights(4);
        size_t count = 0;
        char power[64];
        EXPECT_EQ(lo_options_get(options, "grid.power", power, sizeof power), LO_OK);
        EXPECT_EQ(lo_scene_grid_lights(scene, options, 2, 2, std::strtod(power, nullptr), lights.size(),
                                       lights.data(), &count),
                  LO_OK)
            << lo_last_error(ctx);
        lights.resize(count);
        lo_options_destroy(options);
        lo_scene_destroy(scene);
        lo_context_destroy(ctx);
        return lights;
    };
    const std::vector<lo_light> reference = gridOf({1.0, 1.0});
    ASSERT_EQ(reference.size(), 4u);
    // Not the thesis's 0.5 W: 0.5 of the room's power unit.
    EXPECT_NE(reference[0].power, 0.5);
    for (const Variant variant : kVariants) {
        SCOPED_TRACE(testing::Message() << "length x" << variant.length << ", level x" << variant.level);
        const std::vector<lo_light> grid = gridOf(variant);
        ASSERT_EQ(grid.size(), reference.size());
        const double power_scale = variant.level * variant.length * variant.length;
        for (size_t l = 0; l < grid.size(); ++l)
            EXPECT_NEAR(grid[l].power / power_scale, reference[l].power, 1e-6 * reference[l].power);
    }
}

}  // namespace
}  // namespace lightopt
