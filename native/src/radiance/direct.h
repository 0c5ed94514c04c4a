// Direct light on diffuse vertices (thesis 2.5-2.6, eq. 3.2), summed over
// the points each light emits from (radiance/lights/emitter.h):
//
//   L_v = rho_v / pi * sum_l c_l * P_l / (4 pi) * sum_s a_l(w) max(0, n_v . d) / |d|^3 * V(v, s),
//   d = p_s - x_v, w = -d / |d|,
//
// which is what Cycles renders for a point lamp of `energy` P_l (one point,
// a = 1), a spot (a its cone) and an area lamp (its stratified points).
//
// A rectangular area light's unoccluded part is exact (Lambert's formula,
// emitter.h): its sum over points, T_v = sum_s a K, is replaced by the closed
// form U_v, and its points give the shadow only, as a ratio estimator:
//
//   sum_s a K V  ->  U_v * (sum_s a K V) / T_v,
//
// exact unshadowed, 0 in the umbra, never negative; its gradient is
// dU R + (U / T) sum_s (V_s - R) d(a K)_s, R the visible fraction. (A vertex
// that none of the points lights, T_v = 0, but that sees a sliver of the
// light counts as unshadowed, as an untraced pair does.) A disk has no such
// closed form for a tilted receiver and stays its quadrature.
// Exact and deterministic: one shadow ray per (vertex, emitting point) pair
// that can receive light, traced in 16-wide packets per point.
//
// Visibility is piecewise constant in the light's position, as in the
// framework the thesis extends: the gradient holds the smooth part (the
// cosine and the 1/r^2 fall-off) and no term for shadow edges moving. At a
// shadow edge the objective jumps while the gradient does not see the jump;
// away from edges the gradient is exact.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "light.h"
#include "radiance/convex_interior.h"
#include "radiance/direct_lanes.h"
#include "radiance/lights/emitter.h"
#include "radiance/vertex_lanes.h"
#include "scene.h"
#include "settings.h"

namespace lightopt {

// 1/(4 pi^2): rho/pi for the Lambertian surface times 1/(4 pi) for the
// point light's intensity.
inline constexpr double kDirectFactor = 1.0 / (4.0 * 3.14159265358979323846 * 3.14159265358979323846);

// Which shadow rays may stay untraced (the effects plan decides, effects.h).
// An untraced pair counts as visible.
struct ShadowRays {
    bool trace = true;                         // false: nothing casts a shadow
    std::shared_ptr<const ConvexInterior> clear;  // lights inside it cast no shadow
    // A vertex's radiance may be off by at most this in each channel: a pair
    // whose unshadowed radiance is below it divided by the number of lights
    // is not traced (visibility can only lower a pair's radiance, so its
    // unshadowed value bounds what its shadow ray could change).
    double negligible = 0.0;
    // How finely area lights are sampled (the effects plan's soft shadows):
    // n^2 points, n = ceil(sqrt(omega / sample_solid_angle)) clamped to
    // [1, max_per_axis], omega the light's solid angle A / d^2 at the nearest
    // receiver (at most 2 pi), chosen where a run first evaluates the light
    // (by Light::id) and kept as it moves: a count that followed the
    // distance would make the objective step.
    double sample_solid_angle = 0.02;
    int max_per_axis = 8;
};

// The points per axis an area light of that area gets at distance d from its
// nearest receiver (ShadowRays::sample_solid_angle).
int areaSamplesPerAxis(const ShadowRays &rays, double area, double distance);

// A rectangular light's vertex, from its points' pass to the gradient's.
struct ShadowRatio {
    double scale = 0.0;  // U_v / T_v
    double ratio = 0.0;  // R_v, the visible fraction of T_v (1 where T_v = 0 < U_v; 0 unlit)
};

class DirectLighting {
public:
    // accumulate: the type of the gradient's sums over all vertices (the
    // long sums, where float loses digits). The kernel is always evaluated in
    // double, and a vertex's radiance, a sum over a few lights, always
    // summed in double. ies_interpolation: whose lookup of IES profiles.
    DirectLighting(const Scene &scene, Precision accumulate, IesInterpolation ies_interpolation);

