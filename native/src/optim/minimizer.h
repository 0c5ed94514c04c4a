// What the optimisers share: the function they minimise, the guard that keeps
// non-finite numbers out of them, and the best point they hand back.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include <Eigen/Core>

namespace lightopt {

// Value at x; fills gradient (same size as x).
using ObjectiveFunction = std::function<double(const Eigen::VectorXd &x, Eigen::VectorXd &gradient)>;

struct MinimizeResult {
    Eigen::VectorXd best_x;
    double best_value = std::numeric_limits<double>::infinity();
    int iterations = 0;
    std::string stop_reason;
};

// Calls the function with the framework's rule for bad numbers (a NaN or
// infinite value becomes +inf, a non-finite gradient entry 0) and remembers
// the best point it was called at. Every optimiser returns that best point.
class GuardedFunction {
public:
    explicit GuardedFunction(const ObjectiveFunction &function) : function_(function) {}

    double operator()(const Eigen::VectorXd &x, Eigen::VectorXd &gradient) {
        gradient.resize(x.size());
        double value = function_(x, gradient);
        if (!std::isfinite(value)) value = std::numeric_limits<double>::infinity();
        for (Eigen::Index i = 0; i < gradient.size(); ++i)
            if (!std::isfinite(gradient[i])) gradient[i] = 0.0;
        if (value < result_.best_value || result_.best_x.size() == 0) {
            result_.best_value = value;
            result_.best_x = x;
        }
        return value;
    }

    MinimizeResult &result() { return result_; }

private:
    const ObjectiveFunction &function_;
    MinimizeResult result_;
};

}  // namespace lightopt
