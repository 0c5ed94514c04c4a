#include "dynamic/loop.h"

#include "dynamic/insertion.h"
#include "dynamic/level.h"
#include "dynamic/light_types.h"
#include "dynamic/merge.h"
#include "dynamic/phases.h"
#include "dynamic/removal.h"
#include "error.h"
#include "free_space.h"
#include "lamp_limits.h"
#include "mounting.h"
#include "setting_units.h"

namespace lightopt {

namespace {

// The summed power of lights[first..], W.
double powerOf(const LightSet &lights, size_t first) {
    double power = 0.0;
    for (size_t l = first; l < lights.size(); ++l) power += lights[l].power;
    return power;
}

}  // namespace

LightOptimization::LightOptimization(const Scene &scene, const Settings &settings, LightSet initial)
    : scene_(goalFor(scene, settings)),
      options_(settings),
      settings_(resolveUnits(scene_, settings)),
      objective_(scene_, settings_),
      context_(objective_, cancel_, settings.method == Method::Dynamic ? settings.effective_iterations : 1),
      random_(settings.seed),
      lights_(std::move(initial)) {
    validateLights(lights_);
    validateLimits(lights_, settings_);
    if (settings.method == Method::Dynamic && lights_.size() > size_t(settings.max_lights))
        fail(LO_ERROR_INVALID_ARGUMENT, "the run starts with ", lights_.size(),
             " lights, more than max_lights = ", settings.max_lights);
    for (Light &light : lights_) light.id = next_id_++;
    objective_.setBuildProgress([this](double fraction) { context_.reportBuild(fraction); });
}

const Scene &LightOptimization::goalFor(const Scene &scene, const Settings &settings) {
    goal_ = reachableGoal(scene, settings);
    return goal_ ? *goal_ : scene;
}

RunResult LightOptimization::run(ProgressFunction progress) {
    context_.setProgress(std::move(progress));
    RunResult result;
    result.plan = objective_.plan();  // the plan the objective follows
    try {
        // The lights given start within their limits and on the mounting;
        // those then in solid or outside the scene are not carried into the
        // run (a user's kept lamps are).
        clampPowers(lights_, settings_);
        mountLights(lights_, mountingFor(scene_, settings_));
        result.removed_at_start = removeOutside(lights_, scene_);
        const Evaluation start = context_.evaluate(lights_, LO_PHASE_START);
        checkpoint(result, start);
        if (settings_.method == Method::Dynamic) {
            runDynamic(result, start);
            polish(result);
        } else {
            runBaseline(result);
        }
    } catch (const RunCancelled &) {
        result.cancelled = true;
    }
    result.plan = objective_.plan();  // complete now, unless no light was ever evaluated
    result.best = checkedResult(bestResult(result));
    level(result);
    result.wall_seconds = context_.elapsedSeconds();
    return result;
}

// The selected candidate's new light, of the allowed type that suits it best
// (light_types.h); a point light only where no allowed type had room, which
// cannot happen: a spot or area light placed where the point light would be
// always fits.
Light LightOptimization::newLight(const Candidate &candidate) {
    const uint64_t id = next_id_++;
    const std::optional<Light> light = chooseNewLight(objective_, lights_, candidate, settings_, id);
    return light ? *light : lightFromCandidate(candidate, id);
}

void LightOptimization::runDynamic(RunResult &result, Evaluation current) {
    Adam adam(adamParams(settings_));
    result.candidates = findCandidates(scene_, current.radiance, settings_, random_);
    // Nothing to insert, or no room for it: plain ADAM (Algorithm 4.1, l. 19-21).
    if (result.candidates.empty() || int(lights_.size()) >= settings_.max_lights) {
        context_.setEffectiveIteration(1);
        result.events.emplace_back().iteration = 1;
        optimizeAllLights(context_, lights_, settings_, result.plan, adam, settings_.adam_iterations);
        result.effective_iterations = 1;
        current = cleanUpAndCheckpoint(result, adam);
        result.candidates = findCandidates(scene_, current.radiance, settings_, random_);
        return;
    }
    while (!result.candidates.empty() && result.effective_iterations < settings_.effective_iterations &&
           int(lights_.size()) < settings_.max_lights) {
        context_.setEffectiveIteration(++result.effective_iterations);
        IterationEvents &events = result.events.emplace_back();
        events.iteration = result.effective_iterations;
        const size_t first_new = lights_.size();
        insert(result.candidates, current);
        events.inserted = int(lights_.size() - first_new);
        events.inserted_power = powerOf(lights_, first_new);
        context_.evaluate(lights_, LO_PHASE_INSERT);
        events.lbfgs_stop = optimizeNewLightPowers(context_, lights_, first_new, settings_);
        events.phase1_power = powerOf(lights_, first_new);
        if (!settings_.adam_keep_moments) adam.reset();
        optimizeAllLights(context_, lights_, settings_, result.plan, adam, settings_.adam_iterations);
        current = cleanUpAndCheckpoint(result, adam);
        result.candidates = findCandidates(scene_, current.radiance, settings_, random_);
    }
}

void LightOptimization::insert(const CandidateSearch &search, const Evaluation &current) {
    const size_t first_new = lights_.size();
    const int room = settings_.max_lights - int(lights_.size());
    for (const size_t c : separatedCandidates(search, std::min(settings_.insert_count, room),
                                              settings_.insert_separation, settings_.selection, random_))
        lights_.push_back(newLight(search.candidates[c]));
    // A spot or area light is placed by its own rule (light_types.h), not on
    // the candidate's projected position: onto the mounting with it.
    mountLights(lights_, mountingFor(scene_, settings_));
    if (settings_.insert_power_rule == InsertPower::Fit)
        fitInsertedPowers(objective_, lights_, first_new, current.radiance);
    clampPowers(lights_, settings_);
}

void LightOptimization::polish(RunResult &result) {
    if (settings_.polish_iterations <= 0 || result.cancelled) return;
    const Snapshot best = bestResult(result);
    lights_ = best.lights;
    PolishEvents &polish = result.polish.emplace();
    polish.before = best.normalized;
    polish.lbfgs_stop =
        optimizeAllLightsLbfgs(context_, lights_, settings_, result.plan, settings_.polish_iterations);
    const Evaluation polished = context_.evaluate(lights_, LO_PHASE_LBFGS);
    checkpoint(result, polished);
    polish.after = result.checkpoints.back().normalized;
    result.candidates = findCandidates(scene_, polished.radiance, settings_, random_);
}

void LightOptimization::runBaseline(RunResult &result) {
    context_.setEffectiveIteration(1);
    result.effective_iterations = 1;
    IterationEvents &events = result.events.emplace_back();
    events.iteration = 1;
    if (settings_.method == Method::Adam) {
        Adam adam(adamParams(settings_));
        optimizeAllLights(context_, lights_, settings_, result.plan, adam, settings_.iterations);
    } else {
        events.lbfgs_stop = optimizeAllLightsLbfgs(context_, lights_, settings_, result.plan, settings_.iterations);
    }
    const Evaluation final_state =
        context_.evaluate(lights_, settings_.method == Method::Adam ? LO_PHASE_ADAM : LO_PHASE_LBFGS);

    checkpoint(result, final_state);
    result.candidates = findCandidates(scene_, final_state.radiance, settings_, random_);
}

Evaluation LightOptimization::cleanUpAndCheckpoint(RunResult &result, Adam &adam) {
    Evaluation current = context_.evaluate(lights_, LO_PHASE_ADAM);
    IterationEvents &events = result.events.back();
    bool changed = cleanUp(current, events);
    if (changed && settings_.settle) {
        if (!settings_.adam_keep_moments) adam.reset();
        optimizeAllLights(context_, lights_, settings_, result.plan, adam, settings_.adam_iterations);
        current = context_.evaluate(lights_, LO_PHASE_ADAM);
        cleanUp(current, events);
    }
    checkpoint(result, current);
    return current;
}

bool LightOptimization::cleanUp(Evaluation &current, IterationEvents &events) {
    bool changed = false;
    const size_t merged = settings_.merge ? mergeDimLights(lights_, scene_, settings_) : 0;
    if (merged > 0) {
        events.merged += merged;
        current = context_.evaluate(lights_, LO_PHASE_MERGE);
        changed = true;
    }
    const RemovalCounts removed = removeLights(lights_, current, scene_, settings_, objective_);
    if (removed.total() > 0) {
        events.removed += removed;
        current = context_.evaluate(lights_, LO_PHASE_REMOVE);
        changed = true;
    }
    return changed;
}

void LightOptimization::checkpoint(RunResult &result, const Evaluation &evaluation) {
    result.checkpoints.push_back(checkedResult(context_.snapshot(lights_, evaluation)));
    context_.recordCheckpoint(result.checkpoints.back().normalized);
    context_.startCheckpointInterval();
}

Snapshot LightOptimization::checkedResult(Snapshot best) {
    if (removeUnusable(best.lights, scene_, settings_, objective_).total() == 0) return best;
    const Evaluation checked = objective_.evaluate(best.lights, false);
    best.phi = checked.phi;
    best.penalty = checked.penalty;
    best.normalized = checked.normalized();
    best.uniformity = checked.uniformity;
    return best;
}

void LightOptimization::level(RunResult &result) {
    // A cancelled run's lights stay as they were: leveling them could trace
    // the transport the cancel stopped.
    if (settings_.level == Level::Off || result.cancelled) return;
    Snapshot &best = result.best;
    std::optional<LevelStep> step = levelPowers(objective_, best.lights, settings_);
    if (!step) return;
    step->total_before = best.total();
    step->normalized_before = best.normalized;
    const Evaluation leveled = objective_.evaluate(best.lights, false);
    best.phi = leveled.phi;
    best.penalty = leveled.penalty;
    best.normalized = leveled.normalized();
    best.uniformity = leveled.uniformity;
    result.level = step;
    context_.reportResult(uint32_t(best.lights.size()), leveled.phi, best.normalized);
}

Snapshot LightOptimization::bestResult(const RunResult &result) const {
    const Snapshot *best = nullptr;
    for (const Snapshot &s : result.checkpoints)
        if (!best || s.total() < best->total()) best = &s;
    const auto &recent = context_.bestSinceCheckpoint();
    if (result.cancelled && recent && (!best || recent->total() < best->total())) return *recent;
    if (best) return *best;
    // Cancelled before the first evaluation finished: the lights as given.
    Snapshot untouched;
    untouched.lights = lights_;
    return untouched;
}

}  // namespace lightopt
