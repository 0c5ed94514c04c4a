#include "dynamic/level.h"

#include <cmath>

#include "lamp_limits.h"
#include "uniformity.h"

namespace lightopt {

namespace {

LightSet freePower(const LightSet &lights) {
    LightSet free;
    for (const Light &light : lights)
        if (light.has(LO_LIGHT_FREE_POWER)) free.push_back(light);
    return free;
}

}  // namespace

// Radiance is linear in power but for the shadow rays the effects plan skips
// for faint light (effects.h), so a second pass or two settles what the first
// factor left (a few 0.1% of the mean).
constexpr int kPasses = 3;
constexpr double kMeanTolerance = 1e-9;

std::optional<LevelStep> levelPowers(Objective &objective, LightSet &lights, const Settings &settings) {
    if (freePower(lights).empty()) return std::nullopt;
    const Scene &scene = objective.scene();
    std::optional<LevelStep> step;
    double all = meanShare(scene, objective.evaluate(lights, false).radiance);
    for (int pass = 0; pass < kPasses && std::abs(all - 1.0) > kMeanTolerance; ++pass) {
        const double from_free = meanShare(scene, objective.evaluate(freePower(lights), false).radiance);
        const double held = all - from_free;
        if (from_free <= 0.0 || held >= 1.0) break;
        const double factor = (1.0 - held) / from_free;
        if (!step) step = LevelStep{1.0, all, all};
        step->factor *= factor;
        for (Light &light : lights)
            if (light.has(LO_LIGHT_FREE_POWER)) light.power *= factor;
        clampPowers(lights, settings);
        all = meanShare(scene, objective.evaluate(lights, false).radiance);
        step->mean_after = all;
    }
    return step;
}

}  // namespace lightopt
