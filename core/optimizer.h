#pragma once
// Unconstrained minimisation with L-BFGS (LBFGSpp), made safe for long interactive fits:
// the best point seen is always returned, a failed line search ends the run instead of
// throwing, and a cancellation request stops it at the next evaluation.
#include <Eigen/Core>
#include <functional>
#include <string>

#include "core/progress.h"

namespace motionlab {

struct OptimiserOptions {
  int maxIterations = 100;
  int memory = 10;               // L-BFGS history
  double relativeTolerance = 0;  // stop when |f_{k-5} - f_k| < tol * |f_k| (0: never)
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
// (2693 for 2550 iterations on CMU-35 VGPDS), so the fraction holds at 0.99 near the end
// instead of stopping short.
double optimiserProgress(int evaluations, int maxIterations);

// f(x, gradient) returns the objective and fills the gradient. onEvaluation(k, value) is called
// after every evaluation (for progress reports and traces). x receives the best point found.
using Objective = std::function<double(const Eigen::VectorXd&, Eigen::VectorXd&)>;
OptimiserResult minimise(const Objective& f, Eigen::VectorXd& x, const OptimiserOptions& options,
                         const std::function<void(int, double)>& onEvaluation,
                         const ProgressObserver* observer);

}  // namespace motionlab
