#include "ray_tracer.h"

#include <atomic>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <string>

#include <glm/geometric.hpp>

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

std::vector<glm::vec3> orientedFaceNormals(const std::vector<glm::vec3> &positions,
                                           const std::vector<glm::uvec3> &triangles,
                                           const std::vector<glm::vec3> &normals) {
    std::vector<glm::vec3> out(triangles.size(), glm::vec3(0.0f));
    for (size_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec3 &tri = triangles[t];
        const glm::dvec3 a = positions[tri.x];
        glm::dvec3 face = glm::cross(glm::dvec3(positions[tri.y]) - a, glm::dvec3(positions[tri.z]) - a);
        const double length = glm::length(face);
        if (!(length > 0.0)) continue;
        if (glm::dot(face, glm::dvec3(normals[tri.x] + normals[tri.y] + normals[tri.z])) < 0.0) face = -face;
        out[t] = glm::vec3(face / length);
    }
    return out;
}

// Hands Embree's build progress to a BuildProgress. Embree calls its monitor
// from several build threads at once and cannot take an exception through
// its C frames, so: one report at a time (a thread that finds another one
// reporting skips its own, as progress is only a hint), at most one per
// percent, 0 and 1 told by commitScene itself; a throw from the caller is
// kept, turned into "stop", and rethrown once the commit has returned.
class BuildMonitor {
public:
    explicit BuildMonitor(const BuildProgress &progress) : progress_(progress) {}

    static bool report(void *self, double fraction) {
        return static_cast<BuildMonitor *>(self)->tell(fraction);
    }

    // The caller's throw, if it stopped the build.
    void rethrowIfStopped() const {
        if (stopped_) std::rethrow_exception(stopped_);
    }

private:
    bool tell(double fraction) {
        std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
        if (!lock.owns_lock()) return !stop_.load(std::memory_order_relaxed);
        if (stopped_) return false;
        if (fraction < next_ || fraction >= 1.0) return true;  // the ends are commitScene's
        next_ = fraction + 0.01;
        try {
            progress_(fraction);
            return true;
        } catch (...) {
            stopped_ = std::current_exception();
            stop_.store(true, std::memory_order_relaxed);
            return false;
        }
    }

    const BuildProgress &progress_;
    std::mutex mutex_;
    double next_ = 0.01;
    std::exception_ptr stopped_;
    std::atomic<bool> stop_{false};
};

// Commits the scene, its progress told to progress (when there is one).
void commitScene(RTCDevice device, RTCScene scene, const BuildProgress &progress) {
    if (!progress) {
        rtcCommitScene(scene);
        checkDevice(device, "building the BVH");
        return;
    }
    progress(0.0);
    BuildMonitor monitor(progress);
    rtcSetSceneProgressMonitorFunction(scene, &BuildMonitor::report, &monitor);
    rtcCommitScene(scene);
    rtcSetSceneProgressMonitorFunction(scene, nullptr, nullptr);
    monitor.rethrowIfStopped();
    checkDevice(device, "building the BVH");
    progress(1.0);
}

}  // namespace

RayTracer::RayTracer(const std::vector<glm::vec3> &positions,
                     const std::vector<glm::uvec3> &triangles, const std::vector<glm::vec3> &normals,
                     double near_distance, const BuildProgress &progress)
    : face_normals_(orientedFaceNormals(positions, triangles, normals)),
      near_distance_(float(near_distance)) {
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
        rtcSetGeometryUserData(geometry, this);
        rtcSetGeometryIntersectFilterFunction(geometry, &RayTracer::ignoreSurfaceLeftBehind);
        rtcSetGeometryOccludedFilterFunction(geometry, &RayTracer::ignoreSurfaceLeftBehind);
        rtcCommitGeometry(geometry);
        rtcAttachGeometry(scene_, geometry);
        rtcReleaseGeometry(geometry);
        commitScene(device_, scene_, progress);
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

// Embree calls this for every hit it finds, with the ray's tfar at the hit.
void RayTracer::ignoreSurfaceLeftBehind(const RTCFilterFunctionNArguments *args) {
    const auto *self = static_cast<const RayTracer *>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const glm::vec3 d(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                          RTCRayN_dir_z(args->ray, args->N, i));
        if (RTCRayN_tfar(args->ray, args->N, i) * glm::length(d) >= self->near_distance_) continue;
        const glm::vec3 &front = self->face_normals_[RTCHitN_primID(args->hit, args->N, i)];
        if (glm::dot(front, d) > 0.0f) args->valid[i] = 0;  // arrives at its back: leaving it
    }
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

