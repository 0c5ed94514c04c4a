// Candidate searches and runs.
#include <memory>
#include <optional>

#include "capi/handles.h"
#include "dynamic/explanation.h"
#include "dynamic/loop.h"
#include "io/atomic_file.h"
#include "io/report.h"
#include "light_grid.h"
#include "setting_units.h"
#include "target_samples.h"

using namespace lightopt;
using lightopt::capi::guarded;
using lightopt::capi::refuseNull;
using lightopt::capi::requirePointer;

struct lo_candidates {
    lo_context *context;
    CandidateSearch search;
    std::shared_ptr<const TargetSampling> sampling;  // null: on the vertices
};

struct lo_run {
    lo_context *context;
    // The run's own copy of the goal, on the scene's geometry or its target
    // samples; declared before the optimisation that reads it, so it is
    // destroyed after it.
    Receivers receivers;
    std::unique_ptr<LightOptimization> optimization;
    std::optional<RunResult> result;
};

namespace {

// A candidate's vertex_index names an input vertex: the nearest one of its
// sample's triangle when the run works on target samples.
void copyCandidates(const CandidateSearch &search, const TargetSampling *sampling, size_t capacity,
                    lo_candidate *out, size_t *count) {
    requirePointer(count, "count");
    *count = search.shown.size();
    if (!out) return;
    for (size_t i = 0; i < search.shown.size() && i < capacity; ++i) {
        const Candidate &c = search.candidates[search.shown[i]];
        lo_candidate &o = out[i];
        for (int k = 0; k < 3; ++k) {
            o.vertex_position[k] = c.vertex_position[k];
            o.light_position[k] = c.light_position[k];
        }
        o.delta = c.delta;
        o.probability = c.probability;
        for (int k = 0; k < 4; ++k) o.color[k] = c.color[k];
        o.vertex_index = sampling ? sampling->inputVertex(c.vertex) : c.vertex;
        o.selected = int(search.shown[i]) == search.selected ? 1 : 0;
    }
}

const RunResult &finished(const lo_run *run) {
    if (!run->result) fail(LO_ERROR_INVALID_ARGUMENT, "the run has not been executed yet");
    return *run->result;
}

}  // namespace

extern "C" {

lo_status lo_scene_grid_lights(const lo_scene *scene, const lo_options *options, int nx, int ny,
                               double power, size_t capacity, lo_light *lights, size_t *count) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        const Settings &settings = capi::settingsOf(options);
        const Mounting mounting = mountingFor(*scene->scene, settings);
        LightSet grid = gridLights(*scene->scene, settings.up, nx, ny, power, &mounting);
        // power is in the setting units, as the option grid.power it comes from.
        const double unit = resolveUnits(*capi::receiversOf(*scene, settings).scene, settings).units.power;
        for (Light &light : grid) light.power *= unit;
        capi::fromLights(grid, capacity, lights, count);
    });
}

lo_status lo_scene_find_candidates(lo_scene *scene, const lo_options *options, size_t light_count,
                                   const lo_light *lights, lo_candidates **out) {
    if (!scene || !out) return refuseNull(__func__);
    *out = nullptr;
    return guarded(scene->context, [&] {
        const Settings &settings = capi::settingsOf(options);
        const Receivers receivers = capi::receiversOf(*scene, settings);
        Objective objective(*receivers.scene, settings);
        const Evaluation evaluation = objective.evaluate(capi::toLights(light_count, lights), false);
        Random random(settings.seed);
        *out = new lo_candidates{scene->context,
                                 findCandidates(*receivers.scene, evaluation.radiance, settings, random),
                                 receivers.sampling};
    });
}

lo_status lo_candidates_counts(const lo_candidates *candidates, size_t *total, size_t *shown) {
    if (!candidates) return refuseNull(__func__);
    if (total) *total = candidates->search.candidates.size();
    if (shown) *shown = candidates->search.shown.size();
    return LO_OK;
}

lo_status lo_candidates_shown(const lo_candidates *candidates, size_t capacity, lo_candidate *out,
                              size_t *count) {
    if (!candidates) return refuseNull(__func__);
    return guarded(candidates->context, [&] { copyCandidates(candidates->search, candidates->sampling.get(), capacity, out, count); });
}

void lo_candidates_destroy(lo_candidates *candidates) { delete candidates; }

