// Removal (thesis 3.4.2), after merging. A light that the user did not mark
// LO_LIGHT_KEEP or lock (lamp_limits.h) is removed when
//  - it has left free space (free_space.h: inside solid, outside the
//    scene's enclosure): "outside";
//  - it lights nothing: what it gives the weighted vertex it lights best,
//    directly or after bounces, is below a millionth of the radiance unit
//    (setting_units.h; a light at 0 W): "dead";
//  - it is dim (remove.dim): at or below the insertion power (thesis
//    preset), or giving no weighted vertex as much as the insertion
//    threshold (relative preset: a miss smaller than that earns no light, so
//    a light that supplies no more is not worth keeping either);
//  - it is stuck (remove.stuck): its position and power derivatives all
//    vanish (a light whose changes change nothing). The derivatives are
//    made dimensionless first (power derivative times the power, position
//    derivative times the scene's size, both over phi_0), so the threshold,
//    1e-7 by default, means the same for a cupboard and a stadium.
// removeUnusable is the check every result passes (every method, a
// cancelled run's best so far): outside and dead lights, whatever the
// options say.
#pragma once

#include "light.h"
#include "objective.h"
#include "settings.h"

namespace lightopt {

struct RemovalCounts {
    size_t dim = 0, stuck = 0, outside = 0, dead = 0;
    // Of the lights removed as dim, the largest value the rule compared
    // (power in W for the thesis preset, contribution in W/(m² sr) for the
    // relative one), and the limit it fell short of.
    double dim_largest = 0.0, dim_limit = 0.0;
    size_t total() const { return dim + stuck + outside + dead; }
    RemovalCounts &operator+=(const RemovalCounts &other);
};

// What a light gives is first measured by its direct light
// (largestContribution); a light that measure would remove as dead, or as
// dim by its contribution, is measured again by the objective's model of it
// alone (modelledContribution): a lamp under a table or an uplight reaches
// the targets only after a bounce, and lights them all the same.
//
// evaluation: of exactly these lights, with gradient. settings: resolved.
// objective: the run's, for the second measure.
RemovalCounts removeLights(LightSet &lights, const Evaluation &evaluation, const Scene &scene,
                           const Settings &settings, Objective &objective);

RemovalCounts removeUnusable(LightSet &lights, const Scene &scene, const Settings &settings,
                             Objective &objective);
// Only the lights outside free space (a start may hold a light at 0 W that
// the run is to brighten, never one in solid).
RemovalCounts removeOutside(LightSet &lights, const Scene &scene);

// What the light gives the weighted vertex it lights best: weight times the
// mean over channels of its direct radiance there (shadows included).
double largestContribution(const Light &light, const Scene &scene);
// The same of the radiance the objective's model gives from the light alone
// (indirect light included, as the run's plan has it): one evaluation.
double modelledContribution(const Light &light, Objective &objective, const Scene &scene);

}  // namespace lightopt
