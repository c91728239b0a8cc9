// Covariance functions with analytic gradients (see kernel.h).
#include "core/gp/kernel.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motionlab {

namespace {

constexpr double kPiValue = 3.14159265358979323846;

void requireSameShape(const Eigen::MatrixXd& dK, Eigen::Index rows, Eigen::Index cols,
                      const char* what) {
  if (dK.rows() != rows || dK.cols() != cols) {
    throw std::invalid_argument(std::string(what) + ": dL/dK is " + std::to_string(dK.rows()) +
                                " x " + std::to_string(dK.cols()) + ", expected " +
                                std::to_string(rows) + " x " + std::to_string(cols));
  }
}

}  // namespace

// ---------------------------------------------------------------- transforms

Eigen::VectorXd transformToValues(const Eigen::VectorXd& params, PositiveTransform transform) {
  Eigen::VectorXd values(params.size());
  const double tiny = std::numeric_limits<double>::min();
  for (Eigen::Index i = 0; i < params.size(); ++i) {
    const double u = params(i);
    if (!std::isfinite(u)) throw std::invalid_argument("kernel parameter is not finite");
    double v = 0.0;
    if (transform == PositiveTransform::Log) {
      v = std::exp(u);
    } else {
      v = u > 0.0 ? u + std::log1p(std::exp(-u)) : std::log1p(std::exp(u));
    }
    if (!std::isfinite(v)) throw std::invalid_argument("kernel parameter overflows");
    values(i) = std::max(v, tiny);
  }
  return values;
}

Eigen::VectorXd transformToParams(const Eigen::VectorXd& values, PositiveTransform transform) {
  Eigen::VectorXd params(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double v = values(i);
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("kernel values must be positive and finite");
    }
    params(i) = transform == PositiveTransform::Log ? std::log(v) : v + std::log(-std::expm1(-v));
  }
  return params;
}

Eigen::VectorXd transformDerivative(const Eigen::VectorXd& values, PositiveTransform transform) {
  if (transform == PositiveTransform::Log) return values;
  // softplus'(u) = sigmoid(u) = 1 - exp(-softplus(u)).
  return (-(-values.array()).exp() + 1.0).matrix();
}

// ---------------------------------------------------------------- Kernel

Kernel::Kernel(int inputDim) : inputDim_(inputDim) {
  if (inputDim < 1) throw std::invalid_argument("kernel input dimension must be at least 1");
}

void Kernel::setValues(const Eigen::VectorXd& values) {
  if (values.size() != numParams()) {
    throw std::invalid_argument(name() + ": expected " + std::to_string(numParams()) +
                                " values, got " + std::to_string(values.size()));
  }
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!(values(i) > 0.0) || !std::isfinite(values(i))) {
      throw std::invalid_argument(name() + ": kernel values must be positive and finite");
    }
  }
  assignValues(values);
}

Eigen::VectorXd Kernel::params() const { return transformToParams(values(), transform_); }

void Kernel::setParams(const Eigen::VectorXd& params) {
  if (params.size() != numParams()) {
    throw std::invalid_argument(name() + ": expected " + std::to_string(numParams()) +
                                " parameters, got " + std::to_string(params.size()));
  }
  assignValues(transformToValues(params, transform_));
}

Eigen::VectorXd Kernel::valuesGradientToParams(const Eigen::VectorXd& dValues) const {
  if (dValues.size() != numParams()) {
    throw std::invalid_argument(name() + ": gradient has the wrong size");
  }
  return dValues.cwiseProduct(transformDerivative(values(), transform_));
}

void Kernel::checkInputs(const Eigen::MatrixXd& X) const {
  if (X.cols() != inputDim_) {
    throw std::invalid_argument(name() + ": inputs have " + std::to_string(X.cols()) +
                                " columns, kernel expects " + std::to_string(inputDim_));
  }
}

Eigen::MatrixXd Kernel::K(const Eigen::MatrixXd& X) const {
  checkInputs(X);
  return symK(X);
}

