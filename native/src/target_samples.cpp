#include "target_samples.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "error.h"
#include "geometry.h"
#include "scene.h"

namespace lightopt {

namespace {

// Cuts per edge of a triangle: its longest edge over the spacing, rounded up.
size_t cutsOf(const std::vector<glm::vec3> &p, const glm::uvec3 &t, double spacing) {
    const glm::dvec3 a = p[t.x], b = p[t.y], c = p[t.z];
    const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    return std::max<size_t>(1, size_t(std::ceil(longest / spacing - 1e-9)));
}

// New samples of a triangle cut n times per edge: the grid's (n+1)(n+2)/2
// points less its three corners.
size_t newSamples(size_t n) { return (n + 1) * (n + 2) / 2 - 3; }

// The refined mesh under construction: the input's vertices first, then the
// inner points of each cut triangle.
class Refinement {
public:
    explicit Refinement(const Geometry &geometry) : in_(geometry), out_(vertexSamples(geometry)) {}

    // Cuts triangle t n times per edge, point (i, j) at a + i/n (b - a) + j/n (c - a).
    void cut(uint32_t t, size_t n) {
        const glm::uvec3 &tri = in_.triangles()[t];
        if (n == 1) {
            triangles_.push_back(tri);
            return;
        }
        std::vector<uint32_t> index((n + 1) * (n + 2) / 2);
        auto at = [&](size_t i, size_t j) -> uint32_t & { return index[j * (2 * n + 3 - j) / 2 + i]; };
        for (size_t j = 0; j <= n; ++j)
            for (size_t i = 0; i + j <= n; ++i) {
                if (i == 0 && j == 0) at(i, j) = tri.x;
                else if (i == n) at(i, j) = tri.y;
                else if (j == n) at(i, j) = tri.z;
                else {
                    // Each weight from its own integer: none below 0 by rounding.
                    auto weight = [n](size_t k) { return float(double(k) / double(n)); };
                    at(i, j) = add(tri, {weight(n - i - j), weight(i), weight(j)}, t);
                }
            }
        for (size_t j = 0; j < n; ++j)
            for (size_t i = 0; i + j < n; ++i) {
                triangles_.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
                if (i + j + 1 < n) triangles_.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
            }
    }

    TargetSampling finish() {
        GeometryArrays arrays;
        const std::vector<float> positions = blend(in_.positions());
        std::vector<float> normals = blend(in_.normals());  // renormalised by the geometry
        const std::vector<float> albedo = blend(in_.albedo());
        std::vector<uint32_t> triangles;
        triangles.reserve(3 * triangles_.size());
        for (const glm::uvec3 &t : triangles_) triangles.insert(triangles.end(), {t.x, t.y, t.z});
        arrays.vertex_count = out_.corners.size();
        arrays.positions = positions.data();
        arrays.normals = normals.data();
        arrays.albedo = albedo.data();
        arrays.triangle_count = triangles_.size();
        arrays.triangles = triangles.data();
        out_.geometry = std::make_shared<const Geometry>(arrays);
        return std::move(out_);
    }

private:
    uint32_t add(const glm::uvec3 &corners, const glm::vec3 &weights, uint32_t triangle) {
        out_.corners.push_back(corners);
        out_.barycentric.push_back(weights);
        out_.triangle.push_back(triangle);
        return uint32_t(out_.corners.size() - 1);
    }

    std::vector<float> blend(const std::vector<glm::vec3> &values) const {
        return out_.interpolate(&values[0].x, 3);
    }

