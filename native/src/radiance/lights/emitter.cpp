#include "radiance/lights/emitter.h"

#include <algorithm>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace lightopt {

namespace {
constexpr double kPi = 3.14159265358979323846;

// The rectangle's corners in units of its size, counter-clockwise about
// local +Z: so as seen from its emitting side (-Z), Lambert's sum is positive.
constexpr glm::dvec2 kCorners[4] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
}  // namespace

Emitter::Emitter(const Light &light, size_t light_index, int samples_per_axis, const IesProfile *ies,
                 IesInterpolation ies_interpolation)
    : type_(light.type),
      light_(light_index),
      rotation_(glm::mat3_cast(light.orientation)),
      size_(light.area.size),
      shape_(light.area.shape),
      area_size_(areaOf(light.area)),
      position_(light.position),
      ies_(ies),
      ies_interpolation_(ies_interpolation) {
    if (type_ == LightType::Spot) cone_ = spotCone(light.spot);
    if (type_ != LightType::Area) {
        points_.push_back(light.position);
        return;
    }
    area_ = areaSamples(light.area.shape, samples_per_axis);
    for (const glm::dvec2 &u : area_.unit)
        points_.push_back(light.position + rotation_ * glm::dvec3(u * light.area.size, 0.0));
}

double Emitter::factor(const glm::dvec3 &w) const { return factorWithDerivatives(w, false).value; }

AngularFactor Emitter::factorWithDerivatives(const glm::dvec3 &w) const { return factorWithDerivatives(w, true); }

// In the local frame, l = R^T w: a(l) with gradient g_l gives d_w = R g_l and
// d_omega = g_l x l (turning the frame by omega moves l by l x omega).
AngularFactor Emitter::factorWithDerivatives(const glm::dvec3 &w, bool derivatives) const {
    AngularFactor a;
    if (isotropic()) return a;
    const glm::dvec3 l = glm::transpose(rotation_) * w;
    const double cosine = -l.z;  // the cosine to the lamp's axis, local -Z
    glm::dvec3 g_l(0.0);
    switch (type_) {
        case LightType::Point: break;
        case LightType::Spot: {
            const SpotFalloff falloff = spotFalloff(cone_, cosine);
            a.value = falloff.value;
            g_l = glm::dvec3(0.0, 0.0, -falloff.d_cos);
            break;
        }
        case LightType::Area: {
            const double per_point = kPi / double(points_.size());
            a.value = cosine > 0.0 ? per_point * cosine : 0.0;
            g_l = glm::dvec3(0.0, 0.0, cosine > 0.0 ? -per_point : 0.0);
            break;
        }
    }
    if (ies_) {
        glm::dvec3 g_ies(0.0);
        const double profile = ies_->value(l, ies_interpolation_, derivatives ? &g_ies : nullptr);
        g_l = profile * g_l + a.value * g_ies;
        a.value *= profile;
    }
    if (!derivatives) return a;
    a.d_w = rotation_ * g_l;
    a.d_omega = glm::cross(g_l, l);
    return a;
}

void Emitter::chainPoint(size_t s, const glm::dvec3 &d_point, LightGradient &out) const {
    if (type_ == LightType::Area) chainSurfacePoint(area_.unit[s], d_point, out);
}

void Emitter::chainSurfacePoint(const glm::dvec2 &unit, const glm::dvec3 &d_point, LightGradient &out) const {
    const glm::dvec3 local_gradient = glm::transpose(rotation_) * d_point;
    out.size += glm::dvec2(unit.x * local_gradient.x, unit.y * local_gradient.y);
    out.rotation += glm::cross(glm::dvec3(unit * size_, 0.0), local_gradient);
}

bool Emitter::cornersSeenFrom(const glm::dvec3 &x, Quad &corners) const {
    const glm::dvec3 axis = rotation_ * glm::dvec3(0.0, 0.0, -1.0);
    if (glm::dot(x - position_, axis) <= 0.0) return false;  // one-sided
    for (int i = 0; i < 4; ++i) corners[i] = position_ + rotation_ * glm::dvec3(kCorners[i] * size_, 0.0) - x;
    return true;
}

double Emitter::unshadowed(const glm::dvec3 &x, const glm::dvec3 &n) const {
    Quad corners;
    if (!cornersSeenFrom(x, corners)) return 0.0;
    return std::max(0.0, kPi * projectedSolidAngle(corners, n) / area_size_);
}

double Emitter::unshadowed(const glm::dvec3 &x, const glm::dvec3 &n, double weight, LightGradient &out) const {
    Quad corners, d_corners;
    if (!cornersSeenFrom(x, corners)) return 0.0;
    const double phi = projectedSolidAngle(corners, n, d_corners);
    if (phi <= 0.0) return 0.0;
    const double scale = weight * kPi / area_size_;
    for (int i = 0; i < 4; ++i) {
        out.position += scale * d_corners[i];
        chainSurfacePoint(kCorners[i], scale * d_corners[i], out);
    }
    // 1 / A = 1 / (size_x size_y).
    const double value = kPi * phi / area_size_;
    out.size -= weight * value / size_;
    return value;
}

}  // namespace lightopt
