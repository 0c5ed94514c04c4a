// Geometry entry points: creation and the reference count (as Embree's
// rtcRetainScene / rtcReleaseScene).
#include <atomic>

#include "capi/handles.h"

using namespace lightopt;
using lightopt::capi::refuseNull;
using lightopt::capi::guarded;

namespace lightopt::capi {

GeometryReference referenceTo(std::shared_ptr<const Geometry> geometry) {
    auto handle = std::make_unique<lo_geometry>();
    handle->geometry = std::move(geometry);
    return GeometryReference(handle.release());
}

GeometryReference referenceTo(lo_geometry *handle) {
    lo_geometry_retain(handle);
    return GeometryReference(handle);
}

BuildProgress buildProgressOf(lo_build_progress_fn progress, void *user_data, const char *what) {
    if (!progress) return {};
    return [progress, user_data, what](double fraction) {
        if (progress(fraction, user_data))
            fail(LO_CANCELLED, "cancelled with ", int(100.0 * fraction), "% of ", what, " built; nothing was kept");
    };
}

}  // namespace lightopt::capi

extern "C" {

int lo_build_watch_progress(double fraction, void *watch) {
    auto *told = static_cast<lo_build_watch *>(watch);
    if (!told) return 0;
    std::atomic_ref<double>(told->fraction).store(fraction, std::memory_order_relaxed);
    return std::atomic_ref<int32_t>(told->cancel).load(std::memory_order_relaxed) != 0;
}

lo_status lo_geometry_create(lo_context *ctx, size_t vertex_count, const float *positions,
                             const float *normals, const float *albedo, size_t triangle_count,
                             const uint32_t *triangles, lo_geometry **out) {
    return lo_geometry_create_with_progress(ctx, vertex_count, positions, normals, albedo, triangle_count,
                                            triangles, nullptr, nullptr, out);
}

lo_status lo_geometry_create_with_progress(lo_context *ctx, size_t vertex_count, const float *positions,
                                           const float *normals, const float *albedo, size_t triangle_count,
                                           const uint32_t *triangles, lo_build_progress_fn progress,
                                           void *user_data, lo_geometry **out) {
    if (!ctx || !out) return refuseNull(__func__);
    *out = nullptr;
    return guarded(ctx, [&] {
        const BuildProgress told = capi::buildProgressOf(progress, user_data, "the geometry's BVH");
        const GeometryArrays arrays{vertex_count, positions, normals, albedo, triangle_count, triangles};
        *out = capi::referenceTo(std::make_shared<const Geometry>(arrays, told)).release();
    });
}

void lo_geometry_retain(lo_geometry *geometry) {
    if (geometry) geometry->references.fetch_add(1, std::memory_order_relaxed);
}

void lo_geometry_release(lo_geometry *geometry) {
    // acq_rel: whatever other holders wrote happens before the delete.
    if (geometry && geometry->references.fetch_sub(1, std::memory_order_acq_rel) == 1) delete geometry;
}

lo_status lo_geometry_counts(const lo_geometry *geometry, size_t *vertex_count, size_t *triangle_count) {
    if (!geometry) return refuseNull(__func__);
    if (vertex_count) *vertex_count = geometry->geometry->vertexCount();
    if (triangle_count) *triangle_count = geometry->geometry->triangleCount();
    return LO_OK;
}

}  // extern "C"
