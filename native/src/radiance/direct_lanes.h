// The direct light's inner loops, lane by lane over contiguous vertices
// (vertex_lanes.h): the shadow rays of one 16-wide packet and the gradient's
// sums over one 64-vertex visibility word. Plain loops without branches, so
// that the compiler computes several vertices at once; built twice, for
// AVX2 and for the baseline x86-64, and chosen when the library loads
// (GCC's and Clang's target_clones). Both builds sum in the same order and
// neither contracts a multiply and an add, so they give the same bits.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include "radiance/vertex_lanes.h"

namespace lightopt {

inline constexpr int kPacketLanes = 16;  // shadow rays per Embree packet
inline constexpr int kWordLanes = 64;    // vertices per visibility word

// Fills rays with the shadow rays of the 16 vertices from `first` to the
// point p: from each vertex lifted `offset` off its surface along its normal
// to p, ending `offset` short of it. kernel[i] gets the geometric kernel
// K = max(0, n.d) / (|d|^2 + eps2)^(3/2), d = p - x, of each; brightest[i]
// K times the largest channel of rho * emitted; reach[i] the ray's length.
// Masks, ids and flags are set; which lanes to trace is the caller's choice.
void packetShadowRays(const VertexLanes &vertices, size_t first, const glm::dvec3 &p, double eps2, double offset,
                      const glm::dvec3 &emitted, RTCRay16 &rays, double kernel[kPacketLanes],
                      double brightest[kPacketLanes], double reach[kPacketLanes]);

// Adds rho_v * emitted * kernel[i] to out[i] for each vertex i of the word
// from `first` that sees the point (bits); out: the word's 64 vertices.
void addWordRadiance(const VertexLanes &vertices, size_t first, uint64_t bits, const double kernel[kWordLanes],
                     const glm::dvec3 &emitted, glm::dvec3 *out);

// h_v = dphi/dL_v * rho_v / (4 pi^2) per channel, padded like the lanes.
using ReceiverWeights = std::array<std::vector<double>, 3>;

// The gradient's sums over the vertices of one word that see the point p of
// an isotropic light (bits: which): sum_v K h_v (per channel) and
// sum_v (h_v . c) dK/dp, dK/dp = n / s^(3/2) - 3 (n.d) d / s^(5/2).
struct IsotropicWordSums {
    glm::dvec3 channel{0.0};
    glm::dvec3 position{0.0};
};
IsotropicWordSums isotropicWordSums(const VertexLanes &vertices, const ReceiverWeights &h, size_t first, uint64_t bits,
                                    const glm::dvec3 &p, const glm::dvec3 &color, double eps2);

}  // namespace lightopt
