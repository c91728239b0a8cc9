// Unit tests of the VarDTC bound (core/gp/vardtc.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/gp/vardtc.h"
#include "core/numerics/linalg.h"

using namespace motionlab;

namespace {

struct Problem {
  double psi0;
  Eigen::MatrixXd Psi1, Psi2, Kuu, Y;
  double beta;
};

// A consistent random problem: Psi statistics of an RBF kernel at jittered inputs, so that
// Psi2 - Psi1^T Psi1 is PSD as it is for real uncertain inputs.
Problem randomProblem(int n, int m, int d, unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  auto rbf = [](const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b) {
    return 1.3 * std::exp(-0.5 * (a - b).squaredNorm() / 0.8);
  };
  const int q = 2, samples = 40;
  Eigen::MatrixXd X(n, q), Z(m, q);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < q; ++j) X(i, j) = normal(generator);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < q; ++j) Z(i, j) = normal(generator);
  Problem p;
  p.Kuu.resize(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) p.Kuu(i, j) = rbf(Z.row(i), Z.row(j));
  p.Kuu += 1e-6 * Eigen::MatrixXd::Identity(m, m);
  // Monte-Carlo expectations over x_n ~ N(X_n, 0.1 I): a valid set of statistics.
  p.Psi1 = Eigen::MatrixXd::Zero(n, m);
  p.Psi2 = Eigen::MatrixXd::Zero(m, m);
  p.psi0 = 1.3 * n;
  for (int i = 0; i < n; ++i) {
    for (int s = 0; s < samples; ++s) {
      Eigen::RowVectorXd x = X.row(i);
      for (int j = 0; j < q; ++j) x(j) += std::sqrt(0.1) * normal(generator);
      Eigen::RowVectorXd k(m);
      for (int j = 0; j < m; ++j) k(j) = rbf(x, Z.row(j));
      p.Psi1.row(i) += k / samples;
      p.Psi2 += k.transpose() * k / samples;
    }
  }
  p.Y.resize(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) p.Y(i, j) = normal(generator);
  p.beta = 2.5;
  return p;
}

double bound(const Problem& p) {
  return varDtcBound(p.psi0, p.Psi1, p.Psi2, p.Kuu, p.Y, p.beta).bound;
}

// The textbook form, with explicit inverses and determinants.
double naiveBound(const Problem& p) {
  const double n = p.Y.rows(), d = p.Y.cols();
  const Eigen::MatrixXd sigma = p.Kuu + p.beta * p.Psi2;
  const Eigen::MatrixXd P = p.Psi1.transpose() * p.Y;
  return -0.5 * n * d * std::log(2 * M_PI) + 0.5 * n * d * std::log(p.beta) -
         0.5 * p.beta * p.Y.squaredNorm() - 0.5 * d * p.beta * p.psi0 +
         0.5 * d * p.beta * (p.Kuu.inverse() * p.Psi2).trace() -
         0.5 * d * std::log(sigma.determinant()) + 0.5 * d * std::log(p.Kuu.determinant()) +
         0.5 * p.beta * p.beta * (P.transpose() * sigma.inverse() * P).trace();
}

// Central difference of the bound w.r.t. a symmetric pair of entries (or one diagonal entry).
template <typename Perturb>
double centralDifference(Problem p, Perturb perturb, double h) {
  Problem plus = p, minus = p;
  perturb(plus, h);
  perturb(minus, -h);
  return (bound(plus) - bound(minus)) / (2 * h);
}

}  // namespace

TEST(VarDtc, StableFormEqualsTextbookForm) {
  const Problem p = randomProblem(9, 4, 3, 1);
  EXPECT_NEAR(bound(p), naiveBound(p), 1e-9 * std::abs(naiveBound(p)));
}

TEST(VarDtc, CertainInputsAtTheInducingPointsGiveTheExactMarginalLikelihood) {
  // With q(x) a point mass and Z = X, Psi1 = Kff, Psi2 = Kff Kff, psi0 = tr Kff: the bound is
  // exactly sum_d log N(y_d | 0, Kff + I / beta).
  std::mt19937 generator(3);
  std::normal_distribution<double> normal;
  const int n = 6, d = 2;
  Eigen::MatrixXd B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = normal(generator);
  const Eigen::MatrixXd kff = B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Y(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) Y(i, j) = normal(generator);
  const double beta = 1.7;
  const VarDtcGradients g = varDtcBound(kff.trace(), kff, kff * kff, kff, Y, beta);
  const Eigen::MatrixXd cov = kff + Eigen::MatrixXd::Identity(n, n) / beta;
  const Eigen::MatrixXd covInverse = cov.inverse();
  double exact = 0;
  for (int j = 0; j < d; ++j)
    exact += -0.5 * n * std::log(2 * M_PI) - 0.5 * std::log(cov.determinant()) -
             0.5 * Y.col(j).dot(covInverse * Y.col(j));
  EXPECT_NEAR(g.bound, exact, 1e-9 * std::abs(exact));
}