Eigen::MatrixXd Kernel::K(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const {
  checkInputs(X);
  checkInputs(X2);
  return crossK(X, X2);
}

Eigen::VectorXd Kernel::Kdiag(const Eigen::MatrixXd& X) const {
  checkInputs(X);
  return diagK(X);
}

Eigen::VectorXd Kernel::gradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const {
  checkInputs(X);
  requireSameShape(dK, X.rows(), X.rows(), "Kernel::gradValues");
  return symGradValues(dK, X);
}

Eigen::VectorXd Kernel::gradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                   const Eigen::MatrixXd& X2) const {
  checkInputs(X);
  checkInputs(X2);
  requireSameShape(dK, X.rows(), X2.rows(), "Kernel::gradValues");
  return crossGradValues(dK, X, X2);
}

Eigen::VectorXd Kernel::gradValuesDiag(const Eigen::VectorXd& dKdiag,
                                       const Eigen::MatrixXd& X) const {
  checkInputs(X);
  requireSameShape(dKdiag, X.rows(), 1, "Kernel::gradValuesDiag");
  return diagGradValues(dKdiag, X);
}

Eigen::VectorXd Kernel::gradParams(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const {
  return valuesGradientToParams(gradValues(dK, X));
}

Eigen::VectorXd Kernel::gradParams(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                   const Eigen::MatrixXd& X2) const {
  return valuesGradientToParams(gradValues(dK, X, X2));
}

Eigen::VectorXd Kernel::gradParamsDiag(const Eigen::VectorXd& dKdiag,
                                       const Eigen::MatrixXd& X) const {
  return valuesGradientToParams(gradValuesDiag(dKdiag, X));
}

Eigen::MatrixXd Kernel::gradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const {
  checkInputs(X);
  requireSameShape(dK, X.rows(), X.rows(), "Kernel::gradX");
  return symGradX(dK, X);
}

Eigen::MatrixXd Kernel::gradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                              const Eigen::MatrixXd& X2) const {
  checkInputs(X);
  checkInputs(X2);
  requireSameShape(dK, X.rows(), X2.rows(), "Kernel::gradX");
  return crossGradX(dK, X, X2);
}

