#include "radiance/source_average.h"

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "geometry.h"
#include "radiance/transport.h"

namespace lightopt {

namespace {

constexpr size_t kGrain = 4096;
// Directions of the covered test per point (transport.h's coveredVertices):
// fewer than the transport's 16, as there are more points than vertices.
constexpr int kCoveredRays = 4;

double triangleArea(const Geometry &geometry, uint32_t t) {
    const glm::uvec3 &tri = geometry.triangles()[t];
    const glm::dvec3 a = geometry.positions()[tri.x], b = geometry.positions()[tri.y], c = geometry.positions()[tri.z];
    return 0.5 * glm::length(glm::cross(b - a, c - a));
}

template <typename Body>
void forEach(size_t begin, size_t end, const Body &body) {
    tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, kGrain), [&](const auto &range) {
        for (size_t i = range.begin(); i != range.end(); ++i) body(i);
    });
}

// The vertices, then one point per triangle at its centroid, its normal and
// albedo the corners' mean; the geometry holds the mesh's own triangles, so
// shadow rays meet the same surfaces.
std::shared_ptr<const TargetSampling> withCentroids(const Geometry &geometry) {
    auto out = std::make_shared<TargetSampling>(vertexSamples(geometry));
    for (uint32_t t = 0; t < geometry.triangleCount(); ++t) {
        out->corners.push_back(geometry.triangles()[t]);
        out->barycentric.push_back(glm::vec3(1.0f / 3.0f));
        out->triangle.push_back(t);
    }
    auto blend = [&](const std::vector<glm::vec3> &values) { return out->interpolate(&values[0].x, 3); };
    const std::vector<float> positions = blend(geometry.positions()), normals = blend(geometry.normals()),
                             albedo = blend(geometry.albedo());
    GeometryArrays arrays;
    arrays.vertex_count = out->corners.size();
    arrays.positions = positions.data();
    arrays.normals = normals.data();
    arrays.albedo = albedo.data();
    arrays.triangle_count = geometry.triangleCount();
    arrays.triangles = &geometry.triangles()[0].x;
    out->geometry = std::make_shared<const Geometry>(arrays);
    return out;
}

}  // namespace

// Per triangle of area A: A/12 to each corner's own light, A/4 to each
// corner from the centroid, of D_w = the sum over w's triangles, less what
// is covered.
SourceAverage::SourceAverage(const Geometry &geometry) : points_(withCentroids(geometry)) {
    const size_t n = geometry.vertexCount(), count = points_->corners.size();
    const std::vector<uint8_t> covered = coveredVertices(*points_->geometry, kCoveredRays);
    std::vector<double> own(n, 0.0), total(n, 0.0);
    first_.assign(n + 1, 0);
    std::vector<double> area(count, 0.0);  // per centroid: its triangle's, 0 when covered
    for (size_t p = n; p < count; ++p) {
        const double triangle = triangleArea(geometry, points_->triangle[p]);
        if (!covered[p]) area[p] = triangle;
        for (int k = 0; k < 3; ++k) {
            const uint32_t w = points_->corners[p][k];
            if (!covered[w]) own[w] += triangle / 12.0;
            if (area[p] > 0.0) {
                total[w] += area[p] / 4.0;
                ++first_[w + 1];
            }
        }
    }
    self_.resize(n);
    for (size_t w = 0; w < n; ++w) {
        total[w] += own[w];
        self_[w] = total[w] > 0.0 ? own[w] / total[w] : 1.0;  // nothing around: its own light
        first_[w + 1] += first_[w];
    }
    share_.assign(count, glm::dvec3(0.0));
    around_.resize(first_[n]);
    std::vector<size_t> next(first_.begin(), first_.end() - 1);
    for (size_t p = n; p < count; ++p) {
        if (!(area[p] > 0.0)) continue;  // zero-area or covered: read by no average
        for (int k = 0; k < 3; ++k) {
            const uint32_t w = points_->corners[p][k];
            share_[p][k] = area[p] / 4.0 / total[w];
            around_[next[w]++] = {uint32_t(p), share_[p][k]};
        }
    }
}

std::vector<glm::dvec3> SourceAverage::average(const std::vector<glm::dvec3> &vertex_direct,
                                               const std::vector<glm::dvec3> &point_direct) const {
    std::vector<glm::dvec3> s(vertexCount());
    forEach(0, vertexCount(), [&](size_t w) {
        glm::dvec3 sum = self_[w] * vertex_direct[w];
        for (size_t i = first_[w]; i < first_[w + 1]; ++i) sum += around_[i].weight * point_direct[around_[i].point];
        s[w] = sum;
    });
    return s;
}

void SourceAverage::pullBack(const std::vector<glm::dvec3> &ds, std::vector<glm::dvec3> &vertex_dphi,
                             std::vector<glm::dvec3> &point_dphi) const {
    const size_t n = vertexCount();
    for (size_t w = 0; w < n; ++w) vertex_dphi[w] += self_[w] * ds[w];
    point_dphi.assign(share_.size(), glm::dvec3(0.0));
    forEach(n, share_.size(), [&](size_t p) {
        glm::dvec3 sum(0.0);
        for (int k = 0; k < 3; ++k) sum += share_[p][k] * ds[points_->corners[p][k]];
        point_dphi[p] = sum;
    });
}

std::vector<uint8_t> SourceAverage::pointsOf(const std::vector<uint8_t> &vertices) const {
    std::vector<uint8_t> out(share_.size(), 0);
    for (size_t w = 0; w < vertexCount(); ++w)
        if (vertices[w])
            for (size_t i = first_[w]; i < first_[w + 1]; ++i) out[around_[i].point] = 1;
    return out;
}

std::shared_ptr<const SourceAverage> SourceAverageCache::get(const Geometry &geometry) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!kept_) kept_ = std::make_shared<const SourceAverage>(geometry);
    return kept_;
}

}  // namespace lightopt
