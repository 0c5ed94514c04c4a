#include "dynamic/removal.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>

#include "constraints.h"
#include "free_space.h"
#include "lamp_limits.h"

namespace lightopt {

namespace {

enum class Verdict { Keep, Dim, Stuck, Outside, Dead };

// The objective's own derivatives of each light (the penalty's part taken
// out: a penalty pulls on a light whether or not it lights anything).
std::vector<LightGradient> objectiveGradient(const LightSet &lights, const Evaluation &evaluation,
                                             const Settings &settings) {
    std::vector<LightGradient> penalty(lights.size());
    softConstraintPenalty(lights, settings, &penalty);
    std::vector<LightGradient> out = evaluation.gradient;
    for (size_t l = 0; l < lights.size(); ++l) {
        out[l].position -= penalty[l].position;
        out[l].power -= penalty[l].power;
    }
    return out;
}

bool stuck(const Light &light, const LightGradient &g, double phi_scale, double length,
           const Settings &settings) {
    const double power_scale = std::max(light.power, settings.insert_power) / phi_scale;
    const double position_scale = length / phi_scale;
    // Written as "not below" so that a derivative that is not a number keeps
    // the light: only derivatives known to vanish condemn it.
    auto vanishes = [&](double derivative, double scale) {
        return std::abs(derivative) * scale < settings.stuck_gradient;
    };
    if (!vanishes(g.power, power_scale)) return false;
    for (int k = 0; k < 3; ++k)
        if (!vanishes(g.position[k], position_scale)) return false;
    return true;
}

// Outside or dead, the verdicts every result's check gives too.
Verdict judgeUsable(const Light &light, const FreeSpace &space, const Settings &settings,
                    double contribution) {
    if (!space.contains(light.position)) return Verdict::Outside;
    if (!(contribution >= 1e-6 * settings.units.radiance)) return Verdict::Dead;
    return Verdict::Keep;
}

// The value the dim rule compares and its limit.
std::pair<double, double> dimMeasure(const Light &light, const Settings &settings, double contribution) {
    if (settings.preset == Preset::Thesis) return {light.power, settings.insert_power};
    return {contribution, settings.insert_threshold};
}

bool dim(const Light &light, const Settings &settings, double contribution) {
    const auto [value, limit] = dimMeasure(light, settings, contribution);
    return settings.preset == Preset::Thesis ? value <= limit : value < limit;
}

template <typename Judge>
RemovalCounts removeWhere(LightSet &lights, Judge judge) {
    RemovalCounts counts;
    LightSet kept;
    for (size_t l = 0; l < lights.size(); ++l) {
        switch (held(lights[l]) ? Verdict::Keep : judge(l)) {
        case Verdict::Keep: kept.push_back(lights[l]); break;
        case Verdict::Dim: ++counts.dim; break;
        case Verdict::Stuck: ++counts.stuck; break;
        case Verdict::Outside: ++counts.outside; break;
        case Verdict::Dead: ++counts.dead; break;
        }
    }
    lights = std::move(kept);
    return counts;
}

}  // namespace

RemovalCounts &RemovalCounts::operator+=(const RemovalCounts &other) {
    dim += other.dim;
    stuck += other.stuck;
    outside += other.outside;
    dead += other.dead;
    dim_largest = std::max(dim_largest, other.dim_largest);
    dim_limit = std::max(dim_limit, other.dim_limit);
    return *this;
}

double largestContribution(const Light &light, const Scene &scene) {
    const FreeSpace space(scene);
    const double colour = (light.color.x + light.color.y + light.color.z) / 3.0;
    std::vector<std::pair<double, uint32_t>> unshadowed;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const double w = scene.weight()[v];
        if (!(w > 0.0)) continue;
        const glm::dvec3 d = light.position - glm::dvec3(scene.positions()[v]);
        const double cosine = glm::dot(glm::dvec3(scene.normals()[v]), d);
        if (!(cosine > 0.0)) continue;
        const glm::vec3 rho = scene.albedo()[v];
        const double r2 = glm::dot(d, d);
        const double c = w * kDirectFactor * light.power * colour * (rho.x + rho.y + rho.z) / 3.0 *
                         cosine / (r2 * std::sqrt(r2));
        unshadowed.push_back({c, uint32_t(v)});
    }
    // The brightest pair that no surface shadows.
    std::sort(unshadowed.begin(), unshadowed.end(), [](const auto &a, const auto &b) {
        return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    for (const auto &[c, v] : unshadowed)
        if (space.lights(light.position, v)) return c;
    return 0.0;
}

double modelledContribution(const Light &light, Objective &objective, const Scene &scene) {
    const Evaluation alone = objective.evaluate({light}, false);
    double largest = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const double w = scene.weight()[v];
        if (!(w > 0.0)) continue;
        const glm::dvec3 &l = alone.radiance[v];
        largest = std::max(largest, w * (l.x + l.y + l.z) / 3.0);
    }
    return largest;
}

RemovalCounts removeLights(LightSet &lights, const Evaluation &evaluation, const Scene &scene,
                           const Settings &settings, Objective &objective) {
    const std::vector<LightGradient> gradient = objectiveGradient(lights, evaluation, settings);
    const double phi_scale = evaluation.phi0 > 0.0 ? evaluation.phi0 : 1.0;
    const FreeSpace space(scene);
    auto judge = [&](const Light &light, double contribution) {
        if (settings.remove_out_of_bounds) {
            const Verdict usable = judgeUsable(light, space, settings, contribution);
            if (usable != Verdict::Keep) return usable;
        }
        return settings.remove_dim && dim(light, settings, contribution) ? Verdict::Dim : Verdict::Keep;
    };
    // The relative preset's dim rule weighs the contribution; the thesis
    // preset's weighs the power, which the model cannot change.
    auto byContribution = [&](Verdict verdict) {
        return verdict == Verdict::Dead || (verdict == Verdict::Dim && settings.preset != Preset::Thesis);
    };
    double dim_largest = 0.0, dim_limit = 0.0;
    RemovalCounts counts = removeWhere(lights, [&](size_t l) {
        const Light &light = lights[l];
        double contribution = largestContribution(light, scene);
        Verdict verdict = judge(light, contribution);
        if (byContribution(verdict)) {
            contribution = std::max(contribution, modelledContribution(light, objective, scene));
            verdict = judge(light, contribution);
        }
        if (verdict == Verdict::Dim) {
            const auto [value, limit] = dimMeasure(light, settings, contribution);
            dim_largest = std::max(dim_largest, value);
            dim_limit = limit;
        }
        if (verdict == Verdict::Keep && settings.remove_stuck &&
            stuck(light, gradient[l], phi_scale, scene.lengthScale(), settings))
            return Verdict::Stuck;
        return verdict;
    });
    counts.dim_largest = dim_largest;
    counts.dim_limit = dim_limit;
    return counts;
}

RemovalCounts removeOutside(LightSet &lights, const Scene &scene) {
    const FreeSpace space(scene);
    return removeWhere(lights, [&](size_t l) {
        return space.contains(lights[l].position) ? Verdict::Keep : Verdict::Outside;
    });
}

RemovalCounts removeUnusable(LightSet &lights, const Scene &scene, const Settings &settings,
                             Objective &objective) {
    const FreeSpace space(scene);
    return removeWhere(lights, [&](size_t l) {
        const Verdict verdict = judgeUsable(lights[l], space, settings, largestContribution(lights[l], scene));
        if (verdict != Verdict::Dead) return verdict;
        return judgeUsable(lights[l], space, settings, modelledContribution(lights[l], objective, scene));
    });
}

}  // namespace lightopt
