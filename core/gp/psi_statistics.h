#pragma once
// Psi statistics of the Bayesian GP-LVM / VGPDS bound under q(x_n) = N(mu_n, diag S_n):
//   psi0 = sum_n <k(x_n, x_n)>,  Psi1 = <K_fu> (N x M),  Psi2 = sum_n <k_u(x_n) k_u(x_n)^T> (M x M)
// and their gradients, for ARD RBF, ARD linear, bias, white and sums of those.
//
// Supported sums and their cross terms in Psi2:
//   bias x anything:  sb2 (s 1^T + 1 s^T), s = column sums of the other component's Psi1
//   RBF x linear:     closed form (Gaussian-tilted mean of x)
//   RBF x RBF:        closed form (the product of two Gaussians in x), C + C^T with
//                     C_mm' = sum_n <k1(x_n, z_m) k2(x_n, z_m')>, same pass as one RBF
//   linear x linear:  Z A1 (mu^T mu + diag sum_n S_n) A2 Z^T, plus its transpose
//   white x anything: zero (the white kernel has zero cross-covariance)
// Not supported (std::invalid_argument, with the reason): Matern, periodic.
//
// White kernel convention: white noise adds nothing to Psi1 or Psi2 and, by default, nothing to
// psi0 either: it only acts on Kuu (as a learned jitter), as in the MATLAB vargplvm toolbox
// (whiteVardistPsi0Compute returns 0), which is the convention of the bound values this project
// reproduces. PsiOptions::whiteInPsi0 = true selects GPy's convention, psi0 += N * sw2.
//
// Numerics: every exponential is taken once per entry of a summed log-domain exponent; inputs
// are shifted by the mean of Z first (the statistics are translation invariant), so large
// offsets do not cancel. The RBF Psi2 works over the P = M(M+1)/2 inducing pairs: for each
// point the exponent is affine in (zbar, zbar^2), so a block of points costs one P x (2Q+2)
// by (2Q+2) x B matrix product, one vectorised exp, and (for gradients) two more products,
// tiled as 64 points x 256 pairs. Memory is O(P Q + N M) (the pair table, Psi1 and a few
// N x Q / M x M matrices); nothing N x N, nothing P x N.
#include <Eigen/Core>

#include <string>

#include "core/gp/kernel.h"

namespace motionlab {

struct PsiOptions {
  bool whiteInPsi0 = false;  // false: MATLAB vargplvm (white only on Kuu); true: GPy (N sw2)
};

struct PsiStatistics {
  double psi0 = 0.0;
  Eigen::MatrixXd psi1;  // N x M
  Eigen::MatrixXd psi2;  // M x M, symmetric
};

struct PsiGradients {
  Eigen::MatrixXd dMu;      // N x Q
  Eigen::MatrixXd dS;       // N x Q (w.r.t. the variances S, not their logs)
  Eigen::MatrixXd dZ;       // M x Q
  Eigen::VectorXd dTheta;   // w.r.t. kernel.params() (unconstrained, the kernel's transform)
  Eigen::VectorXd dValues;  // w.r.t. kernel.values() (positive values)
};

// True when the psi statistics of this kernel are available; otherwise *reason says why.
bool psiStatisticsSupported(const Kernel& kernel, std::string* reason = nullptr);

// Throws std::invalid_argument when unsupported or when shapes disagree
// (mu, S: N x Q; Z: M x Q; Q = kernel.inputDim(); S > 0 not required, S >= 0 is).
PsiStatistics computePsiStatistics(const Kernel& kernel, const Eigen::MatrixXd& mu,
                                   const Eigen::MatrixXd& S, const Eigen::MatrixXd& Z,
                                   const PsiOptions& options = {});

// Gradients of L given dL/dpsi0, dL/dPsi1 (N x M) and dL/dPsi2 (M x M; need not be symmetric:
// the pair (m, m') gets dPsi2(m, m') + dPsi2(m', m)).
PsiGradients computePsiGradients(const Kernel& kernel, const Eigen::MatrixXd& mu,
                                 const Eigen::MatrixXd& S, const Eigen::MatrixXd& Z, double dPsi0,
                                 const Eigen::MatrixXd& dPsi1, const Eigen::MatrixXd& dPsi2,
                                 const PsiOptions& options = {});

}  // namespace motionlab
