// The units of the settings that are lengths, light levels or powers, so that
// one set of numbers suits a dollhouse lit to 1e-6 W/(m² sr) and a stadium
// lit to 1e6 (the `preset` option):
//
//  - relative (default): a length unit of an eighth of the scene's
//    bounding-box diagonal (0.97 m for a 6 x 4 x 3 m room, the size of room
//    the thesis's 1 m suits), a radiance unit of the largest weighted target
//    (max over vertices of weight times the mean of the target's channels:
//    the largest radiance difference a vertex can have, in the dark) and a
//    power unit of radiance x length^2 x 1 sr (what puts the thesis's 3.14 W
//    and 10 W beside targets near 1 W/(m² sr) in a metre-sized room), and
//    an objective unit of the dark scene's phi_0 (the soft constraints'
//    penalties, per squared length or power unit, as lights.cost and
//    uniformity.weight are on phi_0).
//  - thesis: metres, W/(m² sr), watts and phi itself: the thesis's absolute
//    numbers.
//
// resolveUnits turns the settings into absolute ones once per run; the
// optimisers measure steps in these units too (optim/parameter_space.h).
#pragma once

#include "scene.h"
#include "settings.h"

namespace lightopt {

SettingUnits unitsFor(const Scene &scene, Preset preset);

// settings with every length, radiance and power setting multiplied by its
// unit, and the units recorded; resolved settings come back as they are, so
// every entry point (a run, an evaluation, a candidate search) may call it.
Settings resolveUnits(const Scene &scene, const Settings &settings);

}  // namespace lightopt
