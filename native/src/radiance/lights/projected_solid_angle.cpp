#include "radiance/lights/projected_solid_angle.h"

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross
#include <unsupported/Eigen/AutoDiff>

namespace lightopt {

namespace {

using Corners = Eigen::Matrix<double, 12, 1>;  // the derivative with respect to the 4 corners
using Dual = Eigen::AutoDiffScalar<Corners>;

template <typename Real>
using Vector = Eigen::Matrix<Real, 3, 1>;

// Lambert's sum over the polygon's corners once clipped to n . v >= 0
// (Sutherland and Hodgman against one plane: a quadrilateral keeps at most
// five corners).
template <typename Real>
Real lambert(const std::array<Vector<Real>, 4> &corners, const Vector<double> &n) {
    const Vector<Real> normal = n.template cast<Real>();
    std::array<Vector<Real>, 5> clipped;
    int count = 0;
    for (int i = 0; i < 4; ++i) {
        const Vector<Real> &a = corners[i], &b = corners[(i + 1) % 4];
        const Real height_a = normal.dot(a), height_b = normal.dot(b);
        if (height_a >= 0.0) clipped[count++] = a;
        if ((height_a >= 0.0) != (height_b >= 0.0)) clipped[count++] = a + (b - a) * (height_a / (height_a - height_b));
    }
    Real sum(0.0);
    for (int i = 0; i < count; ++i) {
        const Vector<Real> u = clipped[i].normalized(), v = clipped[(i + 1) % count].normalized();
        const Vector<Real> c = u.cross(v);
        const Real sine = c.norm();
        if (sine == 0.0) continue;  // a corner the clipping doubled: no edge
        using std::atan2;
        sum += atan2(sine, u.dot(v)) * normal.dot(c) / sine;
    }
    return 0.5 * sum;
}

Vector<double> toEigen(const glm::dvec3 &v) { return {v.x, v.y, v.z}; }

}  // namespace

double projectedSolidAngle(const Quad &corners, const glm::dvec3 &n) {
    std::array<Vector<double>, 4> v;
    for (int i = 0; i < 4; ++i) v[i] = toEigen(corners[i]);
    return lambert(v, toEigen(n));
}

double projectedSolidAngle(const Quad &corners, const glm::dvec3 &n, Quad &d_corners) {
    std::array<Vector<Dual>, 4> v;
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) v[i][k] = Dual(corners[i][k], 12, 3 * i + k);
    const Dual phi = lambert(v, toEigen(n));
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) d_corners[i][k] = phi.derivatives()[3 * i + k];
    return phi.value();
}

}  // namespace lightopt
