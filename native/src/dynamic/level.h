// The level step (issue 12): the result's lamps dimmed or brightened
// together so that the targets get, in all, the light that was asked for.
//
// Least squares settles a region it cannot light evenly below its target:
// with one scale s for a region lit with spread c (its coefficient of
// variation), sum (s L_v - T)^2 is least at a mean of about T / (1 + c^2).
// A table lit on its top and dim on its legs and underside ends at 0.7-0.8
// of the asked level, and an artist who paints 300 lx and renders 220 lx
// sees the tool miss. Lighting designers specify the maintained average
// instead (EN 12464-1: the mean illuminance of the task area). So the last
// step of a run multiplies the power of every light it may change by one
// factor, chosen so that sum m_v L_v = sum m_v T_v over the weighted targets,
// m_v a vertex's weight times its area (the objective's own mass): the light
// delivered is the light painted. Weighted by the target, not a mean of
// shares (uniformity.h's meanShare), because one factor serves targets
// painted to different levels: with a table at 300 lx and a sofa at 100 lx,
// the mean of shares let the sofa's larger area, easier to light evenly,
// hold the table 20% under while the sofa got 107%; weighted as least
// squares weighs them (a table's error counts T^2), the table counts three
// times per square metre. Radiance is linear in power (direct light and
// every bounce), so that factor is exact: with F the lights held and G the
// others, (F + s G) . m / (T . m) = 1 (but for the shadow rays the effects
// plan skips for faint light: a pass or two more settle those).
// The layout (positions, colours, the lamps' power ratios) stays least
// squares' own; setting `level off` keeps the thesis's pure least squares.
#pragma once

#include <optional>

#include "objective.h"

namespace lightopt {

struct LevelStep {
    double factor = 1.0;       // the free lights' powers were multiplied by this
    double mean_before = 0.0;  // delivered / painted light before (level.cpp)
    double mean_after = 0.0;   // and after (1 unless a power limit held)
    // The run's objective (phi + penalty, and normalised) before the step:
    // its best checkpoint's. The step raises it; least squares is least there.
    double total_before = 0.0;
    double normalized_before = 0.0;
};

// Scales the powers of lights (those the run may change) in place, within
// their limits (lamp_limits.h); nothing when no weighted target has light
// from them, or when the lights held already give the targets their mean.
std::optional<LevelStep> levelPowers(Objective &objective, LightSet &lights, const Settings &settings);

}  // namespace lightopt
