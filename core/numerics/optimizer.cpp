// L-BFGS (LBFGSpp) and scaled conjugate gradient minimisation (see optimizer.h).
#include "core/numerics/optimizer.h"

#include <LBFGS.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motionlab {
namespace {

struct Cancelled {};

// Moller (1993), "A scaled conjugate gradient algorithm for fast supervised learning", in the
// form of netlab's scg.m, which the original GP-LVM and VGPDS toolboxes train with: conjugate
// directions, the curvature along each from a finite difference of gradients, and a
// Levenberg-Marquardt style scale instead of a line search. Returns the iterations taken
// (failed steps count, as there); x ends at the last accepted point.
template <class Evaluate, class Probe>
int scaledConjugateGradient(Evaluate& evaluate, Probe& probeAt, Eigen::VectorXd& x,
                            int maxIterations, double relativeTolerance, std::string& stopReason) {
  constexpr double sigma0 = 1e-4;
  constexpr double scaleMin = 1e-15, scaleMax = 1e100;
  const Eigen::Index n = x.size();
  Eigen::VectorXd gradient(n), gradientOld(n), probeGradient(n), candidateGradient(n);
  // A trial point where the objective cannot be computed (a kernel parameter overflows, say)
  // is a failed step, as an infinite value would be.
  auto trial = [](auto& at, const Eigen::VectorXd& point, Eigen::VectorXd& pointGradient) {
    try {
      return at(point, pointGradient);
    } catch (const std::exception&) {
      return std::numeric_limits<double>::infinity();
    }
  };
  double value = evaluate(x, gradient);
  if (!std::isfinite(value)) throw std::runtime_error("the objective is not finite at the start");
  Eigen::VectorXd direction = -gradient;
  double scale = 1.0;  // netlab's beta
  bool success = true;
  Eigen::Index successes = 0;
  double slope = 0, squaredLength = 0, curvature = 0;
  for (int iteration = 1; iteration <= maxIterations; ++iteration) {
    if (success) {
      slope = direction.dot(gradient);
      if (slope >= 0) {  // not a descent direction any more: restart along the gradient
        direction = -gradient;
        slope = direction.dot(gradient);
      }
      squaredLength = direction.squaredNorm();
      if (squaredLength < std::numeric_limits<double>::epsilon()) {
        stopReason = "converged";
        return iteration - 1;
      }
      const double sigma = sigma0 / std::sqrt(squaredLength);
      const Eigen::VectorXd probe = x + sigma * direction;
      const double probeValue = trial(probeAt, probe, probeGradient);
      curvature = direction.dot(probeGradient - gradient) / sigma;
      // A probe in a non-finite region tells nothing about the curvature: rely on the scale.
      if (!std::isfinite(probeValue) || !std::isfinite(curvature)) curvature = 0;
    }
    double delta = curvature + scale * squaredLength;
    if (delta <= 0) {  // make the local model positive definite
      delta = scale * squaredLength;
      scale -= curvature / squaredLength;
    }
    const double step = -slope / delta;
    const Eigen::VectorXd candidate = x + step * direction;
    const double candidateValue = trial(evaluate, candidate, candidateGradient);
    // Ratio of the actual to the predicted decrease.
    const double comparison =
        std::isfinite(candidateValue) ? 2 * (candidateValue - value) / (step * slope) : -1;
    success = comparison >= 0;
    if (success) {
      const double change = std::abs(candidateValue - value);
      x = candidate;
      gradientOld = gradient;
      gradient = candidateGradient;
      value = candidateValue;
      ++successes;
      if (gradient.isZero(0) ||
          (relativeTolerance > 0 && change < relativeTolerance * std::abs(value))) {
        stopReason = "converged";
        return iteration;
      }
    }
    if (comparison < 0.25) scale = std::min(4 * scale, scaleMax);
    if (comparison > 0.75) scale = std::max(0.5 * scale, scaleMin);
    if (successes == n) {  // restart every n successful steps
      direction = -gradient;
      successes = 0;
    } else if (success) {
      const double gamma = (gradientOld - gradient).dot(gradient) / slope;
      direction = gamma * direction - gradient;
    }
  }
  stopReason = "iterations";
  return maxIterations;
}

}  // namespace

std::string optimiserMethodName(OptimiserMethod method) {
  return method == OptimiserMethod::Lbfgs ? "lbfgs" : "scg";
}

OptimiserMethod parseOptimiserMethod(const std::string& name) {
  if (name == "lbfgs") return OptimiserMethod::Lbfgs;
  if (name == "scg") return OptimiserMethod::ScaledConjugateGradient;
  throw std::invalid_argument("unknown optimiser '" + name + "' (expected lbfgs or scg)");
}

double optimiserProgress(int evaluations, int maxIterations, OptimiserMethod method) {
  if (maxIterations <= 0) return 0.99;
  const double perIteration = method == OptimiserMethod::ScaledConjugateGradient ? 2.0 : 1.0;
  return std::clamp(static_cast<double>(evaluations) / (perIteration * maxIterations + 1.0), 0.0,
                    0.99);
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
  // Improving evaluations after the first: the steps taken when a cancel or a failed line
  // search cuts a run short (the optimiser then returns no count of its own), so the count
  // agrees with the improvements the front ends plot.
  int improvements = -1;
  auto stepsTaken = [&] { return std::max(0, improvements); };
  // `candidate`: a point the optimiser may move to (SCG's curvature probes are not: they are
  // never returned, nor reported as an improvement, so one improvement is one step).
  auto evaluateAt = [&](const Eigen::VectorXd& point, Eigen::VectorXd& gradient, bool candidate) {
    if (observer && observer->cancelRequested()) throw Cancelled{};
    const double value = f(point, gradient);
    ++result.evaluations;
    // A non-finite value makes the line search back off; never keep such a point.
    const bool improved =
        candidate && std::isfinite(value) && gradient.allFinite() && value < bestValue;
    if (improved) {
      bestValue = value;
      best = point;
      ++improvements;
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
  auto wrapped = [&](const Eigen::VectorXd& point, Eigen::VectorXd& gradient) {
    return evaluateAt(point, gradient, true);
  };
  auto probe = [&](const Eigen::VectorXd& point, Eigen::VectorXd& gradient) {
    return evaluateAt(point, gradient, false);
  };
  if (options.method == OptimiserMethod::ScaledConjugateGradient) {
    try {
      Eigen::VectorXd point = x;
      result.iterations = scaledConjugateGradient(wrapped, probe, point, options.maxIterations,
                                                  options.relativeTolerance, result.stopReason);
    } catch (const Cancelled&) {
      result.iterations = stepsTaken();
      result.cancelled = true;
      result.stopReason = "cancelled";
    } catch (const std::exception& error) {
      result.iterations = stepsTaken();
      result.stopReason = std::string("ended (") + error.what() + ")";
    }
    x = best;
    result.value = bestValue;
    return result;
  }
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
    result.iterations = stepsTaken();
    result.cancelled = true;
    result.stopReason = "cancelled";
  } catch (const std::exception& error) {
    // LBFGSpp throws when the line search cannot make progress: near a (numerical) optimum.
    result.iterations = stepsTaken();
    result.stopReason = std::string("line search ended (") + error.what() + ")";
  }
  x = best;
  result.value = bestValue;
  return result;
}

}  // namespace motionlab
