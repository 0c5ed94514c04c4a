// Simulate only what the scene calls for. Before a run the solver decides,
// from the scene and its target, which effects it must simulate, states each
// decision with its reason, and follows it. Every effect can be forced on or
// off by the user (Toggle::On / Toggle::Off).
//
// What "effects.tolerance" (tau) guarantees, per vertex and channel:
//  - indirect light: the bounces not simulated add at most tau times the
//    brightest direct radiance of the scene, for any lights (radiance/indirect.h,
//    BounceBounds);
//  - shadows: the shadow rays not traced for being negligible change the
//    total radiance by at most tau times the largest target radiance. Those
//    not traced because nothing can block them (radiance/convex_interior.h)
//    change nothing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "light.h"
#include "radiance/convex_interior.h"
#include "radiance/transport.h"
#include "scene.h"
#include "settings.h"

namespace lightopt {

struct EffectDecision {
    bool on = false;
    std::string reason;
};

struct EffectsPlan {
    double tolerance = 0.0;
    // False until indirect light and shadows are decided (completePlan):
    // they wait for the first light, as no light casts nothing.
    bool complete = false;

    // Colour: optimised only where the target has colour. White lights can
    // match a grey target (relative to the albedo) exactly, so colour would
    // add three parameters per light and buy nothing.
    EffectDecision color;

    // Where target and light are compared: the mesh's vertices or target
    // samples (target_samples.h); and whether a uniformity goal shapes the
    // objective (uniformity.h). Decided by the settings alone.
    EffectDecision target_samples;
    EffectDecision uniformity;

    // Shadows of the direct light. Off when no light inside clear_region can
    // be shadowed; rays are then traced only for lights outside it.
    EffectDecision shadows;
    std::shared_ptr<const ConvexInterior> clear_region;  // null: none
    // ShadowRays::negligible (radiance/direct.h): a vertex's budget for
    // untraced pairs, in W/(m^2 sr); 0 traces every pair that can be shadowed.
    double negligible_radiance = 0.0;

    // Soft shadows of area lights: each is traced from n x n fixed points
    // on it (radiance/lights/area.h), n = ceil(sqrt(omega / area_solid_angle))
    // up to area_points_per_axis, omega the solid angle it spans at its
    // nearest target; one point (a hard shadow) where shadows are off. Off,
    // with that reason, for a run none of whose lights can be an area light.
    EffectDecision soft_shadows;
    double area_solid_angle = 0.0;
    int area_points_per_axis = 1;

    // Indirect light: bounces of the transport operator with samples
    // directions per vertex in the last gather and bounce_samples in the
    // bounces before it; bounce_tail bounds what the bounces past them
    // could add (a fraction of the brightest direct radiance), bounce_gain how
    // much an error of the direct light can grow through them, bounce_norms
    // the bounds on what each bounce can carry (radiance/indirect.h,
    // BounceBounds::norm, for bounces 0 .. bounces + 1).
    EffectDecision indirect;
    int bounces = 0;
    int samples = 0;
    int bounce_samples = 0;
    double bounce_tail = 0.0;
    double bounce_gain = 1.0;
    std::vector<double> bounce_norms;

    // What else constrains the run (constraints.h: mounting, power limits,
    // budget, cost per light), one line each.
    std::vector<std::string> constraints;
};

// The weighted vertices: the rows the objective reads.
RowSet weightedRows(const Scene &scene);
// The rows the indirect light gathers into and bounds its bounces over: the
// weighted ones, or every row (empty) when no vertex is weighted.
RowSet gatherRows(const Scene &scene);

// Whether the plan can ask for indirect light, so that a transport operator
// must be built: not forced off, some bounce allowed, some albedo not black.
bool mayNeedTransport(const Scene &scene, const Settings &settings);

// The operator the plan and the objective use when the plan may need it:
// the geometry's, traced now (reporting to progress) when it keeps none with
// these samples and a gather for the weighted vertices (for every vertex
// with every_row); else null.
std::shared_ptr<const Transport> transportFor(const Scene &scene, const Settings &settings,
                                              const BuildProgress &progress = {}, bool every_row = false);

// The decisions that need no light: colour. Indirect light and shadows are
// left undecided (with that reason) until completePlan: a scene with no light
// has no light to bounce and no shadow, so the transport is traced only when
// a light first appears.
EffectsPlan planWithoutLight(const Scene &scene, const Settings &settings);
// Decides indirect light and shadows. transport: from transportFor; when it
// is null and mayNeedTransport, the geometry's is used (traced if need be).
// lights: those the run starts from; soft shadows are on only where one of
// them, or a light the method may insert, is an area light.
void completePlan(const Scene &scene, const Settings &settings, const Transport *transport,
                  const LightSet &lights, EffectsPlan &plan);
// Both at once.
EffectsPlan planEffects(const Scene &scene, const Settings &settings, const LightSet &lights,
                        const Transport *transport = nullptr);

// The plan for people (one line per effect) and for programs; the JSON holds
// the lines too, so every client shows the same text.
std::vector<std::string> planLines(const EffectsPlan &plan);
nlohmann::json planJson(const EffectsPlan &plan);

}  // namespace lightopt
