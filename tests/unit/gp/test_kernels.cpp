// Unit tests of the covariance functions and their gradients (core/gp/kernel.h).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/gp/kernel.h"

using namespace motionlab;

namespace {

Eigen::MatrixXd randomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng,
                             double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
  return m;
}

// Central differences of a scalar function of a matrix argument.
Eigen::MatrixXd numericGradient(const std::function<double(const Eigen::MatrixXd&)>& f,
                                const Eigen::MatrixXd& x, double h = 1e-5) {
  Eigen::MatrixXd g(x.rows(), x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      Eigen::MatrixXd xp = x, xm = x;
      xp(i, j) += h;
      xm(i, j) -= h;
      g(i, j) = (f(xp) - f(xm)) / (2.0 * h);
    }
  }
  return g;
}

// |analytic - numeric| <= tol * max(1, max |numeric|), entrywise.
::testing::AssertionResult gradientsMatch(const Eigen::MatrixXd& analytic,
                                          const Eigen::MatrixXd& numeric, double tol = 1e-6) {
  if (analytic.rows() != numeric.rows() || analytic.cols() != numeric.cols()) {
    return ::testing::AssertionFailure() << "shape mismatch";
  }
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  const double err = (analytic - numeric).cwiseAbs().maxCoeff();
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max error " << err << " (scale " << scale << ")\n"
                                       << "analytic:\n"
                                       << analytic << "\nnumeric:\n"
                                       << numeric;
}

// A kernel with random, non-default positive values (periods kept away from tiny values).
std::unique_ptr<Kernel> randomKernel(const std::string& name, int Q, std::mt19937& rng) {
  auto k = makeKernel(name, Q);
  std::uniform_real_distribution<double> uniform(0.5, 2.0);
  Eigen::VectorXd v(k->numParams());
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = uniform(rng);
  k->setValues(v);
  return k;
}

const std::vector<std::string> kAllKernels = {
    "rbf",      "linear",         "bias",
    "white",    "matern32",       "matern52",
    "periodic", "rbf+white+bias", "matern52+periodic+linear"};

class KernelGradientTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    rng_.seed(20240613u);
    kernel_ = randomKernel(GetParam(), kQ, rng_);
    X_ = randomMatrix(6, kQ, rng_);
    X2_ = randomMatrix(5, kQ, rng_);
    G_ = randomMatrix(6, 5, rng_);
    Gsym_ = randomMatrix(6, 6, rng_);  // deliberately not symmetric
    g_ = randomMatrix(6, 1, rng_);
  }
  static constexpr int kQ = 3;
  std::mt19937 rng_;
  std::unique_ptr<Kernel> kernel_;
  Eigen::MatrixXd X_, X2_, G_, Gsym_, g_;
};

TEST_P(KernelGradientTest, HyperparametersOfCrossCovariance) {
  for (PositiveTransform t : {PositiveTransform::Log, PositiveTransform::Softplus}) {
    kernel_->setTransform(t);
    const Eigen::VectorXd u0 = kernel_->params();
    auto k = kernel_->clone();
    auto f = [&](const Eigen::MatrixXd& u) {
      k->setParams(u);
      return (G_.array() * k->K(X_, X2_).array()).sum();
    };
    const Eigen::MatrixXd numeric = numericGradient(f, u0);
    EXPECT_TRUE(gradientsMatch(kernel_->gradParams(G_, X_, X2_), numeric));
  }
}

TEST_P(KernelGradientTest, HyperparametersOfSymmetricCovariance) {
  for (PositiveTransform t : {PositiveTransform::Log, PositiveTransform::Softplus}) {
    kernel_->setTransform(t);
    auto k = kernel_->clone();
    auto f = [&](const Eigen::MatrixXd& u) {
      k->setParams(u);
      return (Gsym_.array() * k->K(X_).array()).sum();
    };
    const Eigen::MatrixXd numeric = numericGradient(f, kernel_->params());
    EXPECT_GT(numeric.cwiseAbs().maxCoeff(), 1e-3);  // every kernel depends on its parameters
    EXPECT_TRUE(gradientsMatch(kernel_->gradParams(Gsym_, X_), numeric));
  }
}

