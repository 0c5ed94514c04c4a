// Bad input to every lo_* function: NULL handles and out pointers, capacities
// too small, counts that do not match their arrays, indices out of range,
// option values out of range, lights that are not physical. Each is refused
// with a status and a message naming the input, the element and the value;
// none crashes (these tests run under the sanitizers too).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <csignal>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "abi_lights.h"
#include "lightopt.h"

namespace {

using lightopt::test::abiLight;
using lightopt::test::blankLights;
using lightopt::test::pointLight;

class CapiBadInput : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_EQ(lo_context_create(&ctx), LO_OK);
        // A 1 x 1 m floor of four vertices with a target, and a light over it.
        const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
        const std::vector<float> albedo(12, 0.5f), target(12, 0.1f), weight(4, 1.0f);
        const uint32_t triangles[] = {0, 1, 2, 1, 3, 2};
        ASSERT_EQ(lo_scene_create(ctx, 4, positions, nullptr, albedo.data(), target.data(), weight.data(), 2,
                                  triangles, &scene),
                  LO_OK);
        ASSERT_EQ(lo_options_create(ctx, &options), LO_OK);
        ASSERT_EQ(lo_options_set(options, "up", "z"), LO_OK);
        ASSERT_EQ(lo_options_set(options, "dynamic.iterations", "1"), LO_OK);
        ASSERT_EQ(lo_options_set(options, "adam.iterations", "3"), LO_OK);
    }
    void TearDown() override {
        lo_run_destroy(run);
        lo_options_destroy(options);
        lo_scene_destroy(scene);
        lo_context_destroy(ctx);
    }

    std::string error() const { return lo_last_error(ctx); }

    void executeRun() {
        ASSERT_EQ(lo_run_create(scene, options, 1, &light, &run), LO_OK) << error();
        ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK) << error();
    }

    lo_context *ctx = nullptr;
    lo_scene *scene = nullptr;
    lo_options *options = nullptr;
    lo_run *run = nullptr;
    lo_light light = pointLight({0.5, 0.5, 1.0}, 5.0);
};

