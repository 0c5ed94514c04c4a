// The scene: per-vertex arrays (position, normal, albedo, target radiance,
// weight), triangles, and what is derived from them once: unit normals,
// vertex areas, bounds, the scale that ray offsets follow, and the Embree BVH.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "ray_tracer.h"

namespace lightopt {

// Caller-owned input arrays, as they arrive through the C ABI or a reader.
// normals may be null; everything else must hold vertex_count (or
// triangle_count) entries.
struct MeshArrays {
    size_t vertex_count = 0;
    const float *positions = nullptr;  // xyz
    const float *normals = nullptr;    // xyz, optional
    const float *albedo = nullptr;     // rgb in [0, 1]
    const float *target = nullptr;     // rgb radiance >= 0
    const float *weight = nullptr;     // >= 0
    size_t triangle_count = 0;
    const uint32_t *triangles = nullptr;  // vertex index triples
};

// Arrays of that layout owned in vectors, as a reader or a test builds them.
struct MeshVectors {
    std::vector<float> positions, normals, albedo, target, weight;  // normals may be empty
    std::vector<uint32_t> triangles;

    size_t vertexCount() const { return positions.size() / 3; }
    MeshArrays arrays() const;
};

// A scene farther from the origin than this many times its size (its
// bounding box's diagonal) is refused: float positions there are more than
// 2^-10 of the size apart. A geo-referenced model 5e6 m out lost 17% of its
// objective to rounding, one at 1e14 m all of it; the same room scaled up
// keeps its precision and is fine.
inline constexpr double kMaxOffsetToSize = 8192.0;

// Throws Error naming the array, the element and the value of the first
// problem found (Error::vertex() says which vertex, where it is one).
// Zero-area triangles and zero-length normals are allowed.
void validateMeshArrays(const MeshArrays &mesh);

struct Bounds {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    double diagonal() const;
    bool contains(const glm::dvec3 &p, double margin) const;
};

class Scene {
public:
    explicit Scene(const MeshArrays &mesh);  // validates, then copies

    size_t vertexCount() const { return positions_.size(); }
    size_t triangleCount() const { return triangles_.size(); }

    const std::vector<glm::vec3> &positions() const { return positions_; }
    const std::vector<glm::vec3> &normals() const { return normals_; }  // unit or zero
    const std::vector<glm::vec3> &albedo() const { return albedo_; }
    const std::vector<glm::vec3> &target() const { return target_; }
    const std::vector<float> &weight() const { return weight_; }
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

    const RayTracer &rays() const { return *rays_; }

private:
    void deriveNormals(const float *normals);
    void deriveAreasAndBounds();

    std::vector<glm::vec3> positions_, normals_, albedo_, target_;
    std::vector<float> weight_;
    std::vector<double> area_;
    std::vector<glm::uvec3> triangles_;
    Bounds bounds_;
    double length_scale_ = 1.0;
    double ray_offset_ = 0.0;
    std::unique_ptr<RayTracer> rays_;
};

}  // namespace lightopt
