#include "optim/lbfgs.h"

#include <cmath>
#include <exception>

#include <LBFGS.h>

namespace lightopt {

namespace {

// x folded into [lo, hi] by reflection at the bounds, and the sign of the
// fold's slope there (+1 on rising stretches, -1 on falling ones).
struct Mirrored {
    double value;
    double slope;
};

Mirrored mirror(double x, double lo, double hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return {x, 1.0};
    const double width = hi - lo;
    const double t = std::fmod(x - lo, 2.0 * width);
    const double wrapped = t < 0.0 ? t + 2.0 * width : t;
    return wrapped < width ? Mirrored{lo + wrapped, 1.0} : Mirrored{lo + 2.0 * width - wrapped, -1.0};
}

}  // namespace

MinimizeResult minimizeLbfgs(const ObjectiveFunction &function, const ParameterSpace &space,
                             const Eigen::VectorXd &x, const LbfgsParams &params) {
    const Eigen::Index n = x.size();
    const double scale = params.step;
    Eigen::VectorXd inner_x(n), inner_gradient(n);
    // Evaluates at the mirrored point, scaled: LBFGS++ sees y = x / step.
    const ObjectiveFunction mirrored = [&](const Eigen::VectorXd &mirrored_x, Eigen::VectorXd &g) {
        Eigen::VectorXd slope(n);
        for (Eigen::Index i = 0; i < n; ++i) {
            const Mirrored m = mirror(mirrored_x[i], space.lower()[i], space.upper()[i]);
            inner_x[i] = m.value;
            slope[i] = m.slope;
        }
        const double value = function(inner_x, inner_gradient);
        g = inner_gradient.cwiseProduct(slope);
        return value;
    };
    GuardedFunction guarded(mirrored);
    auto scaled = [&](const Eigen::VectorXd &y, Eigen::VectorXd &gy) {
        const double value = guarded(y * scale, gy);
        gy *= scale;
        return value;
    };

    LBFGSpp::LBFGSParam<double> param;
    param.m = params.memory;
    param.max_iterations = params.iterations;
    param.max_linesearch = params.max_linesearch;
    param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
    param.epsilon = params.epsilon;
    param.epsilon_rel = 0.0;
    param.past = 1;
    param.delta = params.delta;
    LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchBacktracking> solver(param);

    Eigen::VectorXd y = x / scale;
    double value = 0.0;
    MinimizeResult &result = guarded.result();
    result.stop_reason = "converged or iteration limit";
    if (n > 0) {
        try {
            result.iterations = solver.minimize(scaled, y, value);
        } catch (const std::exception &error) {
            result.stop_reason = error.what();  // a failed line search: keep the best point
        }
    }
    if (result.best_x.size() == 0) result.best_x = x;
    for (Eigen::Index i = 0; i < n; ++i)  // hand back a point inside the box
        result.best_x[i] = mirror(result.best_x[i], space.lower()[i], space.upper()[i]).value;
    return result;
}

}  // namespace lightopt
