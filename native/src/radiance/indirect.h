// Indirect diffuse light: interreflection between the scene's surfaces, up to
// B bounces, with the exact adjoint for the gradient.
//
//   L = L_direct + rho G sum_{b=0..B-1} (rho C)^b L_direct,
//
// G and C two estimates of the transport operator T (radiance/transport.h):
// G, the gather, with many directions per vertex, C, the bounce, with few;
// rho the per-vertex albedo (a diagonal, channel by channel). With C = G
// this is the plain series sum_{b=0..B} (rho T)^b L_direct. With a source
// average (radiance/source_average.h) the bounces start from s, the direct
// light averaged over each vertex's triangles, in place of L_direct:
// L = L_direct + rho G sum_b (rho C)^b s.
//
// Design choice: a precomputed sparse vertex-to-vertex operator rather than
// photons or paths traced per evaluation, because
//  - T does not depend on the lights, so it is traced once per scene and an
//    evaluation costs B sparse products instead of B ray passes;
//  - the model is linear in L_direct with fixed matrices, so the objective is
//    deterministic and noise-free (the same lights give the same bits), and
//    its adjoint, dphi/dL_direct = dphi/dL + sum_b (C^T rho)^b G^T rho dphi/dL,
//    is exact for the discrete model: one transposed pass per evaluation,
//    then the direct model's own exact chain rule (radiance/direct.h);
//  - radiance lives on vertices, so it is view-independent like the target.
// Why two estimates ("final gather", as in photon mapping): the light that
// reaches a vertex after several bounces is smooth, so the inner bounces
// need few directions; their noise, and the sharp detail of the direct
// light, is averaged away by the last gather into each vertex, the one that
// decides what the vertex shows. Most of the cost is the B - 1 inner
// bounces, so few directions there buy many bounces (docs/RESULTS.md).
// With gather points (radiance/transport.h), G reads x_P, per point: a vertex's
// own entry of w, or, for a new point p of triangle (a, b, c),
//
//   x_p = E_p + sum_k beta_pk (w - L_direct)_k,
//
// E_p the direct light at the point itself (what the objective's second
// direct model computes, there only) and the bounced part of w blended from
// the corners (smooth: the blend is good there). The adjoint splits the same
// way: G^T rho dphi/dL on a new point goes to its direct light E_p, and,
// spread by beta, into the bounces' chain, less the corners' direct light.
// What the model leaves out: light arriving between the sample directions
// (a fixed error per scene, falling as the samples grow) and bounces past B
// (whose size the effects plan bounds, see BounceBounds).
#pragma once

#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "radiance/source_average.h"
#include "radiance/transport.h"
#include "scene.h"

namespace lightopt {

class IndirectLighting {
public:
    // The last gather goes into gather_rows only (empty: every vertex):
    // whatever other rows the kept operator holds, the same goal gives the
    // same bits.
    // source: the bounces start from the direct light averaged over each
    // vertex's share of the surface (radiance/source_average.h); null: from
    // the direct light at the vertices.
    IndirectLighting(const Scene &scene, std::shared_ptr<const Transport> transport, int bounces,
                     RowSet gather_rows = {}, std::shared_ptr<const SourceAverage> source = nullptr);

    // radiance: L_direct in, L = L_direct + the B bounces out. point_direct:
    // with gather points, E_p of every point the gather reads (the vertices'
    // entries are not read).
    // source_direct, with a source average: the direct light at its points.
    void addBounces(std::vector<glm::dvec3> &radiance, const std::vector<glm::dvec3> &point_direct = {},
                    const std::vector<glm::dvec3> &source_direct = {}) const;
    // dphi: dphi/dL in, dphi/dL_direct out: the transpose of addBounces;
    // point_dphi, with gather points: dphi/dE_p out (0 on the vertices).
    // source_dphi, with a source average: dphi/dE at its points out.
    void pullBack(std::vector<glm::dvec3> &dphi, std::vector<glm::dvec3> *point_dphi = nullptr,
                  std::vector<glm::dvec3> *source_dphi = nullptr) const;
    const SourceAverage *source() const { return source_.get(); }
    // The vertices whose direct light reaches the flagged ones through the
    // bounces (the flagged included): the columns of the last gather's rows,
    // then of the bounces' rows, B - 1 times. The flagged vertices' total
    // radiance, and the gradient of anything of it, need the direct light of
    // these only, to the bit: every other entry multiplies a zero.
    std::vector<uint8_t> reaching(std::vector<uint8_t> flagged) const;
    // With gather points: the new points whose E_p the flagged vertices'
    // radiance reads (one flag per point; the vertices' never set).
    std::vector<uint8_t> pointsReaching(const std::vector<uint8_t> &flagged) const;
    bool gathersEveryRow() const { return gather_rows_.empty(); }

private:
    // The gather's columns of the flagged vertices (flags per vertex, or per
    // point with gather points).
    std::vector<uint8_t> gatherColumns(const std::vector<uint8_t> &flagged) const;
    // x_P from w (sum) and L_direct (above); w itself without gather points.
    std::vector<glm::dvec3> gatherInput(const std::vector<glm::dvec3> &sum, const std::vector<glm::dvec3> &direct,
                                        const std::vector<glm::dvec3> &point_direct) const;

    const Scene &scene_;
    std::shared_ptr<const Transport> transport_;
    std::shared_ptr<const SourceAverage> source_;
    int bounces_;
    RowSet gather_rows_;
};

// How much light each bounce can carry, whatever the lights. Bounce b
// (b >= 1) is the operator M_b = rho G (rho C)^(b-1). Neither matrix has a
// negative entry, so infinity norms are exact and cheap (one product with
// the vector of ones), and they are submultiplicative:
//
//   ||M_b||_inf <= g c_{b-1},   g = ||rho G||_inf,   c_j = ||(rho C)^j||_inf
//
// (per channel, c_0 = 1): bounce b adds at most g c_{b-1} times the
// brightest direct radiance to any vertex. The bound costs one product with
// G and a few with C, and is exact where every row of G and C sums alike
// (a closed room of one albedo).
struct BounceBounds {
    glm::dvec3 gather{0.0};          // g
    std::vector<glm::dvec3> bounce;  // c_0 .. c_{B+1}

    int bounces() const { return int(bounce.size()) - 2; }  // B
    // An upper bound on sum_{b > B} ||M_b|| (the largest channel): what the
    // bounces past B can add, as a fraction of the brightest direct radiance.
    // Infinite when the series may not converge.
    double tail() const;
    // An upper bound on sum_{b = 0..B} ||M_b|| (largest channel, M_0 = I):
    // how much an error in L_direct can grow through the B bounces.
    double gain() const;
    // The bound on ||M_b|| (largest channel): 1 for b = 0, g c_{b-1} after.
    double norm(int b) const;
};

// The fewest bounces B <= max_bounces whose tail() is at most tolerance (or
// max_bounces when none is), with the norms that show it. g is taken over
// gather_rows (empty: every row), the rows the objective reads.
BounceBounds boundBounces(const Scene &scene, const Transport &transport, int max_bounces,
                          double tolerance, const RowSet &gather_rows = {});

}  // namespace lightopt
