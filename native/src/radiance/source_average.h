// The direct light the indirect light starts from: each vertex's direct light
// averaged over its share of the surface, not read at the vertex alone.
//
// The transport (radiance/transport.h) blends the vertices' radiance across
// each triangle a ray hits, so the light it carries away from a surface is
// what the vertex values, spread linearly, hold. Direct light read at the
// vertices holds the wrong amount wherever it changes within a cell: a lamp
// right under a ceiling vertex puts its peak on that vertex and the blend
// spreads the peak over every triangle around it (the indirect light of a
// room comes out tens of percent too high); a lamp between vertices, or a
// shadow edge across a cell, is missed the other way. The average keeps the
// light the surface receives:
//
//   s_w = integral of phi_w E / integral of phi_w,
//
// phi_w the hat function of vertex w (the transport's blend), E the direct
// light: the lumped L2 projection of E onto the hat functions, so that
// sum_w s_w A_w is the surface's received light. Each triangle's part is
// integrated with its corners (weight A/12 each) and its centroid (3A/4),
// the rule exact for quadratics, so for phi_w times a direct light linear
// across the cell; per vertex this is
//
//   s_w = E_w / 4 + 3/4 (the area-weighted mean of E at its triangles' centroids),
//
// one more point per triangle than the vertices alone (a cut of every edge
// would take three). A covered point (transport.h's coveredVertices: under an
// object resting on the surface) counts for nothing: its area neither
// receives nor reflects light that a ray reads. A vertex's own radiance (what
// the objective weighs) stays its direct light at the vertex; only what the
// bounces start from changes. Linear in E, so the gradient is exact: its
// transpose hands each point its share of dphi/ds.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <glm/vec3.hpp>

#include "target_samples.h"

namespace lightopt {

class Geometry;

class SourceAverage {
public:
    explicit SourceAverage(const Geometry &geometry);

    // The points the direct light is read at: the vertices, then the
    // triangles' centroids (the geometry: the same surfaces).
    const TargetSampling &points() const { return *points_; }
    size_t vertexCount() const { return self_.size(); }

    // s from E: vertex_direct at the vertices, point_direct at the points
    // (entries of the vertices not read).
    std::vector<glm::dvec3> average(const std::vector<glm::dvec3> &vertex_direct,
                                    const std::vector<glm::dvec3> &point_direct) const;
    // The transpose: ds in; each vertex's share added to vertex_dphi, the
    // centroids' set in point_dphi (0 at the vertices).
    void pullBack(const std::vector<glm::dvec3> &ds, std::vector<glm::dvec3> &vertex_dphi,
                  std::vector<glm::dvec3> &point_dphi) const;
    // The centroids whose direct light the flagged vertices' averages read.
    std::vector<uint8_t> pointsOf(const std::vector<uint8_t> &vertices) const;

private:
    struct Share {
        uint32_t point;
        double weight;
    };
    std::shared_ptr<const TargetSampling> points_;
    std::vector<double> self_;       // per vertex: the weight of its own direct light
    std::vector<glm::dvec3> share_;  // per centroid: its weight in each corner's average
    std::vector<size_t> first_;      // per vertex (and one past): where its shares start in around_
    std::vector<Share> around_;      // the centroids each vertex's average reads
};

// The source average of one geometry, made on first use and kept (a second
// run or evaluation on the same geometry makes nothing again; thread-safe).
class SourceAverageCache {
public:
    std::shared_ptr<const SourceAverage> get(const Geometry &geometry);

private:
    std::mutex mutex_;
    std::shared_ptr<const SourceAverage> kept_;
};

}  // namespace lightopt
