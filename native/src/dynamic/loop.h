// A run: ADAM Dynamic (thesis 3.3, Algorithm 4.1) or a fixed-count baseline.
//
// ADAM Dynamic, from the given lights (none, a grid, or the user's):
//   search candidates on the current radiance
//   while there are candidates, effective iterations and room for lights:
//     insert the selected candidate (3.14 W, white)
//     phase 1: L-BFGS on its power           (5 iterations)
//     phase 2: ADAM on all free parameters   (80 iterations)
//     clean-up: merge dim lights, remove dim/stuck/out-of-bounds ones
//     checkpoint; search candidates on the new radiance
// With no candidate at the start, plain ADAM runs (and the clean-up).
//
// The result is the best checkpoint (the light set after an effective
// iteration, clean-up included; checkpoint 0 is the start), so the best
// objective never rises. A cancelled run returns the better of the best
// checkpoint and the best light set evaluated since it.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "dynamic/candidates.h"
#include "dynamic/run_context.h"
#include "effects.h"
#include "objective.h"
#include "optim/adam.h"
#include "settings.h"

namespace lightopt {

struct RunResult {
    Snapshot best;
    std::vector<Snapshot> checkpoints;
    CandidateSearch candidates;  // the last search: where the next light would go
    EffectsPlan plan;
    bool cancelled = false;
    int effective_iterations = 0;
    double wall_seconds = 0.0;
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
    const Settings &settings() const { return settings_; }

private:
    void runDynamic(RunResult &result, Evaluation current);
    void runBaseline(RunResult &result);
    // Clean-up (and, if asked, settling) and checkpoint of lights_ as phase 2
    // left them.
    Evaluation cleanUpAndCheckpoint(RunResult &result, Adam &adam);
    // Merge and removal; current is updated to the lights they leave.
    bool cleanUp(Evaluation &current);
    void checkpoint(RunResult &result, const Evaluation &evaluation);
    Snapshot bestResult(const RunResult &result) const;

    const Scene &scene_;
    Settings settings_;
    Objective objective_;
    std::atomic<bool> cancel_{false};
    RunContext context_;
    Random random_;
    LightSet lights_;
    uint64_t next_id_ = 1;
};

}  // namespace lightopt
