// The vertex-to-vertex transport operator T of diffuse interreflection,
// built once per geometry (kept in its TransportCache) and independent of the
// lights and of the goal.
//
// Row v of T estimates what vertex v gathers from the rest of the scene: N
// cosine-weighted directions over v's hemisphere, each traced to its closest
// hit; a hit's radiance is the barycentric blend of its triangle's vertex
// radiances. With cosine-weighted sampling the Lambertian estimator is
//
//   L_ind_v = rho_v * (1/N) sum_i L(hit_i),   L(hit) = sum_w beta_w L_w,
//
// beta_w the barycentric weight of vertex w at the hit. Each sample gives
// its 1/N to ONE vertex of the hit triangle, vertex w picked with
// probability beta_w (a hash of the vertex and the sample decides): the same
// operator on average with a third of the entries. Measured on a furnished
// room against 4096 samples, 256 such samples per vertex err less (0.62%)
// than 128 spread over all three vertices (0.85%) while storing fewer
// entries (197 against 288 per vertex): entries, not rays, cost memory and
// time per evaluation. Every row sums to the fraction of v's rays that reach
// a lit side of a surface, at most 1.
//
// Two estimates are kept (radiance/indirect.h says how they are used): the
// gather, with many directions, for the last bounce into each vertex, and
// the bounce, with few, for the bounces before it. The bounce's rows of the
// vertices on a concave edge (a wall's vertex at the floor, a table leg's at
// the floor, a room's corner) take more directions (indirect.edge_samples):
// such a vertex meets the other face at its own position with half its rays,
// so a hit there reads the vertex across the edge alone, not a blend of many,
// and the few directions' noise of both rows is not averaged away; the two
// feed each other bounce after bounce. Measured against Cycles on the
// furnished room (docs/RESULTS.md): with 16 directions there, a corner
// vertex came out 54% too bright and such vertices held the 99th percentile
// at 10.9% to 12.0%; with 128 at the edges alone it falls to 7.9% to 10.4%
// (lamp heights alike) at 1.07 times the time per evaluation (128
// everywhere: 7.4% to 9.0%, with eight times the bounce's directions).
//
// The gather's points (indirect.gather_cuts = n > 1): the gather is traced
// on the mesh with every triangle cut n times per edge (target_samples.h's
// refinement: the mesh's vertices first, then the new points), so a hit
// blends the radiance of points n times closer together than the vertices.
// Its rows are the mesh's vertices, its columns every point; the bounce stays
// on the mesh. Why: the light a gather hit reads is mostly direct light, and
// direct light is sharp (shadow edges, the hot spot under a lamp near a
// ceiling), so a blend of the vertices' values across a triangle misses it.
// Measured against Cycles on the furnished L-shaped room of compare_cycles.py
// (0.25 m cells, docs/RESULTS.md): the gather's own sampling noise comes
// first; with 1024 directions the vertices alone level off at 3.7% RMS
// (p99 10.9%) and points of 2 cuts bring 3.4% (9.6%), but with 128 they make
// the p99 worse (18% to 30%): a hot spot, once resolved, is met by too few
// directions. Hence the option, off (1) by default. The points' direct light
// costs one shadow ray per light each.
//
// Choices, and why:
//  - Directions come from a fixed, stratified sequence (a Fibonacci lattice
//    shifted per vertex by a hash of its index, mapped to the cosine-weighted
//    hemisphere): deterministic, and less noisy than independent directions
//    (on a furnished room, 128 + 16 directions err by 0.95% on average against
//    2.3% with independent ones).
//  - A ray that reaches the back of a surface is blocked and brings nothing:
//    vertex radiance is the light leaving the side a surface's normals point
//    to, and the direct model lights no back side either, so the back of a
//    wall or the inside of a closed object is dark. A ray that escapes sees a
//    black world.
//  - Rows of black vertices (albedo 0 in every channel) or vertices without a
//    normal stay empty: they reflect nothing, so rho T is the same without them.
//  - The gather is traced only for the rows asked for (the weighted
//    vertices: the last bounce into any other vertex is never read by the
//    objective), the bounce for every row, as its light reaches the weighted
//    vertices from anywhere. A row the gather leaves out gathers nothing. On
//    a production floor (bench_scale) about 5% of the vertices are weighted,
//    and the gather, 88% of the operator with every row, falls to a tenth.
//    Asked for more rows later (another goal on the same geometry, radiance
//    for every vertex), the gather is extended: its traced rows and the
//    bounce are kept, only the new rows are traced.
//  - Each estimate is stored twice, as Eigen row-major sparse matrices of T
//    and of T^T: the forward pass gathers rows of T, the adjoint pass rows of
//    T^T, so both are parallel over rows, need no atomics, and give the same
//    bits for any number of threads. Values are float (multiples of 1/N),
//    sums are double.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/SparseCore>
#include <glm/vec3.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "geometry.h"
#include "radiance/transport_cache.h"
#include "target_samples.h"

namespace lightopt {

// One estimate of T, with `samples` directions per vertex, for the flagged
// rows (the others empty). kept, when given, is an estimate with the same
// samples whose rows are copied rather than traced again. progress is told
// the fraction of rows traced, on this thread, and may throw to stop.
// edge_samples, when above samples: the rows of the vertices on a concave
// edge are traced with that many directions (see Transport).
class TransportMatrix {
public:
    // covered (per vertex, may be null): the corners a hit's blend leaves
    // out (coveredVertices).
    TransportMatrix(const Geometry &geometry, int samples, RowSet rows = {}, const BuildProgress &progress = {},
                    const TransportMatrix *kept = nullptr, int edge_samples = 0,
                    const std::vector<uint8_t> *covered = nullptr);

