#include "dynamic/level.h"

#include <cmath>

#include "lamp_limits.h"

namespace lightopt {

namespace {

LightSet freePower(const LightSet &lights) {
    LightSet free;
    for (const Light &light : lights)
        if (light.has(LO_LIGHT_FREE_POWER)) free.push_back(light);
    return free;
}

// The light delivered to the targets over the light painted on them,
// sum m achieved / sum m target with m a vertex's weight times its area: 1
// when the targets get in all what was painted (level.h says why this and
// not a mean of shares).
double deliveredShare(const Scene &scene, const std::vector<glm::dvec3> &radiance) {
    double delivered = 0.0, painted = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const glm::vec3 &t = scene.target()[v];
        const double target = double(t.x) + t.y + t.z;
        if (!(target > 0.0)) continue;  // a region to keep dark asks for no light
        const double m = double(scene.weight()[v]) * scene.area()[v];
        delivered += m * (radiance[v].x + radiance[v].y + radiance[v].z);
        painted += m * target;
    }
    return painted > 0.0 ? delivered / painted : 0.0;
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
    double all = deliveredShare(scene, objective.evaluate(lights, false).radiance);
    for (int pass = 0; pass < kPasses && std::abs(all - 1.0) > kMeanTolerance; ++pass) {
        const double from_free = deliveredShare(scene, objective.evaluate(freePower(lights), false).radiance);
        const double held = all - from_free;
        if (from_free <= 0.0 || held >= 1.0) break;
        const double factor = (1.0 - held) / from_free;
        if (!step) step = LevelStep{1.0, all, all};
        step->factor *= factor;
        for (Light &light : lights)
            if (light.has(LO_LIGHT_FREE_POWER)) light.power *= factor;
        clampPowers(lights, settings);
        all = deliveredShare(scene, objective.evaluate(lights, false).radiance);
        step->mean_after = all;
    }
    return step;
}

}  // namespace lightopt
