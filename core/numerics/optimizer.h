#pragma once
// Unconstrained minimisation with L-BFGS (LBFGSpp) or Moller's scaled conjugate gradient (the
// optimiser of the original GP-LVM / VGPDS toolboxes, netlab's scg), made safe for long
// interactive fits: the best point seen is always returned, a failed line search ends the run
// instead of throwing, and a cancellation request stops it at the next evaluation.
#include <Eigen/Core>
#include <functional>
#include <string>

#include "core/numerics/progress.h"

namespace motionlab {

enum class OptimiserMethod { Lbfgs, ScaledConjugateGradient };
std::string optimiserMethodName(OptimiserMethod method);        // "lbfgs", "scg"
OptimiserMethod parseOptimiserMethod(const std::string& name);  // throws on anything else

struct OptimiserOptions {
  OptimiserMethod method = OptimiserMethod::Lbfgs;
  // An SCG iteration takes two evaluations (the curvature probe and the step), an L-BFGS one
  // about one: the same count is about twice the work with SCG.
  int maxIterations = 100;
  int memory = 10;  // L-BFGS history
  // Stop when the objective stalls, relative to |f| (0: never): L-BFGS compares with the value
  // 5 iterations back, SCG with the last accepted step.
  double relativeTolerance = 0;
};

struct OptimiserResult {
  int iterations = 0;
  int evaluations = 0;
  double value = 0.0;
  std::string stopReason;  // "iterations", "converged", "line search ended", "cancelled"
  bool cancelled = false;
};

// Fraction of a run of at most maxIterations done after `evaluations` objective evaluations,
// for progress bars. L-BFGS needs one evaluation per iteration plus a few line-search extras
// (2693 for 2550 iterations on CMU-35 VGPDS), SCG two (the probe and the step; one after a
// refused step), so the fraction holds at 0.99 near the end instead of stopping short.
double optimiserProgress(int evaluations, int maxIterations,
                         OptimiserMethod method = OptimiserMethod::Lbfgs);

// f(x, gradient) returns the objective and fills the gradient. onEvaluation(k, value) is called
// after every evaluation (for progress reports and traces). x receives the best point found.
using Objective = std::function<double(const Eigen::VectorXd&, Eigen::VectorXd&)>;
OptimiserResult minimise(const Objective& f, Eigen::VectorXd& x, const OptimiserOptions& options,
                         const std::function<void(int, double)>& onEvaluation,
                         const ProgressObserver* observer);

}  // namespace motionlab
