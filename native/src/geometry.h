// The geometry of a scene: positions, normals, albedo and triangles, and all
// that depends on them alone: vertex areas, bounds, the scale that ray
// offsets follow, the Embree BVH and the indirect-light transport. The
// lighting goal (target and weight, scene.h) is apart, so that a goal can
// change without tracing anything again: a geometry is built once and
// shared, read-only, by every scene, run and search on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "radiance/source_average.h"
#include "radiance/transport_cache.h"
#include "ray_tracer.h"
#include "target_samples.h"

namespace lightopt {

// Caller-owned input arrays of a geometry. normals may be null; the others
// must hold vertex_count (or triangle_count) entries.
struct GeometryArrays {
    size_t vertex_count = 0;
    const float *positions = nullptr;  // xyz
    const float *normals = nullptr;    // xyz, optional
    const float *albedo = nullptr;     // rgb in [0, 1]
    size_t triangle_count = 0;
    const uint32_t *triangles = nullptr;  // vertex index triples
};

// Throws Error naming the array, the element and the value of the first
// problem found. Zero-area triangles and zero-length normals are allowed.
void validateGeometryArrays(const GeometryArrays &arrays);

struct Bounds {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    double diagonal() const;
    bool contains(const glm::dvec3 &p, double margin) const;
};

class Geometry {
public:
    // Validates, copies, builds the BVH; progress hears how much of the BVH
    // is built and may throw to stop (the BVH is nearly all of the time).
    explicit Geometry(const GeometryArrays &arrays, const BuildProgress &progress = {});

    size_t vertexCount() const { return positions_.size(); }
    size_t triangleCount() const { return triangles_.size(); }

    const std::vector<glm::vec3> &positions() const { return positions_; }
    const std::vector<glm::vec3> &normals() const { return normals_; }  // unit or zero
    const std::vector<glm::vec3> &albedo() const { return albedo_; }
    const std::vector<double> &area() const { return area_; }  // 1/3 of adjacent triangles
    const std::vector<glm::uvec3> &triangles() const { return triangles_; }

    const Bounds &bounds() const { return bounds_; }
    // A length that grows with the scene (its bounding-box diagonal): every
    // tolerance in space is a fraction of it, so millimetre and kilometre
    // models behave alike.
    double lengthScale() const { return length_scale_; }
    // How far shadow rays start off the surface: scene-relative, and never
    // below what float coordinates this far from the origin can resolve.
    double rayOffset() const { return ray_offset_; }
    // How near a ray's origin the ray tracer passes over the back of a
    // surface (ray_tracer.h): two ray offsets, so that a ray leaving a
    // concave edge is not stopped by the other face.
    double nearDistance() const { return 2.0 * ray_offset_; }

    const RayTracer &rays() const { return *rays_; }
    // The transport operator, traced on first use and kept (thread-safe).
    TransportCache &transports() const { return transports_; }
    // Its refinement into target samples, made on first use and kept.
    TargetSamplingCache &samplings() const { return samplings_; }
    // Its source average for the indirect light, made on first use and kept.
    SourceAverageCache &sourceAverages() const { return source_averages_; }

private:
    void deriveNormals(const float *normals);
    void deriveAreasAndBounds();

    std::vector<glm::vec3> positions_, normals_, albedo_;
    std::vector<double> area_;
    std::vector<glm::uvec3> triangles_;
    Bounds bounds_;
    double length_scale_ = 1.0;
    double ray_offset_ = 0.0;
    std::unique_ptr<RayTracer> rays_;
    mutable TransportCache transports_;
    mutable TargetSamplingCache samplings_;
    mutable SourceAverageCache source_averages_;
};

}  // namespace lightopt
