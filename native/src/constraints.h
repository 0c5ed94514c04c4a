// Soft constraints (thesis 3.5): same-height and same-power penalties
//
//   psi = alpha / 2 * sum_{i<j} w_ij (a_i - a_j)^2,
//
// with a the light's height (along the up axis) or power. With every w_ij = 1
// the pairwise sum equals N * sum_i (a_i - mean)^2, which costs O(N). A
// falloff sigma > 0 weights pairs by w_ij = exp(-(h_ij / sigma)^2), h_ij their
// horizontal distance, so that far-apart lights are not pulled together; that
// form is evaluated pairwise.
#pragma once

#include <vector>

#include "light.h"
#include "settings.h"

namespace lightopt {

// Returns psi for the penalties of the settings and, when gradient is not
// null, adds d(psi)/d(light) to it (one entry per light).
double softConstraintPenalty(const LightSet &lights, const Settings &settings,
                             std::vector<LightGradient> *gradient);

}  // namespace lightopt
