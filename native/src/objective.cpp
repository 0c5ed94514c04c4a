#include "objective.h"

#include <glm/geometric.hpp>

#include "constraints.h"
#include "setting_units.h"
#include "uniformity.h"

namespace lightopt {

namespace {

// phi for the given radiance; fills dphi/dL when asked.
double weightedSquaredError(const Scene &scene, const std::vector<glm::dvec3> &radiance,
                            std::vector<glm::dvec3> *dphi_dL) {
    const auto &w = scene.weight();
    const auto &area = scene.area();
    const auto &target = scene.target();
    if (dphi_dL) dphi_dL->assign(scene.vertexCount(), glm::dvec3(0.0));
    double phi = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const double mass = double(w[v]) * area[v];
        if (mass == 0.0) continue;
        const glm::dvec3 residual = radiance[v] - glm::dvec3(target[v]);
        phi += 0.5 * mass * glm::dot(residual, residual);
        if (dphi_dL) (*dphi_dL)[v] = mass * residual;
    }
    return phi;
}

// sum += more, light by light.
void addGradients(std::vector<LightGradient> &sum, const std::vector<LightGradient> &more) {
    for (size_t l = 0; l < sum.size(); ++l) {
        sum[l].position += more[l].position;
        sum[l].power += more[l].power;
        sum[l].color += more[l].color;
        sum[l].rotation += more[l].rotation;
        sum[l].size += more[l].size;
    }
}

// The direct light at the points (all of them, or the receivers), none
// without points.
template <typename Points>
std::vector<glm::dvec3> pointRadiance(Points &points, const LightSet &lights, bool all_points) {
    std::vector<glm::dvec3> out;
    if (points) points->direct.radiance(lights, all_points ? nullptr : &points->receivers, out);
    return out;
}

template <typename Points>
void addPointGradients(Points &points, const LightSet &lights, const std::vector<glm::dvec3> &dphi,
                       std::vector<LightGradient> &gradient) {
    if (!points) return;
    std::vector<LightGradient> at_points;
    points->direct.gradient(lights, dphi, at_points);
    addGradients(gradient, at_points);
}

}  // namespace

double darkObjective(const Scene &scene) {
    return weightedSquaredError(scene, std::vector<glm::dvec3>(scene.vertexCount()), nullptr);
}

Objective::Objective(const Scene &scene, const Settings &settings)
    : scene_(scene),
      settings_(resolveUnits(scene, settings)),
      plan_(planWithoutLight(scene, settings_)),
      direct_(scene, settings.accumulate, settings.ies_interpolation) {
    receivers_ = weightedRows(scene_);
    phi0_ = lightopt::darkObjective(scene_);
}

void Objective::completePlan(const LightSet &lights) {
    if (plan_.complete) return;
    const auto transport = transportFor(scene_, settings_, build_progress_);
    lightopt::completePlan(scene_, settings_, transport.get(), lights, plan_);
    // Shadows off with a clear region: still traced for lights outside it.
    direct_.setShadowRays({plan_.shadows.on || plan_.clear_region != nullptr, plan_.clear_region,
                           plan_.negligible_radiance, plan_.area_solid_angle, plan_.area_points_per_axis});
    if (plan_.indirect.on) {
        useSourceAverage();
        indirect_.emplace(scene_, transport, plan_.bounces, gatherRows(scene_), source_);
        usePoints(*transport);
        if (gather_points_) gather_points_->receivers = indirect_->pointsReaching(receivers_);
        receivers_ = indirect_->reaching(std::move(receivers_));
        if (source_) source_points_->receivers = source_->pointsOf(receivers_);
    }
}

Objective::PointLighting::PointLighting(const TargetSampling &points, const Objective &objective)
    : scene([&] {
          const size_t count = points.corners.size();
          const std::vector<float> no_target(3 * count, 0.0f), no_weight(count, 0.0f);
          auto out = std::make_unique<Scene>(points.geometry, no_target.data(), no_weight.data());
          out->shareIesProfiles(objective.scene_);
          return out;
      }()),
      direct(*scene, objective.settings_.accumulate, objective.settings_.ies_interpolation) {
    direct.setShadowRays(objective.direct_.shadowRayPlan());
}

void Objective::usePoints(const Transport &transport) {
    if (const TargetSampling *points = transport.points()) gather_points_.emplace(*points, *this);
}

void Objective::useSourceAverage() {
    if (!settings_.indirect_source_average) return;
    source_ = scene_.geometry().sourceAverages().get(scene_.geometry());
    source_points_.emplace(source_->points(), *this);
}

// Radiance for every vertex needs the last gather into every vertex, not
// only into the weighted ones: the kept operator is extended, once.
void Objective::gatherEveryVertex() {
    if (!indirect_ || indirect_->gathersEveryRow()) return;
    indirect_.emplace(scene_, transportFor(scene_, settings_, build_progress_, true), plan_.bounces, RowSet{},
                      source_);
}

void Objective::prepare(bool all_vertices) {
    completePlan({});  // lights decide only soft shadows, which trace nothing ahead
    if (all_vertices) gatherEveryVertex();
}

Evaluation Objective::evaluate(const LightSet &lights, bool with_gradient, bool all_vertices) {
    if (!lights.empty()) completePlan(lights);
    if (all_vertices) gatherEveryVertex();
    Evaluation result;
    result.phi0 = phi0_;
    direct_.radiance(lights, all_vertices ? nullptr : &receivers_, result.radiance);
    const std::vector<glm::dvec3> point_radiance = pointRadiance(gather_points_, lights, all_vertices),
                                  source_radiance = pointRadiance(source_points_, lights, all_vertices);
    if (indirect_) indirect_->addBounces(result.radiance, point_radiance, source_radiance);
    std::vector<glm::dvec3> dphi_dL;
    result.phi = weightedSquaredError(scene_, result.radiance, with_gradient ? &dphi_dL : nullptr);
    const Uniformity u = uniformity(scene_, result.radiance, settings_.uniformity_goal,
                                    settings_.uniformity_weight * phi0_, with_gradient ? &dphi_dL : nullptr);
    result.uniformity = u.measured;
    if (with_gradient) {
        std::vector<glm::dvec3> point_dphi, source_dphi;
        if (indirect_) indirect_->pullBack(dphi_dL, &point_dphi, &source_dphi);  // now dphi/dL_direct
        direct_.gradient(lights, dphi_dL, result.gradient);
        addPointGradients(gather_points_, lights, point_dphi, result.gradient);
        addPointGradients(source_points_, lights, source_dphi, result.gradient);
    }
    result.penalty =
        u.penalty + softConstraintPenalty(lights, settings_, with_gradient ? &result.gradient : nullptr) +
        lightCountCost(lights.size(), phi0_, settings_);
    return result;
}

}  // namespace lightopt
