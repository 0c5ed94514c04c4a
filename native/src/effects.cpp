#include "effects.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "constraints.h"
#include "dynamic/light_types.h"
#include "radiance/indirect.h"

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

std::string percent(double fraction) {
    if (!std::isfinite(fraction)) return "an unbounded share";
    std::ostringstream text;
    text.precision(3);
    text << 100.0 * fraction << "%";
    return text.str();
}

// Transport serves the gather's directions to the bounces where they are
// no more than these.
int bounceSamples(const Settings &settings) {
    return std::min(settings.indirect_samples, settings.indirect_bounce_samples);
}

bool everyAlbedoBlack(const Scene &scene) {
    return std::all_of(scene.albedo().begin(), scene.albedo().end(),
                       [](const glm::vec3 &rho) { return rho == glm::vec3(0.0f); });
}

// The largest target radiance (any channel) of a vertex the objective weighs.
double largestTarget(const Scene &scene) {
    double largest = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v)
        if (scene.weight()[v] > 0.0f && scene.area()[v] > 0.0)
            largest = std::max({largest, double(scene.target()[v].x), double(scene.target()[v].y),
                                double(scene.target()[v].z)});
    return largest;
}

std::string indirectReason(const EffectsPlan &plan, const Settings &settings) {
    std::ostringstream reason;
    const std::string tail = percent(plan.bounce_tail);
    if (settings.indirect == Toggle::On) {
        reason << "forced on: " << plan.bounces << " bounces; the ones past them add at most " << tail
               << " of the brightest direct radiance";
    } else if (plan.bounces == 0 && plan.bounce_norms[1] == 0.0) {
        reason << "no sample ray of any vertex reaches the lit side of a surface: nothing is "
                  "reflected onto the scene";
    } else if (plan.bounces == 0) {
        reason << "all reflected light together adds at most " << tail
               << " of the brightest direct radiance, within the tolerance of "
               << percent(plan.tolerance);
    } else if (plan.bounce_tail <= plan.tolerance) {
        reason << plan.bounces << " bounces: the ones past them add at most " << tail
               << " of the brightest direct radiance (tolerance " << percent(plan.tolerance) << ")";
    } else {
        reason << plan.bounces << " bounces, the most indirect.bounces allows: the ones past them "
               << "may add up to " << tail << " of the brightest direct radiance (tolerance "
               << percent(plan.tolerance) << ")";
    }
    return reason.str();
}

void decideIndirect(const Scene &scene, const Settings &settings, const Transport *transport,
                    EffectsPlan &plan) {
    plan.samples = settings.indirect_samples;
    plan.bounce_samples = bounceSamples(settings);
    if (settings.indirect == Toggle::Off) {
        plan.indirect = {false, "forced off"};
        return;
    }
    if (settings.indirect_bounces == 0) {
        plan.indirect = {false, "indirect.bounces is 0: direct light only"};
        return;
    }
    if (everyAlbedoBlack(scene)) {
        plan.indirect = {false, "every albedo is black: surfaces reflect nothing"};
        return;
    }
    std::shared_ptr<const Transport> own;
    if (!transport) transport = (own = transportFor(scene, settings)).get();
    // Forced on: a tolerance no bound meets, so exactly indirect.bounces.
    const double tolerance = settings.indirect == Toggle::On ? -1.0 : plan.tolerance;
    const BounceBounds bounds =
        boundBounces(scene, *transport, settings.indirect_bounces, tolerance, gatherRows(scene));
    plan.bounces = bounds.bounces();
    plan.bounce_tail = bounds.tail();
    plan.bounce_gain = bounds.gain();
    for (int b = 0; b <= plan.bounces + 1; ++b) plan.bounce_norms.push_back(bounds.norm(b));
    plan.indirect = {plan.bounces > 0, indirectReason(plan, settings)};
}

