// Targets independent of topology: the goal, the radiance and everything the
// objective weighs live on sample points spread over the surfaces at a chosen
// spacing (the option targets.spacing), not on the mesh's vertices, so a
// painted spot on a four-vertex wall can be expressed and met.
//
// The samples are the vertices of a refinement of the mesh: every triangle
// whose longest edge exceeds the spacing is cut into n^2 congruent triangles,
// n = ceil(longest edge / spacing), so no sub-triangle's edge is longer than
// the spacing. A sample's position, normal, albedo, target and weight are the
// barycentric blend of its triangle's vertices (a painted vertex attribute,
// interpolated); the mesh's own vertices come first and keep their indices,
// so a result maps back to them as the first vertex_count samples.
//
// Why a refinement rather than points strewn inside the triangles: the
// samples stay vertices of triangles, so everything built on vertices works
// on them unchanged, the direct light's kernel (radiance/direct.cpp), the
// indirect transport (whose rays blend the vertices of the triangle they hit:
// radiance/transport.h), candidates, free space; the sample area is the 1/3
// of its sub-triangles that vertex areas already are. The BVH holds the same
// surfaces, cut finer. It is deterministic with no seed: the same mesh and
// spacing give the same samples (a regular grid per triangle rather than
// seeded stratified points: no seed to keep, and a flat face cut this way
// is the subdivided mesh an artist would make). Every triangle is refined,
// weighted or not: unweighted surfaces carry indirect light to the weighted
// ones (a four-vertex wall bounces only what its corners receive), and a
// sampling of the geometry alone is kept with it, so a new goal refines and
// traces nothing again. Edges shared by triangles cut with different
// n meet in T-junctions; their points lie on the neighbour's edge, so the
// surfaces are the same to float rounding.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <glm/vec3.hpp>

namespace lightopt {

class Geometry;
class Scene;

// The most samples a refinement may make: the vertex limit of a scene file
// (io/input_limits.h), so a sampled scene is one the solver can hold.
inline constexpr size_t kMaxTargetSamples = size_t(1) << 24;

// Where each sample lies on the input mesh.
struct TargetSampling {
    std::shared_ptr<const Geometry> geometry;  // the refined mesh; its vertices are the samples
    // Per sample: the input vertices it blends and their barycentric weights
    // (an input vertex: itself with weight 1).
    std::vector<glm::uvec3> corners;
    std::vector<glm::vec3> barycentric;
    // Per sample: the input triangle it lies in (for an input vertex: the
    // first triangle holding it; kNoTriangle when none does).
    std::vector<uint32_t> triangle;
    static constexpr uint32_t kNoTriangle = 0xFFFFFFFFu;

    // The input vertex nearest to sample s (itself for an input vertex): the
    // corner with the largest barycentric weight.
    uint32_t inputVertex(uint32_t s) const;
    // Blends a per-vertex attribute of the input (3 floats or 1 per vertex).
    std::vector<float> interpolate(const float *values, int components) const;
};

// The input vertices alone as samples (what spacing 0 means), each at its
// corner of the first triangle holding it; no refined geometry.
TargetSampling vertexSamples(const Geometry &geometry);
// Refines geometry at the spacing (> 0, in scene units). Throws Error when the
// spacing would make more than kMaxTargetSamples samples, naming both.
TargetSampling sampleTargets(const Geometry &geometry, double spacing);
// Cuts every triangle of geometry `cuts` times per edge (>= 1), whatever its
// size: the points the indirect light's last gather reads (transport.h).
TargetSampling cutTriangles(const Geometry &geometry, size_t cuts);

// The sampling of one geometry at the spacing last asked for, made on first
// use and kept, with the transport its refined mesh traces (a second run on
// the same geometry refines and traces nothing again).
class TargetSamplingCache {
public:
    std::shared_ptr<const TargetSampling> get(const Geometry &geometry, double spacing);

private:
    std::mutex mutex_;
    double spacing_ = 0.0;
    std::shared_ptr<const TargetSampling> kept_;
};

// The scene the objective works on for targets.spacing = spacing: a copy of
// scene for 0 (sampling null), else its goal blended onto the samples of its
// geometry, with the sampling that maps them back.
struct Receivers {
    std::unique_ptr<Scene> scene;
    std::shared_ptr<const TargetSampling> sampling;
};
Receivers receiverScene(const Scene &scene, double spacing);

}  // namespace lightopt
