// Runs through the C ABI: progress, cancellation from another thread,
// results, checkpoints, candidates, the log and the report.
#include <algorithm>
#include <atomic>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "abi_lights.h"
#include "capi_fixture.h"
#include "scenes.h"

namespace {

class CapiRun : public lightopt::test::CapiSession {
protected:
    void SetUp() override {
        open(lightopt::test::twoRoomsWithADoor());
        set("up", "z");
        set("insert.threshold", "0.01");
    }
    void TearDown() override {
        lo_run_destroy(run);
        CapiSession::TearDown();
    }

    std::vector<lo_light> resultLights() {
        size_t count = 0;
        EXPECT_EQ(lo_run_lights(run, 0, nullptr, &count), LO_OK);
        std::vector<lo_light> lights = lightopt::test::blankLights(count);
        EXPECT_EQ(lo_run_lights(run, count, lights.data(), &count), LO_OK);
        return lights;
    }

    lo_run *run = nullptr;
};

// Counts the calls after an evaluation (not those of the transport build).
int countCalls(const lo_progress *progress, void *user) {
    if (progress->phase != LO_PHASE_BUILD) ++*static_cast<int *>(user);
    return 0;
}

TEST_F(CapiRun, ReportsProgressAndHandsBackLightsCheckpointsCandidatesAndLog) {
    set("level", "off");  // one call per evaluation; a leveled run's last report is Level's test
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK);
    int calls = 0;
    ASSERT_EQ(lo_run_execute(run, countCalls, &calls), LO_OK) << lo_last_error(ctx);
    lo_run_summary summary{};
    ASSERT_EQ(lo_run_summary_get(run, &summary), LO_OK);
    EXPECT_EQ(uint64_t(calls), summary.evaluations);
    EXPECT_EQ(summary.cancelled, 0);
    EXPECT_GE(summary.light_count, 2u);
    EXPECT_LT(summary.normalized_objective, 0.05);
    EXPECT_EQ(resultLights().size(), summary.light_count);
    EXPECT_EQ(summary.checkpoint_count, uint32_t(summary.effective_iterations + 1));

    size_t count = 0;
    double normalized = -1;
    ASSERT_EQ(lo_run_checkpoint(run, 0, 0, nullptr, &count, &normalized), LO_OK);
    EXPECT_EQ(count, 0u);  // the dark start
    EXPECT_EQ(normalized, 1.0);
    EXPECT_EQ(lo_run_checkpoint(run, summary.checkpoint_count, 0, nullptr, &count, nullptr),
              LO_ERROR_INVALID_ARGUMENT);

    std::vector<lo_log_row> log(summary.evaluations);
    ASSERT_EQ(lo_run_log(run, log.size(), log.data(), &count), LO_OK);
    EXPECT_EQ(count, summary.evaluations);
    EXPECT_EQ(log.front().phase, LO_PHASE_START);
    for (size_t i = 1; i < log.size(); ++i) EXPECT_GE(log[i].elapsed_seconds, log[i - 1].elapsed_seconds);

    ASSERT_EQ(lo_run_candidates(run, 0, nullptr, &count), LO_OK);
    std::vector<lo_candidate> candidates(count);
    ASSERT_EQ(lo_run_candidates(run, count, candidates.data(), &count), LO_OK);
    int selected = 0;
    for (const lo_candidate &c : candidates) selected += c.selected;
    EXPECT_EQ(selected, count ? 1 : 0);
}

TEST_F(CapiRun, WritesAReportAndALogThatDescribeTheRun) {
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK);
    ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK);
    const std::string dir = ::testing::TempDir();
    ASSERT_EQ(lo_run_write_report(run, (dir + "report.json").c_str()), LO_OK) << lo_last_error(ctx);
    ASSERT_EQ(lo_run_write_log(run, (dir + "log.csv").c_str()), LO_OK) << lo_last_error(ctx);
    lo_run_summary summary{};
    ASSERT_EQ(lo_run_summary_get(run, &summary), LO_OK);
    const auto report = nlohmann::json::parse(std::ifstream(dir + "report.json"));
    EXPECT_EQ(report["result"]["light_count"], summary.light_count);
    EXPECT_DOUBLE_EQ(report["result"]["normalized_objective"].get<double>(), summary.normalized_objective);
    EXPECT_EQ(report["checkpoints"].size(), summary.checkpoint_count);
    EXPECT_EQ(report["evaluations"], summary.evaluations);
    EXPECT_EQ(report["settings"]["insert.threshold"], "0.01");
    const std::vector<lo_light> lights = resultLights();
    for (size_t i = 0; i < lights.size(); ++i)
        EXPECT_DOUBLE_EQ(report["result"]["lights"][i]["power_watts"].get<double>(), lights[i].power);
    std::ifstream csv(dir + "log.csv");
    std::string line;
    size_t rows = 0;
    std::getline(csv, line);
    EXPECT_EQ(line, "evaluation,effective_iteration,phase,objective,normalized_objective,light_count,elapsed_seconds");
    while (std::getline(csv, line)) ++rows;
    EXPECT_EQ(rows, summary.evaluations);
}

