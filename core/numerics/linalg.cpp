// Small dense linear-algebra helpers of the GP models (see linalg.h).
#include "core/numerics/linalg.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

namespace motionlab {

Eigen::MatrixXd jitteredCholesky(const Eigen::MatrixXd& A, double initialJitter, double& jitterUsed,
                                 const char* what, int maxTries) {
  if (A.rows() != A.cols()) throw std::invalid_argument(std::string(what) + " is not square");
  if (!A.allFinite()) throw NumericalError(std::string(what) + " holds NaN or infinite values");
  const Eigen::Index n = A.rows();
  const double scale = n > 0 ? std::max(A.diagonal().mean(), 1e-300) : 1.0;
  double relative = initialJitter;
  for (int attempt = 0;
       attempt<maxTries; ++attempt, relative = relative> 0 ? relative * 10.0 : 1e-10) {
    jitterUsed = relative * scale;
    Eigen::LLT<Eigen::MatrixXd> llt(A + jitterUsed * Eigen::MatrixXd::Identity(n, n));
    if (llt.info() == Eigen::Success) {
      Eigen::MatrixXd L = llt.matrixL();
      if (L.allFinite() && (L.diagonal().array() > 0).all()) return L;
    }
  }
  throw NumericalError(std::string(what) + " is not positive definite even with jitter " +
                       std::to_string(jitterUsed));
}

double logDetFromCholesky(const Eigen::MatrixXd& L) {
  return 2.0 * L.diagonal().array().log().sum();
}

Eigen::MatrixXd inverseFromCholesky(const Eigen::MatrixXd& L) {
  const Eigen::Index n = L.rows();
  Eigen::MatrixXd Linv = Eigen::MatrixXd::Identity(n, n);
  L.triangularView<Eigen::Lower>().solveInPlace(Linv);
  Eigen::MatrixXd inverse = Linv.transpose() * Linv;
  return 0.5 * (inverse + inverse.transpose());
}

}  // namespace motionlab
