// `lightopt convert` and `lightopt evaluate` on a small Quake 3 map, run as a
// user runs them: the real binary (LIGHTOPT_CLI), files on disk, and the
// glTF read back.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bsp_builder.h"
#include "io/bsp.h"
#include "io/gltf.h"

namespace lightopt {
namespace {

struct CliRun {
    int status = -1;
    std::string output;  // stdout and stderr
};

CliRun runCli(const std::string &arguments) {
    const std::string command = std::string(LIGHTOPT_CLI) + " " + arguments + " 2>&1";
    CliRun run;
    FILE *pipe = popen(command.c_str(), "r");
    if (!pipe) return run;
    char buffer[4096];
    size_t count;
    while ((count = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) run.output.append(buffer, count);
    const int status = pclose(pipe);
    run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

glm::vec3 at(const std::vector<float> &array, size_t vertex) {
    return {array[3 * vertex], array[3 * vertex + 1], array[3 * vertex + 2]};
}

class CliConvert : public ::testing::Test {
protected:
    void SetUp() override {
        directory_ = std::filesystem::temp_directory_path() /
                     ("lightopt_cli_convert_" + std::to_string(getpid()));
        std::filesystem::create_directories(directory_);
        // A floor in red light and a wall 100 units (2.54 m) high.
        test::BspBuilder map;
        map.addPolygon({{0, 0, 0}, {64, 0, 0}, {64, 64, 0}, {0, 64, 0}}, {0, 0, 1}, test::Rgba{255, 40, 40, 255});
        map.addPolygon({{0, 0, 0}, {0, 0, 100}, {0, 64, 100}, {0, 64, 0}}, {1, 0, 0});
        bsp_path_ = write("room.bsp", map.bytes());
    }
    void TearDown() override { std::filesystem::remove_all(directory_); }

    std::string path(const std::string &name) const { return (directory_ / name).string(); }

    std::string write(const std::string &name, const std::vector<uint8_t> &bytes) const {
        std::ofstream(path(name), std::ios::binary)
            .write(reinterpret_cast<const char *>(bytes.data()), std::streamsize(bytes.size()));
        return path(name);
    }

    std::filesystem::path directory_;
    std::string bsp_path_;
};

TEST_F(CliConvert, WritesAMapAsAYUpGltf) {
    const std::string out = path("room.gltf");
    const CliRun run = runCli("convert " + bsp_path_ + " " + out);
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("scene: " + bsp_path_ + " (8 vertices, 4 triangles)"), std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find("(up axis z)"), std::string::npos) << run.output;

    const SceneFile map = readBsp(bsp_path_), gltf = readGltf(out);
    ASSERT_EQ(gltf.positions.size(), map.positions.size());
    EXPECT_EQ(gltf.triangles, map.triangles);
    EXPECT_EQ(gltf.target, map.target);
    EXPECT_EQ(gltf.albedo, map.albedo);
    EXPECT_EQ(gltf.weight, map.weight);
    for (size_t v = 0; v < map.vertexCount(); ++v) {
        const glm::vec3 p = at(map.positions, v), n = at(map.normals, v);
        EXPECT_EQ(at(gltf.positions, v), glm::vec3(p.x, p.z, -p.y)) << "vertex " << v;  // z-up to y-up
        const glm::vec3 m = at(gltf.normals, v);
        EXPECT_NEAR(m.x, n.x, 1e-6f);
        EXPECT_NEAR(m.y, n.z, 1e-6f);
        EXPECT_NEAR(m.z, -n.y, 1e-6f);
    }
    float top = 0.0f;
    for (size_t v = 0; v < gltf.vertexCount(); ++v) top = std::max(top, at(gltf.positions, v).y);
    EXPECT_FLOAT_EQ(top, float(100 * kBspMetresPerUnit));  // the wall stands up along glTF's y
}

TEST_F(CliConvert, AnUpAxisTheUserGivesWins) {
    const std::string out = path("as_is.glb");
    const CliRun run = runCli("convert " + bsp_path_ + " " + out + " --up y");
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_EQ(readGltf(out).positions, readBsp(bsp_path_).positions);
}

TEST_F(CliConvert, EvaluatesAMap) {
    const CliRun run = runCli("evaluate " + bsp_path_);
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("(8 vertices, 4 triangles)"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("lights: 0"), std::string::npos) << run.output;
    // No lights: the objective is the dark objective, and not zero (the
    // target is the map's light).
    std::smatch objective, dark;
    ASSERT_TRUE(std::regex_search(run.output, objective, std::regex("\\nobjective: (\\S+)"))) << run.output;
    ASSERT_TRUE(std::regex_search(run.output, dark, std::regex("dark objective: (\\S+)"))) << run.output;
    EXPECT_EQ(objective[1], dark[1]);
    EXPECT_GT(std::stod(objective[1]), 0.0);
}

TEST_F(CliConvert, NamesWhatIsWrongWithABrokenMap) {
    std::ifstream file(bsp_path_, std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    bytes.resize(bytes.size() - 8);
    const std::string broken = write("broken.bsp", bytes);
    const CliRun run = runCli("convert " + broken + " " + path("broken.gltf"));
    EXPECT_EQ(run.status, 1);
    EXPECT_NE(run.output.find("lightopt: error: " + broken + ": lump 13 (faces) at offset"), std::string::npos)
        << run.output;
    EXPECT_FALSE(std::filesystem::exists(path("broken.gltf")));
}

}  // namespace
}  // namespace lightopt