    void setShadowRays(const ShadowRays &rays) { shadow_rays_ = rays; }
    const ShadowRays &shadowRayPlan() const { return shadow_rays_; }

    // The direct radiance of every vertex, or, given receivers (one flag per
    // vertex), only of the flagged ones: the others are left at zero and
    // trace no shadow ray, they only occlude. Keeps the visibility of each
    // pair for gradient().
    void radiance(const LightSet &lights, const std::vector<uint8_t> *receivers,
                  std::vector<glm::dvec3> &out);

    // The chain rule through radiance(): from dphi/dL_v to the gradient of
    // each light's parameters (LightGradient). Uses the emitting points and
    // visibility of the last radiance() call, which must have had the same
    // lights.
    void gradient(const LightSet &lights, const std::vector<glm::dvec3> &dphi_dL,
                  std::vector<LightGradient> &out) const;

    uint64_t shadowRaysTraced() const { return rays_traced_.load(); }

private:
    static constexpr size_t kWord = kWordLanes;      // vertices per visibility word
    static constexpr size_t kPacket = kPacketLanes;  // shadow rays per Embree packet
    // What one light's pass needs to know besides the light.
    struct Pass {
        const uint8_t *receivers;  // null: every vertex
        bool can_be_shadowed;  // of the point being traced
        double negligible;
    };
    struct Bits {
        uint64_t visible = 0, lit = 0;  // lit: a K is not 0
    };
    Bits traceWord(size_t word, const Light &light, const Emitter &emitter, const glm::dvec3 &from,
                   const Pass &pass, double kernel[kWord]) const;
    Bits shadowRays(size_t first, const Emitter &emitter, const glm::dvec3 &from, const glm::dvec3 &emitted,
                    const Pass &pass, RTCRay16 &rays, int valid[kPacket], double kernel[kPacket]) const;
    // Traces point `row` of points_ and hands each word to
    // add(word, its bits, the a K of its vertices).
    template <typename Add>
    void tracePoint(size_t row, const LightSet &lights, Pass pass, Add add);
    // An emitter's light on the receivers: its points' sum, or for a
    // rectangle, the closed form times the points' visible fraction.
    void radianceOf(size_t e, const LightSet &lights, const Pass &pass, std::vector<glm::dvec3> &out);
    // One emitter per light, with as many points as the plan gives it.
    void placeEmitters(const LightSet &lights);
    int pointsPerAxis(const Light &light);
    template <typename Real>
    void accumulateGradient(const LightSet &lights, const std::vector<glm::dvec3> &dphi_dL,
                            std::vector<LightGradient> &out) const;
    // A rectangle's d(U_v)/d(light) R_v and its channel sums.
    void addUnshadowedGradient(size_t e, const Light &light, const std::vector<glm::dvec3> &dphi_dL,
                               LightGradient &out) const;

    const Scene &scene_;
    Precision accumulate_;
    IesInterpolation ies_interpolation_;
    ShadowRays shadow_rays_;
    double epsilon2_;  // regularises 1/r^2 for a light touching a surface
    size_t words_;
    VertexLanes lanes_;
    std::vector<Emitter> emitters_;                       // of the last radiance()
    std::vector<std::pair<size_t, size_t>> points_;      // (emitter, point) in order
    std::vector<size_t> first_point_;                    // per emitter, into points_
    std::vector<uint64_t> visible_;  // point-major bit matrix
    std::vector<uint64_t> lit_;      // the same, of the pairs with a K > 0
    std::vector<std::vector<ShadowRatio>> ratios_;       // per emitter: per vertex, or empty
    std::map<uint64_t, int> per_axis_;                   // an area light's points per axis, by Light::id
    mutable std::atomic<uint64_t> rays_traced_{0};
};

}  // namespace lightopt