TEST_F(CapiBadInput, EveryFunctionRefusesANullHandle) {
    size_t count = 0;
    lo_light lights[1] = {abiLight()};
    lo_candidate candidates[1];
    lo_log_row rows[1];
    lo_run_summary summary;
    lo_evaluation evaluation;
    double lo[3], hi[3];
    char buffer[8];
    const lo_status bad = LO_ERROR_INVALID_ARGUMENT;
    EXPECT_EQ(lo_options_create(nullptr, &options), bad);
    EXPECT_EQ(lo_options_set(nullptr, "seed", "1"), bad);
    EXPECT_EQ(lo_options_get(nullptr, "seed", buffer, sizeof buffer), bad);
    EXPECT_EQ(lo_scene_create(nullptr, 0, nullptr, nullptr, nullptr, nullptr, nullptr, 0, nullptr, &scene), bad);
    EXPECT_EQ(lo_scene_load(nullptr, "x.gltf", &scene), bad);
    EXPECT_EQ(lo_scene_counts(nullptr, &count, &count, &count), bad);
    EXPECT_EQ(lo_scene_arrays(nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr), bad);
    EXPECT_EQ(lo_scene_bounds(nullptr, lo, hi), bad);
    EXPECT_EQ(lo_scene_file_lights(nullptr, 1, lights, &count), bad);
    EXPECT_EQ(lo_scene_warnings(nullptr, buffer, sizeof buffer, &count), bad);
    EXPECT_EQ(lo_scene_write_gltf(nullptr, nullptr, 0, nullptr, "x.gltf"), bad);
    EXPECT_EQ(lo_scene_grid_lights(nullptr, nullptr, 1, 1, 1.0, 1, lights, &count), bad);
    EXPECT_EQ(lo_scene_evaluate(nullptr, nullptr, 0, nullptr, nullptr, &evaluation, nullptr), bad);
    EXPECT_EQ(lo_scene_find_candidates(nullptr, nullptr, 0, nullptr, nullptr), bad);
    EXPECT_EQ(lo_candidates_counts(nullptr, &count, &count), bad);
    EXPECT_EQ(lo_candidates_shown(nullptr, 1, candidates, &count), bad);
    EXPECT_EQ(lo_run_create(nullptr, nullptr, 0, nullptr, &run), bad);
    EXPECT_EQ(lo_run_execute(nullptr, nullptr, nullptr), bad);
    EXPECT_EQ(lo_run_current_lights(nullptr, 1, lights, &count), bad);
    EXPECT_EQ(lo_run_summary_get(nullptr, &summary), bad);
    EXPECT_EQ(lo_run_lights(nullptr, 1, lights, &count), bad);
    EXPECT_EQ(lo_run_checkpoint(nullptr, 0, 1, lights, &count, nullptr), bad);
    EXPECT_EQ(lo_run_candidates(nullptr, 1, candidates, &count), bad);
    EXPECT_EQ(lo_run_log(nullptr, 1, rows, &count), bad);
    EXPECT_EQ(lo_run_write_log(nullptr, "x.csv"), bad);
    EXPECT_EQ(lo_run_write_report(nullptr, "x.json"), bad);
    // With no context to hold it, the message is the thread's (issue 15).
    EXPECT_EQ(lo_scene_counts(nullptr, &count, &count, &count), bad);
    EXPECT_STREQ(lo_last_error(nullptr), "lo_scene_counts: a handle or out pointer it needs is NULL");
    EXPECT_EQ(lo_run_write_report(nullptr, "x.json"), bad);
    EXPECT_STREQ(lo_last_error(nullptr), "lo_run_write_report: a handle or out pointer it needs is NULL");
    EXPECT_EQ(lo_option_describe(lo_option_count(), nullptr, nullptr, nullptr), bad);
    EXPECT_EQ(std::string(lo_last_error(nullptr)).rfind("lo_option_describe: index ", 0), 0u);
    // The destructors and cancel take NULL as free() does.
    lo_run_cancel(nullptr);
    lo_run_destroy(nullptr);
    lo_candidates_destroy(nullptr);
    lo_scene_destroy(nullptr);
    lo_options_destroy(nullptr);
    lo_context_destroy(nullptr);
    EXPECT_EQ(run, nullptr);
}

TEST_F(CapiBadInput, NullOutPointersAreNamed) {
    const lo_status bad = LO_ERROR_INVALID_ARGUMENT;
    lo_scene *loaded = nullptr;
    EXPECT_EQ(lo_scene_create(ctx, 0, nullptr, nullptr, nullptr, nullptr, nullptr, 0, nullptr, nullptr), bad);
    EXPECT_EQ(lo_options_create(ctx, nullptr), bad);
    EXPECT_EQ(lo_scene_find_candidates(scene, options, 0, nullptr, nullptr), bad);
    EXPECT_EQ(lo_run_create(scene, options, 0, nullptr, nullptr), bad);
    EXPECT_EQ(lo_scene_bounds(scene, nullptr, nullptr), bad);

    EXPECT_EQ(lo_scene_load(ctx, nullptr, &loaded), bad);
    EXPECT_EQ(error(), "path is NULL");
    EXPECT_EQ(lo_scene_file_lights(scene, 0, nullptr, nullptr), bad);
    EXPECT_EQ(error(), "count is NULL");
    EXPECT_EQ(lo_scene_warnings(scene, nullptr, 0, nullptr), bad);
    EXPECT_EQ(error(), "needed is NULL");
    EXPECT_EQ(lo_scene_grid_lights(scene, options, 2, 2, 1.0, 0, nullptr, nullptr), bad);
    EXPECT_EQ(error(), "count is NULL");
    EXPECT_EQ(lo_scene_write_gltf(scene, options, 0, nullptr, nullptr), bad);
    EXPECT_EQ(error(), "path is NULL");
    EXPECT_EQ(lo_options_set(options, nullptr, "1"), bad);
    EXPECT_EQ(error(), "name is NULL");
    EXPECT_EQ(lo_options_set(options, "seed", nullptr), bad);
    EXPECT_EQ(error(), "value is NULL");
    EXPECT_EQ(lo_options_get(options, "seed", nullptr, 8), bad);
    EXPECT_EQ(error(), "buffer is NULL");

    lo_candidates *candidates = nullptr;
    ASSERT_EQ(lo_scene_find_candidates(scene, options, 0, nullptr, &candidates), LO_OK);
    EXPECT_EQ(lo_candidates_shown(candidates, 0, nullptr, nullptr), bad);
    EXPECT_EQ(error(), "count is NULL");
    lo_candidates_destroy(candidates);

    executeRun();
    EXPECT_EQ(lo_run_current_lights(run, 0, nullptr, nullptr), bad);
    EXPECT_EQ(lo_run_summary_get(run, nullptr), bad);
    EXPECT_EQ(error(), "summary is NULL");
    for (const auto &call : std::vector<std::function<lo_status()>>{
             [&] { return lo_run_lights(run, 0, nullptr, nullptr); },
             [&] { return lo_run_checkpoint(run, 0, 0, nullptr, nullptr, nullptr); },
             [&] { return lo_run_candidates(run, 0, nullptr, nullptr); },
             [&] { return lo_run_log(run, 0, nullptr, nullptr); }}) {
        EXPECT_EQ(call(), bad);
        EXPECT_EQ(error(), "count is NULL");
    }
    EXPECT_EQ(lo_run_write_log(run, nullptr), bad);
    EXPECT_EQ(error(), "path is NULL");
    EXPECT_EQ(lo_run_write_report(run, nullptr), bad);
    EXPECT_EQ(error(), "path is NULL");
}

