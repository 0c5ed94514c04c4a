#include "dynamic/run_context.h"

#include <cmath>
#include <limits>

namespace lightopt {

RunContext::RunContext(Objective &objective, const std::atomic<bool> &cancel,
                       int max_effective_iterations)
    : objective_(objective),
      cancel_(cancel),
      max_effective_iterations_(max_effective_iterations),
      start_(std::chrono::steady_clock::now()),
      best_normalized_(std::numeric_limits<double>::infinity()) {}

double RunContext::elapsedSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RunContext::throwIfCancelled() const {
    if (cancel_.load(std::memory_order_relaxed)) throw RunCancelled{};
}

Snapshot RunContext::snapshot(const LightSet &lights, const Evaluation &evaluation) const {
    return {lights,           evaluation.phi,   evaluation.penalty, evaluation.normalized(),
            log_.empty() ? 0 : log_.size() - 1, effective_iteration_, evaluation.uniformity};
}

LightSet RunContext::currentLights() const {
    std::lock_guard<std::mutex> lock(current_mutex_);
    return current_;
}

lo_progress RunContext::latestProgress() const {
    std::lock_guard<std::mutex> lock(current_mutex_);
    return latest_;
}

Evaluation RunContext::evaluate(const LightSet &lights, lo_phase phase, bool all_vertices) {
    throwIfCancelled();
    {
        std::lock_guard<std::mutex> lock(current_mutex_);
        current_ = lights;
    }
    Evaluation result = objective_.evaluate(lights, true, all_vertices);
    if (filter_) filter_(result, phase);
    LogRow row;
    row.evaluation = log_.size();
    row.effective_iteration = effective_iteration_;
    row.phase = phase;
    row.objective = result.phi;
    row.normalized = result.normalized();
    row.light_count = uint32_t(lights.size());
    row.elapsed = elapsedSeconds();
    log_.push_back(row);
    if (!best_ || result.total() < best_->total()) best_ = snapshot(lights, result);
    // The best checkpoint so far: what the run would hand back (and its
    // report state) if it ended now; before the first, this evaluation.
    const double best = std::isfinite(best_normalized_) ? best_normalized_ : row.normalized;
    const lo_progress report{log_.size(),      effective_iteration_, max_effective_iterations_,
                             int32_t(phase),   row.light_count,      row.objective,
                             row.normalized,   best,                 row.elapsed, 0.0};
    publish(report);
    return result;
}

void RunContext::reportBuild(double fraction) {
    throwIfCancelled();
    lo_progress report = latestProgress();
    report.effective_iteration = effective_iteration_;
    report.max_effective_iterations = max_effective_iterations_;
    report.phase = LO_PHASE_BUILD;
    report.build_fraction = fraction;
    report.elapsed_seconds = elapsedSeconds();
    publish(report);
}

void RunContext::reportResult(uint32_t light_count, double objective, double normalized) {
    lo_progress report = latestProgress();
    report.light_count = light_count;
    report.objective = objective;
    report.normalized_objective = normalized;
    report.best_normalized_objective = normalized;
    report.elapsed_seconds = elapsedSeconds();
    remember(report);
    if (progress_) progress_(report);  // the run is over: a cancel asked now has nothing left to stop
}

void RunContext::publish(const lo_progress &report) {
    remember(report);
    if (progress_ && progress_(report)) throw RunCancelled{};
}

void RunContext::remember(const lo_progress &report) {
    std::lock_guard<std::mutex> lock(current_mutex_);
    latest_ = report;
}

}  // namespace lightopt