struct CancelFromAnotherThread {
    std::atomic<int> evaluations{0};
    std::atomic<size_t> lights_seen{0};
    std::atomic<int> evaluations_after_cancel{0};
};

int noteProgress(const lo_progress *progress, void *user) {
    static_cast<CancelFromAnotherThread *>(user)->evaluations = int(progress->evaluations);
    return 0;
}

TEST_F(CapiRun, CancelFromAnotherThreadReturnsPromptlyWithTheBestLights) {
    set("dynamic.iterations", "1000");
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK);
    CancelFromAnotherThread state;
    std::thread watcher([&] {
        while (state.evaluations < 120) std::this_thread::yield();
        std::vector<lo_light> snapshot = lightopt::test::blankLights(64);
        size_t count = 0;
        EXPECT_EQ(lo_run_current_lights(run, snapshot.size(), snapshot.data(), &count), LO_OK);
        state.lights_seen = count;
        lo_run_cancel(run);
        state.evaluations_after_cancel = state.evaluations.load();
    });
    ASSERT_EQ(lo_run_execute(run, noteProgress, &state), LO_OK);
    watcher.join();
    lo_run_summary summary{};
    ASSERT_EQ(lo_run_summary_get(run, &summary), LO_OK);
    EXPECT_EQ(summary.cancelled, 1);
    // Only the evaluation in flight when cancel was called may finish.
    EXPECT_LE(summary.evaluations, uint64_t(state.evaluations_after_cancel + 1));
    EXPECT_GE(state.lights_seen.load(), 1u);
    EXPECT_LT(summary.normalized_objective, 1.0);
    EXPECT_GE(resultLights().size(), 1u);
}

TEST_F(CapiRun, ProgressCanBeWatchedFromAnotherThreadWithoutACallback) {
    set("dynamic.iterations", "3");
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK);
    lo_progress before{};
    ASSERT_EQ(lo_run_progress(run, &before), LO_OK);
    EXPECT_EQ(before.evaluations, 0u);
    std::atomic<bool> done{false};
    std::atomic<uint64_t> watched_max{0}, decreases{0};
    std::thread watcher([&] {
        uint64_t last = 0;
        while (!done) {
            lo_progress p{};
            EXPECT_EQ(lo_run_progress(run, &p), LO_OK);
            if (p.evaluations < last) ++decreases;
            last = p.evaluations;
            watched_max = std::max<uint64_t>(watched_max, p.evaluations);
        }
    });
    ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK) << lo_last_error(ctx);
    done = true;
    watcher.join();
    lo_run_summary summary{};
    ASSERT_EQ(lo_run_summary_get(run, &summary), LO_OK);
    lo_progress after{};
    ASSERT_EQ(lo_run_progress(run, &after), LO_OK);
    EXPECT_EQ(after.evaluations, summary.evaluations);
    EXPECT_EQ(after.max_effective_iterations, 3);
    EXPECT_EQ(decreases.load(), 0u);
    EXPECT_LE(watched_max.load(), summary.evaluations);
    EXPECT_EQ(lo_run_progress(run, nullptr), LO_ERROR_INVALID_ARGUMENT);
}

TEST_F(CapiRun, ResultsOfARunNotExecutedAreAnError) {
    ASSERT_EQ(lo_run_create(scene, options, 0, nullptr, &run), LO_OK);
    lo_run_summary summary{};
    EXPECT_EQ(lo_run_summary_get(run, &summary), LO_ERROR_INVALID_ARGUMENT);
    EXPECT_STREQ(lo_last_error(ctx), "the run has not been executed yet");
    ASSERT_EQ(lo_run_execute(run, nullptr, nullptr), LO_OK);
    EXPECT_EQ(lo_run_execute(run, nullptr, nullptr), LO_ERROR_INVALID_ARGUMENT);
}

TEST_F(CapiRun, FindCandidatesWithoutOptimising) {
    lo_candidates *found = nullptr;
    ASSERT_EQ(lo_scene_find_candidates(scene, options, 0, nullptr, &found), LO_OK);
    size_t total = 0, shown = 0;
    ASSERT_EQ(lo_candidates_counts(found, &total, &shown), LO_OK);
    EXPECT_GT(total, 100u);   // two dark tables
    EXPECT_TRUE(shown == 100u || shown == 101u);  // 100 sampled, plus the selected one if not among them
    std::vector<lo_candidate> candidates(shown);
    size_t count = 0;
    ASSERT_EQ(lo_candidates_shown(found, shown, candidates.data(), &count), LO_OK);
    int selected = 0;
    for (const lo_candidate &c : candidates) {
        EXPECT_GT(c.light_position[2], c.vertex_position[2]);  // table tops face up
        EXPECT_GT(c.delta, 0.01);
        selected += c.selected;
    }
    EXPECT_EQ(selected, 1);
    lo_candidates_destroy(found);
}

}  // namespace
