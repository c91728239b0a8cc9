#pragma once
// Small dense linear-algebra helpers shared by the GP models.
#include <Eigen/Core>
#include <stdexcept>

namespace motionlab {

// A matrix that stays indefinite even with the largest jitter tried.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Lower Cholesky factor L of (A + jitter I) with L L^T = A + jitter I. The first try adds
// `initialJitter` times the mean diagonal; each retry multiplies it by 10, up to `maxTries`.
// `jitterUsed` receives the absolute jitter added. Throws NumericalError naming `what`.
Eigen::MatrixXd jitteredCholesky(const Eigen::MatrixXd& A, double initialJitter, double& jitterUsed,
                                 const char* what = "matrix", int maxTries = 8);

// log det(L L^T) from a Cholesky factor.
double logDetFromCholesky(const Eigen::MatrixXd& L);

// (L L^T)^-1 from a lower Cholesky factor, symmetrised.
Eigen::MatrixXd inverseFromCholesky(const Eigen::MatrixXd& L);

}  // namespace motionlab