Eigen::MatrixXd Kernel::gradXDiag(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const {
  checkInputs(X);
  requireSameShape(dKdiag, X.rows(), 1, "Kernel::gradXDiag");
  return diagGradX(dKdiag, X);
}

Eigen::MatrixXd Kernel::symGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const {
  const Eigen::MatrixXd dKt = dK.transpose();
  return crossGradX(dK, X, X) + crossGradX(dKt, X, X);
}

// ---------------------------------------------------------------- LeafKernel

LeafKernel::LeafKernel(int inputDim, Eigen::VectorXd values, std::vector<std::string> names)
    : Kernel(inputDim), values_(std::move(values)), names_(std::move(names)) {
  for (Eigen::Index i = 0; i < values_.size(); ++i) {
    if (!(values_(i) > 0.0) || !std::isfinite(values_(i))) {
      throw std::invalid_argument("kernel values must be positive and finite");
    }
  }
}

// ---------------------------------------------------------------- stationary ARD

namespace {

Eigen::VectorXd stationaryValues(int inputDim, double variance, const Eigen::VectorXd& alpha) {
  if (alpha.size() != inputDim) {
    throw std::invalid_argument("ARD kernel: need one inverse squared lengthscale per dimension");
  }
  Eigen::VectorXd v(inputDim + 1);
  v(0) = variance;
  v.tail(inputDim) = alpha;
  return v;
}

std::vector<std::string> stationaryNames(int inputDim) {
  std::vector<std::string> names{"variance"};
  for (int q = 0; q < inputDim; ++q) names.push_back("alpha_" + std::to_string(q));
  return names;
}

}  // namespace

StationaryArdKernel::StationaryArdKernel(int inputDim, double variance,
                                         const Eigen::VectorXd& alpha)
    : LeafKernel(inputDim, stationaryValues(inputDim, variance, alpha), stationaryNames(inputDim)) {
}

Eigen::MatrixXd StationaryArdKernel::scaledSquaredDistances(const Eigen::MatrixXd& X,
                                                            const Eigen::MatrixXd& X2) const {
  // Exact differences (no |a|^2 + |b|^2 - 2ab expansion): no cancellation for inputs far
  // from the origin such as long time vectors.
  const Eigen::VectorXd a = alpha();
  Eigen::MatrixXd r2 = Eigen::MatrixXd::Zero(X.rows(), X2.rows());
  for (Eigen::Index j = 0; j < X2.rows(); ++j) {
    for (int q = 0; q < inputDim(); ++q) {
      r2.col(j).array() += a(q) * (X.col(q).array() - X2(j, q)).square();
    }
  }
  return r2;
}

Eigen::MatrixXd StationaryArdKernel::crossK(const Eigen::MatrixXd& X,
                                            const Eigen::MatrixXd& X2) const {
  return (variance() * profile(scaledSquaredDistances(X, X2).array())).matrix();
}

Eigen::VectorXd StationaryArdKernel::diagK(const Eigen::MatrixXd& X) const {
  return Eigen::VectorXd::Constant(X.rows(), variance());
}

Eigen::VectorXd StationaryArdKernel::crossGradValues(const Eigen::MatrixXd& dK,
                                                     const Eigen::MatrixXd& X,
                                                     const Eigen::MatrixXd& X2) const {
  const Eigen::ArrayXXd r2 = scaledSquaredDistances(X, X2).array();
  Eigen::VectorXd grad(numParams());
  grad(0) = (dK.array() * profile(r2)).sum();
  // dk/dalpha_q = variance g'(r^2) (x_q - x'_q)^2.
  const Eigen::ArrayXXd W = dK.array() * (variance() * profileDerivative(r2));
  for (int q = 0; q < inputDim(); ++q) {
    double s = 0.0;
    for (Eigen::Index j = 0; j < X2.rows(); ++j) {
      s += (W.col(j) * (X.col(q).array() - X2(j, q)).square()).sum();
    }
    grad(1 + q) = s;
  }
  return grad;
}

Eigen::VectorXd StationaryArdKernel::diagGradValues(const Eigen::VectorXd& dKdiag,
                                                    const Eigen::MatrixXd& /*X*/) const {
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(numParams());
  grad(0) = dKdiag.sum();
  return grad;
}

Eigen::MatrixXd StationaryArdKernel::crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                                const Eigen::MatrixXd& X2) const {
  // dk/dx_q = variance g'(r^2) 2 alpha_q (x_q - x'_q).
  const Eigen::ArrayXXd W =
      dK.array() * (variance() * profileDerivative(scaledSquaredDistances(X, X2).array()));
  const Eigen::VectorXd a = alpha();
  Eigen::MatrixXd grad = Eigen::MatrixXd::Zero(X.rows(), X.cols());
  for (int q = 0; q < inputDim(); ++q) {
    for (Eigen::Index j = 0; j < X2.rows(); ++j) {
      grad.col(q).array() += W.col(j) * (X.col(q).array() - X2(j, q));
    }
    grad.col(q) *= 2.0 * a(q);
  }
  return grad;
}

Eigen::MatrixXd StationaryArdKernel::diagGradX(const Eigen::VectorXd& /*dKdiag*/,
                                               const Eigen::MatrixXd& X) const {
  return Eigen::MatrixXd::Zero(X.rows(), X.cols());
}

RbfArdKernel::RbfArdKernel(int inputDim, double variance)
    : StationaryArdKernel(inputDim, variance, Eigen::VectorXd::Ones(std::max(inputDim, 0))) {}
RbfArdKernel::RbfArdKernel(int inputDim, double variance, const Eigen::VectorXd& alpha)
    : StationaryArdKernel(inputDim, variance, alpha) {}
