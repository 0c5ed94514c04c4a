#include "uniformity.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lightopt {

namespace {

constexpr double kKappa = 1e-6;

// T . 1 of receiver v, 0 when it has no weight or asks for darkness (no
// share of a target to measure).
double targetSum(const Scene &scene, size_t v) {
    if (!(scene.weight()[v] > 0.0f) || !(scene.area()[v] > 0.0)) return 0.0;
    const glm::vec3 &t = scene.target()[v];
    return double(t.x) + double(t.y) + double(t.z);
}

}  // namespace

double meanShare(const Scene &scene, const std::vector<glm::dvec3> &radiance) {
    double mass = 0.0, mean = 0.0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const double target = targetSum(scene, v);
        if (!(target > 0.0)) continue;
        const double m = double(scene.weight()[v]) * scene.area()[v];
        mass += m;
        mean += m * (radiance[v].x + radiance[v].y + radiance[v].z) / target;
    }
    return mass > 0.0 ? mean / mass : 0.0;
}

Uniformity uniformity(const Scene &scene, const std::vector<glm::dvec3> &radiance, double goal,
                      double scale, std::vector<glm::dvec3> *dphi_dL) {
    const size_t count = scene.vertexCount();
    std::vector<double> e(count, 0.0), m(count, 0.0);
    double mass = 0.0, mean = 0.0, least = std::numeric_limits<double>::infinity();
    for (size_t v = 0; v < count; ++v) {
        const double target = targetSum(scene, v);
        if (!(target > 0.0)) continue;
        m[v] = double(scene.weight()[v]) * scene.area()[v];
        e[v] = (radiance[v].x + radiance[v].y + radiance[v].z) / target;
        mass += m[v];
        mean += m[v] * e[v];
        least = std::min(least, e[v]);
    }
    Uniformity out;
    if (!(mass > 0.0)) return out;
    mean /= mass;
    if (!(mean > 0.0)) {  // dark: U = 0, and no light to move
        out.penalty = goal > 0.0 ? scale * goal * goal : 0.0;
        return out;
    }
    out.measured = least / mean;
    if (!(goal > 0.0)) return out;  // no goal: only the measure is reported, no penalty to smooth
    // Summed relative to the least r, so that no power overflows: with
    // rho_v = r_v / r_min >= 1, every rho^p is in (0, 1].
    const double p = kUniformityPower, r_min = out.measured + kKappa;
    double sum = 0.0, q = 0.0;
    for (size_t v = 0; v < count; ++v) {
        if (m[v] == 0.0) continue;
        const double rho = (e[v] / mean + kKappa) / r_min;
        sum += m[v] / mass * std::pow(rho, p);
        q += m[v] / mass * std::pow(rho, p - 1.0) * e[v] / mean;
    }
    out.smooth = r_min * std::pow(sum, 1.0 / p);
    const double shortfall = goal - out.smooth;
    if (shortfall <= 0.0) return out;
    out.penalty = scale * shortfall * shortfall;
    if (!dphi_dL) return out;
    // dU/de_j = U / (r_min s) * m_j / (M e_mean) * (rho_j^(p-1) - q), s the sum.
    const double dpsi_dU = -2.0 * scale * shortfall;
    const double c = out.smooth / (r_min * sum);
    for (size_t v = 0; v < count; ++v) {
        if (m[v] == 0.0) continue;
        const double rho = (e[v] / mean + kKappa) / r_min;
        const double dU_de = c * m[v] / (mass * mean) * (std::pow(rho, p - 1.0) - q);
        (*dphi_dL)[v] += glm::dvec3(dpsi_dU * dU_de / targetSum(scene, v));
    }
    return out;
}

}  // namespace lightopt
