// The C ABI's answers for a panel: the typed option registry as JSON, the
// target vertices no light can reach, and why a run ended as it did.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "abi_lights.h"
#include "capi_fixture.h"
#include "scenes.h"

namespace lightopt {
namespace {

std::string text(const std::function<lo_status(char *, size_t, size_t *)> &call) {
    size_t needed = 0;
    EXPECT_EQ(call(nullptr, 0, &needed), LO_OK);
    std::vector<char> buffer(needed);
    EXPECT_EQ(call(buffer.data(), buffer.size() - 1, &needed), LO_ERROR_INVALID_ARGUMENT);  // one byte short
    EXPECT_EQ(call(buffer.data(), buffer.size(), &needed), LO_OK);
    EXPECT_EQ(buffer.back(), '\0');
    return buffer.data();
}

TEST(CapiOptionsJson, DescribesEveryOptionWithTypeUnitRangeAndChoices) {
    const auto json = nlohmann::json::parse(text([](char *b, size_t s, size_t *n) { return lo_options_json(b, s, n); }));
    ASSERT_EQ(json["options"].size(), lo_option_count());
    std::map<std::string, nlohmann::json> by_name;
    for (const auto &option : json["options"]) {
        by_name[option["name"]] = option;
        for (const char *key : {"type", "default", "unit", "quantity", "group", "label", "help"})
            EXPECT_TRUE(option[key].is_string()) << option["name"] << " " << key;
        EXPECT_TRUE(option["choices"].is_array()) << option["name"];
    }
    const auto &threshold = by_name.at("insert.threshold");
    EXPECT_EQ(threshold["type"], "number");
    EXPECT_EQ(threshold["default"], "0.15");
    EXPECT_EQ(threshold["min"], 0.0);
    EXPECT_TRUE(threshold["max"].is_null());
    EXPECT_EQ(threshold["quantity"], "fraction");
    EXPECT_EQ(threshold["group"], "Insertion");
    EXPECT_EQ(threshold["label"], "Insertion Threshold");
    EXPECT_EQ(by_name.at("seed")["type"], "seed");
    EXPECT_EQ(by_name.at("power.max")["unit"], "W");
    EXPECT_EQ(by_name.at("power.max")["quantity"], "power");
    EXPECT_EQ(by_name.at("color")["label"], "Color");
    const auto &method = by_name.at("method");
    EXPECT_EQ(method["type"], "choice");
    ASSERT_EQ(method["choices"].size(), 3u);
    EXPECT_EQ(method["choices"][0]["value"], "dynamic");
    EXPECT_EQ(method["choices"][0]["label"], "ADAM Dynamic");
    EXPECT_EQ(by_name.at("preset")["default"], "relative");
}

class CapiExplain : public test::CapiSession {
protected:
    void SetUp() override {
        mesh = test::roomWithOneTable();
        mesh.addBox({0.5f, 2.8f, 0.0f}, {2.5f, 3.6f, 0.8f}, 4, false, glm::vec3(0.5f));  // a sofa on the floor
        mesh.paintTarget({0.5f, 2.8f, -0.01f}, {2.5f, 3.6f, 0.01f}, glm::vec3(0.1f), {0, 0, -1});  // its bottom
        open(mesh);
        set("up", "z");
    }
    test::Mesh mesh;
};

TEST_F(CapiExplain, NamesTheTargetsNoLightCanReach) {
    std::vector<uint8_t> reason(mesh.vertexCount(), 9);
    std::vector<float> gap(mesh.vertexCount(), -1.0f);
    ASSERT_EQ(lo_scene_unlit_targets(scene, options, reason.data(), gap.data()), LO_OK) << lo_last_error(ctx);
    size_t bottom = 0, table = 0;
    for (size_t v = 0; v < mesh.vertexCount(); ++v) {
        if (mesh.weight[v] == 0.0f) {
            EXPECT_EQ(reason[v], 0) << v;
        } else if (mesh.normals[3 * v + 2] < -0.5f) {
            EXPECT_EQ(reason[v], 1) << v;  // faces the floor, 0 m away
            EXPECT_LT(gap[v], 1e-3f) << v;
            ++bottom;
        } else {
            EXPECT_EQ(reason[v], 0) << v;  // the table top
            ++table;
        }
    }
    EXPECT_GT(bottom, 0u);
    EXPECT_GT(table, 0u);
    EXPECT_EQ(lo_scene_unlit_targets(scene, options, nullptr, nullptr), LO_OK);
}

// An evaluation weighs what a run weighs: the sofa's bottom, which no light
// can reach and a run leaves out, counts in neither phi nor phi_0 (the
// dark scene's objective that normalises it); targets.keep_unlit keeps it.
TEST_F(CapiExplain, EvaluationLeavesOutTheTargetsARunLeavesOut) {
    std::vector<uint8_t> reason(mesh.vertexCount());
    ASSERT_EQ(lo_scene_unlit_targets(scene, options, reason.data(), nullptr), LO_OK);
    test::Mesh reachable = mesh;
    for (size_t v = 0; v < mesh.vertexCount(); ++v)
        if (reason[v] != 0) reachable.weight[v] = 0.0f;
    lo_scene *without = nullptr;
    ASSERT_EQ(lo_scene_create(ctx, reachable.vertexCount(), reachable.positions.data(), reachable.normals.data(),
                              reachable.albedo.data(), reachable.target.data(), reachable.weight.data(),
                              reachable.triangles.size() / 3, reachable.triangles.data(), &without),
              LO_OK);
    const lo_light lamp = test::pointLight({1.5, 1.5, 2.0}, 5.0);
    lo_evaluation all{}, left_out{}, kept{};
    ASSERT_EQ(lo_scene_evaluate(scene, options, 1, &lamp, nullptr, &all, nullptr), LO_OK) << lo_last_error(ctx);
    ASSERT_EQ(lo_scene_evaluate(without, options, 1, &lamp, nullptr, &left_out, nullptr), LO_OK);
    EXPECT_NEAR(all.dark_objective, left_out.dark_objective, 1e-12 * left_out.dark_objective);
    EXPECT_NEAR(all.objective, left_out.objective, 1e-9 * left_out.objective);
    EXPECT_NEAR(all.normalized_objective, left_out.normalized_objective, 1e-9);
    set("targets.keep_unlit", "true");
    ASSERT_EQ(lo_scene_evaluate(scene, options, 1, &lamp, nullptr, &kept, nullptr), LO_OK);
    EXPECT_GT(kept.dark_objective, 1.01 * all.dark_objective);
    lo_scene_destroy(without);
}

// The living room in small: a table to be lit to 0.05 W/(m² sr), a
// third of what the thesis's absolute insertion threshold asks for.
class DimRoom : public test::CapiSession {
protected:
    void SetUp() override {
        mesh.addBox({0, 0, 0}, {6, 4, 3}, 12, true, glm::vec3(0.6f));
        test::addTable(mesh, {2.4f, 1.5f, 0.70f}, {3.6f, 2.5f, 0.75f}, 0.05f);
        open(mesh);
        set("up", "z");
    }
    test::Mesh mesh;
};

TEST_F(DimRoom, WithTheThesisNumbersNoLightIsInsertedAndTheRunSaysWhy) {
    set("preset", "thesis");
    set("dynamic.iterations", "3");
    set("adam.iterations", "10");
    lo_run *run = nullptr;
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK) << lo_last_error(ctx);
    ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK) << lo_last_error(ctx);
    const std::string why = text([run](char *b, size_t s, size_t *n) { return lo_run_explanation(run, b, s, n); });
    EXPECT_NE(why.find("0 lights"), std::string::npos) << why;
    EXPECT_NE(why.find("No light was inserted"), std::string::npos) << why;
    lo_run_destroy(run);
}

TEST_F(DimRoom, WithTheDefaultsItGetsLightsAndSaysWhatEachIterationDid) {
    set("dynamic.iterations", "2");
    set("adam.iterations", "20");
    lo_run *run = nullptr;
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK) << lo_last_error(ctx);
    ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK) << lo_last_error(ctx);
    lo_run_summary summary{};
    ASSERT_EQ(lo_run_summary_get(run, &summary), LO_OK);
    EXPECT_GT(summary.light_count, 0u);
    const std::string why = text([run](char *b, size_t s, size_t *n) { return lo_run_explanation(run, b, s, n); });
    EXPECT_NE(why.find("iteration 1: inserted 1"), std::string::npos) << why;
    EXPECT_NE(why.find("L-BFGS"), std::string::npos) << why;
    lo_run_destroy(run);
}

}  // namespace
}  // namespace lightopt
