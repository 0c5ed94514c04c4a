#include "ray_tracer.h"

#include <cstring>
#include <limits>
#include <string>

#include "error.h"

namespace lightopt {

namespace {

void checkDevice(RTCDevice device, const char *what) {
    const RTCError code = rtcGetDeviceError(device);
    if (code == RTC_ERROR_NONE) return;
    if (code == RTC_ERROR_OUT_OF_MEMORY)
        fail(LO_ERROR_OUT_OF_MEMORY, "Embree ran out of memory while ", what);
    fail(LO_ERROR_INTERNAL, "Embree failed while ", what, " (error ", int(code), ")");
}

}  // namespace

RayTracer::RayTracer(const std::vector<glm::vec3> &positions,
                     const std::vector<glm::uvec3> &triangles) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) fail(LO_ERROR_INTERNAL, "Embree could not create a device");
    try {
        scene_ = rtcNewScene(device_);
        // Robust traversal: shadow rays must not leak through the shared edges
        // of a closed room. High quality: the BVH is built once and queried
        // millions of times.
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
        RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto *vertices = static_cast<float *>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
            positions.size()));
        auto *indices = static_cast<uint32_t *>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
            triangles.size()));
        checkDevice(device_, "allocating the geometry");
        std::memcpy(vertices, positions.data(), positions.size() * 3 * sizeof(float));
        std::memcpy(indices, triangles.data(), triangles.size() * 3 * sizeof(uint32_t));
        rtcCommitGeometry(geometry);
        rtcAttachGeometry(scene_, geometry);
        rtcReleaseGeometry(geometry);
        rtcCommitScene(scene_);
        checkDevice(device_, "building the BVH");
    } catch (...) {
        if (scene_) rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
        throw;
    }
}

RayTracer::~RayTracer() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
}

void RayTracer::occluded16(const int valid[16], RTCRay16 &rays) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcOccluded16(valid, scene_, &context, &rays);
}

Hit RayTracer::intersect(const glm::vec3 &origin, const glm::vec3 &direction, float t_near,
                         float t_far) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit query{};
    query.ray.org_x = origin.x;
    query.ray.org_y = origin.y;
    query.ray.org_z = origin.z;
    query.ray.dir_x = direction.x;
    query.ray.dir_y = direction.y;
    query.ray.dir_z = direction.z;
    query.ray.tnear = t_near;
    query.ray.tfar = t_far;
    query.ray.mask = 0xFFFFFFFFu;
    query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &query);
    Hit hit;
    if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    hit.found = true;
    hit.distance = query.ray.tfar;
    hit.triangle = query.hit.primID;
    hit.u = query.hit.u;
    hit.v = query.hit.v;
    return hit;
}

}  // namespace lightopt
