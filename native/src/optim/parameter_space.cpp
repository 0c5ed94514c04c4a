#include "optim/parameter_space.h"

#include <cmath>
#include <limits>

namespace lightopt {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

ParameterSpace::ParameterSpace(const LightSet &lights, const std::vector<uint32_t> &free_flags,
                               const Settings &settings, const FreeSpace *space)
    : space_(space),
      length_unit_(settings.units.length),
      power_unit_(settings.units.power),
      a_(0.1 * std::sqrt(settings.insert_power / power_unit_ / kTwoPi)) {
    for (size_t l = 0; l < lights.size(); ++l) {
        light_ids_.push_back(lights[l].id);
        const uint32_t flags = free_flags[l];
        if (flags & LO_LIGHT_FREE_POSITION)
            for (Kind k : {Kind::PositionX, Kind::PositionY, Kind::PositionZ}) entries_.push_back({l, k});
        if (flags & LO_LIGHT_FREE_POWER) entries_.push_back({l, Kind::Power});
        if (flags & LO_LIGHT_FREE_COLOR)
            for (Kind k : {Kind::ColorR, Kind::ColorG, Kind::ColorB}) entries_.push_back({l, k});
    }
    const double inf = std::numeric_limits<double>::infinity();
    lower_ = Eigen::VectorXd::Constant(Eigen::Index(size()), -inf);
    upper_ = Eigen::VectorXd::Constant(Eigen::Index(size()), inf);
    for (size_t i = 0; i < size(); ++i)
        if (entries_[i].kind >= Kind::ColorR) {
            lower_[Eigen::Index(i)] = 0.0;
            upper_[Eigen::Index(i)] = 1.0;
        }
}

double ParameterSpace::powerOf(double u) const {
    const double m = std::abs(u);
    return power_unit_ * kTwoPi * (m * m + 2.0 * a_ * m);
}

double ParameterSpace::unitOf(double power) const {
    return -a_ + std::sqrt(a_ * a_ + power / (power_unit_ * kTwoPi));
}

Eigen::VectorXd ParameterSpace::pack(const LightSet &lights) const {
    Eigen::VectorXd x(static_cast<Eigen::Index>(size()));
    for (size_t i = 0; i < size(); ++i) {
        const Light &light = lights[entries_[i].light];
        const int k = int(entries_[i].kind);
        x[Eigen::Index(i)] = k < 3 ? light.position[k] / length_unit_
                           : k == 3 ? unitOf(light.power)
                                    : light.color[k - 4];
    }
    return x;
}

void ParameterSpace::unpack(const Eigen::VectorXd &x, LightSet &lights) const {
    for (size_t i = 0; i < size(); ++i) {
        Light &light = lights[entries_[i].light];
        const int k = int(entries_[i].kind);
        const double value = x[Eigen::Index(i)];
        if (k < 3) light.position[k] = value * length_unit_;
        else if (k == 3) light.power = powerOf(value);
        else light.color[k - 4] = value;
    }
}

Eigen::VectorXd ParameterSpace::chain(const Eigen::VectorXd &x,
                                      const std::vector<LightGradient> &gradient) const {
    Eigen::VectorXd g(static_cast<Eigen::Index>(size()));
    for (size_t i = 0; i < size(); ++i) {
        const LightGradient &d = gradient[entries_[i].light];
        const int k = int(entries_[i].kind);
        const double u = x[Eigen::Index(i)];
        // d|u|/du is taken as +1 at u = 0: the way out of the boundary.
        const double sign = u < 0.0 ? -1.0 : 1.0;
        g[Eigen::Index(i)] = k < 3 ? d.position[k] * length_unit_
                           : k == 3 ? d.power * power_unit_ * 2.0 * kTwoPi * (std::abs(u) + a_) * sign
                                    : d.color[k - 4];
    }
    return g;
}

Eigen::VectorXd ParameterSpace::stopAtSurfaces(const Eigen::VectorXd &from,
                                               const Eigen::VectorXd &to) const {
    Eigen::VectorXd out = to;
    if (!space_) return out;
    // A light's position entries are consecutive, x first.
    for (size_t i = 0; i < size(); ++i) {
        if (entries_[i].kind != Kind::PositionX) continue;
        const auto e = Eigen::Index(i);
        const glm::dvec3 start(from[e], from[e + 1], from[e + 2]), end(to[e], to[e + 1], to[e + 2]);
        const glm::dvec3 stop = space_->stopAtSurface(start * length_unit_, end * length_unit_) / length_unit_;
        for (int k = 0; k < 3; ++k) out[e + k] = stop[k];
    }
    return out;
}

uint64_t ParameterSpace::key(size_t entry) const {
    return light_ids_[entries_[entry].light] * 8 + uint64_t(entries_[entry].kind);
}

std::vector<uint32_t> freeFlags(const LightSet &lights, uint32_t phase_mask) {
    std::vector<uint32_t> flags(lights.size());
    for (size_t l = 0; l < lights.size(); ++l) flags[l] = lights[l].flags & phase_mask;
    return flags;
}

}  // namespace lightopt
