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
// and that see it, with the kernel of each such pair in kernel[bit]. Pairs
// that cannot be shadowed, or whose unshadowed radiance stays below
// negligible in every channel, count as visible without a ray.
uint64_t DirectLighting::traceWord(size_t word, const Light &light, const Emitter &emitter, const glm::dvec3 &from,
                                   const Pass &pass, double kernel[kWord]) const {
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
        if (std::abs(from[k]) > kMaxTraceableCoordinate) return 0;
    uint64_t bits = 0;
    uint64_t traced = 0;
    for (size_t packet = 0; packet < kWord / kPacket; ++packet) {
        // Embree wants the packet and its mask 64-byte aligned. Zeroed: a
        // build of Embree with assertions checks every lane of a coherent
        // packet's rays (the AVX2 kernels, which trace it as two of 8), so the
        // lanes not traced must hold finite numbers too.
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
            const glm::dvec3 origin = glm::dvec3(x[v]) + offset * glm::dvec3(n[v]);
            const glm::dvec3 to_light = from - origin;
            const double length = glm::length(to_light);
            // Touching (nothing fits in between), in the clear, or too faint
            // for its shadow to matter: no ray.
            const glm::dvec3 unshadowed = glm::dvec3(rho[v]) * emitted * kernel[bit];
            if (length <= 2.0 * offset || !pass.can_be_shadowed ||
                std::max({unshadowed.x, unshadowed.y, unshadowed.z}) < pass.negligible) {
                bits |= uint64_t(1) << bit;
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
                bits |= uint64_t(1) << (packet * kPacket + lane);
        }
    }
    rays_traced_.fetch_add(traced, std::memory_order_relaxed);
    return bits;
}

void DirectLighting::placeEmitters(const LightSet &lights) {
    emitters_.clear();
    points_.clear();
    for (size_t l = 0; l < lights.size(); ++l) {
        const Light &light = lights[l];
        const int per_axis = light.type != LightType::Area
                                 ? 1
                                 : areaSamplesPerAxis(shadow_rays_, areaOf(light.area),
                                                      nearestTarget(scene_, light.position));
        emitters_.emplace_back(light, l, per_axis, light.ies ? &scene_.iesProfile(light.ies, l) : nullptr);
        for (size_t s = 0; s < emitters_.back().pointCount(); ++s) points_.emplace_back(l, s);
    }
}

// Point by point, so that consecutive packets share their end point and their
// region of the BVH; each vertex sums its points in the same order every time.
void DirectLighting::radiance(const LightSet &lights, const std::vector<uint8_t> *receivers,
                              std::vector<glm::dvec3> &out) {
    out.assign(scene_.vertexCount(), glm::dvec3(0.0));
    placeEmitters(lights);
    visible_.assign(points_.size() * words_, 0);
    const auto &rho = scene_.albedo();
    const double negligible = points_.empty() ? 0.0 : shadow_rays_.negligible / double(points_.size());
    for (size_t l = 0; l < points_.size(); ++l) {
        const Emitter &emitter = emitters_[points_[l].first];
        const Light &light = lights[emitter.light()];
        const glm::dvec3 &from = emitter.point(points_[l].second);
        const glm::dvec3 emitted = light.color * (light.power * kDirectFactor);
        const bool in_the_clear = shadow_rays_.clear && shadow_rays_.clear->holds(from);
        const Pass pass{receivers ? receivers->data() : nullptr, shadow_rays_.trace && !in_the_clear,
                        negligible};
        tbb::parallel_for(tbb::blocked_range<size_t>(0, words_, kGrainWords), [&](const auto &range) {
            double kernel[kWord];
            for (size_t word = range.begin(); word != range.end(); ++word) {
                uint64_t bits = traceWord(word, light, emitter, from, pass, kernel);
                visible_[l * words_ + word] = bits;
                while (bits) {
                    const size_t bit = size_t(__builtin_ctzll(bits));
                    bits &= bits - 1;
                    const size_t v = word * kWord + bit;
                    out[v] += glm::dvec3(rho[v]) * emitted * kernel[bit];
                }
            }
        });
    }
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
        // A deterministic reduction: the same split and join order for any
        // number of threads, so the same inputs give the same bits.
        const Sums sums = tbb::parallel_deterministic_reduce(
            tbb::blocked_range<size_t>(0, words_, kGrainWords), Sums{},
            [&](const tbb::blocked_range<size_t> &range, Sums partial) {
                for (size_t word = range.begin(); word != range.end(); ++word) {
                    uint64_t bits = visible_[l * words_ + word];
                    while (bits) {
                        const size_t v = word * kWord + size_t(__builtin_ctzll(bits));
                        bits &= bits - 1;
                        const glm::dvec3 h = dphi_dL[v] * glm::dvec3(rho[v]) * kDirectFactor;
                        if (h == glm::dvec3(0.0)) continue;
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
                        partial.channel += Vec(h * (a.value * pair.kernel));
                        partial.position += Vec(hc * (a.value * kernelGradient(pair, n[v]) + pair.kernel * da_dp));
                        partial.rotation += Vec(hc * pair.kernel * a.d_omega);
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
}

}  // namespace lightopt
