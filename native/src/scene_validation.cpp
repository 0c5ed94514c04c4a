// Validation of the mesh arrays with messages that name the array, the
// element and the value, so a user can find the bad vertex in their model.
#include <algorithm>
#include <cmath>
#include <initializer_list>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "error.h"
#include "scene.h"

namespace lightopt {

namespace {

const char *const kXyz[3] = {"x", "y", "z"};
const char *const kRgb[3] = {"r", "g", "b"};

const char *describeNonFinite(float value) { return std::isnan(value) ? "NaN" : "infinite"; }

void requireFinite(const char *array, const float *values, size_t count,
                   const char *const *component_names) {
    for (size_t i = 0; i < count; ++i)
        for (int k = 0; k < 3; ++k) {
            const float v = values[3 * i + k];
            if (!std::isfinite(v))
                failAtVertex(LO_ERROR_INVALID_SCENE, i, array, "[", i, "].", component_names[k], " is ",
                             describeNonFinite(v));
        }
}

void requireTraceable(const float *positions, size_t count) {
    for (size_t i = 0; i < count; ++i)
        for (int k = 0; k < 3; ++k) {
            const float v = positions[3 * i + k];
            if (std::abs(double(v)) > kMaxTraceableCoordinate)
                failAtVertex(LO_ERROR_INVALID_SCENE, i, "positions[", i, "].", kXyz[k], " = ", v,
                             " m is farther than ", kMaxTraceableCoordinate,
                             " m from the origin, beyond what rays can be traced in");
        }
}

// Float positions are as precise relative to the scene's size at any scale,
// but not far from the origin: refused rather than recentred, since a
// caller's floats are rounded already and recentring would move every light
// and output the caller sees.
void requirePrecise(const float *positions, size_t count) {
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    size_t farthest = 0;
    int axis = 0;
    for (size_t i = 0; i < count; ++i)
        for (int k = 0; k < 3; ++k) {
            const double v = positions[3 * i + k];
            lo[k] = std::min(lo[k], v);
            hi[k] = std::max(hi[k], v);
            if (std::abs(v) > std::abs(double(positions[3 * farthest + axis]))) farthest = i, axis = k;
        }
    const double size = glm::length(hi - lo);
    const float v = positions[3 * farthest + axis];
    if (size > 0.0 && std::abs(double(v)) > kMaxOffsetToSize * size)
        failAtVertex(LO_ERROR_INVALID_SCENE, farthest, "positions[", farthest, "].", kXyz[axis], " = ", v,
                     " m is ", std::abs(double(v)) / size, " times the scene's size (", size,
                     " m) from the origin, where float positions are ",
                     std::nextafter(std::abs(v), INFINITY) - std::abs(v), " m apart; move the model near the origin");
}

void requireInRange(const char *array, const float *values, size_t count, float upper) {
    for (size_t i = 0; i < count; ++i)
        for (int k = 0; k < 3; ++k) {
            const float v = values[3 * i + k];
            if (!std::isfinite(v))
                failAtVertex(LO_ERROR_INVALID_SCENE, i, array, "[", i, "].", kRgb[k], " is ",
                             describeNonFinite(v));
            if (v < 0.0f)
                failAtVertex(LO_ERROR_INVALID_SCENE, i, array, "[", i, "].", kRgb[k], " = ", v,
                             " is negative");
            if (v > upper)
                failAtVertex(LO_ERROR_INVALID_SCENE, i, array, "[", i, "].", kRgb[k], " = ", v,
                             " is above ", upper, " (albedo is a reflectance in [0, 1])");
        }
}

void requireWeights(const float *weight, size_t count) {
    for (size_t i = 0; i < count; ++i) {
        const float w = weight[i];
        if (!std::isfinite(w))
            failAtVertex(LO_ERROR_INVALID_SCENE, i, "weight[", i, "] is ", describeNonFinite(w));
        if (w < 0.0f) failAtVertex(LO_ERROR_INVALID_SCENE, i, "weight[", i, "] = ", w, " is negative");
    }
}

void requireIndices(const uint32_t *triangles, size_t triangle_count, size_t vertex_count) {
    for (size_t t = 0; t < triangle_count; ++t)
        for (int k = 0; k < 3; ++k) {
            const uint32_t index = triangles[3 * t + k];
            if (index >= vertex_count)
                fail(LO_ERROR_INVALID_SCENE, "triangles[", t, "][", k, "] = ", index,
                     " is out of range: the scene has ", vertex_count, " vertices");
        }
}

struct NamedArray {
    const char *name;
    const void *data;
};

void requirePointers(std::initializer_list<NamedArray> arrays) {
    for (const NamedArray &array : arrays)
        if (array.data == nullptr) fail(LO_ERROR_INVALID_ARGUMENT, array.name, " is NULL");
}

}  // namespace

void validateGeometryArrays(const GeometryArrays &arrays) {
    if (arrays.vertex_count == 0) fail(LO_ERROR_INVALID_SCENE, "the scene has no vertices");
    if (arrays.triangle_count == 0) fail(LO_ERROR_INVALID_SCENE, "the scene has no triangles");
    if (arrays.vertex_count > UINT32_MAX)
        fail(LO_ERROR_INVALID_SCENE, "the scene has ", arrays.vertex_count,
             " vertices; at most 4294967295 are supported");
    // Embree numbers triangles with 32 bits; and 3 * triangle_count must
    // not wrap (2^62 triangles read the caller's memory out of bounds).
    if (arrays.triangle_count > UINT32_MAX)
        fail(LO_ERROR_INVALID_SCENE, "the scene has ", arrays.triangle_count,
             " triangles; at most 4294967295 are supported");
    requirePointers({{"positions", arrays.positions}, {"albedo", arrays.albedo},
                     {"triangles", arrays.triangles}});
    requireFinite("positions", arrays.positions, arrays.vertex_count, kXyz);
    requireTraceable(arrays.positions, arrays.vertex_count);
    requirePrecise(arrays.positions, arrays.vertex_count);
    if (arrays.normals) requireFinite("normals", arrays.normals, arrays.vertex_count, kXyz);
    requireInRange("albedo", arrays.albedo, arrays.vertex_count, 1.0f);
    requireIndices(arrays.triangles, arrays.triangle_count, arrays.vertex_count);
}

void validateGoalArrays(size_t vertex_count, const float *target, const float *weight) {
    requirePointers({{"target", target}, {"weight", weight}});
    requireInRange("target", target, vertex_count, INFINITY);
    requireWeights(weight, vertex_count);
}

}  // namespace lightopt
