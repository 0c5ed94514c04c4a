#include "dynamic/removal.h"

#include <algorithm>
#include <cmath>

#include "constraints.h"

namespace lightopt {

namespace {

enum class Verdict { Keep, Dim, Stuck, OutOfBounds };

// The objective's own derivatives of each light (the penalty's part taken
// out: a penalty pulls on a light whether or not it lights anything).
std::vector<LightGradient> objectiveGradient(const LightSet &lights, const Evaluation &evaluation,
                                             const Settings &settings) {
    std::vector<LightGradient> penalty(lights.size());
    softConstraintPenalty(lights, settings, &penalty);
    std::vector<LightGradient> out = evaluation.gradient;
    for (size_t l = 0; l < lights.size(); ++l) {
        out[l].position -= penalty[l].position;
        out[l].power -= penalty[l].power;
    }
    return out;
}

bool stuck(const Light &light, const LightGradient &g, double phi_scale, double length,
           const Settings &settings) {
    const double power_scale = std::max(light.power, settings.insert_power) / phi_scale;
    const double position_scale = length / phi_scale;
    if (std::abs(g.power) * power_scale >= settings.stuck_gradient) return false;
    for (int k = 0; k < 3; ++k)
        if (std::abs(g.position[k]) * position_scale >= settings.stuck_gradient) return false;
    return true;
}

Verdict judge(const Light &light, const LightGradient &g, const Scene &scene, double phi_scale,
              const Settings &settings) {
    if (light.has(LO_LIGHT_KEEP)) return Verdict::Keep;
    if (settings.remove_dim && light.power <= settings.insert_power) return Verdict::Dim;
    if (settings.remove_out_of_bounds &&
        !scene.bounds().contains(light.position, 1e-3 * scene.lengthScale()))
        return Verdict::OutOfBounds;
    if (settings.remove_stuck && stuck(light, g, phi_scale, scene.lengthScale(), settings))
        return Verdict::Stuck;
    return Verdict::Keep;
}

}  // namespace

RemovalCounts removeLights(LightSet &lights, const Evaluation &evaluation, const Scene &scene,
                           const Settings &settings) {
    const std::vector<LightGradient> gradient = objectiveGradient(lights, evaluation, settings);
    const double phi_scale = evaluation.phi0 > 0.0 ? evaluation.phi0 : 1.0;
    RemovalCounts counts;
    LightSet kept;
    for (size_t l = 0; l < lights.size(); ++l) {
        switch (judge(lights[l], gradient[l], scene, phi_scale, settings)) {
        case Verdict::Keep: kept.push_back(lights[l]); break;
        case Verdict::Dim: ++counts.dim; break;
        case Verdict::Stuck: ++counts.stuck; break;
        case Verdict::OutOfBounds: ++counts.out_of_bounds; break;
        }
    }
    lights = std::move(kept);
    return counts;
}

}  // namespace lightopt