TEST_P(KernelGradientTest, HyperparametersOfDiagonal) {
  auto k = kernel_->clone();
  auto f = [&](const Eigen::MatrixXd& u) {
    k->setParams(u);
    return g_.col(0).dot(k->Kdiag(X_));
  };
  EXPECT_TRUE(gradientsMatch(kernel_->gradParamsDiag(g_.col(0), X_),
                             numericGradient(f, kernel_->params())));
  // Values-space gradient of the diagonal, checked against the chain rule.
  EXPECT_TRUE(
      gradientsMatch(kernel_->valuesGradientToParams(kernel_->gradValuesDiag(g_.col(0), X_)),
                     kernel_->gradParamsDiag(g_.col(0), X_), 1e-14));
}

TEST_P(KernelGradientTest, InputsOfCrossCovariance) {
  auto f = [&](const Eigen::MatrixXd& X) {
    return (G_.array() * kernel_->K(X, X2_).array()).sum();
  };
  EXPECT_TRUE(gradientsMatch(kernel_->gradX(G_, X_, X2_), numericGradient(f, X_)));
}

TEST_P(KernelGradientTest, InputsOfSymmetricCovariance) {
  auto f = [&](const Eigen::MatrixXd& X) { return (Gsym_.array() * kernel_->K(X).array()).sum(); };
  EXPECT_TRUE(gradientsMatch(kernel_->gradX(Gsym_, X_), numericGradient(f, X_)));
}

TEST_P(KernelGradientTest, InputsOfDiagonal) {
  auto f = [&](const Eigen::MatrixXd& X) { return g_.col(0).dot(kernel_->Kdiag(X)); };
  EXPECT_TRUE(gradientsMatch(kernel_->gradXDiag(g_.col(0), X_), numericGradient(f, X_)));
}

TEST_P(KernelGradientTest, DiagonalMatchesFullAndCovarianceIsPsd) {
  const Eigen::MatrixXd K = kernel_->K(X_);
  EXPECT_LT((K.diagonal() - kernel_->Kdiag(X_)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-14);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-10 * std::max(1.0, eig.eigenvalues().maxCoeff()));
}

TEST_P(KernelGradientTest, CloneIsDeepAndEqual) {
  auto copy = kernel_->clone();
  EXPECT_EQ(copy->name(), kernel_->name());
  EXPECT_EQ((copy->K(X_, X2_) - kernel_->K(X_, X2_)).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd before = kernel_->values();
  copy->setValues(Eigen::VectorXd::Constant(copy->numParams(), 0.3));
  EXPECT_EQ((kernel_->values() - before).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(static_cast<int>(kernel_->paramNames().size()), kernel_->numParams());
}

INSTANTIATE_TEST_SUITE_P(KernelAll, KernelGradientTest, ::testing::ValuesIn(kAllKernels),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param;
                           for (char& c : s)
                             if (c == '+') c = '_';
                           return s;
                         });

}  // namespace