std::unique_ptr<Kernel> RbfArdKernel::clone() const {
  return std::make_unique<RbfArdKernel>(*this);
}
Eigen::ArrayXXd RbfArdKernel::profile(const Eigen::ArrayXXd& r2) const { return (-0.5 * r2).exp(); }
Eigen::ArrayXXd RbfArdKernel::profileDerivative(const Eigen::ArrayXXd& r2) const {
  return -0.5 * (-0.5 * r2).exp();
}

Matern32Kernel::Matern32Kernel(int inputDim, double variance)
    : StationaryArdKernel(inputDim, variance, Eigen::VectorXd::Ones(std::max(inputDim, 0))) {}
Matern32Kernel::Matern32Kernel(int inputDim, double variance, const Eigen::VectorXd& alpha)
    : StationaryArdKernel(inputDim, variance, alpha) {}
std::unique_ptr<Kernel> Matern32Kernel::clone() const {
  return std::make_unique<Matern32Kernel>(*this);
}
Eigen::ArrayXXd Matern32Kernel::profile(const Eigen::ArrayXXd& r2) const {
  const Eigen::ArrayXXd sr = std::sqrt(3.0) * r2.sqrt();
  return (1.0 + sr) * (-sr).exp();
}
Eigen::ArrayXXd Matern32Kernel::profileDerivative(const Eigen::ArrayXXd& r2) const {
  // dg/dr = -3 r exp(-sqrt3 r); dg/d(r^2) = dg/dr / (2 r), finite at r = 0.
  return -1.5 * (-std::sqrt(3.0) * r2.sqrt()).exp();
}

Matern52Kernel::Matern52Kernel(int inputDim, double variance)
    : StationaryArdKernel(inputDim, variance, Eigen::VectorXd::Ones(std::max(inputDim, 0))) {}
Matern52Kernel::Matern52Kernel(int inputDim, double variance, const Eigen::VectorXd& alpha)
    : StationaryArdKernel(inputDim, variance, alpha) {}
std::unique_ptr<Kernel> Matern52Kernel::clone() const {
  return std::make_unique<Matern52Kernel>(*this);
}
Eigen::ArrayXXd Matern52Kernel::profile(const Eigen::ArrayXXd& r2) const {
  const Eigen::ArrayXXd sr = std::sqrt(5.0) * r2.sqrt();
  return (1.0 + sr + (5.0 / 3.0) * r2) * (-sr).exp();
}
Eigen::ArrayXXd Matern52Kernel::profileDerivative(const Eigen::ArrayXXd& r2) const {
  // dg/dr = -(5/3) r (1 + sqrt5 r) exp(-sqrt5 r).
  const Eigen::ArrayXXd sr = std::sqrt(5.0) * r2.sqrt();
  return (-5.0 / 6.0) * (1.0 + sr) * (-sr).exp();
}

// ---------------------------------------------------------------- linear

namespace {
std::vector<std::string> linearNames(int inputDim) {
  std::vector<std::string> names;
  for (int q = 0; q < inputDim; ++q) names.push_back("variance_" + std::to_string(q));
  return names;
}
Eigen::VectorXd checkedLinearValues(int inputDim, const Eigen::VectorXd& v) {
  if (v.size() != inputDim) {
    throw std::invalid_argument("linear kernel: need one variance per input dimension");
  }
  return v;
}
}  // namespace

LinearArdKernel::LinearArdKernel(int inputDim)
    : LeafKernel(inputDim, Eigen::VectorXd::Ones(std::max(inputDim, 0)), linearNames(inputDim)) {}
LinearArdKernel::LinearArdKernel(int inputDim, const Eigen::VectorXd& variances)
    : LeafKernel(inputDim, checkedLinearValues(inputDim, variances), linearNames(inputDim)) {}
std::unique_ptr<Kernel> LinearArdKernel::clone() const {
  return std::make_unique<LinearArdKernel>(*this);
}

