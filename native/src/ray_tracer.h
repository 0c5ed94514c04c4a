// The Embree BVH of a scene, built once, and the two queries the solver needs:
// 16-wide shadow-ray packets (direct light) and single closest-hit rays
// (candidate placement, indirect transport).
//
// Both ignore a hit on the back of a surface nearer to the ray's origin than
// near_distance: the ray starts on that surface and leaves it. Rays start a
// small offset along the vertex normal, and at a concave edge of a mesh whose
// faces do not share vertices (a room's floor against its wall, each its own
// grid) that origin still lies on the other face; without the rule, every
// ray out of the edge would hit it at t = 0 and the edge would be dark. A ray
// that enters a surface through its front, near or far, is blocked as ever,
// so a box standing on the floor still hides a light inside it.
#pragma once

#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include "build_progress.h"

namespace lightopt {

// Embree traces rays whose origin and direction components stay below
// 1.8e18 (and asserts or misses beyond). Scenes and lights are kept within
// this distance of the origin along each axis, which leaves room for the
// directions between them.
inline constexpr double kMaxTraceableCoordinate = 1e15;

struct Hit {
    bool found = false;
    float distance = 0.0f;  // in units of the direction's length
    uint32_t triangle = 0;
    float u = 0.0f, v = 0.0f;  // barycentrics of vertices 1 and 2
};

class RayTracer {
public:
    // normals: the vertex normals, which orient each face (front: the side
    // they point to; faces without any keep their winding's normal).
    // progress hears how much of the BVH is built (0 first, 1 last) and may
    // throw to stop the build; the throw leaves here.
    RayTracer(const std::vector<glm::vec3> &positions, const std::vector<glm::uvec3> &triangles,
              const std::vector<glm::vec3> &normals, double near_distance,
              const BuildProgress &progress = {});
    ~RayTracer();
    RayTracer(const RayTracer &) = delete;
    RayTracer &operator=(const RayTracer &) = delete;

    // Sets ray.tfar of each valid lane to -inf where the segment is blocked
    // (Embree's convention). Rays of one packet should share an end point.
    // valid and rays must be 64-byte aligned.
    void occluded16(const int valid[16], RTCRay16 &rays) const;

    Hit intersect(const glm::vec3 &origin, const glm::vec3 &direction, float t_near,
                  float t_far) const;

    // Unit normal of a triangle's front; zero for a triangle without area.
    const glm::vec3 &faceNormal(uint32_t triangle) const { return face_normals_[triangle]; }

private:
    static void ignoreSurfaceLeftBehind(const RTCFilterFunctionNArguments *args);

    std::vector<glm::vec3> face_normals_;
    float near_distance_ = 0.0f;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

}  // namespace lightopt
