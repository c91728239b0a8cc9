#pragma once
// Covariance functions with analytic gradients for hyperparameters and inputs.
//
// Every hyperparameter is positive. A kernel stores the positive values; an optimiser sees the
// flat vector of unconstrained parameters u with value = T(u), T = exp (default) or softplus.
// Inputs are row-wise: X is N x Q (one point per row).
//
// Conventions
//  * K(X) is the covariance of X with itself and includes the white-noise term; K(X, X2) is a
//    cross-covariance and never does (the white kernel has zero cross-covariance, also when X2
//    happens to equal X). Kdiag(X) is the diagonal of K(X).
//  * Gradients take dL/dK (any matrix, not necessarily symmetric) and return dL/dvalues,
//    dL/dparams (unconstrained) or dL/dX. For K(X) the input gradient counts both arguments.
//  * ARD stationary kernels (RBF, Matern 3/2, Matern 5/2) are parameterised as in MODELS.md:
//    values = [variance, alpha_1 .. alpha_Q], alpha_q the inverse squared lengthscales, and
//    r^2 = sum_q alpha_q (x_q - x'_q)^2. The Matern kernels are ARD (one alpha per dimension).
//  * Any dimension mismatch or non-positive / non-finite value throws std::invalid_argument.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace motionlab {

// How positive values map to unconstrained parameters.
enum class PositiveTransform {
  Log,       // value = exp(u)
  Softplus,  // value = log(1 + exp(u))
};

// value = T(u), u = T^-1(value) and dvalue/du expressed through the value, elementwise.
// Values that would underflow to 0 are clamped to the smallest positive normal double.
Eigen::VectorXd transformToValues(const Eigen::VectorXd& params, PositiveTransform transform);
Eigen::VectorXd transformToParams(const Eigen::VectorXd& values, PositiveTransform transform);
Eigen::VectorXd transformDerivative(const Eigen::VectorXd& values, PositiveTransform transform);

class Kernel {
 public:
  explicit Kernel(int inputDim);
  virtual ~Kernel() = default;
  Kernel(const Kernel&) = default;
  Kernel& operator=(const Kernel&) = default;

  virtual std::unique_ptr<Kernel> clone() const = 0;
  // Factory spelling of this kernel ("rbf", "rbf+white+bias", ...).
  virtual std::string name() const = 0;
  int inputDim() const { return inputDim_; }

  // Positive hyperparameter values, in a fixed flat order (sums: the components' in order).
  virtual int numParams() const = 0;
  virtual Eigen::VectorXd values() const = 0;
  void setValues(const Eigen::VectorXd& values);  // checks size, positivity, finiteness
  virtual std::vector<std::string> paramNames() const = 0;

  // The unconstrained view used by optimisers.
  PositiveTransform transform() const { return transform_; }
  void setTransform(PositiveTransform transform) { transform_ = transform; }
  Eigen::VectorXd params() const;
  void setParams(const Eigen::VectorXd& params);
  // Chain rule: dL/dvalues -> dL/dparams.
  Eigen::VectorXd valuesGradientToParams(const Eigen::VectorXd& dValues) const;

  // Covariances.
  Eigen::MatrixXd K(const Eigen::MatrixXd& X) const;
  Eigen::MatrixXd K(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const;
  Eigen::VectorXd Kdiag(const Eigen::MatrixXd& X) const;

  // dL/dvalues given dL/dK(X), dL/dK(X, X2) or dL/dKdiag(X).
  Eigen::VectorXd gradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const;
  Eigen::VectorXd gradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& X2) const;
  Eigen::VectorXd gradValuesDiag(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const;

  // The same w.r.t. the unconstrained parameters.
  Eigen::VectorXd gradParams(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const;
  Eigen::VectorXd gradParams(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& X2) const;
  Eigen::VectorXd gradParamsDiag(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const;

  // dL/dX (N x Q). For K(X, X2) only X's dependence is differentiated (X2 held fixed).
  Eigen::MatrixXd gradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const;
  Eigen::MatrixXd gradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                        const Eigen::MatrixXd& X2) const;
  Eigen::MatrixXd gradXDiag(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const;

 protected:
  // Inputs are validated by the public wrappers before these are called.
  virtual void assignValues(const Eigen::VectorXd& values) = 0;
  virtual Eigen::MatrixXd crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const = 0;
  virtual Eigen::MatrixXd symK(const Eigen::MatrixXd& X) const { return crossK(X, X); }
  virtual Eigen::VectorXd diagK(const Eigen::MatrixXd& X) const = 0;
  virtual Eigen::VectorXd crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                          const Eigen::MatrixXd& X2) const = 0;
  virtual Eigen::VectorXd symGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const {
    return crossGradValues(dK, X, X);
  }
  virtual Eigen::VectorXd diagGradValues(const Eigen::VectorXd& dKdiag,
                                         const Eigen::MatrixXd& X) const = 0;
  // Assumes k(a, b) = k(b, a) (all kernels here), so the second argument's share is the first
  // argument's with dK transposed.
  virtual Eigen::MatrixXd crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                     const Eigen::MatrixXd& X2) const = 0;
  virtual Eigen::MatrixXd symGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const;
  virtual Eigen::MatrixXd diagGradX(const Eigen::VectorXd& dKdiag,
                                    const Eigen::MatrixXd& X) const = 0;

  friend class SumKernel;  // forwards the protected hooks to its components

 private:
  void checkInputs(const Eigen::MatrixXd& X) const;

  int inputDim_;
  PositiveTransform transform_ = PositiveTransform::Log;
};

// A kernel whose parameters are a plain vector of positive values.
class LeafKernel : public Kernel {
 public:
  LeafKernel(int inputDim, Eigen::VectorXd values, std::vector<std::string> names);
  int numParams() const override { return static_cast<int>(values_.size()); }
  Eigen::VectorXd values() const override { return values_; }
  std::vector<std::string> paramNames() const override { return names_; }