Eigen::MatrixXd LinearArdKernel::crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const {
  return X * values_.asDiagonal() * X2.transpose();
}
Eigen::VectorXd LinearArdKernel::diagK(const Eigen::MatrixXd& X) const {
  return X.array().square().matrix() * values_;
}
Eigen::VectorXd LinearArdKernel::crossGradValues(const Eigen::MatrixXd& dK,
                                                 const Eigen::MatrixXd& X,
                                                 const Eigen::MatrixXd& X2) const {
  return (X.array() * (dK * X2).array()).colwise().sum().transpose();
}
Eigen::VectorXd LinearArdKernel::diagGradValues(const Eigen::VectorXd& dKdiag,
                                                const Eigen::MatrixXd& X) const {
  return X.array().square().matrix().transpose() * dKdiag;
}
Eigen::MatrixXd LinearArdKernel::crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& /*X*/,
                                            const Eigen::MatrixXd& X2) const {
  return dK * X2 * values_.asDiagonal();
}
Eigen::MatrixXd LinearArdKernel::diagGradX(const Eigen::VectorXd& dKdiag,
                                           const Eigen::MatrixXd& X) const {
  return 2.0 * dKdiag.asDiagonal() * X * values_.asDiagonal();
}

// ---------------------------------------------------------------- bias

BiasKernel::BiasKernel(int inputDim, double variance)
    : LeafKernel(inputDim, Eigen::VectorXd::Constant(1, variance), {"variance"}) {}
std::unique_ptr<Kernel> BiasKernel::clone() const { return std::make_unique<BiasKernel>(*this); }
Eigen::MatrixXd BiasKernel::crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const {
  return Eigen::MatrixXd::Constant(X.rows(), X2.rows(), variance());
}
Eigen::VectorXd BiasKernel::diagK(const Eigen::MatrixXd& X) const {
  return Eigen::VectorXd::Constant(X.rows(), variance());
}
Eigen::VectorXd BiasKernel::crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd&,
                                            const Eigen::MatrixXd&) const {
  return Eigen::VectorXd::Constant(1, dK.sum());
}
Eigen::VectorXd BiasKernel::diagGradValues(const Eigen::VectorXd& dKdiag,
                                           const Eigen::MatrixXd&) const {
  return Eigen::VectorXd::Constant(1, dKdiag.sum());
}
Eigen::MatrixXd BiasKernel::crossGradX(const Eigen::MatrixXd&, const Eigen::MatrixXd& X,
                                       const Eigen::MatrixXd&) const {
  return Eigen::MatrixXd::Zero(X.rows(), X.cols());
}
Eigen::MatrixXd BiasKernel::diagGradX(const Eigen::VectorXd&, const Eigen::MatrixXd& X) const {
  return Eigen::MatrixXd::Zero(X.rows(), X.cols());
}

// ---------------------------------------------------------------- white

WhiteKernel::WhiteKernel(int inputDim, double variance)
    : LeafKernel(inputDim, Eigen::VectorXd::Constant(1, variance), {"variance"}) {}
