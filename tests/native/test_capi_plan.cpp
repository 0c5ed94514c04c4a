// The effects plan through the C ABI: JSON text in a caller's buffer, the
// size query, and errors for a missing pointer or a short buffer.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "capi_fixture.h"
#include "scenes.h"

namespace {

class CapiPlan : public lightopt::test::CapiSession {
protected:
    void SetUp() override { open(lightopt::test::roomWithOneTable()); }

    nlohmann::json plan() {
        size_t needed = 0;
        EXPECT_EQ(lo_scene_plan(scene, options, nullptr, 0, &needed), LO_OK) << lo_last_error(ctx);
        std::vector<char> text(needed);
        EXPECT_EQ(lo_scene_plan(scene, options, text.data(), text.size(), &needed), LO_OK);
        EXPECT_EQ(text.back(), '\0');
        return nlohmann::json::parse(text.data());
    }
};

TEST_F(CapiPlan, DescribesEveryEffectWithItsReason) {
    const nlohmann::json json = plan();
    for (const char *effect : {"color", "shadows", "soft_shadows", "indirect"}) {
        EXPECT_TRUE(json[effect]["on"].is_boolean()) << effect;
        EXPECT_FALSE(json[effect]["reason"].get<std::string>().empty()) << effect;
    }
    EXPECT_TRUE(json["shadows"]["on"]);   // the table casts shadows
    EXPECT_TRUE(json["indirect"]["on"]);  // grey walls
    EXPECT_GT(json["indirect"]["bounces"], 0);
    EXPECT_EQ(json["lines"].size(), 6u);
}

TEST_F(CapiPlan, FollowsTheOptions) {
    ASSERT_EQ(lo_options_set(options, "indirect", "off"), LO_OK);
    ASSERT_EQ(lo_options_set(options, "shadows", "off"), LO_OK);
    const nlohmann::json json = plan();
    EXPECT_FALSE(json["indirect"]["on"]);
    EXPECT_FALSE(json["shadows"]["on"]);
    EXPECT_EQ(json["indirect"]["reason"], "forced off");
}

TEST_F(CapiPlan, ASmallBufferOrNoSizePointerIsAnError) {
    size_t needed = 0;
    ASSERT_EQ(lo_scene_plan(scene, nullptr, nullptr, 0, &needed), LO_OK);
    std::vector<char> text(needed - 1);
    EXPECT_EQ(lo_scene_plan(scene, nullptr, text.data(), text.size(), &needed), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(std::string(lo_last_error(ctx)), "buffer of " + std::to_string(text.size()) +
                                                   " bytes is too small for the plan (" +
                                                   std::to_string(needed) + " needed)");
    EXPECT_EQ(lo_scene_plan(scene, nullptr, nullptr, 0, nullptr), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(std::string(lo_last_error(ctx)), "needed is NULL");
    EXPECT_EQ(lo_scene_plan(nullptr, nullptr, nullptr, 0, &needed), LO_ERROR_INVALID_ARGUMENT);
}

using lightopt::test::logProgress;
using lightopt::test::ProgressLog;

TEST_F(CapiPlan, PrepareTracesTheTransportOnceTellingItsProgress) {
    ProgressLog log;
    ASSERT_EQ(lo_scene_prepare(scene, options, 1, logProgress, &log), LO_OK) << lo_last_error(ctx);
    ASSERT_GE(log.fractions.size(), 2u);
    EXPECT_EQ(log.fractions.back(), 1.0);
    for (size_t i = 1; i < log.fractions.size(); ++i) EXPECT_GE(log.fractions[i], log.fractions[i - 1]) << i;
    ProgressLog again;  // kept with the geometry: nothing to trace
    ASSERT_EQ(lo_scene_prepare(scene, options, 1, logProgress, &again), LO_OK);
    EXPECT_TRUE(again.fractions.empty());
    ProgressLog direct;  // a plan without indirect light traces nothing
    set("indirect", "off");
    EXPECT_EQ(lo_scene_prepare(scene, options, 1, logProgress, &direct), LO_OK);
    EXPECT_TRUE(direct.fractions.empty());
}

TEST_F(CapiPlan, ACancelledPrepareKeepsNothing) {
    ProgressLog log;
    log.cancel_above = -1.0;
    EXPECT_EQ(lo_scene_prepare(scene, options, 0, logProgress, &log), LO_CANCELLED);
    EXPECT_NE(std::string(lo_last_error(ctx)).find("of the indirect-light transport built"), std::string::npos)
        << lo_last_error(ctx);
    ProgressLog again;
    ASSERT_EQ(lo_scene_prepare(scene, options, 0, logProgress, &again), LO_OK) << lo_last_error(ctx);
    EXPECT_EQ(again.fractions.back(), 1.0) << "the cancelled trace was kept";
}

}  // namespace