TEST(VarDtc, GradientsMatchFiniteDifferences) {
  const Problem p = randomProblem(8, 5, 3, 2);
  const VarDtcGradients g = varDtcBound(p.psi0, p.Psi1, p.Psi2, p.Kuu, p.Y, p.beta);
  const double h = 1e-6;
  auto expectClose = [](double analytic, double numeric, const std::string& what) {
    EXPECT_NEAR(analytic, numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << what;
  };
  expectClose(g.dPsi0,
              centralDifference(
                  p, [](Problem& q, double e) { q.psi0 += e; }, h),
              "psi0");
  expectClose(g.dBeta,
              centralDifference(
                  p, [](Problem& q, double e) { q.beta += e; }, h),
              "beta");
  for (int i = 0; i < p.Psi1.rows(); ++i)
    for (int j = 0; j < p.Psi1.cols(); ++j)
      expectClose(g.dPsi1(i, j),
                  centralDifference(
                      p, [&](Problem& q, double e) { q.Psi1(i, j) += e; }, h),
                  "Psi1(" + std::to_string(i) + "," + std::to_string(j) + ")");
  for (int i = 0; i < p.Psi2.rows(); ++i)
    for (int j = 0; j <= i; ++j) {
      // A symmetric perturbation of (i, j) and (j, i) changes F by (G_ij + G_ji) e.
      const double factor = i == j ? 1.0 : 2.0;
      auto sym = [&](Eigen::MatrixXd& m, double e) {
        m(i, j) += e;
        if (i != j) m(j, i) += e;
      };
      expectClose(factor * g.dPsi2(i, j),
                  centralDifference(
                      p, [&](Problem& q, double e) { sym(q.Psi2, e); }, h),
                  "Psi2(" + std::to_string(i) + "," + std::to_string(j) + ")");
      expectClose(factor * g.dKuu(i, j),
                  centralDifference(
                      p, [&](Problem& q, double e) { sym(q.Kuu, e); }, h),
                  "Kuu(" + std::to_string(i) + "," + std::to_string(j) + ")");
    }
  EXPECT_LT((g.dPsi2 - g.dPsi2.transpose()).norm(), 1e-10);
  EXPECT_LT((g.dKuu - g.dKuu.transpose()).norm(), 1e-10);
}

TEST(VarDtc, DataGradientIsBetaTimesTheResidualOfThePosteriorMean) {
  // dF/dY = -beta (Y - Psi1 alpha): what fitting an offset of the data needs.
  const Problem p = randomProblem(7, 4, 3, 6);
  const VarDtcGradients g = varDtcBound(p.psi0, p.Psi1, p.Psi2, p.Kuu, p.Y, p.beta);
  const Eigen::MatrixXd analytic = -p.beta * (p.Y - p.Psi1 * g.alpha);
  const VarDtcPosterior posterior = varDtcPosterior(p.Psi1, p.Psi2, p.Kuu, p.Y, p.beta);
  EXPECT_LT((g.alpha - posterior.alpha).norm(), 1e-10 * posterior.alpha.norm());
  for (int i = 0; i < p.Y.rows(); ++i)
    for (int j = 0; j < p.Y.cols(); ++j) {
      const double numeric = centralDifference(
          p, [&](Problem& q, double e) { q.Y(i, j) += e; }, 1e-6);
      EXPECT_NEAR(analytic(i, j), numeric, 1e-5 * std::max(1.0, std::abs(numeric)))
          << "Y(" << i << "," << j << ")";
    }
}

TEST(VarDtc, PosteriorMeanAtTrainingInputsMatchesExactGpWhenInducingAtData) {
  std::mt19937 generator(5);
  std::normal_distribution<double> normal;
  const int n = 5;
  Eigen::MatrixXd B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = normal(generator);
  const Eigen::MatrixXd kff = B * B.transpose() + Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Y(n, 1);
  for (int i = 0; i < n; ++i) Y(i, 0) = normal(generator);
  const double beta = 3.0;
  const VarDtcPosterior posterior = varDtcPosterior(kff, kff * kff, kff, Y, beta);
  const Eigen::MatrixXd exactMean =
      kff * (kff + Eigen::MatrixXd::Identity(n, n) / beta).inverse() * Y;
  EXPECT_LT((kff * posterior.alpha - exactMean).norm(), 1e-9);
}

TEST(VarDtc, RejectsBadInputs) {
  const Problem p = randomProblem(6, 3, 2, 4);
  EXPECT_THROW(varDtcBound(p.psi0, p.Psi1, p.Psi2, p.Kuu, p.Y, -1.0), std::invalid_argument);
  EXPECT_THROW(varDtcBound(p.psi0, p.Psi1.leftCols(2), p.Psi2, p.Kuu, p.Y, p.beta),
               std::invalid_argument);
  EXPECT_THROW(varDtcBound(p.psi0, p.Psi1, p.Psi2, p.Kuu, p.Y.topRows(3), p.beta),
               std::invalid_argument);
  Eigen::MatrixXd broken = p.Kuu;
  broken(0, 0) = std::nan("");
  EXPECT_THROW(varDtcBound(p.psi0, p.Psi1, p.Psi2, broken, p.Y, p.beta), NumericalError);
  EXPECT_THROW(varDtcBound(p.psi0, p.Psi1, p.Psi2, -p.Kuu, p.Y, p.beta), NumericalError);
}

TEST(Linalg, JitteredCholeskyRetriesOnASingularMatrix) {
  Eigen::MatrixXd singular = Eigen::MatrixXd::Ones(4, 4);  // rank 1
  double jitter = 0;
  const Eigen::MatrixXd L = jitteredCholesky(singular, 0.0, jitter, "test");
  EXPECT_GT(jitter, 0.0);
  EXPECT_LT((L * L.transpose() - singular - jitter * Eigen::MatrixXd::Identity(4, 4)).norm(),
            1e-12);
  const Eigen::MatrixXd spd = singular + Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd L2 = jitteredCholesky(spd, 0.0, jitter, "test");
  EXPECT_EQ(jitter, 0.0);
  EXPECT_LT((inverseFromCholesky(L2) * spd - Eigen::MatrixXd::Identity(4, 4)).norm(), 1e-12);
  EXPECT_NEAR(logDetFromCholesky(L2), std::log(spd.determinant()), 1e-12);
}