std::unique_ptr<Kernel> WhiteKernel::clone() const { return std::make_unique<WhiteKernel>(*this); }
Eigen::MatrixXd WhiteKernel::crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const {
  return Eigen::MatrixXd::Zero(X.rows(), X2.rows());
}
Eigen::MatrixXd WhiteKernel::symK(const Eigen::MatrixXd& X) const {
  return variance() * Eigen::MatrixXd::Identity(X.rows(), X.rows());
}
Eigen::VectorXd WhiteKernel::diagK(const Eigen::MatrixXd& X) const {
  return Eigen::VectorXd::Constant(X.rows(), variance());
}
Eigen::VectorXd WhiteKernel::crossGradValues(const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                             const Eigen::MatrixXd&) const {
  return Eigen::VectorXd::Zero(1);
}
Eigen::VectorXd WhiteKernel::symGradValues(const Eigen::MatrixXd& dK,
                                           const Eigen::MatrixXd&) const {
  return Eigen::VectorXd::Constant(1, dK.trace());
}
Eigen::VectorXd WhiteKernel::diagGradValues(const Eigen::VectorXd& dKdiag,
                                            const Eigen::MatrixXd&) const {
  return Eigen::VectorXd::Constant(1, dKdiag.sum());
}
Eigen::MatrixXd WhiteKernel::crossGradX(const Eigen::MatrixXd&, const Eigen::MatrixXd& X,
                                        const Eigen::MatrixXd&) const {
  return Eigen::MatrixXd::Zero(X.rows(), X.cols());
}
Eigen::MatrixXd WhiteKernel::symGradX(const Eigen::MatrixXd&, const Eigen::MatrixXd& X) const {
  return Eigen::MatrixXd::Zero(X.rows(), X.cols());
}
Eigen::MatrixXd WhiteKernel::diagGradX(const Eigen::VectorXd&, const Eigen::MatrixXd& X) const {
  return Eigen::MatrixXd::Zero(X.rows(), X.cols());
}

// ---------------------------------------------------------------- periodic

PeriodicKernel::PeriodicKernel(int inputDim, double variance, double period, double lengthscale)
    : LeafKernel(inputDim, Eigen::Vector3d(variance, period, lengthscale),
                 {"variance", "period", "lengthscale"}) {}
std::unique_ptr<Kernel> PeriodicKernel::clone() const {
  return std::make_unique<PeriodicKernel>(*this);
}

namespace {
// E_ij = sum_q sin^2(pi (x_iq - x2_jq) / p).
Eigen::ArrayXXd periodicSinSquares(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2, double p) {
  Eigen::ArrayXXd E = Eigen::ArrayXXd::Zero(X.rows(), X2.rows());
  for (Eigen::Index j = 0; j < X2.rows(); ++j) {
    for (Eigen::Index q = 0; q < X.cols(); ++q) {
      E.col(j) += ((kPiValue / p) * (X.col(q).array() - X2(j, q))).sin().square();
    }
  }
  return E;
}
}  // namespace

Eigen::MatrixXd PeriodicKernel::crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const {
  const double l = lengthscale();
  return (variance() * (-2.0 / (l * l) * periodicSinSquares(X, X2, period())).exp()).matrix();
}
Eigen::VectorXd PeriodicKernel::diagK(const Eigen::MatrixXd& X) const {
  return Eigen::VectorXd::Constant(X.rows(), variance());
}
Eigen::VectorXd PeriodicKernel::crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                                const Eigen::MatrixXd& X2) const {
  const double p = period(), l = lengthscale(), sf2 = variance();
  const Eigen::ArrayXXd E = periodicSinSquares(X, X2, p);
  const Eigen::ArrayXXd g = (-2.0 / (l * l) * E).exp();
  const Eigen::ArrayXXd W = dK.array() * sf2 * g;  // dL/dk * k
  // d sin^2(pi d / p) / dp = -sin(2 pi d / p) pi d / p^2.
  double dPeriod = 0.0;
  for (Eigen::Index j = 0; j < X2.rows(); ++j) {
    for (Eigen::Index q = 0; q < X.cols(); ++q) {
      const Eigen::ArrayXd d = X.col(q).array() - X2(j, q);
      dPeriod += (W.col(j) * d * ((2.0 * kPiValue / p) * d).sin()).sum();
    }
  }
  Eigen::VectorXd grad(3);
  grad(0) = (dK.array() * g).sum();
  grad(1) = dPeriod * 2.0 * kPiValue / (l * l * p * p);
  grad(2) = (W * E).sum() * 4.0 / (l * l * l);
  return grad;
}
Eigen::VectorXd PeriodicKernel::diagGradValues(const Eigen::VectorXd& dKdiag,
                                               const Eigen::MatrixXd&) const {
  return Eigen::Vector3d(dKdiag.sum(), 0.0, 0.0);
}
Eigen::MatrixXd PeriodicKernel::crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                           const Eigen::MatrixXd& X2) const {
  const double p = period(), l = lengthscale();
  const Eigen::ArrayXXd W =
      dK.array() * variance() * (-2.0 / (l * l) * periodicSinSquares(X, X2, p)).exp();
  // dk/dx_q = -k (2 / l^2) (pi / p) sin(2 pi (x_q - x'_q) / p).
  Eigen::MatrixXd grad = Eigen::MatrixXd::Zero(X.rows(), X.cols());
  for (Eigen::Index q = 0; q < X.cols(); ++q) {
    for (Eigen::Index j = 0; j < X2.rows(); ++j) {
      grad.col(q).array() +=
          W.col(j) * ((2.0 * kPiValue / p) * (X.col(q).array() - X2(j, q))).sin();
    }
  }
  return grad * (-2.0 * kPiValue / (l * l * p));
}
Eigen::MatrixXd PeriodicKernel::diagGradX(const Eigen::VectorXd&, const Eigen::MatrixXd& X) const {
  return Eigen::MatrixXd::Zero(X.rows(), X.cols());
}