 protected:
  void assignValues(const Eigen::VectorXd& values) override { values_ = values; }
  Eigen::VectorXd values_;

 private:
  std::vector<std::string> names_;
};

// k = variance * g(r^2), r^2 = sum_q alpha_q (x_q - x'_q)^2; values = [variance, alpha_1..Q].
class StationaryArdKernel : public LeafKernel {
 public:
  StationaryArdKernel(int inputDim, double variance, const Eigen::VectorXd& alpha);
  double variance() const { return values_(0); }
  Eigen::VectorXd alpha() const { return values_.tail(inputDim()); }
  // Squared scaled distances r^2 (N x N2), computed from exact differences.
  Eigen::MatrixXd scaledSquaredDistances(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const;

 protected:
  // g(r^2) and dg/d(r^2), elementwise; g(0) must be 1.
  virtual Eigen::ArrayXXd profile(const Eigen::ArrayXXd& r2) const = 0;
  virtual Eigen::ArrayXXd profileDerivative(const Eigen::ArrayXXd& r2) const = 0;

  Eigen::MatrixXd crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd diagK(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd diagGradValues(const Eigen::VectorXd& dKdiag,
                                 const Eigen::MatrixXd& X) const override;
  Eigen::MatrixXd crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& X2) const override;
  Eigen::MatrixXd diagGradX(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const override;
};

// ARD squared exponential: variance * exp(-0.5 r^2).
class RbfArdKernel : public StationaryArdKernel {
 public:
  explicit RbfArdKernel(int inputDim, double variance = 1.0);
  RbfArdKernel(int inputDim, double variance, const Eigen::VectorXd& alpha);
  std::unique_ptr<Kernel> clone() const override;
  std::string name() const override { return "rbf"; }

 protected:
  Eigen::ArrayXXd profile(const Eigen::ArrayXXd& r2) const override;
  Eigen::ArrayXXd profileDerivative(const Eigen::ArrayXXd& r2) const override;
};

// ARD Matern 3/2: variance * (1 + sqrt(3) r) exp(-sqrt(3) r).
class Matern32Kernel : public StationaryArdKernel {
 public:
  explicit Matern32Kernel(int inputDim, double variance = 1.0);
  Matern32Kernel(int inputDim, double variance, const Eigen::VectorXd& alpha);
  std::unique_ptr<Kernel> clone() const override;
  std::string name() const override { return "matern32"; }

 protected:
  Eigen::ArrayXXd profile(const Eigen::ArrayXXd& r2) const override;
  Eigen::ArrayXXd profileDerivative(const Eigen::ArrayXXd& r2) const override;
};

// ARD Matern 5/2: variance * (1 + sqrt(5) r + 5/3 r^2) exp(-sqrt(5) r).
class Matern52Kernel : public StationaryArdKernel {
 public:
  explicit Matern52Kernel(int inputDim, double variance = 1.0);
  Matern52Kernel(int inputDim, double variance, const Eigen::VectorXd& alpha);
  std::unique_ptr<Kernel> clone() const override;
  std::string name() const override { return "matern52"; }

 protected:
  Eigen::ArrayXXd profile(const Eigen::ArrayXXd& r2) const override;
  Eigen::ArrayXXd profileDerivative(const Eigen::ArrayXXd& r2) const override;
};

// ARD linear: sum_q a_q x_q x'_q; values = [a_1..a_Q].
class LinearArdKernel : public LeafKernel {
 public:
  explicit LinearArdKernel(int inputDim);
  LinearArdKernel(int inputDim, const Eigen::VectorXd& variances);
  std::unique_ptr<Kernel> clone() const override;
  std::string name() const override { return "linear"; }
  Eigen::VectorXd variances() const { return values_; }

 protected:
  Eigen::MatrixXd crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd diagK(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd diagGradValues(const Eigen::VectorXd& dKdiag,
                                 const Eigen::MatrixXd& X) const override;
  Eigen::MatrixXd crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& X2) const override;
  Eigen::MatrixXd diagGradX(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const override;
};

// Constant: k = variance; values = [variance].
class BiasKernel : public LeafKernel {
 public:
  explicit BiasKernel(int inputDim, double variance = 1.0);
  std::unique_ptr<Kernel> clone() const override;
  std::string name() const override { return "bias"; }
  double variance() const { return values_(0); }

 protected:
  Eigen::MatrixXd crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd diagK(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd diagGradValues(const Eigen::VectorXd& dKdiag,
                                 const Eigen::MatrixXd& X) const override;
  Eigen::MatrixXd crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& X2) const override;
  Eigen::MatrixXd diagGradX(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const override;
};

// White noise: K(X) = variance * I, K(X, X2) = 0; values = [variance].
class WhiteKernel : public LeafKernel {
 public:
  explicit WhiteKernel(int inputDim, double variance = 1.0);
  std::unique_ptr<Kernel> clone() const override;
  std::string name() const override { return "white"; }
  double variance() const { return values_(0); }

 protected:
  Eigen::MatrixXd crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const override;
  Eigen::MatrixXd symK(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd diagK(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd symGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd diagGradValues(const Eigen::VectorXd& dKdiag,
                                 const Eigen::MatrixXd& X) const override;
  Eigen::MatrixXd crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& X2) const override;
  Eigen::MatrixXd symGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const override;
  Eigen::MatrixXd diagGradX(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const override;
};

// Standard periodic (MacKay): variance * exp(-2 sum_q sin^2(pi (x_q - x'_q) / period) / l^2),
// one period and one lengthscale shared by all input dimensions;
// values = [variance, period, lengthscale].
class PeriodicKernel : public LeafKernel {
 public:
  explicit PeriodicKernel(int inputDim, double variance = 1.0, double period = 1.0,
                          double lengthscale = 1.0);
  std::unique_ptr<Kernel> clone() const override;
  std::string name() const override { return "periodic"; }
  double variance() const { return values_(0); }
  double period() const { return values_(1); }
  double lengthscale() const { return values_(2); }

 protected:
  Eigen::MatrixXd crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd diagK(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd diagGradValues(const Eigen::VectorXd& dKdiag,
                                 const Eigen::MatrixXd& X) const override;
  Eigen::MatrixXd crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& X2) const override;
  Eigen::MatrixXd diagGradX(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const override;
};

// Sum of kernels on the same inputs. Owns deep copies of its components; the parameter vector
// is the concatenation of the components' (the sum's transform applies to all of them).
class SumKernel : public Kernel {
 public:
  explicit SumKernel(std::vector<std::unique_ptr<Kernel>> components);
  SumKernel(const SumKernel& other);
  SumKernel& operator=(const SumKernel& other);
  std::unique_ptr<Kernel> clone() const override;
  std::string name() const override;
  int numParams() const override;
  Eigen::VectorXd values() const override;
  std::vector<std::string> paramNames() const override;

  int numComponents() const { return static_cast<int>(components_.size()); }
  const Kernel& component(int i) const { return *components_.at(static_cast<size_t>(i)); }
  // Offset of component i's values in the flat vector.
  int paramOffset(int i) const;

 protected:
  void assignValues(const Eigen::VectorXd& values) override;
  Eigen::MatrixXd crossK(const Eigen::MatrixXd& X, const Eigen::MatrixXd& X2) const override;
  Eigen::MatrixXd symK(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd diagK(const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd crossGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& X2) const override;
  Eigen::VectorXd symGradValues(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const override;
  Eigen::VectorXd diagGradValues(const Eigen::VectorXd& dKdiag,
                                 const Eigen::MatrixXd& X) const override;
  Eigen::MatrixXd crossGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& X2) const override;
  Eigen::MatrixXd symGradX(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& X) const override;
  Eigen::MatrixXd diagGradX(const Eigen::VectorXd& dKdiag, const Eigen::MatrixXd& X) const override;

 private:
  std::vector<std::unique_ptr<Kernel>> components_;
};

// Builds a kernel from its name: "rbf", "linear", "bias", "white", "matern32", "matern52",
// "periodic", or a '+'-separated sum such as "rbf+white+bias" (case and spaces ignored).
// All values start at 1 (alpha_q = 1, linear variances 1, period 1, lengthscale 1).
// Throws std::invalid_argument on an unknown or empty component or inputDim < 1.
std::unique_ptr<Kernel> makeKernel(const std::string& name, int inputDim);

}  // namespace motionlab
