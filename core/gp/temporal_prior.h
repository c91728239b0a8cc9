#pragma once
// The temporal prior of VGPDS (Damianou, Titsias & Lawrence 2011): every latent dimension is
// a GP over time, independent across sequences (block-diagonal K_t), and q(X) is
// reparameterised per dimension q by free vectors mubar_q and lambda_q > 0:
//   mu_q = K_t mubar_q,   S_q = (K_t^-1 + diag(lambda_q))^-1
//   KL_q = 0.5 [tr(B^-1) + mubar_q^T K_t mubar_q - N + log|B|],  B = I + L^1/2 K_t L^1/2
// so that only B's Cholesky is needed (K_t is never inverted) and the parameter count is O(N).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/gp/kernel.h"
#include "core/motion/cmu35_representation.h"  // RowRange

namespace motionlab {

class TemporalPrior {
 public:
  // times: one time stamp per row; blocks: the rows of each independent sequence (they must
  // tile 0..N-1 without overlap). The kernel acts on 1-D inputs and is held fixed.
  TemporalPrior(const Kernel& timeKernel, const Eigen::VectorXd& times,
                std::vector<RowRange> blocks);

  int rows() const { return static_cast<int>(times_.size()); }
  const std::vector<RowRange>& blocks() const { return blocks_; }
  const Kernel& kernel() const { return *kernel_; }
  const Eigen::VectorXd& times() const { return times_; }
  const Eigen::MatrixXd& blockCovariance(size_t block) const { return covariances_[block]; }

  struct Posterior {
    Eigen::MatrixXd mu;  // N x Q
    Eigen::MatrixXd S;   // N x Q (diagonals of S_q)
    double kl = 0.0;     // sum over q and blocks
    // Per block and dimension, the full S_q block (needed by the lambda gradient).
    std::vector<std::vector<Eigen::MatrixXd>> fullS;
    // ... and B^-1 = (I + L^1/2 K L^1/2)^-1 (needed by the kernel gradient).
    std::vector<std::vector<Eigen::MatrixXd>> fullBinv;
  };
  // mubar and lambda are N x Q (lambda > 0).
  Posterior posterior(const Eigen::MatrixXd& mubar, const Eigen::MatrixXd& lambda) const;

  // Given dFhat/dmu and dFhat/dS of the data term, the gradients of F = Fhat - KL w.r.t.
  // mubar and lambda (not log lambda).
  void gradients(const Posterior& posterior, const Eigen::MatrixXd& mubar,
                 const Eigen::MatrixXd& lambda, const Eigen::MatrixXd& dFhatdMu,
                 const Eigen::MatrixXd& dFhatdS, Eigen::MatrixXd& dMubar,
                 Eigen::MatrixXd& dLambda) const;

  // Replaces the time kernel's unconstrained parameters and recomputes the K_t blocks.
  void setKernelParams(const Eigen::VectorXd& params);
  // dF/dtheta of F = Fhat - KL w.r.t. the time kernel's unconstrained parameters, through both
  // mu = K_t mubar and S = (K_t^-1 + Lambda)^-1 and the KL term.
  // `posterior` is posterior(mubar, lambda) (its full S blocks are reused).
  Eigen::VectorXd kernelGradient(const Posterior& posterior, const Eigen::MatrixXd& mubar,
                                 const Eigen::MatrixXd& lambda, const Eigen::MatrixXd& dFhatdMu,
                                 const Eigen::MatrixXd& dFhatdS) const;

  // mubar such that K_t mubar = mu (block by block, with jitter where K_t is ill-conditioned).
  Eigen::MatrixXd mubarFor(const Eigen::MatrixXd& mu) const;
  // mubar = (K_t + noise_q I)^-1 mu_q per dimension q: then K_t mubar is the temporal GP's
  // posterior mean given mu observed with noise variance noise_q, i.e. mu smoothed in time
  // (noise 0 gives mubarFor). A start for points guessed frame by frame (nearest neighbours),
  // whose exact interpolation K_t^-1 mu would carry a huge KL for every jump.
  Eigen::MatrixXd smoothedMubarFor(const Eigen::MatrixXd& mu, const Eigen::VectorXd& noise) const;
  // The constant lambda for which the median of diag(S) over all rows equals `medianS`
  // (what the MATLAB toolbox calls calibrating the variational variances).
  double calibrateLambda(double medianS) const;

  // Prior-posterior prediction at new time stamps of the same sequence as `block`:
  // mean = K_*N mubar, var = k_** - diag(K_*N (K_t + Lambda^-1)^-1 K_N*).
  void predict(size_t block, const Eigen::VectorXd& newTimes, const Eigen::MatrixXd& mubar,
               const Eigen::MatrixXd& lambda, Eigen::MatrixXd& mean,
               Eigen::MatrixXd& variance) const;
  // One joint draw of the latent trajectories at `newTimes` (newTimes x Q) from the same
  // posterior as predict(), with its full covariance K_** - K_*N (K_t + Lambda^-1)^-1 K_N*
  // per dimension. `normals` holds newTimes x Q standard normal numbers (the caller's RNG).
  // Smooth: the draw of the time kernel's smooth part (K_** without its white term, which
  // has no cross-covariance, so K_*N is the same): a white term adds independent noise to
  // every frame, which shows as jitter (the CMU-35 model's white variance 0.135 made sampled
  // walks 9x as jerky as real ones). WithWhiteNoise: x(t) as the prior defines it.
  enum class Draw { Smooth, WithWhiteNoise };
  Eigen::MatrixXd sample(size_t block, const Eigen::VectorXd& newTimes,
                         const Eigen::MatrixXd& mubar, const Eigen::MatrixXd& lambda,
                         const Eigen::MatrixXd& normals, Draw draw = Draw::Smooth) const;

 private:
  // W = LB^-1 L^1/2 K_N* for one dimension (lambda: its N-vector), so that
  // K_*N (K_t + Lambda^-1)^-1 K_N* = W^T W.
  Eigen::MatrixXd crossSolve(size_t block, const Eigen::VectorXd& lambda,
                             const Eigen::MatrixXd& kStar) const;

  std::shared_ptr<const Kernel> kernel_;  // immutable, so copies of the prior may share it
  Eigen::VectorXd times_;
  std::vector<RowRange> blocks_;
  std::vector<Eigen::MatrixXd> covariances_;  // K_t per block
};

}  // namespace motionlab
