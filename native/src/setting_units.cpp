#include "setting_units.h"

#include <algorithm>

#include "objective.h"

namespace lightopt {

namespace {

// An eighth of the diagonal: see setting_units.h.
constexpr double kLengthPerDiagonal = 1.0 / 8.0;

double largestWeightedTarget(const Scene &scene) {
    double largest = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const glm::vec3 &t = scene.target()[v];
        largest = std::max(largest, double(scene.weight()[v]) * (t.x + t.y + t.z) / 3.0);
    }
    return largest;
}

}  // namespace

SettingUnits unitsFor(const Scene &scene, Preset preset) {
    SettingUnits units;
    if (preset == Preset::Thesis) return units;
    units.length = kLengthPerDiagonal * scene.lengthScale();
    const double largest = largestWeightedTarget(scene);
    // With no target at all nothing is inserted; any unit serves.
    units.radiance = largest > 0.0 ? largest : 1.0;
    units.power = units.radiance * units.length * units.length;
    const double phi0 = darkObjective(scene);
    units.objective = phi0 > 0.0 ? phi0 : 1.0;
    return units;
}

Settings resolveUnits(const Scene &scene, const Settings &settings) {
    if (settings.units.resolved) return settings;
    Settings out = settings;
    out.units = unitsFor(scene, settings.preset);
    out.units.resolved = true;
    out.insert_threshold *= out.units.radiance;
    out.insert_power *= out.units.power;
    out.merge_threshold *= out.units.power;
    out.merge_range *= out.units.length;
    out.area_size *= out.units.length;
    out.light_clearance *= out.units.length;
    out.insert_separation *= out.units.length;
    out.penalty_falloff *= out.units.length;
    out.grid_power *= out.units.power;
    // A pair one length (power) unit apart costs alpha/2 of the objective unit.
    out.height_penalty *= out.units.objective / (out.units.length * out.units.length);
    out.power_penalty *= out.units.objective / (out.units.power * out.units.power);
    return out;
}

}  // namespace lightopt