// ---------------------------------------------------------------- sum

namespace {
int sumInputDim(const std::vector<std::unique_ptr<Kernel>>& components) {
  if (components.empty()) throw std::invalid_argument("sum kernel needs at least one component");
  for (const auto& c : components) {
    if (!c) throw std::invalid_argument("sum kernel: null component");
    if (c->inputDim() != components.front()->inputDim()) {
      throw std::invalid_argument("sum kernel: components have different input dimensions");
    }
  }
  return components.front()->inputDim();
}
}  // namespace

SumKernel::SumKernel(std::vector<std::unique_ptr<Kernel>> components)
    : Kernel(sumInputDim(components)), components_(std::move(components)) {}

SumKernel::SumKernel(const SumKernel& other) : Kernel(other) {
  for (const auto& c : other.components_) components_.push_back(c->clone());
}

SumKernel& SumKernel::operator=(const SumKernel& other) {
  if (this != &other) {
    Kernel::operator=(other);
    std::vector<std::unique_ptr<Kernel>> copies;
    for (const auto& c : other.components_) copies.push_back(c->clone());
    components_ = std::move(copies);
  }
  return *this;
}

std::unique_ptr<Kernel> SumKernel::clone() const { return std::make_unique<SumKernel>(*this); }

std::string SumKernel::name() const {
  std::string out;
  for (const auto& c : components_) out += (out.empty() ? "" : "+") + c->name();
  return out;
}

int SumKernel::numParams() const {
  int n = 0;
  for (const auto& c : components_) n += c->numParams();
  return n;
}

int SumKernel::paramOffset(int i) const {
  if (i < 0 || i >= numComponents()) throw std::out_of_range("SumKernel::paramOffset");
  int offset = 0;
  for (int k = 0; k < i; ++k) offset += components_[static_cast<size_t>(k)]->numParams();
  return offset;
}

Eigen::VectorXd SumKernel::values() const {
  Eigen::VectorXd v(numParams());
  int offset = 0;
  for (const auto& c : components_) {
    v.segment(offset, c->numParams()) = c->values();
    offset += c->numParams();
  }
  return v;
}

std::vector<std::string> SumKernel::paramNames() const {
  std::vector<std::string> names;
  for (size_t i = 0; i < components_.size(); ++i) {
    for (const auto& n : components_[i]->paramNames()) {
      names.push_back(components_[i]->name() + std::to_string(i) + "." + n);
    }
  }
  return names;
}

void SumKernel::assignValues(const Eigen::VectorXd& values) {
  int offset = 0;
  for (auto& c : components_) {
    c->assignValues(values.segment(offset, c->numParams()));
    offset += c->numParams();
  }
}

