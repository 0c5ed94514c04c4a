// The unoccluded light of a one-sided Lambertian quadrilateral in closed form
// (Lambert's formula, as in Arvo's "Irradiance Tensors" and pbrt's polygon
// lights): seen from a receiver at the origin with unit normal n, the
// projected solid angle
//
//   Phi = integral over the polygon of max(0, n . w) dw
//       = 1/2 sum_edges atan2(|v_i x v_j|, v_i . v_j) n . (v_i x v_j) / |v_i x v_j|,
//
// v_i the unit vectors to the corners of the polygon clipped to the
// receiver's upper hemisphere (n . v >= 0). A surface of radiance L_e gives
// the receiver the irradiance E = L_e Phi. The atan2 form keeps the angle
// exact for short edges, where acos(v_i . v_j) loses half its digits.
#pragma once

#include <array>

#include <glm/vec3.hpp>

namespace lightopt {

// Corners relative to the receiver, wound counter-clockwise as the receiver
// sees the emitting side (a receiver behind the polygon gets -Phi).
using Quad = std::array<glm::dvec3, 4>;

double projectedSolidAngle(const Quad &corners, const glm::dvec3 &n);

// The same, and dPhi/d(corner i) in d_corners[i] (forward-mode automatic
// differentiation through the clipping and the sum).
double projectedSolidAngle(const Quad &corners, const glm::dvec3 &n, Quad &d_corners);

}  // namespace lightopt
