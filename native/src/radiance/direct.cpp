#include "radiance/direct.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace lightopt {

namespace {

constexpr size_t kPacket = 16;
// Words per TBB task: large enough to amortise scheduling, small enough to
// balance two cores on a 10k-vertex scene.
constexpr size_t kGrainWords = 8;

// The geometric kernel K = max(0, n.d) / (|d|^2 + eps^2)^(3/2) of one pair and
// what its derivative needs.
struct Pair {
    glm::dvec3 d;
    double cosine_term;  // n . d
    double inv_s;        // 1 / (|d|^2 + eps^2)
    double kernel;       // cosine_term * inv_s^(3/2), or 0 facing away
};

inline Pair makePair(const glm::vec3 &x, const glm::vec3 &n, const glm::dvec3 &p, double eps2) {
    Pair pair;
    pair.d = p - glm::dvec3(x);
    pair.cosine_term = glm::dot(glm::dvec3(n), pair.d);
    pair.inv_s = 1.0 / (glm::dot(pair.d, pair.d) + eps2);
    pair.kernel = pair.cosine_term > 0.0 ? pair.cosine_term * pair.inv_s * std::sqrt(pair.inv_s) : 0.0;
    return pair;
}

// dK/dp = n / s^(3/2) - 3 (n.d) d / s^(5/2), for a pair facing the light.
inline glm::dvec3 kernelGradient(const Pair &pair, const glm::vec3 &n) {
    const double inv_s32 = pair.inv_s * std::sqrt(pair.inv_s);
    return glm::dvec3(n) * inv_s32 - pair.d * (3.0 * pair.cosine_term * inv_s32 * pair.inv_s);
}

// The emitting point's kernel a(w) K (emitter.h); w = -d / |d| is defined
// wherever K is not 0.
inline double emittedKernel(const Pair &pair, const Emitter &emitter) {
    if (pair.kernel == 0.0 || emitter.isotropic()) return pair.kernel;
    return pair.kernel * emitter.factor(-pair.d / glm::length(pair.d));
}

template <typename Real>
struct LightSums {
    glm::vec<3, Real> channel{0};   // sum_v a K h_v, h_v = dphi/dL_v * rho_v / (4 pi^2)
    glm::vec<3, Real> position{0};  // sum_v (h_v . c) d(a K)/dp
    glm::vec<3, Real> rotation{0};  // sum_v (h_v . c) K da/d(omega)
};

// The distance from p to the nearest weighted vertex (the receivers an area
// light is sampled for); to the nearest vertex when none is weighted.
double nearestTarget(const Scene &scene, const glm::dvec3 &p) {
    double nearest = std::numeric_limits<double>::infinity(), any = nearest;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const double distance = glm::length(glm::dvec3(scene.positions()[v]) - p);
        any = std::min(any, distance);
        if (scene.weight()[v] > 0.0f) nearest = std::min(nearest, distance);
    }
    return std::isinf(nearest) ? any : nearest;
}

}  // namespace

int areaSamplesPerAxis(const ShadowRays &rays, double area, double distance) {
    constexpr double kHemisphere = 6.283185307179586;
    const double omega = distance > 0.0 ? std::min(area / (distance * distance), kHemisphere) : kHemisphere;
    const double n = std::ceil(std::sqrt(omega / rays.sample_solid_angle));
    return int(std::clamp(n, 1.0, double(std::max(rays.max_per_axis, 1))));
}

DirectLighting::DirectLighting(const Scene &scene, Precision accumulate)
    : scene_(scene),
      accumulate_(accumulate),
      epsilon2_(std::pow(1e-5 * scene.lengthScale(), 2)),
      words_((scene.vertexCount() + kWord - 1) / kWord) {}

