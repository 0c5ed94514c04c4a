#include "dynamic/light_types.h"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "dynamic/insertion.h"
#include "free_space.h"

namespace lightopt {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A vertex facing a placement more obliquely than this (the cosine) gets no light there.
constexpr double kLeastFacing = 0.5;

// The unit quaternion turning local -Z onto the unit vector to.
glm::dquat aiming(const glm::dvec3 &to) {
    const glm::dvec3 from(0.0, 0.0, -1.0);
    const double c = glm::dot(from, to);
    if (c < -1.0 + 1e-12) return glm::dquat(0.0, 1.0, 0.0, 0.0);  // half a turn about x
    return glm::normalize(glm::dquat(1.0 + c, glm::cross(from, to)));
}

// Where a light above the vertex goes: just under the surface above it (how
// far up), or nothing above within the scene's size.
std::optional<double> ceilingAbove(const Scene &scene, const FreeSpace &space, uint32_t v, const glm::dvec3 &up) {
    const glm::dvec3 x(scene.positions()[v]);
    const double offset = scene.rayOffset();
    const Hit hit = scene.rays().intersect(glm::vec3(x + offset * up), glm::vec3(up), 0.0f, float(scene.lengthScale()));
    if (!hit.found) return std::nullopt;
    const double height = offset + hit.distance - std::max(space.clearance(), 2.0 * offset);
    if (height < space.clearance()) return std::nullopt;
    return height;
}

// A light of the type at `position`, aimed at the candidate's vertex, with
// the power that gives the vertex what the candidate's point light would
// (a: the light's angular factor toward the vertex, emitter.h); nothing where
// the vertex faces it too obliquely or free space has no room.
std::optional<Light> aimedAt(LightType type, const Candidate &candidate, const glm::dvec3 &position,
                             const Scene &scene, const FreeSpace &space, const Settings &settings, uint64_t id) {
    const glm::dvec3 to_light = position - candidate.vertex_position;
    const double distance = glm::length(to_light);
    const double facing = glm::dot(glm::dvec3(scene.normals()[candidate.vertex]), to_light / distance);
    if (facing < kLeastFacing) return std::nullopt;
    Light light = defaultLight(type);
    light.position = position;
    light.orientation = aiming(-to_light / distance);
    const double r = glm::length(candidate.light_position - candidate.vertex_position);
    const double a = type == LightType::Area ? kPi : 1.0;
    light.power = candidate.power * (distance * distance) / (r * r * facing * a);
    light.spot = {settings.spot_size, settings.spot_blend};
    light.area.size = glm::dvec2(settings.area_size);
    light.id = id;
    if (!(light.power <= kMaxLightPower) || !space.contains(light.position) ||
        !space.lights(light.position, candidate.vertex))
        return std::nullopt;
    return light;
}

}  // namespace

bool allowsType(LightTypes types, LightType type) {
    switch (types) {
        case LightTypes::Point: return type == LightType::Point;
        case LightTypes::Spot: return type == LightType::Spot;
        case LightTypes::Area: return type == LightType::Area;
        case LightTypes::PointSpot: return type != LightType::Area;
        case LightTypes::PointArea: return type != LightType::Spot;
        case LightTypes::SpotArea: return type != LightType::Point;
        case LightTypes::All: return true;
    }
    return false;
}

LightSet typedPlacements(const Candidate &candidate, const Scene &scene, const Settings &settings, uint64_t id) {
    LightSet out;
    if (allowsType(settings.light_types, LightType::Point)) out.push_back(lightFromCandidate(candidate, id));
    const FreeSpace space(scene, settings);
    const glm::dvec3 up(settings.up == Axis::X, settings.up == Axis::Y, settings.up == Axis::Z);
    const std::optional<double> ceiling = ceilingAbove(scene, space, candidate.vertex, up);
    for (const LightType type : {LightType::Spot, LightType::Area}) {
        if (!allowsType(settings.light_types, type)) continue;
        // Above the vertex where a ceiling is (a spot without one: at the
        // point light's distance), else where the point light would be.
        const double r = glm::length(candidate.light_position - candidate.vertex_position);
        std::optional<Light> light;
        if (ceiling || type == LightType::Spot)
            light = aimedAt(type, candidate, candidate.vertex_position + ceiling.value_or(r) * up, scene, space,
                            settings, id);
        if (!light) light = aimedAt(type, candidate, candidate.light_position, scene, space, settings, id);
        if (light) out.push_back(*light);
    }
    return out;
}

std::optional<Light> chooseNewLight(Objective &objective, const LightSet &lights, const Candidate &candidate,
                                    const Settings &settings, uint64_t id) {
    const LightSet placements = typedPlacements(candidate, objective.scene(), settings, id);
    if (placements.empty()) return std::nullopt;
    if (placements.size() == 1) return placements.front();
    size_t best = 0;
    double lowest = std::numeric_limits<double>::infinity();
    LightSet trial = lights;
    trial.emplace_back();
    for (size_t i = 0; i < placements.size(); ++i) {
        trial.back() = placements[i];
        const double total = objective.evaluate(trial, false).total();
        if (total < lowest) {
            lowest = total;
            best = i;
        }
    }
    return placements[best];
}

}  // namespace lightopt
