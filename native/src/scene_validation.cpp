// Validation of the mesh arrays with messages that name the array, the
// element and the value, so a user can find the bad vertex in their model.
#include <cmath>
#include <initializer_list>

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
                fail(LO_ERROR_INVALID_SCENE, array, "[", i, "].", component_names[k], " is ",
                     describeNonFinite(v));
        }
}

void requireTraceable(const float *positions, size_t count) {
    for (size_t i = 0; i < count; ++i)
        for (int k = 0; k < 3; ++k) {
            const float v = positions[3 * i + k];
            if (std::abs(double(v)) > kMaxTraceableCoordinate)
                fail(LO_ERROR_INVALID_SCENE, "positions[", i, "].", kXyz[k], " = ", v, " m is farther than ",
                     kMaxTraceableCoordinate, " m from the origin, beyond what rays can be traced in");
        }
}

void requireInRange(const char *array, const float *values, size_t count, float upper) {
    for (size_t i = 0; i < count; ++i)
        for (int k = 0; k < 3; ++k) {
            const float v = values[3 * i + k];
            if (!std::isfinite(v))
                fail(LO_ERROR_INVALID_SCENE, array, "[", i, "].", kRgb[k], " is ",
                     describeNonFinite(v));
            if (v < 0.0f)
                fail(LO_ERROR_INVALID_SCENE, array, "[", i, "].", kRgb[k], " = ", v,
                     " is negative");
            if (v > upper)
                fail(LO_ERROR_INVALID_SCENE, array, "[", i, "].", kRgb[k], " = ", v,
                     " is above ", upper, " (albedo is a reflectance in [0, 1])");
        }
}

void requireWeights(const float *weight, size_t count) {
    for (size_t i = 0; i < count; ++i) {
        const float w = weight[i];
        if (!std::isfinite(w))
            fail(LO_ERROR_INVALID_SCENE, "weight[", i, "] is ", describeNonFinite(w));
        if (w < 0.0f) fail(LO_ERROR_INVALID_SCENE, "weight[", i, "] = ", w, " is negative");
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
    requirePointers({{"positions", arrays.positions}, {"albedo", arrays.albedo},
                     {"triangles", arrays.triangles}});
    requireFinite("positions", arrays.positions, arrays.vertex_count, kXyz);
    requireTraceable(arrays.positions, arrays.vertex_count);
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
