// A real game level, oa_dm4 of Debian's openarena-081-maps (docs/BSP_MAPS.md),
// through every method: no light of any result may be inside solid, outside
// the level, lighting nothing or at 0 W (free_space.h). Skipped where the
// package is not installed (scripts/install-deps.sh installs it).
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dynamic/loop.h"
#include "free_space.h"
#include "io/scene_file.h"
#include "light_grid.h"

namespace lightopt {
namespace {

const char *const kPk3 = "/usr/share/games/openarena/baseoa/pak1-maps.pk3";

// The map out of the package's zip, with Python's zipfile (no zip reader in
// the library: the study reads the package the same way).
std::string extractMap(const std::string &map) {
    const std::filesystem::path out = std::filesystem::temp_directory_path() / ("lightopt_" + map + ".bsp");
    const std::string command = "python3 -c \"import zipfile,sys; open(sys.argv[2], 'wb').write("
                                "zipfile.ZipFile(sys.argv[1]).read('maps/" + map + ".bsp'))\" " +
                                kPk3 + " " + out.string();
    return std::system(command.c_str()) == 0 ? out.string() : std::string();
}

size_t unusableLights(const Scene &scene, const LightSet &lights) {
    const FreeSpace space(scene);
    size_t count = 0;
    for (const Light &light : lights)
        if (!space.contains(light.position) || !space.lightsAnyTarget(light.position) || !(light.power > 0.0))
            ++count;
    return count;
}

TEST(OpenArena, NoMethodLeavesALightInSolidOutsideOrDark) {
    if (!std::filesystem::exists(kPk3)) GTEST_SKIP() << kPk3 << " is not installed (openarena-081-maps)";
    const std::string path = extractMap("oa_dm4");
    ASSERT_FALSE(path.empty()) << "could not extract oa_dm4.bsp from " << kPk3;
    const SceneFile file = readSceneFile(path);
    const Scene scene(file.arrays());
    Settings settings;
    settings.up = Axis::Z;
    settings.indirect = Toggle::Off;  // direct light is what puts lights in walls or not
    settings.iterations = 30;
    settings.effective_iterations = 4;
    settings.adam_iterations = 20;
    const LightSet grid = gridLights(scene, settings.up, 4, 5, settings.grid_power);
    EXPECT_GT(grid.size(), 0u);
    EXPECT_EQ(unusableLights(scene, grid), 0u) << "the starting grid";
    for (const Method method : {Method::Dynamic, Method::Adam, Method::Lbfgs}) {
        SCOPED_TRACE(methodName(method));
        settings.method = method;
        LightOptimization run(scene, settings, method == Method::Dynamic ? LightSet{} : grid);
        const RunResult result = run.run({});
        EXPECT_FALSE(result.best.lights.empty());
        EXPECT_EQ(unusableLights(scene, result.best.lights), 0u);
        for (const Snapshot &checkpoint : result.checkpoints)
            EXPECT_EQ(unusableLights(scene, checkpoint.lights), 0u) << "checkpoint " << checkpoint.effective_iteration;
        std::printf("oa_dm4 %s: %zu lights, %zu outside free space or dark, normalized %.4f\n", methodName(method),
                    result.best.lights.size(), unusableLights(scene, result.best.lights), result.best.normalized);
    }
}

}  // namespace
}  // namespace lightopt
