#include "radiance/indirect.h"

#include <algorithm>
#include <limits>

#include <glm/common.hpp>

namespace lightopt {

namespace {

// x_v = rho_v * x_v, the diagonal of albedos.
void scaleByAlbedo(const Scene &scene, std::vector<glm::dvec3> &x) {
    const auto &rho = scene.albedo();
    for (size_t v = 0; v < x.size(); ++v) x[v] *= glm::dvec3(rho[v]);
}

void addTo(std::vector<glm::dvec3> &sum, const std::vector<glm::dvec3> &x) {
    for (size_t v = 0; v < x.size(); ++v) sum[v] += x[v];
}

double largestChannel(const glm::dvec3 &x) { return std::max({x.x, x.y, x.z}); }

glm::dvec3 largestEntry(const std::vector<glm::dvec3> &x) {
    glm::dvec3 largest(0.0);
    for (const glm::dvec3 &e : x) largest = glm::max(largest, e);
    return largest;
}

// out = rho M x for one estimate M of the transport operator.
void reflect(const Scene &scene, const TransportMatrix &m, const std::vector<glm::dvec3> &x,
             std::vector<glm::dvec3> &out) {
    m.apply(x, out);
    scaleByAlbedo(scene, out);
}

// out = M^T rho y.
void reflectTransposed(const Scene &scene, const TransportMatrix &m, std::vector<glm::dvec3> y,
                       std::vector<glm::dvec3> &out) {
    scaleByAlbedo(scene, y);
    m.applyTransposed(y, out);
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
                                   int bounces)
    : scene_(scene), transport_(std::move(transport)), bounces_(bounces) {}

// L = L_d + rho G w with w = sum_{b < B} (rho C)^b L_d.
void IndirectLighting::addBounces(std::vector<glm::dvec3> &radiance) const {
    if (bounces_ == 0) return;
    std::vector<glm::dvec3> sum = radiance, bounce = radiance, next;
    for (int b = 1; b < bounces_; ++b) {
        reflect(scene_, transport_->bounce(), bounce, next);
        bounce.swap(next);
        addTo(sum, bounce);
    }
    reflect(scene_, transport_->gather(), sum, next);
    addTo(radiance, next);
}

// The transpose of addBounces, in reverse: dphi/dw = G^T rho dphi/dL, then
// dphi/dL_d = dphi/dL + sum_{b < B} (C^T rho)^b dphi/dw.
void IndirectLighting::pullBack(std::vector<glm::dvec3> &dphi) const {
    if (bounces_ == 0) return;
    std::vector<glm::dvec3> adjoint, next;
    reflectTransposed(scene_, transport_->gather(), dphi, adjoint);
    addTo(dphi, adjoint);
    for (int b = 1; b < bounces_; ++b) {
        reflectTransposed(scene_, transport_->bounce(), adjoint, next);
        adjoint.swap(next);
        addTo(dphi, adjoint);
    }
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
                          double tolerance) {
    BounceBounds bounds;
    std::vector<glm::dvec3> power(scene.vertexCount(), glm::dvec3(1.0)), next;
    reflect(scene, transport.gather(), power, next);
    bounds.gather = largestEntry(next);
    bounds.bounce.push_back(glm::dvec3(1.0));
    for (;;) {
        reflect(scene, transport.bounce(), power, next);
        power.swap(next);
        bounds.bounce.push_back(largestEntry(power));
        if (bounds.tail() <= tolerance || bounds.bounces() >= max_bounces) return bounds;
    }
}

}  // namespace lightopt
