#include "geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace lightopt {

namespace {

std::vector<glm::vec3> copyVec3(const float *data, size_t count) {
    std::vector<glm::vec3> out(count);
    for (size_t i = 0; i < count; ++i) out[i] = {data[3 * i], data[3 * i + 1], data[3 * i + 2]};
    return out;
}

// Unnormalised face normal: its length is twice the triangle's area.
glm::dvec3 faceNormal(const std::vector<glm::vec3> &p, const glm::uvec3 &t) {
    const glm::dvec3 a = p[t.x], b = p[t.y], c = p[t.z];
    return glm::cross(b - a, c - a);
}

}  // namespace

double Bounds::diagonal() const { return glm::length(max - min); }

bool Bounds::contains(const glm::dvec3 &p, double margin) const {
    for (int k = 0; k < 3; ++k)
        if (p[k] < min[k] - margin || p[k] > max[k] + margin) return false;
    return true;
}

Geometry::Geometry(const GeometryArrays &arrays, const BuildProgress &progress) {
    validateGeometryArrays(arrays);
    const size_t n = arrays.vertex_count;
    positions_ = copyVec3(arrays.positions, n);
    albedo_ = copyVec3(arrays.albedo, n);
    triangles_.resize(arrays.triangle_count);
    for (size_t t = 0; t < arrays.triangle_count; ++t)
        triangles_[t] = {arrays.triangles[3 * t], arrays.triangles[3 * t + 1],
                         arrays.triangles[3 * t + 2]};
    deriveNormals(arrays.normals);
    deriveAreasAndBounds();
    rays_ = std::make_unique<RayTracer>(positions_, triangles_, normals_, nearDistance(), progress);
}

// Input normals are normalised. Where none was given, or one has zero length,
// the area-weighted mean of the adjacent face normals stands in. A vertex
// that touches no face with area keeps a zero normal: it receives no direct
// light, which is exact for a point without a surface.
void Geometry::deriveNormals(const float *normals) {
    const size_t n = positions_.size();
    std::vector<glm::dvec3> from_faces(n, glm::dvec3(0.0));
    for (const glm::uvec3 &t : triangles_) {
        const glm::dvec3 f = faceNormal(positions_, t);
        from_faces[t.x] += f;
        from_faces[t.y] += f;
        from_faces[t.z] += f;
    }
    normals_.assign(n, glm::vec3(0.0f));
    for (size_t i = 0; i < n; ++i) {
        glm::dvec3 candidate(0.0);
        if (normals) candidate = {normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]};
        if (!(glm::length(candidate) > 1e-12)) candidate = from_faces[i];
        const double length = glm::length(candidate);
        if (length > 0.0 && std::isfinite(length)) normals_[i] = glm::vec3(candidate / length);
    }
}

void Geometry::deriveAreasAndBounds() {
    area_.assign(positions_.size(), 0.0);
    for (const glm::uvec3 &t : triangles_) {
        const double third = 0.5 * glm::length(faceNormal(positions_, t)) / 3.0;
        area_[t.x] += third;
        area_[t.y] += third;
        area_[t.z] += third;
    }
    bounds_.min = bounds_.max = glm::dvec3(positions_[0]);
    double max_abs = 0.0;
    for (const glm::vec3 &p : positions_)
        for (int k = 0; k < 3; ++k) {
            bounds_.min[k] = std::min(bounds_.min[k], double(p[k]));
            bounds_.max[k] = std::max(bounds_.max[k], double(p[k]));
            max_abs = std::max(max_abs, std::abs(double(p[k])));
        }
    // A single point or a degenerate scene still needs a positive scale.
    length_scale_ = std::max(bounds_.diagonal(), std::max(max_abs, 1.0) * 1e-6);
    // 1e-5 of the scene keeps self-intersection away on curved meshes; 8 float
    // ulps of the largest coordinate keep it away far from the origin.
    ray_offset_ = std::max(1e-5 * length_scale_, 8.0 * 1.2e-7 * max_abs);
}

}  // namespace lightopt
