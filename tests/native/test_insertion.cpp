// ADAM Dynamic's insertion and polish (issue 16): the fitted insertion power,
// several spatially separated lights per effective iteration, and the final
// L-BFGS-B polish.
#include <algorithm>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "dynamic/loop.h"
#include "scenes.h"

namespace lightopt {
namespace {

// The 500 lx tables of scenes.h with the thesis's absolute units; a bright
// insertion power (300 W) places lights far out, where the ceiling stops them
// at half its distance and the candidate's power overshoots the table.
Settings brightInsertion(InsertPower rule) {
    Settings settings;
    settings.up = Axis::Z;
    settings.preset = Preset::Thesis;
    settings.insert_threshold = 0.01;
    settings.insert_power = 300.0;
    settings.indirect = Toggle::Off;
    settings.effective_iterations = 4;
    settings.insert_power_rule = rule;
    return settings;
}

// The largest rise of the normalised objective from the checkpoint before an
// insertion to the insertion's own evaluation.
double largestInsertionRise(const Scene &scene, const Settings &settings) {
    LightOptimization optimization(scene, settings, {});
    optimization.run({});
    double before = 1.0, rise = 0.0;
    for (const LogRow &row : optimization.log()) {
        if (row.phase == LO_PHASE_INSERT) rise = std::max(rise, row.normalized - before);
        else before = row.normalized;  // the last before an insertion is the clean-up's
    }
    return rise;
}

TEST(Insertion, TheCandidatesPowerCanJoltTheObjectiveTheFittedOneNever) {
    const Scene scene = test::twoRoomsWithADoor().scene();
    // What the fit is for: the candidate's power overshoots here.
    EXPECT_GT(largestInsertionRise(scene, brightInsertion(InsertPower::Candidate)), 0.1);
    EXPECT_LE(largestInsertionRise(scene, brightInsertion(InsertPower::Fit)), 1e-9);
}

TEST(Insertion, SeveralLightsPerIterationLieApart) {
    const Scene scene = test::twoRoomsWithADoor().scene();
    Settings settings = brightInsertion(InsertPower::Fit);
    settings.insert_power = 3.14;
    settings.insert_count = 3;
    settings.insert_separation = 2.0;
    settings.effective_iterations = 1;
    settings.merge = false;
    settings.remove_dim = settings.remove_stuck = false;
    const RunResult result = LightOptimization(scene, settings, {}).run({});
    ASSERT_EQ(result.events.size(), 1u);
    EXPECT_GE(result.events[0].inserted, 2);
    EXPECT_EQ(result.checkpoints.back().lights.size(), size_t(result.events[0].inserted));
}

TEST(Insertion, SeparatedCandidatesKeepTheirDistance) {
    CandidateSearch search;
    for (int i = 0; i < 6; ++i) {
        Candidate c;
        c.delta = 6.0 - i;
        c.light_position = glm::dvec3(0.5 * i, 0.0, 0.0);  // 0.5 m apart on a line
        search.candidates.push_back(c);
    }
    search.selected = 0;
    Random random(1);
    const std::vector<size_t> chosen = separatedCandidates(search, 4, 1.2, Selection::Best, random);
    // From x = 0: the next at least 1.2 away is x = 1.5 (index 3); then none is
    // left 1.2 from both.
    ASSERT_EQ(chosen.size(), 2u);
    EXPECT_EQ(chosen[0], 0u);
    EXPECT_EQ(chosen[1], 3u);
}

TEST(Polish, LbfgsOnEveryLightEndsNoWorseAndSaysWhyItStopped) {
    const Scene scene = test::twoRoomsWithADoor().scene();
    Settings settings = brightInsertion(InsertPower::Candidate);
    settings.insert_power = 3.14;
    settings.effective_iterations = 2;
    settings.adam_iterations = 10;  // leaves something to polish
    const RunResult plain = LightOptimization(scene, settings, {}).run({});
    settings.polish_iterations = 30;
    const RunResult polished = LightOptimization(scene, settings, {}).run({});
    ASSERT_TRUE(polished.polish.has_value());
    EXPECT_FALSE(plain.polish.has_value());
    EXPECT_DOUBLE_EQ(polished.polish->before, plain.fittedNormalized());
    EXPECT_LT(polished.polish->after, polished.polish->before);
    EXPECT_LE(polished.fittedNormalized(), polished.polish->after);
    EXPECT_FALSE(polished.polish->lbfgs_stop.empty());
}

}  // namespace
}  // namespace lightopt
