// The scene: a geometry (geometry.h: positions, normals, albedo, triangles,
// with their BVH and transport) and the lighting goal on it, the target
// radiance and the weight of every vertex. Scenes on one geometry share it:
// a new goal, or a copy of the scene for a run, traces nothing again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry.h"
#include "mounting.h"

namespace lightopt {

class IesProfile;  // radiance/lights/ies.h

// Caller-owned input arrays, as they arrive through the C ABI or a reader:
// a geometry's arrays and the goal's, target and weight.
struct MeshArrays : GeometryArrays {
    const float *target = nullptr;  // rgb radiance >= 0
    const float *weight = nullptr;  // >= 0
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
// problem found: the geometry's arrays first, then the goal's
// (Error::vertex() says which vertex, where it is one). Zero-area triangles
// and zero-length normals are allowed.
void validateMeshArrays(const MeshArrays &mesh);
// target: 3 floats per vertex, weight 1; both must be given.
void validateGoalArrays(size_t vertex_count, const float *target, const float *weight);

class Scene {
public:
    explicit Scene(const MeshArrays &mesh);  // validates, then copies; its own geometry
    // A goal on a shared geometry; target and weight are validated and copied.
    Scene(std::shared_ptr<const Geometry> geometry, const float *target, const float *weight);

    // Replaces the goal (validated first: on error the old one stays).
    void setGoal(const float *target, const float *weight);
    // Where lights may go (mounting.h); empty: anywhere in free space.
    void setMounting(MountingGoal mounting) { mounting_ = std::move(mounting); }
    const MountingGoal &mounting() const { return mounting_; }

    const Geometry &geometry() const { return *geometry_; }
    const std::shared_ptr<const Geometry> &sharedGeometry() const { return geometry_; }

    size_t vertexCount() const { return geometry_->vertexCount(); }
    size_t triangleCount() const { return geometry_->triangleCount(); }

    const std::vector<glm::vec3> &positions() const { return geometry_->positions(); }
    const std::vector<glm::vec3> &normals() const { return geometry_->normals(); }  // unit or zero
    const std::vector<glm::vec3> &albedo() const { return geometry_->albedo(); }
    const std::vector<glm::vec3> &target() const { return target_; }
    const std::vector<float> &weight() const { return weight_; }
    const std::vector<double> &area() const { return geometry_->area(); }
    const std::vector<glm::uvec3> &triangles() const { return geometry_->triangles(); }

    const Bounds &bounds() const { return geometry_->bounds(); }
    double lengthScale() const { return geometry_->lengthScale(); }  // see Geometry
    double rayOffset() const { return geometry_->rayOffset(); }
    double nearDistance() const { return geometry_->nearDistance(); }
    const RayTracer &rays() const { return geometry_->rays(); }

    // The IES profiles lights refer to by number (Light::ies, 1-based);
    // kept with the goal, so a run's copy of the scene has them.
    uint32_t addIesProfile(std::shared_ptr<const IesProfile> profile);
    // Profile `number` of lights[light]; throws naming the light when the
    // scene has no such profile.
    const IesProfile &iesProfile(uint32_t number, size_t light) const;
    // The same profiles, by the same numbers, as other's.
    void shareIesProfiles(const Scene &other) { ies_profiles_ = other.ies_profiles_; }

private:
    std::shared_ptr<const Geometry> geometry_;
    std::vector<glm::vec3> target_;
    std::vector<float> weight_;
    std::vector<std::shared_ptr<const IesProfile>> ies_profiles_;
    MountingGoal mounting_;
};

}  // namespace lightopt
