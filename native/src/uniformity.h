// The uniformity goal of a lighting design: EN 12464-1 asks a task area for a
// uniformity U0 = Emin / Emean of its maintained illuminance (0.4 to 0.7 by
// task), beside the mean. As a term of the objective:
//
//   psi = lambda phi_0 max(0, U* - U)^2,
//   U   = ( sum_v m_v r_v^p / sum_v m_v )^(1/p),  r_v = e_v / e_mean + kappa,
//
// over the weighted receivers with a target, m_v = w_v A_v (the objective's
// own weights), e_v = (L_v . 1) / (T_v . 1) the fraction of its target a
// receiver gets, e_mean their m-weighted mean. With T_v = rho_v E* / pi (a
// target illuminance E* painted on surfaces of albedo rho) e_v = E_v / E*:
// on one task area U is Emin/Emean; over areas painted to different levels
// (a table at 300 lx, a sofa at 100 lx) it asks each for the same share of
// its own level rather than the sofa for the table's light.
//
// Why a power mean with p = -64 for the minimum: min is not differentiable,
// and a soft-min by log-sum-exp needs a temperature in lux, which would not
// fit a scene at another light level. The power mean M_p is homogeneous of
// degree 1 like min and mean, so U is scale-free and lies in [U0, 1]; it is
// smooth where every e_v > 0 (kappa = 1e-6 keeps an unlit receiver finite).
// Its error: U <= (M / m_min)^(1/|p|) (U0 + kappa), M the total mass, m_min
// the darkest receiver's. p = -16 left U 1.4 times U0 on a 16 x 16 floor
// (dark corners weigh 1/6 of a cell), too soft for the goal to bite (a run
// with it gained 0.03 of U0); at -64 the factor is at most 1.12 there and
// 1.2 over 10^5 equal receivers. Summed relative to the least receiver, no
// power overflows. The measured U0 (the true minimum) is reported beside it.
// lambda phi_0 makes a full miss (U = 0 against U* = 1) cost lambda times
// the dark scene's objective, so the weight reads alike on every scene.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "scene.h"

namespace lightopt {

struct Uniformity {
    double measured = 0.0;  // U0 = Emin/Emean over the weighted receivers; 0 in the dark
    double smooth = 0.0;    // U, the power mean's ratio (only with a goal: it is its penalty's)
    double penalty = 0.0;   // psi
};

inline constexpr double kUniformityPower = -64.0;

// e_mean: the m-weighted mean over the weighted receivers with a target of
// the share of its own target each gets (the level step's measure, level.h).
double meanShare(const Scene &scene, const std::vector<glm::dvec3> &radiance);

// U0 and, with goal > 0, psi for the radiance; adds dpsi/dL_v to *dphi_dL
// when given. scale = lambda phi_0.
Uniformity uniformity(const Scene &scene, const std::vector<glm::dvec3> &radiance, double goal,
                      double scale, std::vector<glm::dvec3> *dphi_dL);

}  // namespace lightopt
