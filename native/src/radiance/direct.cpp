#include "radiance/direct.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace lightopt {

namespace {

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

template <typename Real>
struct LightSums {
    glm::vec<3, Real> channel{0};   // sum_v a K h_v, h_v = dphi/dL_v * rho_v / (4 pi^2)
    glm::vec<3, Real> position{0};  // sum_v (h_v . c) d(a K)/dp
    glm::vec<3, Real> rotation{0};  // sum_v (h_v . c) K da/d(omega)

    // A word's sums (always in double) into the long sum over words.
    template <typename Other>
    LightSums &operator+=(const LightSums<Other> &other) {
        channel += glm::vec<3, Real>(other.channel);
        position += glm::vec<3, Real>(other.position);
        rotation += glm::vec<3, Real>(other.rotation);
        return *this;
    }
};

using WordSums = LightSums<double>;

// h_v = dphi/dL_v * rho_v / (4 pi^2) of every vertex, the same for every
// light, as lanes (padded_count of them).
ReceiverWeights receiverWeights(const Scene &scene, const std::vector<glm::dvec3> &dphi_dL, size_t padded_count) {
    const auto &rho = scene.albedo();
    ReceiverWeights h;
    for (std::vector<double> &channel : h) channel.assign(padded_count, 0.0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, dphi_dL.size(), kGrainWords * kWordLanes), [&](const auto &range) {
        for (size_t v = range.begin(); v != range.end(); ++v)
            for (int k = 0; k < 3; ++k) h[size_t(k)][v] = dphi_dL[v][k] * double(rho[v][k]) * kDirectFactor;
    });
    return h;
}

// What the gradient pass reads for every emitting point: one word's sums
// (over its visible vertices) for a point at `from` of colour c.
struct GradientPass {
    const VertexLanes &lanes;
    const std::vector<glm::vec3> &x, &n;
    double eps2;
    ReceiverWeights h;

    // ratios: a rectangle's per vertex (direct.h), whose points weigh
    // (U / T)(V - R) in dL_v, visible or not, and whose channel is in U R;
    // null for other lights, whose visible points weigh 1.
    WordSums wordSums(size_t word, uint64_t visible, uint64_t lit, const Emitter &emitter, const glm::dvec3 &from,
                      const glm::dvec3 &color, const std::vector<ShadowRatio> *ratios) const {
        if (ratios) return angularSums(word, lit, visible, emitter, from, color, ratios);
        if (!emitter.isotropic()) return angularSums(word, visible, visible, emitter, from, color, nullptr);
        const IsotropicWordSums sums = isotropicWordSums(lanes, h, word * kWordLanes, visible, from, color, eps2);
        WordSums out;
        out.channel = sums.channel;
        out.position = sums.position;
        return out;
    }

