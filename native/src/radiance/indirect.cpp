#include "radiance/indirect.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include <glm/common.hpp>

namespace lightopt {

namespace {

double largestChannel(const glm::dvec3 &x) { return std::max({x.x, x.y, x.z}); }

// Over the flagged entries (every entry for an empty set; rows of the
// vertices, the entries of the gather's points past them unflagged).
glm::dvec3 largestEntry(const std::vector<glm::dvec3> &x, const RowSet &rows = {}) {
    glm::dvec3 largest(0.0);
    for (size_t v = 0; v < x.size(); ++v)
        if (rows.empty() || (v < rows.size() && rows[v])) largest = glm::max(largest, x[v]);
    return largest;
}

// out = rho M x for one estimate M of the transport operator (the rows past
// the vertices, the gather points', are empty and stay 0).
void reflect(const Scene &scene, const TransportMatrix &m, const std::vector<glm::dvec3> &x,
             std::vector<glm::dvec3> &out) {
    const auto &rho = scene.albedo();
    out.assign(x.size(), glm::dvec3(0.0));
    m.applyEach(x, [&](size_t v, const glm::dvec3 &gathered) {
        if (v < rho.size()) out[v] = glm::dvec3(rho[v]) * gathered;
    });
}

// Flags per vertex as flags per point of the gather (the new points unset).
std::vector<uint8_t> asPointFlags(const std::vector<uint8_t> &flagged, size_t points) {
    std::vector<uint8_t> out(flagged);
    out.resize(points, 0);
    return out;
}

// sum_{b > B} g c_{b-1} for one channel, from c_0 .. c_{B+1}: c_{B+i} <=
// c_B c_i, and grouping i = k K + r gives sum_i c_i <= (sum_{r < K} c_r) /
// (1 - c_K) for every K with c_K < 1; the best K is taken.
double channelTail(double g, const std::vector<double> &c) {
    const double last = c[c.size() - 2];  // c_B
    if (g == 0.0 || last == 0.0) return 0.0;
    double series = std::numeric_limits<double>::infinity(), head = 0.0;
    for (size_t k = 1; k < c.size(); ++k) {
        head += c[k - 1];
        if (c[k] < 1.0) series = std::min(series, head / (1.0 - c[k]));
    }
    return g * last * series;
}

}  // namespace

IndirectLighting::IndirectLighting(const Scene &scene, std::shared_ptr<const Transport> transport,
                                   int bounces, RowSet gather_rows, std::shared_ptr<const SourceAverage> source)
    : scene_(scene),
      transport_(std::move(transport)),
      source_(std::move(source)),
      bounces_(bounces),
      gather_rows_(std::move(gather_rows)) {}

std::vector<glm::dvec3> IndirectLighting::gatherInput(const std::vector<glm::dvec3> &sum,
                                                      const std::vector<glm::dvec3> &direct,
                                                      const std::vector<glm::dvec3> &point_direct) const {
    const TargetSampling *points = transport_->points();
    if (!points) return sum;
    std::vector<glm::dvec3> x(points->corners.size());
    std::copy(sum.begin(), sum.end(), x.begin());
    tbb::parallel_for(tbb::blocked_range<size_t>(sum.size(), x.size(), 4096), [&](const auto &range) {
        for (size_t p = range.begin(); p != range.end(); ++p) {
            glm::dvec3 bounced(0.0);
            for (int k = 0; k < 3; ++k) {
                const uint32_t c = points->corners[p][k];
                bounced += double(points->barycentric[p][k]) * (sum[c] - direct[c]);
            }
            x[p] = point_direct[p] + bounced;
        }
    });
    return x;
}

// L = L_d + rho G x with w = sum_{b < B} (rho C)^b L_d and x = w, or x_P
// from w with gather points; each product reflects and adds up its rows in
// the same pass.
void IndirectLighting::addBounces(std::vector<glm::dvec3> &radiance, const std::vector<glm::dvec3> &point_direct,
                                  const std::vector<glm::dvec3> &source_direct) const {
    if (bounces_ == 0) return;
    const auto &rho = scene_.albedo();
    const std::vector<glm::dvec3> source = source_ ? source_->average(radiance, source_direct) : radiance;
    std::vector<glm::dvec3> sum = source, bounce = source, next(radiance.size());
    for (int b = 1; b < bounces_; ++b) {
        transport_->bounce().applyEach(bounce, [&](size_t v, const glm::dvec3 &gathered) {
            next[v] = glm::dvec3(rho[v]) * gathered;
            sum[v] += next[v];
        });
        bounce.swap(next);
    }
    const std::vector<glm::dvec3> x = gatherInput(sum, source, point_direct);
    transport_->gather().applyEach(x, [&](size_t v, const glm::dvec3 &gathered) {
        if (v < radiance.size() && (gather_rows_.empty() || gather_rows_[v]))
            radiance[v] += glm::dvec3(rho[v]) * gathered;
    });
}

// The transpose of addBounces, in reverse: g = G^T rho dphi/dL, a_0 = g
// (plus, with gather points, the spread s = sum_p beta_p g_p to the corners)
// and a_b = C^T rho a_{b-1}, then dphi/dL_d = dphi/dL + sum_{b < B} a_b - s
// and dphi/dE_p = g_p. Each bounce's product adds its rows up and scales
// them for the next in the same pass.
void IndirectLighting::pullBack(std::vector<glm::dvec3> &dphi, std::vector<glm::dvec3> *point_dphi,
                                std::vector<glm::dvec3> *source_dphi) const {
    if (bounces_ == 0) return;
    const auto &rho = scene_.albedo();
    const size_t n = dphi.size();
    std::vector<glm::dvec3> scaled(transport_->gather().size(), glm::dvec3(0.0)), g;
    for (size_t v = 0; v < n; ++v)
        if (gather_rows_.empty() || gather_rows_[v]) scaled[v] = glm::dvec3(rho[v]) * dphi[v];
    transport_->gather().applyTransposed(scaled, g);
    std::vector<glm::dvec3> a(g.begin(), g.begin() + std::ptrdiff_t(n));  // a_0
    if (const TargetSampling *points = transport_->points()) {
        // In point order on one thread: the same sums for any thread count.
        for (size_t p = n; p < g.size(); ++p)
            for (int k = 0; k < 3; ++k) a[points->corners[p][k]] += double(points->barycentric[p][k]) * g[p];
        if (point_dphi) {
            point_dphi->assign(g.size(), glm::dvec3(0.0));
            std::copy(g.begin() + std::ptrdiff_t(n), g.end(), point_dphi->begin() + std::ptrdiff_t(n));
        }
    }
    scaled.resize(n);
    std::vector<glm::dvec3> ds(g.begin(), g.begin() + std::ptrdiff_t(n)), next(n);  // a_0 less the spread; rho a_b
    for (size_t v = 0; v < n; ++v) next[v] = glm::dvec3(rho[v]) * a[v];
    auto addAndScale = [&](size_t v, const glm::dvec3 &gathered) {
        ds[v] += gathered;
        next[v] = glm::dvec3(rho[v]) * gathered;
    };
    for (int b = 1; b < bounces_; ++b) {
        scaled.swap(next);
        transport_->bounce().applyTransposedEach(scaled, addAndScale);
    }
    if (source_) {
        std::vector<glm::dvec3> unused;
        source_->pullBack(ds, dphi, source_dphi ? *source_dphi : unused);
    } else {
        for (size_t v = 0; v < n; ++v) dphi[v] += ds[v];
    }
}

std::vector<uint8_t> IndirectLighting::gatherColumns(const std::vector<uint8_t> &flagged) const {
    return transport_->gather().columnsOf(asPointFlags(flagged, transport_->gather().size()));
}

// A new point's columns reach its corners: its x_p reads their w and L_d.
std::vector<uint8_t> IndirectLighting::reaching(std::vector<uint8_t> flagged) const {
    if (bounces_ == 0) return flagged;
    std::vector<uint8_t> columns = gatherColumns(flagged);
    std::vector<uint8_t> frontier(columns.begin(), columns.begin() + std::ptrdiff_t(flagged.size()));
    if (const TargetSampling *points = transport_->points())
        for (size_t p = flagged.size(); p < columns.size(); ++p)
            if (columns[p])
                for (int k = 0; k < 3; ++k) frontier[points->corners[p][k]] = 1;
    for (int b = 1; b < bounces_; ++b) {
        for (size_t v = 0; v < flagged.size(); ++v) flagged[v] |= frontier[v];
        frontier = transport_->bounce().columnsOf(frontier);
    }
    for (size_t v = 0; v < flagged.size(); ++v) flagged[v] |= frontier[v];
    return flagged;
}

std::vector<uint8_t> IndirectLighting::pointsReaching(const std::vector<uint8_t> &flagged) const {
    std::vector<uint8_t> columns = gatherColumns(flagged);
    std::fill(columns.begin(), columns.begin() + std::ptrdiff_t(flagged.size()), uint8_t(0));
    return columns;
}

double BounceBounds::tail() const {
    double worst = 0.0;
    for (int k = 0; k < 3; ++k) {
        std::vector<double> c;
        for (const glm::dvec3 &x : bounce) c.push_back(x[k]);
        worst = std::max(worst, channelTail(gather[k], c));
    }
    return worst;
}

double BounceBounds::gain() const {
    glm::dvec3 sum(0.0);
    for (int j = 0; j < bounces(); ++j) sum += bounce[size_t(j)];
    return largestChannel(glm::dvec3(1.0) + gather * sum);
}

double BounceBounds::norm(int b) const {
    return b == 0 ? 1.0 : largestChannel(gather * bounce[size_t(b - 1)]);
}

// g first, then c_j = |(rho C)^j 1| one product at a time until the tail of
// B = j - 1 bounces is small enough.
BounceBounds boundBounces(const Scene &scene, const Transport &transport, int max_bounces,
                          double tolerance, const RowSet &gather_rows) {
    BounceBounds bounds;
    std::vector<glm::dvec3> power(transport.gather().size(), glm::dvec3(1.0)), next;
    reflect(scene, transport.gather(), power, next);
    power.assign(scene.vertexCount(), glm::dvec3(1.0));
    bounds.gather = largestEntry(next, gather_rows);
    bounds.bounce.push_back(glm::dvec3(1.0));
    for (;;) {
        reflect(scene, transport.bounce(), power, next);
        power.swap(next);
        bounds.bounce.push_back(largestEntry(power));
        if (bounds.tail() <= tolerance || bounds.bounces() >= max_bounces) return bounds;
    }
}

}  // namespace lightopt