// Traces the shadow rays of 64 vertices to one emitting point `from` of a
// light, 16 at a time, and returns the bits of the vertices that it lights
// and of those that also see it, with the kernel of each lit pair in kernel[bit]. Pairs
// that cannot be shadowed, or whose unshadowed radiance stays below
// negligible in every channel, count as visible without a ray.
DirectLighting::Bits DirectLighting::traceWord(size_t word, const Light &light, const Emitter &emitter,
                                               const glm::dvec3 &from, const Pass &pass, double kernel[kWord]) const {
    const auto &x = scene_.positions();
    const auto &n = scene_.normals();
    const auto &rho = scene_.albedo();
    const glm::dvec3 emitted = light.color * (light.power * kDirectFactor);
    const size_t count = scene_.vertexCount();
    const double offset = scene_.rayOffset();
    // Only an optimiser's trial point (a line search's long step) can be this
    // far away; what such a light would add is far below anything a target
    // resolves, so it lights nothing rather than handing Embree invalid rays.
    for (int k = 0; k < 3; ++k)
        if (std::abs(from[k]) > kMaxTraceableCoordinate) return {};
    Bits bits;
    uint64_t traced = 0;
    for (size_t packet = 0; packet < kWord / kPacket; ++packet) {
        // Embree wants the packet and its mask 64-byte aligned; zeroed, as
        // Debian's Embree asserts that the lanes it skips hold finite rays too.
        RTCRay16 rays{};
        alignas(64) int valid[kPacket];
        bool any = false;
        const size_t first = word * kWord + packet * kPacket;
        for (size_t lane = 0; lane < kPacket; ++lane) {
            valid[lane] = 0;
            const size_t v = first + lane;
            if (v >= count || (pass.receivers && !pass.receivers[v])) continue;
            const size_t bit = packet * kPacket + lane;
            kernel[bit] = emittedKernel(makePair(x[v], n[v], from, epsilon2_), emitter);
            if (kernel[bit] == 0.0) continue;  // facing away, or outside its beam
            bits.lit |= uint64_t(1) << bit;
            const glm::dvec3 origin = glm::dvec3(x[v]) + offset * glm::dvec3(n[v]);
            const glm::dvec3 to_light = from - origin;
            const double length = glm::length(to_light);
            // Touching (nothing fits in between), in the clear, or too faint
            // for its shadow to matter: no ray.
            const glm::dvec3 unshadowed = glm::dvec3(rho[v]) * emitted * kernel[bit];
            if (length <= 2.0 * offset || !pass.can_be_shadowed ||
                std::max({unshadowed.x, unshadowed.y, unshadowed.z}) < pass.negligible) {
                bits.visible |= uint64_t(1) << bit;
                continue;
            }
            rays.org_x[lane] = float(origin.x);
            rays.org_y[lane] = float(origin.y);
            rays.org_z[lane] = float(origin.z);
            rays.dir_x[lane] = float(to_light.x);
            rays.dir_y[lane] = float(to_light.y);
            rays.dir_z[lane] = float(to_light.z);
            rays.tnear[lane] = 0.0f;
            rays.tfar[lane] = float(1.0 - offset / length);
            rays.time[lane] = 0.0f;
            rays.mask[lane] = 0xFFFFFFFFu;
            rays.id[lane] = unsigned(lane);
            rays.flags[lane] = 0;
            valid[lane] = -1;
            any = true;
        }
        if (!any) continue;
        scene_.rays().occluded16(valid, rays);
        for (size_t lane = 0; lane < kPacket; ++lane) {
            if (!valid[lane]) continue;
            ++traced;
            if (rays.tfar[lane] != -std::numeric_limits<float>::infinity())
                bits.visible |= uint64_t(1) << (packet * kPacket + lane);
        }
    }
    rays_traced_.fetch_add(traced, std::memory_order_relaxed);
    return bits;
}

int DirectLighting::pointsPerAxis(const Light &light) {
    if (light.type != LightType::Area) return 1;
    if (const auto kept = per_axis_.find(light.id); light.id != 0 && kept != per_axis_.end()) return kept->second;
    const int n = areaSamplesPerAxis(shadow_rays_, areaOf(light.area), nearestTarget(scene_, light.position));
    if (light.id != 0) per_axis_.emplace(light.id, n);
    return n;
}

void DirectLighting::placeEmitters(const LightSet &lights) {
    emitters_.clear();
    points_.clear();
    first_point_.clear();
    for (size_t l = 0; l < lights.size(); ++l) {
        const Light &light = lights[l];
        first_point_.push_back(points_.size());
        emitters_.emplace_back(light, l, pointsPerAxis(light), light.ies ? &scene_.iesProfile(light.ies, l) : nullptr);
        for (size_t s = 0; s < emitters_.back().pointCount(); ++s) points_.emplace_back(l, s);
    }
}

template <typename Add>
void DirectLighting::tracePoint(size_t row, const LightSet &lights, Pass pass, Add add) {
    const Emitter &emitter = emitters_[points_[row].first];
    const Light &light = lights[emitter.light()];
    const glm::dvec3 &from = emitter.point(points_[row].second);
    pass.can_be_shadowed = shadow_rays_.trace && !(shadow_rays_.clear && shadow_rays_.clear->holds(from));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, words_, kGrainWords), [&](const auto &range) {
        double kernel[kWord];
        for (size_t word = range.begin(); word != range.end(); ++word) {
            const Bits bits = traceWord(word, light, emitter, from, pass, kernel);
            visible_[row * words_ + word] = bits.visible;
            lit_[row * words_ + word] = bits.lit;
            for (uint64_t left = bits.lit; left; left &= left - 1) {
                const size_t bit = size_t(__builtin_ctzll(left));
                add(word * kWord + bit, kernel[bit], ((bits.visible >> bit) & 1) != 0);
            }
        }
    });
}