lo_status lo_run_create(lo_scene *scene, const lo_options *options, size_t light_count,
                        const lo_light *initial_lights, lo_run **out) {
    if (!scene || !out) return refuseNull(__func__);
    *out = nullptr;
    return guarded(scene->context, [&] {
        const Settings &settings = capi::settingsOf(options);
        Receivers receivers = capi::receiversOf(*scene, settings);
        auto optimization = std::make_unique<LightOptimization>(*receivers.scene, settings,
                                                                capi::toLights(light_count, initial_lights));
        *out = new lo_run{scene->context, std::move(receivers), std::move(optimization), std::nullopt};
    });
}

lo_status lo_run_execute(lo_run *run, lo_progress_fn progress, void *user_data) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] {
        if (run->result) fail(LO_ERROR_INVALID_ARGUMENT, "the run has been executed already");
        ProgressFunction report;
        if (progress) report = [progress, user_data](const lo_progress &p) { return progress(&p, user_data) != 0; };
        run->result = run->optimization->run(report);
    });
}

void lo_run_cancel(lo_run *run) {
    if (run) run->optimization->cancel();
}

lo_status lo_run_current_lights(lo_run *run, size_t capacity, lo_light *lights, size_t *count) {
    if (!run || !count) return refuseNull(__func__);
    // No guarded() here: it may run on another thread than lo_run_execute and
    // must not write the context's message. fromLights cannot fail once count is set.
    try {
        capi::fromLights(run->optimization->currentLights(), capacity, lights, count);
        return LO_OK;
    } catch (...) {
        return LO_ERROR_OUT_OF_MEMORY;
    }
}

lo_status lo_run_progress(const lo_run *run, lo_progress *progress) {
    if (!run || !progress) return refuseNull(__func__);
    *progress = run->optimization->latestProgress();  // cannot throw: a copy under a mutex
    return LO_OK;
}

lo_status lo_run_summary_get(const lo_run *run, lo_run_summary *summary) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] {
        requirePointer(summary, "summary");
        const RunResult &r = finished(run);
        *summary = {run->optimization->log().size(), r.effective_iterations, r.cancelled ? 1 : 0,
                    uint32_t(r.best.lights.size()),  uint32_t(r.checkpoints.size()), r.best.phi,
                    r.best.normalized,               r.best.penalty,            r.wall_seconds};
    });
}

lo_status lo_run_lights(const lo_run *run, size_t capacity, lo_light *lights, size_t *count) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] { capi::fromLights(finished(run).best.lights, capacity, lights, count); });
}

lo_status lo_run_checkpoint(const lo_run *run, size_t index, size_t capacity, lo_light *lights,
                            size_t *count, double *normalized_objective) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] {
        const auto &checkpoints = finished(run).checkpoints;
        if (index >= checkpoints.size())
            fail(LO_ERROR_INVALID_ARGUMENT, "checkpoint ", index, " does not exist (the run has ",
                 checkpoints.size(), ")");
        capi::fromLights(checkpoints[index].lights, capacity, lights, count);
        if (normalized_objective) *normalized_objective = checkpoints[index].normalized;
    });
}

lo_status lo_run_candidates(const lo_run *run, size_t capacity, lo_candidate *out, size_t *count) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] { copyCandidates(finished(run).candidates, run->receivers.sampling.get(), capacity, out, count); });
}

lo_status lo_run_log(const lo_run *run, size_t capacity, lo_log_row *rows, size_t *count) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] {
        requirePointer(count, "count");
        const auto &log = run->optimization->log();
        *count = log.size();
        if (!rows) return;
        for (size_t i = 0; i < log.size() && i < capacity; ++i)
            rows[i] = {log[i].evaluation,  log[i].effective_iteration, int32_t(log[i].phase),
                       log[i].objective,   log[i].normalized,          log[i].light_count,
                       log[i].elapsed};
    });
}

lo_status lo_run_write_log(const lo_run *run, const char *path) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] {
        requirePointer(path, "path");
        writeTextAtomically(path, logCsv(run->optimization->log()));
    });
}

lo_status lo_run_write_report(const lo_run *run, const char *path) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] {
        requirePointer(path, "path");
        writeTextAtomically(path, reportJson(finished(run), run->optimization->log(), *run->receivers.scene,
                                             run->optimization->options(), run->optimization->settings()));
    });
}

lo_status lo_run_explanation(const lo_run *run, char *buffer, size_t size, size_t *needed) {
    if (!run) return refuseNull(__func__);
    return guarded(run->context, [&] {
        capi::copyText(explanation(finished(run), run->optimization->settings()), buffer, size, needed,
                       "the explanation");
    });
}

void lo_run_destroy(lo_run *run) { delete run; }

}  // extern "C"