    // A light with an angular factor, vertex by vertex over the pairs:
    // d(a K)/dp = a dK/dp + K da/dw dw/dp, dw/dp = -(I - w w^T) / |d|.
    WordSums angularSums(size_t word, uint64_t pairs, uint64_t visible, const Emitter &emitter,
                         const glm::dvec3 &from, const glm::dvec3 &color,
                         const std::vector<ShadowRatio> *ratios) const {
        WordSums sums;
        for (; pairs; pairs &= pairs - 1) {
            const size_t bit = size_t(__builtin_ctzll(pairs));
            const size_t v = word * kWordLanes + bit;
            const glm::dvec3 h_v(h[0][v], h[1][v], h[2][v]);
            if (h_v == glm::dvec3(0.0)) continue;
            double slope = 1.0, value = 1.0;  // this pair's a K's weights in dL_v and L_v
            if (ratios) {
                slope = (*ratios)[v].scale * (double((visible >> bit) & 1) - (*ratios)[v].ratio);
                value = 0.0;
                if (slope == 0.0) continue;
            }
            const Pair pair = makePair(x[v], n[v], from, eps2);
            const double hc = glm::dot(h_v, color);
            const double r = glm::length(pair.d);
            const glm::dvec3 w = -pair.d / r;
            const AngularFactor a = emitter.factorWithDerivatives(w);
            const glm::dvec3 da_dp = -(a.d_w - w * glm::dot(w, a.d_w)) / r;
            sums.channel += h_v * (value * a.value * pair.kernel);
            sums.position += hc * slope * (a.value * kernelGradient(pair, n[v]) + pair.kernel * da_dp);
            sums.rotation += hc * slope * pair.kernel * a.d_omega;
        }
        return sums;
    }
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

DirectLighting::DirectLighting(const Scene &scene, Precision accumulate, IesInterpolation ies_interpolation)
    : scene_(scene),
      accumulate_(accumulate),
      ies_interpolation_(ies_interpolation),
      epsilon2_(std::pow(1e-5 * scene.lengthScale(), 2)),
      words_((scene.vertexCount() + kWord - 1) / kWord),
      lanes_(scene.geometry(), words_ * kWord) {}

// Traces the shadow rays of 64 vertices to one emitting point `from` of a
// light, 16 at a time, and returns the bits of the vertices that it lights
// and of those that also see it, with the kernel of each lit pair in
// kernel[bit].
DirectLighting::Bits DirectLighting::traceWord(size_t word, const Light &light, const Emitter &emitter,
                                               const glm::dvec3 &from, const Pass &pass, double kernel[kWord]) const {
    // Only an optimiser's trial point (a line search's long step) can be this
    // far away; what such a light would add is far below anything a target
    // resolves, so it lights nothing rather than handing Embree invalid rays.
    for (int k = 0; k < 3; ++k)
        if (std::abs(from[k]) > kMaxTraceableCoordinate) return {};
    const glm::dvec3 emitted = light.color * (light.power * kDirectFactor);
    Bits bits;
    uint64_t traced = 0;
    for (size_t packet = 0; packet < kWord / kPacket; ++packet) {
        const size_t first = word * kWord + packet * kPacket;
        // Embree wants the packet and its mask 64-byte aligned; every lane
        // is filled, as Debian's Embree asserts that the lanes it skips hold
        // finite rays too.
        RTCRay16 rays;
        alignas(64) int valid[kPacket];
        const Bits lanes = shadowRays(first, emitter, from, emitted, pass, rays, valid, kernel + packet * kPacket);
        bits.lit |= lanes.lit << (packet * kPacket);
        bits.visible |= lanes.visible << (packet * kPacket);
        if (std::none_of(valid, valid + kPacket, [](int lane) { return lane != 0; })) continue;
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

// The packet's shadow rays and kernels a(w) K (0 for a vertex facing away,
// outside the light's beam, or not a receiver); marks in `valid` the rays to
// trace and returns the lit lanes and, as visible, those lit that need no
// ray: touching (nothing fits in between), in the clear, or too faint for
// their shadow to matter.
DirectLighting::Bits DirectLighting::shadowRays(size_t first, const Emitter &emitter, const glm::dvec3 &from,
                                                const glm::dvec3 &emitted, const Pass &pass, RTCRay16 &rays,
                                                int valid[kPacket], double kernel[kPacket]) const {
    double brightest[kPacket], reach[kPacket];
    const double offset = scene_.rayOffset();
    packetShadowRays(lanes_, first, from, epsilon2_, offset, emitted, rays, kernel, brightest, reach);
    const size_t count = scene_.vertexCount();
    Bits lanes;
    for (size_t lane = 0; lane < kPacket; ++lane) {
        valid[lane] = 0;
        if (kernel[lane] == 0.0) continue;
        const size_t v = first + lane;
        if (pass.receivers && (v >= count || !pass.receivers[v])) {
            kernel[lane] = 0.0;
            continue;
        }
        if (!emitter.isotropic()) {
            const double a = emitter.factor(glm::normalize(glm::dvec3(scene_.positions()[v]) - from));
            kernel[lane] *= a;
            brightest[lane] *= a;
            if (kernel[lane] == 0.0) continue;
        }
        lanes.lit |= uint64_t(1) << lane;
        if (pass.can_be_shadowed && reach[lane] > 2.0 * offset && brightest[lane] >= pass.negligible)
            valid[lane] = -1;
        else
            lanes.visible |= uint64_t(1) << lane;
    }
    return lanes;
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
        emitters_.emplace_back(light, l, pointsPerAxis(light), light.ies ? &scene_.iesProfile(light.ies, l) : nullptr,
                               ies_interpolation_);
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
            add(word, bits, kernel);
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
            tracePoint(row, lights, pass, [&](size_t word, const Bits &bits, const double *kernel) {
                addWordRadiance(lanes_, word * kWord, bits.visible, kernel, emitted, out.data() + word * kWord);
            });
        return;
    }
    std::vector<glm::dvec2> sums(scene_.vertexCount(), glm::dvec2(0.0));  // (T_v, its visible part)
    for (size_t row = first; row < end; ++row)
        tracePoint(row, lights, pass, [&](size_t word, const Bits &bits, const double *kernel) {
            for (uint64_t left = bits.lit; left; left &= left - 1) {
                const size_t bit = size_t(__builtin_ctzll(left));
                const bool visible = ((bits.visible >> bit) & 1) != 0;
                sums[word * kWord + bit] += glm::dvec2(kernel[bit], visible ? kernel[bit] : 0.0);
            }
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
    out.assign(words_ * kWord, glm::dvec3(0.0));  // whole words while the lanes add to it
    placeEmitters(lights);
    visible_.assign(points_.size() * words_, 0);
    lit_.assign(points_.size() * words_, 0);
    ratios_.assign(emitters_.size(), {});
    const double negligible = points_.empty() ? 0.0 : shadow_rays_.negligible / double(points_.size());
    const Pass pass{receivers ? receivers->data() : nullptr, true, negligible};
    for (size_t e = 0; e < emitters_.size(); ++e) radianceOf(e, lights, pass, out);
    out.resize(scene_.vertexCount());
}

void DirectLighting::gradient(const LightSet &lights, const std::vector<glm::dvec3> &dphi_dL,
                              std::vector<LightGradient> &out) const {
    if (accumulate_ == Precision::Float) accumulateGradient<float>(lights, dphi_dL, out);
    else accumulateGradient<double>(lights, dphi_dL, out);
}

template <typename Real>
void DirectLighting::accumulateGradient(const LightSet &lights, const std::vector<glm::dvec3> &dphi_dL,
                                        std::vector<LightGradient> &out) const {
    using Sums = LightSums<Real>;
    const GradientPass pass{lanes_, scene_.positions(), scene_.normals(), epsilon2_,
                            receiverWeights(scene_, dphi_dL, words_ * kWord)};
    out.assign(lights.size(), LightGradient{});
    for (size_t l = 0; l < points_.size(); ++l) {
        const Emitter &emitter = emitters_[points_[l].first];
        const size_t point = points_[l].second;
        const Light &light = lights[emitter.light()];
        const glm::dvec3 &from = emitter.point(point);
        const std::vector<ShadowRatio> *ratios = ratios_[points_[l].first].empty() ? nullptr : &ratios_[points_[l].first];
        // A deterministic reduction: the same split and join order for any
        // number of threads, so the same inputs give the same bits.
        const Sums sums = tbb::parallel_deterministic_reduce(
            tbb::blocked_range<size_t>(0, words_, kGrainWords), Sums{},
            [&](const tbb::blocked_range<size_t> &range, Sums partial) {
                for (size_t word = range.begin(); word != range.end(); ++word) {
                    const uint64_t visible = visible_[l * words_ + word], lit = lit_[l * words_ + word];
                    if (lit) partial += pass.wordSums(word, visible, lit, emitter, from, light.color, ratios);
                }
                return partial;
            },
            [](Sums a, const Sums &b) { return a += b; });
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
