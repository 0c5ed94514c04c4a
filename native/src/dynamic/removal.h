// Removal (thesis 3.4.2), after merging. A light that the user did not mark
// LO_LIGHT_KEEP is removed when
//  - its power is at or below the insertion power (it never got going), or
//  - it is stuck: its position and power derivatives all vanish (a light
//    inside a closed mesh, whose changes change nothing). The derivatives are
//    made dimensionless first (power derivative times the power, position
//    derivative times the scene's size, both over phi_0), so the threshold,
//    1e-7 by default, means the same for a cupboard and a stadium; or
//  - it has left the scene's bounding box (for a flat scene, the slab
//    within one scene size of its plane).
#pragma once

#include "light.h"
#include "objective.h"
#include "settings.h"

namespace lightopt {

struct RemovalCounts {
    size_t dim = 0, stuck = 0, out_of_bounds = 0;
    size_t total() const { return dim + stuck + out_of_bounds; }
};

// evaluation: of exactly these lights, with gradient.
RemovalCounts removeLights(LightSet &lights, const Evaluation &evaluation, const Scene &scene,
                           const Settings &settings);

}  // namespace lightopt
