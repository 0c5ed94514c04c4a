#include "dynamic/phases.h"

#include "optim/lbfgs.h"
#include "optim/parameter_space.h"

namespace lightopt {

namespace {

using Minimizer = std::function<MinimizeResult(const ObjectiveFunction &, const Eigen::VectorXd &)>;

// Minimises over the space's parameters and writes the best point found into
// lights. A space without parameters evaluates nothing.
std::string minimizeOver(RunContext &context, LightSet &lights, const ParameterSpace &space,
                         lo_phase phase, const Minimizer &minimizer) {
    if (space.size() == 0) return "nothing to optimise";
    const double phi0 = context.objective().darkObjective();
    const double scale = phi0 > 0.0 ? 1.0 / phi0 : 1.0;
    LightSet trial = lights;
    const ObjectiveFunction function = [&](const Eigen::VectorXd &x, Eigen::VectorXd &gradient) {
        space.unpack(x, trial);
        const Evaluation evaluation = context.evaluate(trial, phase);
        gradient = space.chain(x, evaluation.gradient) * scale;
        return evaluation.total() * scale;
    };
    const MinimizeResult result = minimizer(function, space.pack(lights));
    space.unpack(result.best_x, lights);
    return result.stop_reason;
}

uint32_t phaseTwoMask(const EffectsPlan &plan) {
    return LO_LIGHT_FREE_POSITION | LO_LIGHT_FREE_POWER | LO_LIGHT_FREE_DIRECTION | LO_LIGHT_FREE_SIZE |
           (plan.color.on ? LO_LIGHT_FREE_COLOR : 0u);
}

LbfgsParams lbfgsParams(const Settings &settings, int iterations) {
    LbfgsParams params;
    params.step = settings.lbfgs_step;
    params.iterations = iterations;
    params.memory = settings.lbfgs_memory;
    params.max_linesearch = settings.lbfgs_max_linesearch;
    params.epsilon = settings.lbfgs_epsilon;
    params.delta = settings.lbfgs_delta;
    return params;
}

}  // namespace

AdamParams adamParams(const Settings &settings) {
    return {settings.adam_step, settings.adam_beta1, settings.adam_beta2, settings.adam_epsilon,
            settings.adam_schedule == Schedule::Cosine ? settings.adam_final_step : 1.0};
}

std::string optimizeNewLightPowers(RunContext &context, LightSet &lights, size_t first_new,
                                   const Settings &settings) {
    std::vector<uint32_t> flags(lights.size(), 0u);
    for (size_t l = first_new; l < lights.size(); ++l) flags[l] = lights[l].flags & LO_LIGHT_FREE_POWER;
    const ParameterSpace space(lights, flags, settings);
    const LbfgsParams params = lbfgsParams(settings, settings.lbfgs_iterations);
    return minimizeOver(context, lights, space, LO_PHASE_LBFGS, [&](const auto &f, const auto &x) {
        return minimizeLbfgs(f, space, x, params);
    });
}

void optimizeAllLights(RunContext &context, LightSet &lights, const Settings &settings,
                       const EffectsPlan &plan, Adam &adam, int iterations) {
    const FreeSpace free_space(context.objective().scene(), settings);
    const Mounting mounting = mountingFor(context.objective().scene(), settings);
    const ParameterSpace space(lights, freeFlags(lights, phaseTwoMask(plan)), settings, &free_space,
                               &mounting);
    minimizeOver(context, lights, space, LO_PHASE_ADAM, [&](const auto &f, const auto &x) {
        return adam.minimize(f, space, x, iterations);
    });
}

std::string optimizeAllLightsLbfgs(RunContext &context, LightSet &lights, const Settings &settings,
                                   const EffectsPlan &plan, int iterations) {
    const FreeSpace free_space(context.objective().scene(), settings);
    const Mounting mounting = mountingFor(context.objective().scene(), settings);
    const ParameterSpace space(lights, freeFlags(lights, phaseTwoMask(plan)), settings, &free_space,
                               &mounting);
    const LbfgsParams params = lbfgsParams(settings, iterations);
    return minimizeOver(context, lights, space, LO_PHASE_LBFGS, [&](const auto &f, const auto &x) {
        return minimizeLbfgs(f, space, x, params);
    });
}

}  // namespace lightopt