TEST(KernelValues, ClosedFormsAtKnownPoints) {
  const Eigen::RowVector2d x(0.3, -1.0), y(1.1, 0.5);
  const Eigen::Vector2d alpha(0.7, 2.0);
  const double r2 = 0.7 * 0.8 * 0.8 + 2.0 * 1.5 * 1.5, r = std::sqrt(r2);
  EXPECT_NEAR(RbfArdKernel(2, 1.3, alpha).K(x, y)(0, 0), 1.3 * std::exp(-0.5 * r2), 1e-15);
  EXPECT_NEAR(Matern32Kernel(2, 1.3, alpha).K(x, y)(0, 0),
              1.3 * (1 + std::sqrt(3.0) * r) * std::exp(-std::sqrt(3.0) * r), 1e-15);
  EXPECT_NEAR(Matern52Kernel(2, 1.3, alpha).K(x, y)(0, 0),
              1.3 * (1 + std::sqrt(5.0) * r + 5.0 / 3.0 * r2) * std::exp(-std::sqrt(5.0) * r),
              1e-15);
  EXPECT_NEAR(LinearArdKernel(2, alpha).K(x, y)(0, 0), 0.7 * 0.3 * 1.1 - 2.0 * 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(BiasKernel(2, 0.4).K(x, y)(0, 0), 0.4);
  const double pi = std::acos(-1.0), p = 1.7, l = 0.9;
  const double e = std::pow(std::sin(pi * 0.8 / p), 2) + std::pow(std::sin(pi * 1.5 / p), 2);
  EXPECT_NEAR(PeriodicKernel(2, 1.3, p, l).K(x, y)(0, 0), 1.3 * std::exp(-2.0 * e / (l * l)),
              1e-15);
  // The periodic kernel repeats with its period in every dimension.
  const Eigen::RowVector2d shifted = y + Eigen::RowVector2d(p, 2 * p);
  EXPECT_NEAR(PeriodicKernel(2, 1.3, p, l).K(x, shifted)(0, 0),
              PeriodicKernel(2, 1.3, p, l).K(x, y)(0, 0), 1e-13);
}

TEST(KernelValues, WhiteIsOnlyOnTheSymmetricDiagonal) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd X = randomMatrix(4, 2, rng);
  WhiteKernel white(2, 0.25);
  EXPECT_EQ((white.K(X) - 0.25 * Eigen::MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(white.K(X, X).cwiseAbs().maxCoeff(), 0.0);  // cross-covariance: zero even for X2 = X
  EXPECT_EQ((white.Kdiag(X).array() - 0.25).abs().maxCoeff(), 0.0);
  auto sum = makeKernel("rbf+white", 2);
  EXPECT_NEAR((sum->K(X) - sum->K(X, X)).trace(), 4.0, 1e-14);  // default white variance 1
}

TEST(KernelValues, SumIsTheSumOfItsComponents) {
  std::mt19937 rng(5);
  const Eigen::MatrixXd X = randomMatrix(5, 3, rng), X2 = randomMatrix(4, 3, rng);
  auto sum = randomKernel("rbf+linear+periodic+bias", 3, rng);
  const auto& s = dynamic_cast<const SumKernel&>(*sum);
  ASSERT_EQ(s.numComponents(), 4);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(5, 4);
  int offset = 0;
  for (int i = 0; i < s.numComponents(); ++i) {
    expected += s.component(i).K(X, X2);
    EXPECT_EQ(s.paramOffset(i), offset);
    EXPECT_EQ((s.values().segment(offset, s.component(i).numParams()) - s.component(i).values())
                  .cwiseAbs()
                  .maxCoeff(),
              0.0);
    offset += s.component(i).numParams();
  }
  EXPECT_EQ(offset, sum->numParams());
  EXPECT_LT((sum->K(X, X2) - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(sum->name(), "rbf+linear+periodic+bias");
}

TEST(KernelValues, StationaryKernelsDependOnDifferencesOnly) {
  std::mt19937 rng(11);
  const Eigen::MatrixXd X = randomMatrix(4, 2, rng), X2 = randomMatrix(3, 2, rng);
  const Eigen::RowVector2d shift(1000.0, -2500.0);
  for (const char* name : {"rbf", "matern32", "matern52", "periodic"}) {
    auto k = randomKernel(name, 2, rng);
    const Eigen::MatrixXd K0 = k->K(X, X2);
    const Eigen::MatrixXd K1 = k->K(X.rowwise() + shift, X2.rowwise() + shift);
    EXPECT_LT((K0 - K1).cwiseAbs().maxCoeff(), 1e-10) << name;
  }
}

TEST(KernelTransform, RoundTripsAndDerivatives) {
  const Eigen::Vector4d values(1e-8, 0.3, 1.0, 800.0);
  for (PositiveTransform t : {PositiveTransform::Log, PositiveTransform::Softplus}) {
    const Eigen::VectorXd u = transformToParams(values, t);
    const Eigen::VectorXd back = transformToValues(u, t);
    EXPECT_LT(((back - values).array() / values.array()).abs().maxCoeff(), 1e-12);
    const double h = 1e-6;
    const Eigen::VectorXd numeric =
        (transformToValues(u.array() + h, t) - transformToValues(u.array() - h, t)) / (2 * h);
    EXPECT_LT(
        ((transformDerivative(values, t) - numeric).array() / numeric.array()).abs().maxCoeff(),
        1e-6);
  }
  EXPECT_NEAR(transformToValues(Eigen::VectorXd::Constant(1, 0.0), PositiveTransform::Softplus)(0),
              std::log(2.0), 1e-15);
  EXPECT_GT(transformToValues(Eigen::VectorXd::Constant(1, -1000.0), PositiveTransform::Log)(0),
            0.0);
  EXPECT_THROW(transformToParams(Eigen::VectorXd::Constant(1, 0.0), PositiveTransform::Log),
               std::invalid_argument);
}

TEST(KernelTransform, RejectsInvalidValues) {
  auto k = makeKernel("rbf", 2);
  EXPECT_THROW(k->setValues(Eigen::Vector3d(1.0, -1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(k->setValues(Eigen::Vector2d(1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(k->setValues(Eigen::Vector3d(1.0, std::nan(""), 1.0)), std::invalid_argument);
  EXPECT_THROW(k->setParams(Eigen::Vector3d(0.0, std::nan(""), 0.0)), std::invalid_argument);
  EXPECT_THROW(k->K(Eigen::MatrixXd::Zero(3, 3)), std::invalid_argument);
  EXPECT_THROW(k->gradParams(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(3, 2)),
               std::invalid_argument);
  k->setParams(Eigen::Vector3d(0.0, std::log(2.0), std::log(3.0)));
  EXPECT_NEAR(k->values()(1), 2.0, 1e-15);
  EXPECT_NEAR(k->values()(2), 3.0, 1e-15);
}

TEST(KernelFactory, BuildsKnownNamesAndSums) {
  for (const char* name : {"rbf", "linear", "bias", "white", "matern32", "matern52", "periodic"}) {
    EXPECT_EQ(makeKernel(name, 3)->name(), name);
  }
  EXPECT_EQ(makeKernel("rbf", 3)->numParams(), 4);
  EXPECT_EQ(makeKernel("linear", 3)->numParams(), 3);
  EXPECT_EQ(makeKernel("periodic", 3)->numParams(), 3);
  auto sum = makeKernel(" RBF + White+bias ", 3);
  EXPECT_EQ(sum->name(), "rbf+white+bias");
  EXPECT_EQ(sum->numParams(), 6);
  EXPECT_NE(dynamic_cast<SumKernel*>(sum.get()), nullptr);
  EXPECT_NE(dynamic_cast<RbfArdKernel*>(makeKernel("rbf", 1).get()), nullptr);
}

TEST(KernelFactory, UnknownNamesThrow) {
  for (const char* name :
       {"rbff", "", "rbf+", "+rbf", "rbf++bias", "rbf+foo", "matern12", "rbf*bias"}) {
    EXPECT_THROW(makeKernel(name, 2), std::invalid_argument) << "'" << name << "'";
  }
  EXPECT_THROW(makeKernel("rbf", 0), std::invalid_argument);
  std::vector<std::unique_ptr<Kernel>> mixed;
  mixed.push_back(makeKernel("rbf", 2));
  mixed.push_back(makeKernel("bias", 3));
  EXPECT_THROW(SumKernel{std::move(mixed)}, std::invalid_argument);
}
