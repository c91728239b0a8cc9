#pragma once
// The collapsed variational bound of sparse GP regression with uncertain inputs (Titsias &
// Lawrence 2010, "VarDTC"), in the numerically stable form of GPy/GPflow, given the psi
// statistics. Shared by the Bayesian GP-LVM and VGPDS; the KL term is the model's.
//
//   F = -(ND/2) log 2pi + (ND/2) log beta - (beta/2) tr(Y^T Y) - (D/2)(beta psi0 - tr A)
//       - D sum log diag LB + 0.5 ||c||^2
//   L = chol(Kuu), A = beta L^-1 Psi2 L^-T, LB = chol(I + A), c = beta LB^-1 L^-1 Psi1^T Y.
//
// Y enters only through tr(Y^T Y) and Psi1^T Y, so a large D (video) never forms D x D.
#include <Eigen/Core>

namespace motionlab {

struct VarDtcGradients {
  double bound = 0.0;     // F without the KL term
  double dPsi0 = 0.0;     // dF/dpsi0
  Eigen::MatrixXd dPsi1;  // dF/dPsi1 (N x M)
  Eigen::MatrixXd dPsi2;  // dF/dPsi2 (M x M, symmetric; dF = tr(dPsi2 dPsi2^T))
  Eigen::MatrixXd dKuu;   // dF/dKuu (M x M, symmetric)
  double dBeta = 0.0;     // dF/dbeta
  double jitter = 0.0;    // jitter that Kuu's Cholesky needed
  // beta Sigma^-1 Psi1^T Y (M x D), Sigma = Kuu + beta Psi2: the posterior's alpha, and what
  // dF/dY needs: dF/dY = -beta (Y - Psi1 alpha).
  Eigen::MatrixXd alpha;
};

// Y is N x D (the data of the output dimensions this bound covers, already centred), Kuu the
// inducing covariance (the caller adds its base jitter). Throws NumericalError when Kuu cannot
// be factorised and std::invalid_argument on inconsistent sizes or a non-positive beta.
VarDtcGradients varDtcBound(double psi0, const Eigen::MatrixXd& Psi1, const Eigen::MatrixXd& Psi2,
                            const Eigen::MatrixXd& Kuu, const Eigen::Ref<const Eigen::MatrixXd>& Y,
                            double beta);

// Posterior quantities for prediction at new inputs, from the same statistics:
// E[f*] = Psi1* alpha with alpha = beta Sigma^-1 Psi1^T Y (M x D), Sigma = Kuu + beta Psi2;
// the uncertain-input predictive variance needs Kuu^-1 - Sigma^-1 (M x M).
struct VarDtcPosterior {
  Eigen::MatrixXd alpha;         // M x D
  Eigen::MatrixXd kuuInverse;    // M x M
  Eigen::MatrixXd sigmaInverse;  // M x M
};
VarDtcPosterior varDtcPosterior(const Eigen::MatrixXd& Psi1, const Eigen::MatrixXd& Psi2,
                                const Eigen::MatrixXd& Kuu,
                                const Eigen::Ref<const Eigen::MatrixXd>& Y, double beta);

}  // namespace motionlab
