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
    // Written as "not below" so that a derivative that is not a number keeps
    // the light: only derivatives known to vanish condemn it.
    auto vanishes = [&](double derivative, double scale) {
        return std::abs(derivative) * scale < settings.stuck_gradient;
    };
    if (!vanishes(g.power, power_scale)) return false;
    for (int k = 0; k < 3; ++k)
        if (!vanishes(g.position[k], position_scale)) return false;
    return true;
}

// Inside the scene's bounding box, with a margin of 1e-3 of the scene. Along
// an axis where the scene is flat (a ground plane, a single triangle) there is
// no box to leave: there a light may be as far off the plane as a candidate
// is placed (at most one lengthScale, candidates.h).
bool insideLightBox(const Scene &scene, const glm::dvec3 &p) {
    const Bounds &box = scene.bounds();
    const double margin = 1e-3 * scene.lengthScale();
    for (int k = 0; k < 3; ++k) {
        const bool flat = box.max[k] - box.min[k] <= margin;
        const double reach = flat ? scene.lengthScale() : margin;
        if (p[k] < box.min[k] - reach || p[k] > box.max[k] + reach) return false;
    }
    return true;
}

Verdict judge(const Light &light, const LightGradient &g, const Scene &scene, double phi_scale,
              const Settings &settings) {
    if (light.has(LO_LIGHT_KEEP)) return Verdict::Keep;
    if (settings.remove_dim && light.power <= settings.insert_power) return Verdict::Dim;
    if (settings.remove_out_of_bounds && !insideLightBox(scene, light.position))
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
