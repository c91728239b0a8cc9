// Unit tests of the optimisers (core/numerics/optimizer.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "core/numerics/optimizer.h"

using namespace motionlab;

namespace {

double rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
  gradient.setZero(x.size());
  double value = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x(i + 1) - x(i) * x(i), b = 1 - x(i);
    value += 100 * a * a + b * b;
    gradient(i) += -400 * a * x(i) - 2 * b;
    gradient(i + 1) += 200 * a;
  }
  return value;
}

// A random, well-conditioned positive definite quadratic 0.5 x'Ax - b'x.
struct Quadratic {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  explicit Quadratic(int n) {
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    Eigen::MatrixXd R(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) R(i, j) = normal(rng);
    A = R * R.transpose() / n + Eigen::MatrixXd::Identity(n, n);
    b = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  }
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
    gradient = A * x - b;
    return 0.5 * x.dot(A * x) - b.dot(x);
  }
};

OptimiserOptions scg(int iterations) {
  OptimiserOptions options;
  options.method = OptimiserMethod::ScaledConjugateGradient;
  options.maxIterations = iterations;
  return options;
}

}  // namespace

TEST(Optimizer, MethodNamesRoundTripAndUnknownIsRefused) {
  for (OptimiserMethod method : {OptimiserMethod::Lbfgs, OptimiserMethod::ScaledConjugateGradient})
    EXPECT_EQ(parseOptimiserMethod(optimiserMethodName(method)), method);
  EXPECT_THROW(parseOptimiserMethod("newton"), std::invalid_argument);
}

TEST(Optimizer, ScgSolvesAQuadraticToItsExactMinimum) {
  const Quadratic quadratic(20);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(20);
  const OptimiserResult result = minimise(quadratic, x, scg(200), nullptr, nullptr);
  const Eigen::VectorXd exact = quadratic.A.ldlt().solve(quadratic.b);
  EXPECT_LT((x - exact).norm(), 1e-6 * exact.norm());
  EXPECT_NEAR(result.value, -0.5 * quadratic.b.dot(exact), 1e-9);
}

TEST(Optimizer, ScgAndLbfgsBothFindTheRosenbrockMinimum) {
  for (OptimiserMethod method :
       {OptimiserMethod::Lbfgs, OptimiserMethod::ScaledConjugateGradient}) {
    Eigen::VectorXd x(4);
    x << -1.2, 1.0, -1.2, 1.0;
    OptimiserOptions options = scg(5000);
    options.method = method;
    const OptimiserResult result = minimise(rosenbrock, x, options, nullptr, nullptr);
    EXPECT_LT((x - Eigen::VectorXd::Ones(4)).norm(), 1e-4) << optimiserMethodName(method);
    EXPECT_LT(result.value, 1e-8) << optimiserMethodName(method);
  }
}

TEST(Optimizer, ScgReportsOneImprovementPerAcceptedStepAndReturnsTheLast) {
  // Observers (the GUI's live plots, its single-step button) count an improving evaluation as
  // one iteration: SCG's curvature probes must not count, nor be returned.
  struct Counter : ProgressObserver {
    mutable int evaluations = 0, improvements = 0;
    mutable double lastImproved = std::numeric_limits<double>::infinity();
    void optimiserEvaluation(int evaluation, const double*, std::size_t, double bestValue,
                             bool improved) const override {
      evaluations = evaluation;
      if (improved) ++improvements, lastImproved = bestValue;
    }
  } counter;
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  Eigen::VectorXd unused(2);
  const double start = rosenbrock(x, unused);
  int traced = 0;
  const OptimiserResult result = minimise(
      rosenbrock, x, scg(15), [&](int k, double) { traced = k; }, &counter);
  EXPECT_EQ(result.iterations, 15);
  EXPECT_EQ(result.stopReason, "iterations");
  EXPECT_EQ(result.evaluations, traced);
  EXPECT_EQ(result.evaluations, counter.evaluations);
  // One evaluation at the start, then a probe and a step per iteration (no probe after a
  // refused step).
  EXPECT_GT(result.evaluations, 15);
  EXPECT_LE(result.evaluations, 1 + 2 * 15);
  // The start, then one improvement per accepted step: at most 15, fewer than the evaluations.
  EXPECT_GE(counter.improvements, 2);
  EXPECT_LE(counter.improvements, 1 + 15);
  EXPECT_LT(result.value, start);
  EXPECT_DOUBLE_EQ(result.value, counter.lastImproved);
  EXPECT_DOUBLE_EQ(rosenbrock(x, unused), result.value);
}

TEST(Optimizer, ScgTreatsAnObjectiveThatCannotBeComputedAsAFailedStep) {
  // exp(x) - 5x has its minimum at log 5 = 1.609; beyond 1.65 the objective throws (as a
  // kernel whose parameter overflows does). From -3 the first step lands at 1.72: it must be
  // taken back and a shorter one tried.
  int refused = 0;
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
    if (x(0) > 1.65) {
      ++refused;
      throw std::invalid_argument("parameter overflows");
    }
    gradient.resize(1);
    gradient(0) = std::exp(x(0)) - 5;
    return std::exp(x(0)) - 5 * x(0);
  };
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, -3.0);
  const OptimiserResult result = minimise(f, x, scg(200), nullptr, nullptr);
  EXPECT_GE(refused, 1);
  EXPECT_NEAR(x(0), std::log(5.0), 1e-6);
  EXPECT_FALSE(result.cancelled);
}

TEST(Optimizer, ScgStopsWhenCancelled) {
  CancellableObserver observer;
  int calls = 0;
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
    if (++calls == 5) observer.requestCancel();
    return rosenbrock(x, gradient);
  };
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  const OptimiserResult result = minimise(f, x, scg(1000), nullptr, &observer);
  EXPECT_TRUE(result.cancelled);
  EXPECT_EQ(result.stopReason, "cancelled");
  EXPECT_EQ(calls, 5);
  EXPECT_TRUE(x.allFinite());
}

TEST(Optimizer, ACancelledRunCountsTheStepsItTookAsThePlotsDo) {
  // The GUI plots one iteration per improving evaluation after the first; a run cut short by a
  // cancel must report the same count (it used to report 0, and the saved model file said so).
  for (const OptimiserMethod method :
       {OptimiserMethod::Lbfgs, OptimiserMethod::ScaledConjugateGradient}) {
    struct Counter : CancellableObserver {
      mutable int improvements = 0;
      void optimiserEvaluation(int, const double*, std::size_t, double,
                               bool improved) const override {
        if (improved) ++improvements;
      }
    } observer;
    int calls = 0;
    auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
      if (++calls == 25) observer.requestCancel();
      return rosenbrock(x, gradient);
    };
    // A 20-dimensional Rosenbrock valley: neither optimiser is near its end after 25 calls.
    Eigen::VectorXd x = Eigen::VectorXd::Constant(20, -1.2);
    OptimiserOptions options;
    options.method = method;
    options.maxIterations = 1000;
    const OptimiserResult result = minimise(f, x, options, nullptr, &observer);
    ASSERT_TRUE(result.cancelled) << optimiserMethodName(method) << ": " << result.stopReason;
    EXPECT_GE(result.iterations, 5) << optimiserMethodName(method);
    EXPECT_EQ(result.iterations, observer.improvements - 1) << optimiserMethodName(method);
  }
}