Eigen::MatrixXd SumKernel::crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(X.rows(), X2.rows());
  for (const auto& c : components_) K += c->crossK(X, X2);
  return K;
}
Eigen::MatrixXd SumKernel::symK(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(X.rows(), X.rows());
  for (const auto& c : components_) K += c->symK(X);
  return K;
}
Eigen::VectorXd SumKernel::diagK(const Eigen::MatrixXd& X) const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(X.rows());
  for (const auto& c : components_) d += c->diagK(X);
  return d;
}

Eigen::VectorXd SumKernel::crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                           const Eigen::MatrixXd& X2) const {
  Eigen::VectorXd g(numParams());
  int offset = 0;
  for (const auto& c : components_) {
    g.segment(offset, c->numParams()) = c->crossGradValues(dK, X, X2);
    offset += c->numParams();
  }
  return g;
}
Eigen::VectorXd SumKernel::symGradValues(const Eigen::MatrixXd& dK,
                                         const Eigen::MatrixXd& X) const {
  Eigen::VectorXd g(numParams());
  int offset = 0;
  for (const auto& c : components_) {
    g.segment(offset, c->numParams()) = c->symGradValues(dK, X);
    offset += c->numParams();
  }
  return g;
}
Eigen::VectorXd SumKernel::diagGradValues(const Eigen::VectorXd& dKdiag,
                                          const Eigen::MatrixXd& X) const {
  Eigen::VectorXd g(numParams());
  int offset = 0;
  for (const auto& c : components_) {
    g.segment(offset, c->numParams()) = c->diagGradValues(dKdiag, X);
    offset += c->numParams();
  }
  return g;
}

Eigen::MatrixXd SumKernel::crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                      const Eigen::MatrixXd& X2) const {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(X.rows(), X.cols());
  for (const auto& c : components_) g += c->crossGradX(dK, X, X2);
  return g;
}
Eigen::MatrixXd SumKernel::symGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(X.rows(), X.cols());
  for (const auto& c : components_) g += c->symGradX(dK, X);
  return g;
}
Eigen::MatrixXd SumKernel::diagGradX(const Eigen::VectorXd& dKdiag,
                                     const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(X.rows(), X.cols());
  for (const auto& c : components_) g += c->diagGradX(dKdiag, X);
  return g;
}

// ---------------------------------------------------------------- factory

namespace {

std::unique_ptr<Kernel> makeComponent(const std::string& name, int inputDim) {
  if (name == "rbf") return std::make_unique<RbfArdKernel>(inputDim);
  if (name == "linear") return std::make_unique<LinearArdKernel>(inputDim);
  if (name == "bias") return std::make_unique<BiasKernel>(inputDim);
  if (name == "white") return std::make_unique<WhiteKernel>(inputDim);
  if (name == "matern32") return std::make_unique<Matern32Kernel>(inputDim);
  if (name == "matern52") return std::make_unique<Matern52Kernel>(inputDim);
  if (name == "periodic") return std::make_unique<PeriodicKernel>(inputDim);
  throw std::invalid_argument(
      "unknown kernel '" + name +
      "' (known: rbf, linear, bias, white, matern32, matern52, periodic, and '+' sums)");
}

}  // namespace

std::unique_ptr<Kernel> makeKernel(const std::string& name, int inputDim) {
  if (inputDim < 1) throw std::invalid_argument("kernel input dimension must be at least 1");
  std::string clean;
  for (char ch : name) {
    if (!std::isspace(static_cast<unsigned char>(ch))) {
      clean.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
    }
  }
  std::vector<std::unique_ptr<Kernel>> parts;
  size_t start = 0;
  while (true) {
    const size_t plus = clean.find('+', start);
    const std::string part =
        clean.substr(start, plus == std::string::npos ? std::string::npos : plus - start);
    if (part.empty()) {
      throw std::invalid_argument("kernel name '" + name + "' has an empty component");
    }
    parts.push_back(makeComponent(part, inputDim));
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  if (parts.size() == 1) return std::move(parts.front());
  return std::make_unique<SumKernel>(std::move(parts));
}

}  // namespace motionlab