// A capacity below the count writes `capacity` elements, never one more, and
// still reports the full count.
TEST_F(CapiBadInput, SmallCapacitiesWriteNoMoreThanTheyHold) {
    std::vector<lo_light> lights = blankLights(9);
    for (lo_light &l : lights) l.power = -7.0;  // a sentinel no light has
    size_t count = 0;
    ASSERT_EQ(lo_options_set(options, "preset", "thesis"), LO_OK);  // the grid's power in W
    ASSERT_EQ(lo_scene_grid_lights(scene, options, 3, 3, 2.0, 4, lights.data(), &count), LO_OK);
    EXPECT_EQ(count, 9u);
    for (size_t i = 0; i < 9; ++i) EXPECT_EQ(lights[i].power, i < 4 ? 2.0 : -7.0) << i;

    executeRun();
    std::vector<lo_log_row> rows(3);
    rows[2].evaluation = 12345;
    ASSERT_EQ(lo_run_log(run, 2, rows.data(), &count), LO_OK);
    EXPECT_GT(count, 2u);
    EXPECT_EQ(rows[2].evaluation, 12345u);
    lights[0].power = -7.0;
    ASSERT_EQ(lo_run_lights(run, 0, lights.data(), &count), LO_OK);
    EXPECT_EQ(lights[0].power, -7.0);

    char value[4] = {'x', 'x', 'x', 'x'};
    EXPECT_EQ(lo_options_get(options, "adam.step", value, 0), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "buffer of 0 bytes is too small for option adam.step (5 needed)");
    EXPECT_EQ(lo_options_get(options, "adam.step", value, 4), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(value[0], 'x');
}

TEST_F(CapiBadInput, CountsThatDoNotMatchTheirArrays) {
    lo_evaluation evaluation;
    EXPECT_EQ(lo_scene_evaluate(scene, options, 2, nullptr, nullptr, &evaluation, nullptr), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "lights is NULL but light_count is 2");
    EXPECT_EQ(lo_run_create(scene, options, 3, nullptr, &run), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "lights is NULL but light_count is 3");
    EXPECT_EQ(run, nullptr);
    EXPECT_EQ(lo_scene_write_gltf(scene, options, 1, nullptr, "never.gltf"), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_FALSE(std::filesystem::exists("never.gltf"));
    const float p[] = {0, 0, 0};
    lo_scene *empty = nullptr;
    EXPECT_EQ(lo_scene_create(ctx, 0, p, nullptr, p, p, p, 1, nullptr, &empty), LO_ERROR_INVALID_SCENE);
    EXPECT_EQ(error(), "the scene has no vertices");
    EXPECT_EQ(empty, nullptr);
}

// Found by fuzz_scene_create: finite coordinates of 1e30 made Embree assert
// (it traces rays only within 1.8e18) and abort the process.
TEST_F(CapiBadInput, CoordinatesBeyondWhatRaysCanBeTracedIn) {
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1e30f, 0};
    const std::vector<float> albedo(9, 0.5f), target(9, 0.1f), weight(3, 1.0f);
    const uint32_t triangle[] = {0, 1, 2};
    lo_scene *far = nullptr;
    EXPECT_EQ(lo_scene_create(ctx, 3, positions, nullptr, albedo.data(), target.data(), weight.data(), 1,
                              triangle, &far),
              LO_ERROR_INVALID_SCENE);
    EXPECT_EQ(error(), "positions[2].y = 1e+30 m is farther than 1e+15 m from the origin, beyond what rays can be "
                       "traced in");
    EXPECT_EQ(far, nullptr);
}

// 3 * triangle_count wrapped: 2^62 triangles read the caller's memory out of
// bounds until they met a bad index (issue 15).
TEST_F(CapiBadInput, ATriangleCountThatWouldOverflowIsRefused) {
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::vector<float> albedo(9, 0.5f), target(9, 0.1f), weight(3, 1.0f);
    const uint32_t triangle[] = {0, 1, 2};
    for (const size_t count : {size_t(1) << 62, size_t(UINT32_MAX) + 1, SIZE_MAX / 3 + 1}) {
        lo_scene *huge = nullptr;
        EXPECT_EQ(lo_scene_create(ctx, 3, positions, nullptr, albedo.data(), target.data(), weight.data(), count,
                                  triangle, &huge),
                  LO_ERROR_INVALID_SCENE);
        EXPECT_EQ(error(), "the scene has " + std::to_string(count) +
                               " triangles; at most 4294967295 are supported");
        EXPECT_EQ(huge, nullptr);
    }
}

TEST_F(CapiBadInput, IndicesOutOfRange) {
    EXPECT_EQ(lo_option_describe(lo_option_count(), nullptr, nullptr, nullptr), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_STREQ(lo_phase_name(-1), "unknown");
    EXPECT_STREQ(lo_phase_name(LO_PHASE_BUILD), "build");
    EXPECT_STREQ(lo_phase_name(7), "unknown");
    executeRun();
    lo_run_summary summary;
    ASSERT_EQ(lo_run_summary_get(run, &summary), LO_OK);
    size_t count = 0;
    EXPECT_EQ(lo_run_checkpoint(run, summary.checkpoint_count, 0, nullptr, &count, nullptr),
              LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "checkpoint " + std::to_string(summary.checkpoint_count) + " does not exist (the run has " +
                           std::to_string(summary.checkpoint_count) + ")");
}

// Every option of the registry refuses text that is not a value, a value
// out of its range and non-finite numbers, names itself and the value, and
// keeps the value it had.
TEST_F(CapiBadInput, EveryOptionRefusesValuesOutOfRange) {
    for (size_t i = 0; i < lo_option_count(); ++i) {
        const char *name = nullptr, *default_value = nullptr;
        ASSERT_EQ(lo_option_describe(i, &name, &default_value, nullptr), LO_OK);
        for (const std::string value : {"", "garbage", "-1", "nan", "inf", "-inf", "1e999", " 1", "1 "}) {
            SCOPED_TRACE(std::string(name) + " = '" + value + "'");
            EXPECT_EQ(lo_options_set(options, name, value.c_str()), LO_ERROR_INVALID_ARGUMENT);
            EXPECT_EQ(error().rfind(std::string("option ") + name + ": '" + value + "' is not ", 0), 0u) << error();
        }
    }
    // Above the top of a range.
    for (const auto &[name, value] : std::vector<std::pair<const char *, const char *>>{
             {"adam.beta1", "1"}, {"adam.beta2", "1"}, {"adam.epsilon", "2"}, {"adam.final_step", "1.5"},
             {"lbfgs.memory", "1001"}, {"lbfgs.max_linesearch", "0"}, {"max_lights", "0"},
             {"candidates.count", "0"}, {"adam.step", "0"}, {"insert.power", "0"}}) {
        char before[64], after[64];
        ASSERT_EQ(lo_options_get(options, name, before, sizeof before), LO_OK);
        EXPECT_EQ(lo_options_set(options, name, value), LO_ERROR_INVALID_ARGUMENT) << name;
        EXPECT_NE(error().find(std::string("'") + value + "' is not"), std::string::npos) << error();
        ASSERT_EQ(lo_options_get(options, name, after, sizeof after), LO_OK);
        EXPECT_STREQ(before, after);
    }
}

TEST_F(CapiBadInput, LightsThatAreNotPhysicalOrCarryUnknownFlags) {
    const struct {
        lo_light light;
        std::string message;
    } cases[] = {
        {pointLight({0.5, 0.5, INFINITY}, 5.0, 0, {1, 1, 1}), "lights[0].position.z = inf is not finite"},
        {pointLight({0.5, 0.5, 1.0}, INFINITY, 0, {1, 1, 1}), "lights[0].power = inf W is not a finite, non-negative number"},
        {pointLight({0.5, 0.5, 1.0}, NAN, 0, {1, 1, 1}), "lights[0].power = nan W is not a finite, non-negative number"},
        {pointLight({0.5, 0.5, 1.0}, 5.0, 0, {1, NAN, 1}), "lights[0].color.g = nan is outside [0, 1]"},
        {pointLight({0.5, 0.5, 1.0}, 5.0, 0, {1, 1, -0.1}), "lights[0].color.b = -0.1 is outside [0, 1]"},
        {pointLight({-2e15, 0.5, 1.0}, 5.0, 0, {1, 1, 1}),
         "lights[0].position.x = -2e+15 m is farther than 1e+15 m from the origin, beyond what rays can be traced in"},
        {pointLight({0.5, 0.5, 1.0}, 5.0, 0x100, {1, 1, 1}),
         "lights[0].flags = 256 has bits that are not LO_LIGHT_* flags (63 are)"},
    };
    lo_evaluation evaluation;
    lo_candidates *candidates = nullptr;
    for (const auto &c : cases) {
        SCOPED_TRACE(c.message);
        EXPECT_EQ(lo_scene_evaluate(scene, options, 1, &c.light, nullptr, &evaluation, nullptr),
                  LO_ERROR_INVALID_ARGUMENT);
        EXPECT_EQ(error(), c.message);
        EXPECT_EQ(lo_run_create(scene, options, 1, &c.light, &run), LO_ERROR_INVALID_ARGUMENT);
        EXPECT_EQ(error(), c.message);
        EXPECT_EQ(lo_scene_find_candidates(scene, options, 1, &c.light, &candidates), LO_ERROR_INVALID_ARGUMENT);
        EXPECT_EQ(lo_scene_write_gltf(scene, options, 1, &c.light, "never.gltf"), LO_ERROR_INVALID_ARGUMENT);
        EXPECT_EQ(error(), c.message);
    }
    EXPECT_EQ(run, nullptr);
    EXPECT_EQ(candidates, nullptr);
    EXPECT_FALSE(std::filesystem::exists("never.gltf"));
}

TEST_F(CapiBadInput, ARunThatStartsWithMoreLightsThanItMayHold) {
    ASSERT_EQ(lo_options_set(options, "max_lights", "2"), LO_OK);
    const lo_light three[3] = {light, light, light};
    EXPECT_EQ(lo_run_create(scene, options, 3, three, &run), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "the run starts with 3 lights, more than max_lights = 2");
    ASSERT_EQ(lo_options_set(options, "method", "adam"), LO_OK);  // a baseline keeps any count
    EXPECT_EQ(lo_run_create(scene, options, 3, three, &run), LO_OK) << error();
}

TEST_F(CapiBadInput, AGridOfNoLightsOrOfBadPower) {
    size_t count = 0;
    EXPECT_EQ(lo_scene_grid_lights(scene, options, 0, 3, 1.0, 0, nullptr, &count), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "grid 0 x 3 needs at least 1 x 1 lights");
    EXPECT_EQ(lo_scene_grid_lights(scene, options, 2, -1, 1.0, 0, nullptr, &count), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "grid 2 x -1 needs at least 1 x 1 lights");
    EXPECT_EQ(lo_scene_grid_lights(scene, options, 2, 2, -1.0, 0, nullptr, &count), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "grid power -1 is not a finite, non-negative number");
    EXPECT_EQ(lo_scene_grid_lights(scene, options, 2, 2, NAN, 0, nullptr, &count), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "grid power nan is not a finite, non-negative number");
}

TEST_F(CapiBadInput, ARunIsExecutedOnceAndResultsWaitForIt) {
    ASSERT_EQ(lo_run_create(scene, options, 1, &light, &run), LO_OK);
    size_t count = 0;
    EXPECT_EQ(lo_run_lights(run, 0, nullptr, &count), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "the run has not been executed yet");
    EXPECT_EQ(lo_run_write_report(run, "never.json"), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_FALSE(std::filesystem::exists("never.json"));
    ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK);
    EXPECT_EQ(lo_run_execute(run, nullptr, nullptr), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(error(), "the run has been executed already");
}

TEST_F(CapiBadInput, FilesThatCannotBeReadOrWritten) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lightopt_capi_bad_input";
    const std::filesystem::path not_a_file = dir / "folder.gltf";
    std::filesystem::create_directories(not_a_file);
    lo_scene *loaded = nullptr;
    EXPECT_EQ(lo_scene_load(ctx, not_a_file.c_str(), &loaded), LO_ERROR_IO);
    EXPECT_EQ(error().rfind(not_a_file.string() + ": ", 0), 0u) << error();
    const std::filesystem::path empty = dir / "empty.glb";
    std::ofstream(empty).close();
    EXPECT_EQ(lo_scene_load(ctx, empty.c_str(), &loaded), LO_ERROR_IO);
    EXPECT_EQ(error().rfind(empty.string() + ": ", 0), 0u) << error();
    EXPECT_EQ(loaded, nullptr);
    const std::string unwritable = (dir / "no" / "such" / "log.csv").string();
    executeRun();
    EXPECT_EQ(lo_run_write_log(run, unwritable.c_str()), LO_ERROR_IO);
    EXPECT_NE(error().find(unwritable), std::string::npos) << error();
    std::filesystem::remove_all(dir);
}

// Every writer, in a child process under a file-size limit (RLIMIT_FSIZE,
// as a full disk would): it fails naming the cause and leaves the previous
// file as it was, with no partial file beside it (issue 15).
TEST_F(CapiBadInput, AWritePastTheFileSizeLimitKeepsThePreviousFile) {
    executeRun();
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / ("lightopt-fsize-" + std::to_string(getpid()));
    std::filesystem::create_directories(folder);
    const std::pair<const char *, std::function<lo_status(const char *)>> writers[] = {
        {"report.json", [&](const char *path) { return lo_run_write_report(run, path); }},
        {"log.csv", [&](const char *path) { return lo_run_write_log(run, path); }},
        {"scene.gltf", [&](const char *path) { return lo_scene_write_gltf(scene, options, 1, &light, path); }},
        {"scene.glb", [&](const char *path) { return lo_scene_write_gltf(scene, options, 1, &light, path); }},
    };
    for (const auto &[name, write] : writers) {
        const std::string path = (folder / name).string();
        std::ofstream(path) << "previous";
        const pid_t child = fork();
        if (child == 0) {
            std::signal(SIGXFSZ, SIG_IGN);  // EFBIG, not death, past the limit
            const rlimit limit{16, 16};
            setrlimit(RLIMIT_FSIZE, &limit);
            const bool refused = write(path.c_str()) == LO_ERROR_IO &&
                                 std::string(error()).find("File too large") != std::string::npos;
            _exit(refused ? 0 : 1);
        }
        int status = 0;
        ASSERT_EQ(waitpid(child, &status, 0), child);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << name;
        std::ifstream kept(path);
        EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), "previous") << name;
    }
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder), {}), 4);
    std::filesystem::remove_all(folder);
}

}  // namespace
