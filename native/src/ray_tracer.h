// The Embree BVH of a scene, built once, and the two queries the solver needs:
// 16-wide shadow-ray packets (direct light) and single closest-hit rays
// (candidate placement, indirect transport).
#pragma once

#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

namespace lightopt {

struct Hit {
    bool found = false;
    float distance = 0.0f;  // in units of the direction's length
    uint32_t triangle = 0;
    float u = 0.0f, v = 0.0f;  // barycentrics of vertices 1 and 2
};

class RayTracer {
public:
    RayTracer(const std::vector<glm::vec3> &positions, const std::vector<glm::uvec3> &triangles);
    ~RayTracer();
    RayTracer(const RayTracer &) = delete;
    RayTracer &operator=(const RayTracer &) = delete;

    // Sets ray.tfar of each valid lane to -inf where the segment is blocked
    // (Embree's convention). Rays of one packet should share an end point.
    // valid and rays must be 64-byte aligned.
    void occluded16(const int valid[16], RTCRay16 &rays) const;

    Hit intersect(const glm::vec3 &origin, const glm::vec3 &direction, float t_near,
                  float t_far) const;

private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

}  // namespace lightopt