    const Geometry &in_;
    TargetSampling out_;
    std::vector<glm::uvec3> triangles_;
};

}  // namespace

std::vector<float> TargetSampling::interpolate(const float *values, int components) const {
    std::vector<float> out(corners.size() * size_t(components));
    for (size_t s = 0; s < corners.size(); ++s)
        for (int k = 0; k < components; ++k) {
            double sum = 0.0;
            for (int c = 0; c < 3; ++c)
                if (barycentric[s][c] != 0.0f)
                    sum += double(barycentric[s][c]) * values[size_t(components) * corners[s][c] + size_t(k)];
            out[size_t(components) * s + size_t(k)] = float(sum);
        }
    return out;
}

// An input vertex lies in the first triangle that holds it, at its corner
// (weight 1 there); one in no triangle blends itself alone.
TargetSampling vertexSamples(const Geometry &geometry) {
    const size_t count = geometry.vertexCount();
    TargetSampling out;
    out.corners.resize(count);
    for (uint32_t v = 0; v < count; ++v) out.corners[v] = {v, v, v};
    out.barycentric.assign(count, glm::vec3(1.0f, 0.0f, 0.0f));
    out.triangle.assign(count, TargetSampling::kNoTriangle);
    for (uint32_t t = 0; t < geometry.triangleCount(); ++t)
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = geometry.triangles()[t][k];
            if (out.triangle[v] != TargetSampling::kNoTriangle) continue;
            out.triangle[v] = t;
            out.corners[v] = geometry.triangles()[t];
            out.barycentric[v] = glm::vec3(0.0f);
            out.barycentric[v][k] = 1.0f;
        }
    return out;
}

TargetSampling sampleTargets(const Geometry &geometry, double spacing) {
    if (!(spacing > 0.0) || !std::isfinite(spacing))
        fail(LO_ERROR_INVALID_ARGUMENT, "targets.spacing = ", spacing, " must be a positive length");
    std::vector<size_t> cuts(geometry.triangleCount());
    size_t samples = geometry.vertexCount();
    for (size_t t = 0; t < cuts.size(); ++t) {
        cuts[t] = cutsOf(geometry.positions(), geometry.triangles()[t], spacing);
        // Counted before anything is allocated, without overflow.
        if (cuts[t] > (size_t(1) << 13) || (samples += newSamples(cuts[t])) > kMaxTargetSamples)
            fail(LO_ERROR_INVALID_ARGUMENT, "targets.spacing = ", spacing, " m would make more than ",
                 kMaxTargetSamples, " sample points (the vertex limit) on ", geometry.triangleCount(),
                 " triangles: raise the spacing, or 0 for the vertices");
    }
    Refinement refinement(geometry);
    for (size_t t = 0; t < cuts.size(); ++t) refinement.cut(uint32_t(t), cuts[t]);
    return refinement.finish();
}

TargetSampling cutTriangles(const Geometry &geometry, size_t cuts) {
    if (geometry.vertexCount() + geometry.triangleCount() * newSamples(cuts) > kMaxTargetSamples)
        fail(LO_ERROR_INVALID_ARGUMENT, "indirect.gather_cuts = ", cuts, " would make more than ",
             kMaxTargetSamples, " points on ", geometry.triangleCount(), " triangles: lower it");
    Refinement refinement(geometry);
    for (size_t t = 0; t < geometry.triangleCount(); ++t) refinement.cut(uint32_t(t), cuts);
    return refinement.finish();
}

std::shared_ptr<const TargetSampling> TargetSamplingCache::get(const Geometry &geometry, double spacing) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!kept_ || spacing_ != spacing) {
        kept_ = std::make_shared<const TargetSampling>(sampleTargets(geometry, spacing));
        spacing_ = spacing;
    }
    return kept_;
}

uint32_t TargetSampling::inputVertex(uint32_t s) const {
    const glm::vec3 &b = barycentric[s];
    return corners[s][b.x >= b.y && b.x >= b.z ? 0 : b.y >= b.z ? 1 : 2];
}

Receivers receiverScene(const Scene &scene, double spacing) {
    if (spacing == 0.0) return {std::make_unique<Scene>(scene), nullptr};
    auto sampling = scene.geometry().samplings().get(scene.geometry(), spacing);
    const std::vector<float> target = sampling->interpolate(&scene.target()[0].x, 3);
    const std::vector<float> weight = sampling->interpolate(scene.weight().data(), 1);
    return {std::make_unique<Scene>(sampling->geometry, target.data(), weight.data()), std::move(sampling)};
}

}  // namespace lightopt
