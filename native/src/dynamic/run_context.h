// What every step of a run shares: the objective, the log of every
// evaluation (thesis 4.2.1), progress reports, cancellation, and the best
// light set seen since the last checkpoint (what a cancelled run returns).
#pragma once

#include <atomic>
#include <algorithm>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "lightopt.h"
#include "objective.h"

namespace lightopt {

// Thrown out of an evaluation when the run is cancelled. Deliberately not a
// std::exception, so that an optimiser's catch of its own failures (a failed
// line search) lets it through to the loop.
struct RunCancelled {};

struct LogRow {
    uint64_t evaluation = 0;
    int effective_iteration = 0;
    lo_phase phase = LO_PHASE_START;
    double objective = 0.0;
    double normalized = 0.0;
    uint32_t light_count = 0;
    double elapsed = 0.0;
};

// A light set with what it scored: a checkpoint, or the best seen lately.
struct Snapshot {
    LightSet lights;
    double phi = 0.0;
    double penalty = 0.0;
    double normalized = 0.0;
    uint64_t evaluation = 0;
    int effective_iteration = 0;
    double uniformity = 0.0;  // measured U0 (uniformity.h)

    double total() const { return phi + penalty; }
};

// Called after every evaluation; returns true to cancel.
using ProgressFunction = std::function<bool(const lo_progress &)>;

// A seam for fault injection: sees (and may change) every evaluation of a run
// before it is logged and handed to the optimiser, so a test can feed a real
// run the failures its numerics must survive (a non-finite gradient, a value
// that makes a line search fail). Production code leaves it empty.
using EvaluationFilter = std::function<void(Evaluation &, lo_phase)>;

class RunContext {
public:
    RunContext(Objective &objective, const std::atomic<bool> &cancel, int max_effective_iterations);

    void setProgress(ProgressFunction progress) { progress_ = std::move(progress); }
    void setEvaluationFilter(EvaluationFilter filter) { filter_ = std::move(filter); }

    // Evaluates, logs, reports progress, and throws RunCancelled when asked to stop.
    Evaluation evaluate(const LightSet &lights, lo_phase phase, bool all_vertices = false);
    // Reports a fraction of the transport build (phase LO_PHASE_BUILD) and
    // throws RunCancelled when asked to stop: the objective's BuildProgress.
    void reportBuild(double fraction);
    void throwIfCancelled() const;

    void setEffectiveIteration(int iteration) { effective_iteration_ = iteration; }
    int effectiveIteration() const { return effective_iteration_; }

    // The best (by phi + penalty) light set evaluated since the last call of
    // startCheckpointInterval, if any.
    const std::optional<Snapshot> &bestSinceCheckpoint() const { return best_; }
    void startCheckpointInterval() { best_.reset(); }
    // A checkpoint of this normalised objective was taken: progress reports
    // the best of them as "best".
    void recordCheckpoint(double normalized) { best_normalized_ = std::min(best_normalized_, normalized); }
    Snapshot snapshot(const LightSet &lights, const Evaluation &evaluation) const;

    LightSet currentLights() const;  // thread-safe
    lo_progress latestProgress() const;  // thread-safe
    // The run's result, once the level step has changed it, as the last
    // progress report: its best is then what the run hands back.
    void reportResult(uint32_t light_count, double objective, double normalized);
    const std::vector<LogRow> &log() const { return log_; }
    double elapsedSeconds() const;
    Objective &objective() { return objective_; }

private:
    // Publishes report for lo_run_progress, then hands it to the callback.
    void publish(const lo_progress &report);
    void remember(const lo_progress &report);  // as latestProgress(), thread-safe

    Objective &objective_;
    ProgressFunction progress_;
    EvaluationFilter filter_;
    const std::atomic<bool> &cancel_;
    int max_effective_iterations_;
    int effective_iteration_ = 0;
    std::chrono::steady_clock::time_point start_;
    std::vector<LogRow> log_;
    double best_normalized_;
    std::optional<Snapshot> best_;
    mutable std::mutex current_mutex_;  // guards current_ and latest_
    LightSet current_;
    lo_progress latest_{};
};

}  // namespace lightopt
