// ADAM (Kingma and Ba 2014; thesis 2.2.2) with a box projection.
//
// Moments are kept per parameter key (light id and parameter, see
// ParameterSpace::key), each with its own step count for the bias
// correction. reset() forgets them, as the thesis does before every phase 2;
// not resetting is the "warm restart" it leaves for future work (4.2.2): a
// light that survives keeps its momentum, a new light starts from zero with
// its own correct bias correction.
#pragma once

#include <unordered_map>

#include "optim/minimizer.h"
#include "optim/parameter_space.h"

namespace lightopt {

struct AdamParams {
    double step = 0.15;
    double beta1 = 0.9;
    double beta2 = 0.999;
    double epsilon = 1.5e-9;  // on the gradient times the step (see adam.cpp)
    // 1 for a constant step; below 1, the step is annealed along half a cosine
    // from `step` to final_step * step over the iterations of one call.
    double final_step = 1.0;
};

class Adam {
public:
    explicit Adam(const AdamParams &params) : params_(params) {}

    // Runs `iterations` evaluations from x, projecting onto the space's
    // bounds after each step and stopping each light's step where it meets a
    // surface; returns the best point evaluated.
    MinimizeResult minimize(const ObjectiveFunction &function, const ParameterSpace &space,
                            Eigen::VectorXd x, int iterations);
    void reset() { moments_.clear(); }

private:
    struct Moments {
        double m = 0.0, v = 0.0;
        int steps = 0;
    };

    AdamParams params_;
    std::unordered_map<uint64_t, Moments> moments_;
};

}  // namespace lightopt