// After decideIndirect: an error of the direct light grows by up to
// plan.bounce_gain through the bounces.
void decideShadows(const Scene &scene, const Settings &settings, EffectsPlan &plan) {
    if (settings.shadows != Toggle::Auto) {
        plan.shadows = {settings.shadows == Toggle::On,
                        settings.shadows == Toggle::On ? "forced on: every shadow ray is traced"
                                                       : "forced off: nothing casts a shadow"};
        return;
    }
    std::ostringstream reason;
    reason.precision(3);
    std::string not_convex;
    if (auto region = ConvexInterior::find(scene, &not_convex)) {
        reason << "the scene bounds a convex region from inside (" << region->planeCount()
               << " planes): lights inside it cast no shadow, rays are traced for lights outside it only";
        plan.clear_region = std::make_shared<const ConvexInterior>(std::move(*region));
    } else {
        reason << "something can stand in the light (" << not_convex << ")";
    }
    plan.negligible_radiance = plan.tolerance * largestTarget(scene) / plan.bounce_gain;
    if (plan.negligible_radiance > 0.0)
        reason << "; no ray for a pair whose unshadowed radiance is below " << plan.negligible_radiance
               << " W/(m^2 sr) over the number of lights (" << percent(plan.tolerance)
               << " of the largest target, over the bounces' gain of " << plan.bounce_gain << ")";
    else
        reason << "; the target is black: no pair is negligible";
    plan.shadows = {!plan.clear_region, reason.str()};
}

// Whether a light of the run can be an area light, the only type with a
// penumbra: one of those it starts from, or one ADAM Dynamic may insert.
bool mayHaveAreaLight(const Settings &settings, const LightSet &lights) {
    for (const Light &light : lights)
        if (light.type == LightType::Area) return true;
    return settings.method == Method::Dynamic && allowsType(settings.light_types, LightType::Area);
}

std::string withoutAreaLight(const Settings &settings) {
    std::string reason = "no light of the run can be an area light (none it starts from is one";
    if (settings.method == Method::Dynamic) reason += ", and light.types inserts none";
    return reason + "): point and spot lights cast hard shadows";
}

// After decideShadows: how finely area lights are sampled, if any can be.
void decideSoftShadows(const Settings &settings, const LightSet &lights, EffectsPlan &plan) {
    plan.area_solid_angle = settings.area_solid_angle;
    plan.area_points_per_axis = settings.area_points_per_axis;
    if (!mayHaveAreaLight(settings, lights)) {
        plan.soft_shadows = {false, withoutAreaLight(settings)};
        return;
    }
    std::ostringstream reason;
    reason.precision(3);
    const bool traced = plan.shadows.on || plan.clear_region;
    reason << "an area light shines from one fixed point per " << plan.area_solid_angle
           << " sr it spans at its nearest target, at most " << plan.area_points_per_axis << " x "
           << plan.area_points_per_axis
           << (traced ? ", each with its shadow ray: its penumbra is as fine as it is seen"
                      : "; no shadow is traced, so none has a penumbra");
    plan.soft_shadows = {traced, reason.str()};
}

}  // namespace

RowSet weightedRows(const Scene &scene) {
    RowSet weighted(scene.vertexCount());
    for (size_t v = 0; v < weighted.size(); ++v) weighted[v] = scene.weight()[v] > 0.0f ? 1 : 0;
    return weighted;
}

RowSet gatherRows(const Scene &scene) {
    RowSet weighted = weightedRows(scene);
    // A scene with no goal is evaluated for its radiance alone (a comparison
    // with a render): every row, and the bounces it needs everywhere.
    const bool any = std::find(weighted.begin(), weighted.end(), uint8_t(1)) != weighted.end();
    return any ? weighted : RowSet{};
}

bool mayNeedTransport(const Scene &scene, const Settings &settings) {
    return settings.indirect != Toggle::Off && settings.indirect_bounces > 0 &&
           !everyAlbedoBlack(scene);
}

std::shared_ptr<const Transport> transportFor(const Scene &scene, const Settings &settings,
                                              const BuildProgress &progress, bool every_row) {
    if (!mayNeedTransport(scene, settings)) return nullptr;
    return scene.geometry().transports().get(scene.geometry(), settings.indirect_samples,
                                             settings.indirect_bounce_samples, settings.indirect_gather_cuts,
                                             settings.indirect_edge_samples,
                                             every_row ? RowSet{} : gatherRows(scene), progress);
}