void DirectLighting::radianceOf(size_t e, const LightSet &lights, const Pass &pass, std::vector<glm::dvec3> &out) {
    const Emitter &emitter = emitters_[e];
    const Light &light = lights[emitter.light()];
    const glm::dvec3 emitted = light.color * (light.power * kDirectFactor);
    const auto &rho = scene_.albedo();
    const size_t first = first_point_[e], end = first + emitter.pointCount();
    if (!emitter.exactUnshadowed()) {
        for (size_t row = first; row < end; ++row)
            tracePoint(row, lights, pass, [&](size_t v, double kernel, bool visible) {
                if (visible) out[v] += glm::dvec3(rho[v]) * emitted * kernel;
            });
        return;
    }
    std::vector<glm::dvec2> sums(scene_.vertexCount(), glm::dvec2(0.0));  // (T_v, its visible part)
    for (size_t row = first; row < end; ++row)
        tracePoint(row, lights, pass, [&](size_t v, double kernel, bool visible) {
            sums[v] += glm::dvec2(kernel, visible ? kernel : 0.0);
        });
    std::vector<ShadowRatio> &ratios = ratios_[e];
    ratios.assign(scene_.vertexCount(), ShadowRatio{});
    const auto &x = scene_.positions();
    const auto &n = scene_.normals();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, scene_.vertexCount(), kGrainWords * kWord), [&](const auto &range) {
        for (size_t v = range.begin(); v != range.end(); ++v) {
            if (pass.receivers && !pass.receivers[v]) continue;
            const double exact = emitter.unshadowed(glm::dvec3(x[v]), glm::dvec3(n[v]));
            if (exact == 0.0) continue;
            ratios[v] = sums[v].x > 0.0 ? ShadowRatio{exact / sums[v].x, sums[v].y / sums[v].x} : ShadowRatio{0.0, 1.0};
            out[v] += glm::dvec3(rho[v]) * emitted * (exact * ratios[v].ratio);
        }
    });
}

// Light by light, point by point, so that consecutive packets share their
// end point and their region of the BVH; each vertex sums its points in the
// same order every time.
void DirectLighting::radiance(const LightSet &lights, const std::vector<uint8_t> *receivers,
                              std::vector<glm::dvec3> &out) {
    out.assign(scene_.vertexCount(), glm::dvec3(0.0));
    placeEmitters(lights);
    visible_.assign(points_.size() * words_, 0);
    lit_.assign(points_.size() * words_, 0);
    ratios_.assign(emitters_.size(), {});
    const double negligible = points_.empty() ? 0.0 : shadow_rays_.negligible / double(points_.size());
    const Pass pass{receivers ? receivers->data() : nullptr, true, negligible};
    for (size_t e = 0; e < emitters_.size(); ++e) radianceOf(e, lights, pass, out);
}

void DirectLighting::gradient(const LightSet &lights, const std::vector<glm::dvec3> &dphi_dL,
                              std::vector<LightGradient> &out) const {
    if (accumulate_ == Precision::Float) accumulateGradient<float>(lights, dphi_dL, out);
    else accumulateGradient<double>(lights, dphi_dL, out);
}

