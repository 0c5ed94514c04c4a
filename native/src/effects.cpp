#include "effects.h"

#include <cmath>
#include <sstream>

namespace lightopt {

namespace {

// Relative chroma of the light the target asks for: the light colour a
// vertex needs is T / rho per channel; its spread across the channels, as a
// fraction of its size, weighted like the objective.
double requiredChroma(const Scene &scene) {
    double spread = 0.0, size = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const double mass = double(scene.weight()[v]) * scene.area()[v];
        if (mass == 0.0) continue;
        glm::dvec3 need(0.0);
        bool absorbs = false;
        for (int k = 0; k < 3; ++k) {
            if (scene.albedo()[v][k] <= 0.0f) absorbs = true;
            else need[k] = scene.target()[v][k] / scene.albedo()[v][k];
        }
        if (absorbs) continue;  // no light colour can reach a black channel
        const double mean = (need.x + need.y + need.z) / 3.0;
        for (int k = 0; k < 3; ++k) spread += mass * (need[k] - mean) * (need[k] - mean);
        size += mass * (need.x * need.x + need.y * need.y + need.z * need.z);
    }
    return size > 0.0 ? std::sqrt(spread / size) : 0.0;
}

// A target whose required colour is grey to within 0.1% is matched by white
// lights to well below the accuracy of any renderer that checks it.
constexpr double kGreyChroma = 1e-3;

EffectDecision decideColor(const Scene &scene, Toggle toggle) {
    if (toggle != Toggle::Auto)
        return {toggle == Toggle::On, toggle == Toggle::On ? "forced on" : "forced off"};
    const double chroma = requiredChroma(scene);
    std::ostringstream reason;
    reason.precision(3);
    reason << "the target divided by the albedo has a relative chroma of " << 100.0 * chroma << "%";
    if (chroma <= kGreyChroma) reason << ": it is grey, white lights match it";
    else reason << ": light colour is needed";
    return {chroma > kGreyChroma, reason.str()};
}

}  // namespace

EffectsPlan planEffects(const Scene &scene, const Settings &settings) {
    EffectsPlan plan;
    plan.color = decideColor(scene, settings.color);
    return plan;
}

}  // namespace lightopt
