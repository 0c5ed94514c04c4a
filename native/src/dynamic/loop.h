// A run: ADAM Dynamic (thesis 3.3, Algorithm 4.1) or a fixed-count baseline.
//
// ADAM Dynamic, from the given lights (none, a grid, or the user's):
//   search candidates on the current radiance
//   while there are candidates, effective iterations and room for lights:
//     insert the selected candidate (3.14 W, white), or insert.count of them
//       spatially separated; at the candidate's power or the fitted one
//       (insert.power_rule, insertion.h)
//     phase 1: L-BFGS on the new lights' power (5 iterations)
//     phase 2: ADAM on all free parameters   (80 iterations)
//     clean-up: merge dim lights, remove dim/stuck/out-of-bounds ones
//     checkpoint; search candidates on the new radiance
//   polish (dynamic.polish > 0): L-BFGS-B on every free parameter of the best
//     checkpoint's lights; checkpoint
// Every method ends with the level step (level.h, unless `level off`): the
// result's powers scaled together so that the targets' mean is met (not a
// cancelled run's).
// With no candidate at the start, plain ADAM runs (and the clean-up).
//
// The result is the best checkpoint (the light set after an effective
// iteration, clean-up included; checkpoint 0 is the start), so the best
// objective never rises. A cancelled run returns the better of the best
// checkpoint and the best light set evaluated since it. No checkpoint, and so
// no result, holds a light outside free space or lighting nothing
// (removeUnusable): a checkpoint is taken of the lights without those,
// rescored; lights given outside free space are dropped before the start.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dynamic/candidates.h"
#include "dynamic/level.h"
#include "dynamic/removal.h"
#include "dynamic/run_context.h"
#include "effects.h"
#include "objective.h"
#include "optim/adam.h"
#include "settings.h"

namespace lightopt {

// What one effective iteration did to the light count, for the report and
// the explanation of a run (explanation.h).
struct IterationEvents {
    int iteration = 0;
    int inserted = 0;
    double inserted_power = 0.0;  // W, as inserted (all new lights together)
    double phase1_power = 0.0;    // W, after phase 1
    size_t merged = 0;
    RemovalCounts removed;
    std::string lbfgs_stop;  // why phase 1 (or the L-BFGS baseline) stopped
};

// The polish phase: the normalised objective before and after, and why
// L-BFGS-B stopped.
struct PolishEvents {
    double before = 0.0;
    double after = 0.0;
    std::string lbfgs_stop;
};

struct RunResult {
    Snapshot best;
    std::vector<IterationEvents> events;  // one per effective iteration
    std::optional<PolishEvents> polish;   // when it ran
    std::optional<LevelStep> level;       // when it scaled the powers
    RemovalCounts removed_at_start;       // of the lights given (removeOutside)
    std::vector<Snapshot> checkpoints;
    CandidateSearch candidates;  // the last search: where the next light would go
    EffectsPlan plan;
    bool cancelled = false;
    int effective_iterations = 0;
    double wall_seconds = 0.0;

    // The best checkpoint's objective: the result's before the level step.
    double fittedTotal() const { return level ? level->total_before : best.total(); }
    double fittedNormalized() const { return level ? level->normalized_before : best.normalized; }
};

class LightOptimization {
public:
    // The transport is traced, if the plan needs it, when the run first
    // evaluates a light; the build reports progress and can be cancelled.
    LightOptimization(const Scene &scene, const Settings &settings, LightSet initial);

    // Runs to the end; call once. progress may be empty.
    RunResult run(ProgressFunction progress);
    void cancel() { cancel_.store(true); }
    // See EvaluationFilter (run_context.h); set before run().
    void setEvaluationFilter(EvaluationFilter filter) { context_.setEvaluationFilter(std::move(filter)); }
    LightSet currentLights() const { return context_.currentLights(); }
    lo_progress latestProgress() const { return context_.latestProgress(); }
    const std::vector<LogRow> &log() const { return context_.log(); }
    // As given, and resolved into the scene's units (setting_units.h).
    const Settings &options() const { return options_; }
    const Settings &settings() const { return settings_; }

private:
    void runDynamic(RunResult &result, Evaluation current);
    void runBaseline(RunResult &result);
    // Inserts the candidates of one effective iteration (insertion.h).
    void insert(const CandidateSearch &search, const Evaluation &current);
    // The polish phase, when dynamic.polish asks for one.
    void polish(RunResult &result);
    // Clean-up (and, if asked, settling) and checkpoint of lights_ as phase 2
    // left them.
    Evaluation cleanUpAndCheckpoint(RunResult &result, Adam &adam);
    // Merge and removal; current is updated to the lights they leave.
    bool cleanUp(Evaluation &current, IterationEvents &events);
    void checkpoint(RunResult &result, const Evaluation &evaluation);
    Snapshot bestResult(const RunResult &result) const;
    // The level step (level.h) on the result, rescored; level off: nothing.
    void level(RunResult &result);
    // best with the lights no result may hold taken out (removeUnusable),
    // rescored when any were.
    Snapshot checkedResult(Snapshot best);

    // The scene the run optimises: the given one or, unless targets.keep_unlit,
    // a copy without the weighted vertices no light can reach (free_space.h).
    const Scene &goalFor(const Scene &scene, const Settings &settings);

    std::unique_ptr<Scene> goal_;
    const Scene &scene_;
    Settings options_;
    Settings settings_;
    Objective objective_;
    std::atomic<bool> cancel_{false};
    RunContext context_;
    Random random_;
    LightSet lights_;
    uint64_t next_id_ = 1;

    Light newLight(const Candidate &candidate);
};

}  // namespace lightopt