    int samples() const { return samples_; }
    int edgeSamples() const { return edge_samples_; }
    size_t size() const { return size_t(forward_.rows()); }  // rows (= columns)
    // Whether every flagged row (every row, for an empty set) is traced.
    bool holds(const RowSet &rows) const;
    const RowSet &rows() const { return rows_; }
    size_t nonZeros() const { return size_t(forward_.nonZeros()); }
    size_t memoryBytes() const;  // of both matrices
    uint64_t raysTraced() const { return rays_traced_; }

    // Flags the columns of the flagged rows: the vertices they gather from.
    std::vector<uint8_t> columnsOf(const std::vector<uint8_t> &rows) const;

    // out = T x and out = T^T y (one RGB triple per vertex).
    void apply(const std::vector<glm::dvec3> &x, std::vector<glm::dvec3> &out) const;
    void applyTransposed(const std::vector<glm::dvec3> &y, std::vector<glm::dvec3> &out) const;
    // finish(v, (T x)_v) or finish(v, (T^T y)_v) for every row v, once each,
    // rows in parallel: what a bounce does with its row (reflect it, add it
    // up) happens in the same pass.
    template <typename Finish>
    void applyEach(const std::vector<glm::dvec3> &x, const Finish &finish) const {
        gatherEach(forward_, x, finish);
    }
    template <typename Finish>
    void applyTransposedEach(const std::vector<glm::dvec3> &y, const Finish &finish) const {
        gatherEach(transposed_, y, finish);
    }

private:
    using Matrix = Eigen::SparseMatrix<float, Eigen::RowMajor, int32_t>;
    // Rows per TBB task: a fixed split (rows are independent anyway).
    static constexpr size_t kGrainRows = 256;

    template <typename Finish>
    static void gatherEach(const Matrix &m, const std::vector<glm::dvec3> &x, const Finish &finish) {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(m.rows()), kGrainRows), [&](const auto &range) {
            for (size_t row = range.begin(); row != range.end(); ++row) {
                glm::dvec3 sum(0.0);
                for (Matrix::InnerIterator it(m, Eigen::Index(row)); it; ++it)
                    sum += double(it.value()) * x[size_t(it.index())];
                finish(row, sum);
            }
        });
    }

    bool traced(size_t row) const { return rows_.empty() || rows_[row]; }

    int samples_, edge_samples_;
    RowSet rows_;
    uint64_t rays_traced_ = 0;
    Matrix forward_;     // T
    Matrix transposed_;  // T^T, stored row-major as well
};

// Per vertex of geometry: whether it is covered, nearly all of `rays` of its
// directions (16 for the transport) meeting the back of a surface: it lies inside a solid, or under
// an object resting on its face (a pillar's top against the ceiling, a leg's
// top under a table top, a box on the floor), where no light arrives and no
// ray of another vertex reaches. A hit on a triangle with such a corner reads
// the triangle's other corners (their visible part is what the ray sees), so
// that the light around an object standing on a coarse floor is not blended
// with the dark vertex under it. Measured against Cycles on the furnished room
// (docs/RESULTS.md): the pillar's sides at the ceiling and the table's
// underside at its legs came out 15-24% too dark without it.
std::vector<uint8_t> coveredVertices(const Geometry &geometry, int rays = 16);

struct Transport {
    // The gather for gather_rows, the bounce for every row. bounce_samples >=
    // gather_samples and gather_cuts 1: one estimate, of every row, serves
    // both. gather_cuts > 1: the gather reads points() (see above).
    // edge_samples: the bounce's directions at the vertices on a concave
    // edge (at most gather_samples; none above bounce_samples: none).
    Transport(const Geometry &geometry, int gather_samples, int bounce_samples, const RowSet &gather_rows = {},
              const BuildProgress &progress = {}, int gather_cuts = 1, int edge_samples = 0);
    // kept's operator with the gather extended to gather_rows as well: kept's
    // bounce is shared, its gather rows copied, only the new rows traced.
    Transport(const Transport &kept, const Geometry &geometry, const RowSet &gather_rows,
              const BuildProgress &progress = {});

    const TransportMatrix &gather() const { return gather_; }
    const TransportMatrix &bounce() const { return bounce_ ? *bounce_ : gather_; }
    // The points the gather reads, the mesh's vertices first (null: the
    // vertices alone, and the gather is a matrix of the vertices).
    const TargetSampling *points() const { return points_.get(); }
    int gatherCuts() const { return gather_cuts_; }
    // Whether the gather holds these rows of the mesh (empty: every vertex).
    bool gathers(const RowSet &rows) const;
    size_t memoryBytes() const;
    uint64_t raysTraced() const;

private:
    // The covered flags the gather's picks read: the mesh's (none with gather
    // points, whose gather traces the cut mesh).
    const std::vector<uint8_t> *gatherCovered() const { return points_ ? nullptr : covered_.get(); }

    size_t vertices_;  // of the mesh
    int gather_cuts_;
    std::shared_ptr<const TargetSampling> points_;
    std::shared_ptr<const std::vector<uint8_t>> covered_;  // coveredVertices of the mesh
    TransportMatrix gather_;
    std::shared_ptr<const TransportMatrix> bounce_;  // null: the gather serves
};

}  // namespace lightopt
