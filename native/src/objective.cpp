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
        indirect_.emplace(scene_, transport, plan_.bounces, gatherRows(scene_));
        usePoints(*transport);
        if (point_direct_) point_receivers_ = indirect_->pointsReaching(receivers_);
        receivers_ = indirect_->reaching(std::move(receivers_));
    }
}

void Objective::usePoints(const Transport &transport) {
    const TargetSampling *points = transport.points();
    if (!points) return;
    const size_t count = points->corners.size();
    const std::vector<float> no_target(3 * count, 0.0f), no_weight(count, 0.0f);
    point_scene_ = std::make_unique<Scene>(points->geometry, no_target.data(), no_weight.data());
    point_scene_->shareIesProfiles(scene_);
    point_direct_.emplace(*point_scene_, settings_.accumulate, settings_.ies_interpolation);
    point_direct_->setShadowRays(direct_.shadowRayPlan());
}

// Radiance for every vertex needs the last gather into every vertex, not
// only into the weighted ones: the kept operator is extended, once.
void Objective::gatherEveryVertex() {
    if (!indirect_ || indirect_->gathersEveryRow()) return;
    indirect_.emplace(scene_, transportFor(scene_, settings_, build_progress_, true), plan_.bounces);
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
    std::vector<glm::dvec3> point_radiance;
    if (point_direct_) point_direct_->radiance(lights, all_vertices ? nullptr : &point_receivers_, point_radiance);
    if (indirect_) indirect_->addBounces(result.radiance, point_radiance);
    std::vector<glm::dvec3> dphi_dL;
    result.phi = weightedSquaredError(scene_, result.radiance, with_gradient ? &dphi_dL : nullptr);
    const Uniformity u = uniformity(scene_, result.radiance, settings_.uniformity_goal,
                                    settings_.uniformity_weight * phi0_, with_gradient ? &dphi_dL : nullptr);
    result.uniformity = u.measured;
    if (with_gradient) {
        std::vector<glm::dvec3> point_dphi;
        if (indirect_) indirect_->pullBack(dphi_dL, &point_dphi);  // now dphi/dL_direct
        direct_.gradient(lights, dphi_dL, result.gradient);
        if (point_direct_) {
            std::vector<LightGradient> at_points;
            point_direct_->gradient(lights, point_dphi, at_points);
            addGradients(result.gradient, at_points);
        }
    }
    result.penalty =
        u.penalty + softConstraintPenalty(lights, settings_, with_gradient ? &result.gradient : nullptr) +
        lightCountCost(lights.size(), phi0_, settings_);
    return result;
}

}  // namespace lightopt