namespace {

std::string metres(double length) {
    std::ostringstream text;
    text << length << " m";
    return text.str();
}

EffectDecision describeTargets(const Scene &scene, const Settings &settings) {
    const std::string count = std::to_string(scene.vertexCount());
    if (settings.target_spacing == 0.0)
        return {false, "on the mesh's " + count + " vertices (targets.spacing 0)"};
    return {true, count + " sample points at most " + metres(settings.target_spacing) +
                      " apart over the surfaces, the painted target interpolated (targets.spacing)"};
}

EffectDecision describeUniformity(const Settings &settings) {
    if (settings.uniformity_goal == 0.0) return {false, "no goal (uniformity.goal 0)"};
    std::ostringstream text;
    text << "U0 = Emin/Emean >= " << settings.uniformity_goal << ", weight " << settings.uniformity_weight
         << " (uniformity.goal, uniformity.weight)";
    return {true, text.str()};
}

}  // namespace

EffectsPlan planWithoutLight(const Scene &scene, const Settings &settings) {
    EffectsPlan plan;
    plan.tolerance = settings.effects_tolerance;
    plan.color = decideColor(scene, settings.color);
    plan.target_samples = describeTargets(scene, settings);
    plan.uniformity = describeUniformity(settings);
    plan.constraints = constraintLines(scene, settings);
    const std::string pending = "decided when the first light is evaluated (no light bounces or casts a shadow)";
    plan.indirect = {false, pending};
    plan.shadows = {false, pending};
    plan.soft_shadows = {false, pending};
    return plan;
}

void completePlan(const Scene &scene, const Settings &settings, const Transport *transport,
                  const LightSet &lights, EffectsPlan &plan) {
    decideIndirect(scene, settings, transport, plan);
    decideShadows(scene, settings, plan);
    decideSoftShadows(settings, lights, plan);
    plan.complete = true;
}

EffectsPlan planEffects(const Scene &scene, const Settings &settings, const LightSet &lights,
                        const Transport *transport) {
    EffectsPlan plan = planWithoutLight(scene, settings);
    completePlan(scene, settings, transport, lights, plan);
    return plan;
}

std::vector<std::string> planLines(const EffectsPlan &plan) {
    auto line = [](const char *name, const EffectDecision &d, const std::string &detail = "") {
        return std::string(name) + ": " + (d.on ? "on" : "off") + detail + " - " + d.reason;
    };
    const std::string bounces = plan.indirect.on ? ", " + std::to_string(plan.bounces) + " bounces, " +
                                                       std::to_string(plan.samples) + " + " +
                                                       std::to_string(plan.bounce_samples) +
                                                       " samples per vertex"
                                                 : "";
    std::vector<std::string> lines = {line("color", plan.color), line("shadows", plan.shadows),
                                      line("soft shadows", plan.soft_shadows),
                                      line("indirect light", plan.indirect, bounces),
                                      line("target samples", plan.target_samples),
                                      line("uniformity goal", plan.uniformity)};
    lines.insert(lines.end(), plan.constraints.begin(), plan.constraints.end());
    return lines;
}

nlohmann::json planJson(const EffectsPlan &plan) {
    auto decision = [](const EffectDecision &d) { return nlohmann::json{{"on", d.on}, {"reason", d.reason}}; };
    nlohmann::json json;
    json["tolerance"] = plan.tolerance;
    json["complete"] = plan.complete;
    json["color"] = decision(plan.color);
    json["shadows"] = decision(plan.shadows);
    json["target_samples"] = decision(plan.target_samples);
    json["uniformity"] = decision(plan.uniformity);
    json["shadows"]["clear_region_planes"] = plan.clear_region ? plan.clear_region->planeCount() : 0;
    json["shadows"]["negligible_radiance"] = plan.negligible_radiance;
    json["soft_shadows"] = decision(plan.soft_shadows);
    json["soft_shadows"]["area_solid_angle"] = plan.area_solid_angle;
    json["soft_shadows"]["area_points_per_axis"] = plan.area_points_per_axis;
    json["indirect"] = decision(plan.indirect);
    json["indirect"]["bounces"] = plan.bounces;
    json["indirect"]["samples"] = plan.samples;
    json["indirect"]["bounce_samples"] = plan.bounce_samples;
    // JSON has no infinity: an unbounded tail is null.
    json["indirect"]["bounce_gain"] = plan.bounce_gain;
    json["indirect"]["bounce_tail"] = std::isfinite(plan.bounce_tail) ? nlohmann::json(plan.bounce_tail)
                                                                       : nlohmann::json(nullptr);
    json["indirect"]["bounce_norms"] = plan.bounce_norms;
    json["constraints"] = plan.constraints;
    json["lines"] = planLines(plan);
    return json;
}

}  // namespace lightopt