template <typename Real>
void DirectLighting::accumulateGradient(const LightSet &lights, const std::vector<glm::dvec3> &dphi_dL,
                                        std::vector<LightGradient> &out) const {
    using Vec = glm::vec<3, Real>;
    using Sums = LightSums<Real>;
    const auto &x = scene_.positions();
    const auto &n = scene_.normals();
    const auto &rho = scene_.albedo();
    out.assign(lights.size(), LightGradient{});
    for (size_t l = 0; l < points_.size(); ++l) {
        const Emitter &emitter = emitters_[points_[l].first];
        const size_t point = points_[l].second;
        const Light &light = lights[emitter.light()];
        const glm::dvec3 &from = emitter.point(point);
        // A rectangle's points weigh (U / T)(V - R) in L_v, whether or not
        // they are visible (direct.h); their channel is in U R.
        const std::vector<ShadowRatio> &ratios = ratios_[points_[l].first];
        const std::vector<uint64_t> &pairs = ratios.empty() ? visible_ : lit_;
        // A deterministic reduction: the same split and join order for any
        // number of threads, so the same inputs give the same bits.
        const Sums sums = tbb::parallel_deterministic_reduce(
            tbb::blocked_range<size_t>(0, words_, kGrainWords), Sums{},
            [&](const tbb::blocked_range<size_t> &range, Sums partial) {
                for (size_t word = range.begin(); word != range.end(); ++word) {
                    const uint64_t visible = visible_[l * words_ + word];
                    for (uint64_t bits = pairs[l * words_ + word]; bits; bits &= bits - 1) {
                        const size_t bit = size_t(__builtin_ctzll(bits));
                        const size_t v = word * kWord + bit;
                        const glm::dvec3 h = dphi_dL[v] * glm::dvec3(rho[v]) * kDirectFactor;
                        if (h == glm::dvec3(0.0)) continue;
                        double slope = 1.0, value = 1.0;  // this pair's a K's weights in dL_v and L_v
                        if (!ratios.empty()) {
                            slope = ratios[v].scale * (double((visible >> bit) & 1) - ratios[v].ratio);
                            value = 0.0;
                            if (slope == 0.0) continue;
                        }
                        const Pair pair = makePair(x[v], n[v], from, epsilon2_);
                        const double hc = glm::dot(h, light.color);
                        if (emitter.isotropic()) {
                            partial.channel += Vec(h * pair.kernel);
                            partial.position += Vec(hc * kernelGradient(pair, n[v]));
                            continue;
                        }
                        // d(a K)/dp = a dK/dp + K da/dw dw/dp, dw/dp = -(I - w w^T) / |d|.
                        const double r = glm::length(pair.d);
                        const glm::dvec3 w = -pair.d / r;
                        const AngularFactor a = emitter.factorWithDerivatives(w);
                        const glm::dvec3 da_dp = -(a.d_w - w * glm::dot(w, a.d_w)) / r;
                        partial.channel += Vec(h * (value * a.value * pair.kernel));
                        partial.position +=
                            Vec(hc * slope * (a.value * kernelGradient(pair, n[v]) + pair.kernel * da_dp));
                        partial.rotation += Vec(hc * slope * pair.kernel * a.d_omega);
                    }
                }
                return partial;
            },
            [](Sums a, const Sums &b) {
                a.channel += b.channel;
                a.position += b.position;
                a.rotation += b.rotation;
                return a;
            });
        const glm::dvec3 channel(sums.channel), d_point(light.power * glm::dvec3(sums.position));
        LightGradient &g = out[emitter.light()];
        g.power += glm::dot(light.color, channel);
        g.color += light.power * channel;
        g.position += d_point;
        g.rotation += light.power * glm::dvec3(sums.rotation);
        emitter.chainPoint(point, d_point, g);
    }
    for (size_t e = 0; e < emitters_.size(); ++e) {
        const size_t l = emitters_[e].light();
        if (!ratios_[e].empty()) addUnshadowedGradient(e, lights[l], dphi_dL, out[l]);
    }
}

// In double whatever accumulate_ says: one pass over the vertices per
// rectangle, not one per point.
void DirectLighting::addUnshadowedGradient(size_t e, const Light &light, const std::vector<glm::dvec3> &dphi_dL,
                                           LightGradient &out) const {
    struct Sums {
        LightGradient d;  // sum_v (h_v . c) R_v dU_v
        glm::dvec3 channel{0.0};  // sum_v h_v U_v R_v
    };
    const Emitter &emitter = emitters_[e];
    const std::vector<ShadowRatio> &ratios = ratios_[e];
    const auto &x = scene_.positions();
    const auto &n = scene_.normals();
    const auto &rho = scene_.albedo();
    const Sums sums = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<size_t>(0, scene_.vertexCount(), kGrainWords * kWord), Sums{},
        [&](const tbb::blocked_range<size_t> &range, Sums partial) {
            for (size_t v = range.begin(); v != range.end(); ++v) {
                const glm::dvec3 h = dphi_dL[v] * glm::dvec3(rho[v]) * kDirectFactor;
                const double ratio = ratios[v].ratio;
                if (ratio == 0.0 || h == glm::dvec3(0.0)) continue;  // unlit, in its umbra, or not a receiver
                const double exact = emitter.unshadowed(glm::dvec3(x[v]), glm::dvec3(n[v]),
                                                        glm::dot(h, light.color) * ratio, partial.d);
                partial.channel += h * (exact * ratio);
            }
            return partial;
        },
        [](Sums a, const Sums &b) {
            a.d.position += b.d.position;
            a.d.rotation += b.d.rotation;
            a.d.size += b.d.size;
            a.channel += b.channel;
            return a;
        });
    out.power += glm::dot(light.color, sums.channel);
    out.color += light.power * sums.channel;
    out.position += light.power * sums.d.position;
    out.rotation += light.power * sums.d.rotation;
    out.size += light.power * sums.d.size;
}

}  // namespace lightopt
