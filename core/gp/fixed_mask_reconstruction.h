#pragma once
// Test-time reconstruction for wide data (raw-pixel video, D >> N) when every test row misses
// the same columns (a fixed mask): the decoupled variant q(X) q(X*) of gp_latent_model.h, in a
// form whose cost per optimiser iteration does not grow with D. With the trained posterior of
// u fixed (alpha = beta Sigma^-1 Psi1^T Y, M x D, formed once), the expected log-likelihood of
// the present entries y (T x P) needs y only through ||y||^2, y alpha_P^T (T x M) and
// alpha_P alpha_P^T (M x M), all formed once:
//   E[log N(y | f, 1/beta)] = -TP/2 log(2 pi / beta) - beta/2 [ ||y||^2 - 2 <Psi1*, y alpha_P^T>
//        + <alpha_P alpha_P^T, Psi2*> + P (psi0* - <Kuu^-1 - Sigma^-1, Psi2*>) ].
// The joint variant with training fixed (gp_latent_model.h, ReconstructionVariant::Joint) is
// offered too: the present columns' VarDTC bound over the training rows and the test rows,
// from the (N + T) x (N + T) Gram matrix of those columns (formed once); the missing columns'
// term involves the training rows only, so it is constant and left out, and their prediction
// uses the training posterior as in the decoupled variant.
// The test latents q(x*_t) = N(mu_t, diag S_t) have as prior, for VGPDS, the temporal
// posterior predictive at the test time stamps given the training frames (so a frame after
// the last training frame is extrapolated by the time kernel and corrected by its present
// pixels), for the static models N(0, I). The missing entries are the posterior mean
// Psi1(q*) alpha_M plus the pixel means.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "core/gp/gp_latent_model.h"
#include "core/gp/vardtc_gram.h"

namespace motionlab {

struct FixedMaskResult {
  Eigen::MatrixXd filled;  // the test rows with their missing columns predicted (model units)
  Eigen::MatrixXd latentMean, latentVariance;  // T x Q
  FitReport report;
};

// The present and missing columns of test rows that miss the same columns (NaN) on every row;
// std::invalid_argument when the mask varies between rows or no column is present.
void fixedMaskColumns(const Eigen::MatrixXd& test, std::vector<int>& present,
                      std::vector<int>& missing);

// Maximises `bound` (value, and the gradient when asked) from x with L-BFGS for at most
// `iterations`, x moved to the point reached; the report's trace, counts, stop reason, final
// bound and seconds. Shared by the fixed-mask reconstructors.
using ReconstructionObjective = std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*)>;
FitReport maximiseReconstructionBound(const ReconstructionObjective& bound, Eigen::VectorXd& x,
                                      int iterations, ProgressObserver* observer);

class FixedMaskReconstructor {
 public:
  // test: T x D in the model's units, NaN exactly at the missing columns (the same on every
  // row; std::invalid_argument otherwise). testTimes: one per test row (VGPDS; ignored by the
  // static models). The model must outlive the reconstructor.
  FixedMaskReconstructor(const GpLatentModel& model, const Eigen::MatrixXd& test,
                         const Eigen::VectorXd& testTimes,
                         ReconstructionVariant variant = ReconstructionVariant::Decoupled);

  // The objective (expected log-likelihood of the present entries minus KL to the prior) and
  // its gradient w.r.t. x = [mu (T x Q, column-major), log S (T x Q)].
  double bound(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const;
  // Each test row at the latent mean of the training row nearest on the present columns, the
  // variances at the prior's (VGPDS) or the median trained ones.
  const Eigen::VectorXd& start() const { return start_; }
  FixedMaskResult run(int iterations, ProgressObserver* observer = nullptr) const;

  // The latent prior of the test rows (T x Q means and variances).
  const Eigen::MatrixXd& priorMean() const { return priorMean_; }
  const Eigen::MatrixXd& priorVariance() const { return priorVariance_; }

 private:
  FixedMaskResult fill(const Eigen::VectorXd& x) const;

  const GpLatentModel& model_;
  ReconstructionVariant variant_;
  Eigen::Index rows_ = 0, latent_ = 0;
  std::vector<int> present_, missing_;
  Eigen::MatrixXd Z_;
  double beta_ = 1.0;
  Eigen::MatrixXd alphaMissing_;      // M x (missing columns)
  Eigen::MatrixXd presentCross_;      // y alpha_P^T (T x M)
  Eigen::MatrixXd presentOuter_;      // alpha_P alpha_P^T (M x M)
  Eigen::MatrixXd residualVariance_;  // Kuu^-1 - Sigma^-1
  double presentSquares_ = 0.0;       // ||y||^2
  // Joint: the training statistics, Kuu, and the Gram matrix of the present columns.
  Eigen::MatrixXd trainPsi1_, trainPsi2_, kuu_;
  double trainPsi0_ = 0.0;
  std::shared_ptr<const DataGram> presentGram_;
  Eigen::MatrixXd priorMean_, priorVariance_;
  Eigen::VectorXd start_;
};

}  // namespace motionlab
