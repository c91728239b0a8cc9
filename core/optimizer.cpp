#include "core/optimizer.h"

#include <LBFGS.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace motionlab {
namespace {

struct Cancelled {};

}  // namespace

double optimiserProgress(int evaluations, int maxIterations) {
  if (maxIterations <= 0) return 0.99;
  return std::clamp(static_cast<double>(evaluations) / (maxIterations + 1.0), 0.0, 0.99);
}

OptimiserResult minimise(const Objective& f, Eigen::VectorXd& x, const OptimiserOptions& options,
                         const std::function<void(int, double)>& onEvaluation,
                         const ProgressObserver* observer) {
  OptimiserResult result;
  if (options.maxIterations <= 0) {  // LBFGSpp reads 0 as "no limit"
    Eigen::VectorXd gradient(x.size());
    result.value = f(x, gradient);
    result.evaluations = 1;
    result.stopReason = "iterations";
    return result;
  }
  Eigen::VectorXd best = x;
  double bestValue = std::numeric_limits<double>::infinity();
  auto wrapped = [&](const Eigen::VectorXd& point, Eigen::VectorXd& gradient) {
    if (observer && observer->cancelRequested()) throw Cancelled{};
    const double value = f(point, gradient);
    ++result.evaluations;
    // A non-finite value makes the line search back off; never keep such a point.
    const bool improved = std::isfinite(value) && gradient.allFinite() && value < bestValue;
    if (improved) {
      bestValue = value;
      best = point;
    }
    if (onEvaluation) onEvaluation(result.evaluations, value);
    if (observer)
      observer->optimiserEvaluation(result.evaluations, best.data(),
                                    static_cast<std::size_t>(best.size()), bestValue, improved);
    if (!std::isfinite(value) || !gradient.allFinite()) {
      gradient.setZero();
      return std::numeric_limits<double>::infinity();
    }
    return value;
  };
  LBFGSpp::LBFGSParam<double> param;
  param.m = options.memory;
  param.max_iterations = options.maxIterations;
  param.epsilon = 1e-8;
  param.epsilon_rel = 1e-10;
  if (options.relativeTolerance > 0) {
    param.past = 5;
    param.delta = options.relativeTolerance;
  }
  param.max_linesearch = 40;
  LBFGSpp::LBFGSSolver<double> solver(param);
  double value = 0.0;
  try {
    result.iterations = solver.minimize(wrapped, x, value);
    result.stopReason = result.iterations >= options.maxIterations ? "iterations" : "converged";
  } catch (const Cancelled&) {
    result.cancelled = true;
    result.stopReason = "cancelled";
  } catch (const std::exception& error) {
    // LBFGSpp throws when the line search cannot make progress: near a (numerical) optimum.
    result.stopReason = std::string("line search ended (") + error.what() + ")";
  }
  x = best;
  result.value = bestValue;
  return result;
}

}  // namespace motionlab
