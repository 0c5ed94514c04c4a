// The light interface of the radiance model (as pbrt-v4's base/light.h
// before its lights): what the shadow-ray loop of radiance/direct.cpp asks of
// a light of any type. A light emits from one point (point, spot) or from a
// fixed stratified set of N points (area); toward a receiver in the unit
// direction w (from the emitting point to the receiver) each point's radiant
// intensity is an isotropic point light's, c P / (4 pi), times its angular
// factor a(w):
//
//   point  1, or an IES profile's relative intensity        (point.h, ies.h)
//   spot   Cycles' smoothstep across the cone's edge         (spot.h)
//   area   pi max(0, n_l . w) / N for each of its N points    (area.h)
//
// so the direct kernel of direct.h becomes a(w) max(0, n . d) / |d|^3. The
// factor is the same function of w at every point of a light; it is
// differentiable in w and in the light's rotation, and an area light's points
// move with its position, rotation and size: the chain rule to the light's
// parameters is here, so direct.cpp stays one loop over emitting points.
//
// A rectangle's unoccluded light also has a closed form (Lambert's formula,
// projected_solid_angle.h): unshadowed() is the exact value of what the sum
// of a(w) K over its points approximates, and direct.cpp scales it by the
// points' visible fraction (direct.h).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "light.h"
#include "radiance/lights/area.h"
#include "radiance/lights/ies.h"
#include "radiance/lights/projected_solid_angle.h"
#include "radiance/lights/spot.h"

namespace lightopt {

// a(w) and its derivatives: d/dw (world) and d/d(omega) at fixed w, omega
// the local rotation vector of LightGradient::rotation.
struct AngularFactor {
    double value = 1.0;
    glm::dvec3 d_w{0.0};
    glm::dvec3 d_omega{0.0};
};

class Emitter {
public:
    // samples_per_axis: an area light emits from samples_per_axis^2 points
    // (the effects plan's choice); other types from their position. ies: the
    // light's profile (a point or spot light's), null for none, looked up as
    // ies_interpolation's Cycles does.
    Emitter(const Light &light, size_t light_index, int samples_per_axis, const IesProfile *ies,
            IesInterpolation ies_interpolation);

    size_t light() const { return light_; }
    size_t pointCount() const { return points_.size(); }
    const glm::dvec3 &point(size_t s) const { return points_[s]; }
    // a = 1 everywhere (a point light without IES profile): no factor to apply.
    bool isotropic() const { return type_ == LightType::Point && !ies_; }

    double factor(const glm::dvec3 &w) const;
    AngularFactor factorWithDerivatives(const glm::dvec3 &w) const;

    // Adds to out what d(phi)/d(point s) = d_point (world) means for the
    // light's rotation and size (its position takes d_point as it is).
    void chainPoint(size_t s, const glm::dvec3 &d_point, LightGradient &out) const;

    // A rectangular area light: its unoccluded kernel has a closed form.
    bool exactUnshadowed() const { return type_ == LightType::Area && shape_ == AreaShape::Rectangle; }
    // That closed form at a receiver x with unit normal n: pi Phi / A, the
    // limit of sum_s a(w_s) K_s for ever more points (0 behind the light).
    double unshadowed(const glm::dvec3 &x, const glm::dvec3 &n) const;
    // The same; adds weight times its derivative in the light's position,
    // rotation and size to out.
    double unshadowed(const glm::dvec3 &x, const glm::dvec3 &n, double weight, LightGradient &out) const;

private:
    AngularFactor factorWithDerivatives(const glm::dvec3 &w, bool derivatives) const;
    // Adds to out what d(phi)/d(p) = d_point means for a point p = position + R (unit * size, 0).
    void chainSurfacePoint(const glm::dvec2 &unit, const glm::dvec3 &d_point, LightGradient &out) const;
    // The rectangle's corners relative to x; false where x is not in front of it.
    bool cornersSeenFrom(const glm::dvec3 &x, Quad &corners) const;

    LightType type_;
    size_t light_;
    glm::dmat3 rotation_;   // local to world
    glm::dvec2 size_;       // an area light's
    AreaShape shape_;
    double area_size_ = 0.0;  // its area, m^2
    glm::dvec3 position_;
    SpotCone cone_;
    AreaSamples area_;
    const IesProfile *ies_;
    IesInterpolation ies_interpolation_;
    std::vector<glm::dvec3> points_;
};

}  // namespace lightopt
