// Simulate only what the scene calls for. Before a run the solver decides,
// from the scene and its target, which effects it must simulate, states each
// decision with its reason, and follows it. Every effect can be forced on or
// off by the user (Toggle::On / Toggle::Off).
#pragma once

#include <string>

#include "scene.h"
#include "settings.h"

namespace lightopt {

struct EffectDecision {
    bool on = false;
    std::string reason;
};

struct EffectsPlan {
    // Colour: optimised only where the target has colour. White lights can
    // match a grey target (relative to the albedo) exactly, so colour would
    // add three parameters per light and buy nothing.
    EffectDecision color;
};

EffectsPlan planEffects(const Scene &scene, const Settings &settings);

}  // namespace lightopt
