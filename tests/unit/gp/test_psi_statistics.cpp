// Unit tests of the psi statistics (core/gp/psi_statistics.h).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/gp/kernel.h"
#include "core/gp/psi_statistics.h"

using namespace motionlab;

namespace {

Eigen::MatrixXd randomNormal(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng,
                             double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
  return m;
}

Eigen::MatrixXd randomUniform(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng, double lo,
                              double hi) {
  std::uniform_real_distribution<double> uniform(lo, hi);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = uniform(rng);
  return m;
}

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

std::unique_ptr<Kernel> randomKernel(const std::string& name, int Q, std::mt19937& rng) {
  auto k = makeKernel(name, Q);
  std::uniform_real_distribution<double> uniform(0.5, 2.0);
  Eigen::VectorXd v(k->numParams());
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = uniform(rng);
  k->setValues(v);
  return k;
}

double whiteVariance(const Kernel& kernel) {
  if (const auto* w = dynamic_cast<const WhiteKernel*>(&kernel)) return w->variance();
  double total = 0.0;
  if (const auto* s = dynamic_cast<const SumKernel*>(&kernel)) {
    for (int i = 0; i < s->numComponents(); ++i) total += whiteVariance(s->component(i));
  }
  return total;
}

// L = g0 psi0 + sum(G1 o Psi1) + sum(G2 o Psi2).
struct Objective {
  double g0;
  Eigen::MatrixXd G1, G2;
  double operator()(const PsiStatistics& s) const {
    return g0 * s.psi0 + (G1.array() * s.psi1.array()).sum() + (G2.array() * s.psi2.array()).sum();
  }
};

const std::vector<std::string> kPsiKernels = {"rbf",
                                              "linear",
                                              "bias",
                                              "white",
                                              "rbf+bias",
                                              "rbf+white+bias",
                                              "linear+bias",
                                              "rbf+linear",
                                              "linear+rbf+white+bias",
                                              "bias+bias",
                                              "rbf+rbf",
                                              "linear+linear",
                                              "rbf+rbf+linear+bias",
                                              "rbf+linear+rbf+linear+white"};

class PsiTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    rng_.seed(77u);
    kernel_ = randomKernel(GetParam(), kQ, rng_);
    mu_ = randomNormal(kN, kQ, rng_);
    S_ = randomUniform(kN, kQ, rng_, 0.1, 0.8);
    Z_ = randomNormal(kM, kQ, rng_);
    obj_.g0 = 0.7;
    obj_.G1 = randomNormal(kN, kM, rng_);
    obj_.G2 = randomNormal(kM, kM, rng_);  // not symmetric on purpose
  }
  static constexpr int kN = 7, kQ = 3, kM = 4;
  std::mt19937 rng_;
  std::unique_ptr<Kernel> kernel_;
  Eigen::MatrixXd mu_, S_, Z_;
  Objective obj_;
};

TEST_P(PsiTest, GradientsMatchFiniteDifferences) {
  for (bool whiteInPsi0 : {false, true}) {
    PsiOptions opt;
    opt.whiteInPsi0 = whiteInPsi0;
    for (PositiveTransform t : {PositiveTransform::Log, PositiveTransform::Softplus}) {
      kernel_->setTransform(t);
      const PsiGradients g =
          computePsiGradients(*kernel_, mu_, S_, Z_, obj_.g0, obj_.G1, obj_.G2, opt);
      auto k = kernel_->clone();
      auto fMu = [&](const Eigen::MatrixXd& m) {
        return obj_(computePsiStatistics(*kernel_, m, S_, Z_, opt));
      };
      auto fS = [&](const Eigen::MatrixXd& s) {
        return obj_(computePsiStatistics(*kernel_, mu_, s, Z_, opt));
      };
      auto fZ = [&](const Eigen::MatrixXd& z) {
        return obj_(computePsiStatistics(*kernel_, mu_, S_, z, opt));
      };
      auto fTheta = [&](const Eigen::MatrixXd& u) {
        k->setParams(u);
        return obj_(computePsiStatistics(*k, mu_, S_, Z_, opt));
      };
      EXPECT_TRUE(gradientsMatch(g.dMu, numericGradient(fMu, mu_))) << "mu";
      EXPECT_TRUE(gradientsMatch(g.dS, numericGradient(fS, S_))) << "S";
      EXPECT_TRUE(gradientsMatch(g.dZ, numericGradient(fZ, Z_))) << "Z";
      const Eigen::MatrixXd numTheta = numericGradient(fTheta, kernel_->params());
      EXPECT_TRUE(gradientsMatch(g.dTheta, numTheta)) << "theta";
      EXPECT_TRUE(gradientsMatch(kernel_->valuesGradientToParams(g.dValues), g.dTheta, 1e-14));
      // No vacuous check: the parameters always matter, except a lone white kernel whose psi0
      // term is switched off.
      if (!(GetParam() == "white" && !whiteInPsi0)) {
        EXPECT_GT(numTheta.cwiseAbs().maxCoeff(), 1e-3);
      }
    }
  }
}

// Monte Carlo: Psi1 = <K(x_n, Z)>, Psi2 = sum_n <k_u k_u^T>, psi0 = sum_n <k(x_n, x_n)> under
// x_n ~ N(mu_n, diag S_n), using the kernel's own K and Kdiag; tolerance 5 standard errors.
// Sample s uses the same standard normal draw eps_s for every point (x_ns = mu_n + sqrt(S_n)
// eps_s), so the per-sample sums over n are i.i.d. across s and their spread gives the standard
// error.
TEST_P(PsiTest, ClosedFormsEqualMonteCarloExpectations) {
  constexpr int kSamples = 200000, kChunk = 8000;  // chunks keep the buffers small
  std::mt19937 rng(4242u);
  const double sw2 = whiteVariance(*kernel_);
  // Running sums and sums of squares of: K(x_n, Z) per point; the per-sample sums over n of
  // k_u k_u^T (upper triangle) and of k(x_n, x_n).
  Eigen::ArrayXXd s1 = Eigen::ArrayXXd::Zero(kN, kM), q1 = Eigen::ArrayXXd::Zero(kN, kM);
  Eigen::ArrayXXd s2 = Eigen::ArrayXXd::Zero(kM, kM), q2 = Eigen::ArrayXXd::Zero(kM, kM);
  double s0 = 0.0, q0 = 0.0;
  Eigen::ArrayXXd chunk2(kChunk, kM * kM);
  Eigen::ArrayXd chunk0(kChunk);
  for (int c = 0; c < kSamples / kChunk; ++c) {
    const Eigen::MatrixXd eps = randomNormal(kChunk, kQ, rng);
    chunk2.setZero();
    chunk0.setZero();
    for (int n = 0; n < kN; ++n) {
      const Eigen::MatrixXd X = (eps * S_.row(n).cwiseSqrt().asDiagonal()).rowwise() + mu_.row(n);
      const Eigen::ArrayXXd Kxz = kernel_->K(X, Z_).array();
      s1.row(n) += Kxz.colwise().sum();
      q1.row(n) += Kxz.square().colwise().sum();
      for (int a = 0; a < kM; ++a)
        for (int b = a; b < kM; ++b) chunk2.col(a * kM + b) += Kxz.col(a) * Kxz.col(b);
      chunk0 += kernel_->Kdiag(X).array() - sw2;  // white handled by the option below
    }
    for (int a = 0; a < kM; ++a)
      for (int b = a; b < kM; ++b) {
        s2(a, b) += chunk2.col(a * kM + b).sum();
        q2(a, b) += chunk2.col(a * kM + b).square().sum();
      }
    s0 += chunk0.sum();
    q0 += chunk0.square().sum();
  }
  const double ns = kSamples;
  auto stderrOf = [ns](const Eigen::ArrayXXd& sum, const Eigen::ArrayXXd& sumSq) {
    return ((sumSq - sum.square() / ns).max(0.0) / (ns - 1.0) / ns).sqrt().matrix().eval();
  };
  const Eigen::MatrixXd mc1 = (s1 / ns).matrix(), se1 = stderrOf(s1, q1);
  Eigen::MatrixXd mc2 = (s2 / ns).matrix(), se2 = stderrOf(s2, q2);
  mc2.triangularView<Eigen::StrictlyLower>() = mc2.transpose();
  se2.triangularView<Eigen::StrictlyLower>() = se2.transpose();
  const double mc0 = s0 / ns;
  const double se0 = std::sqrt(std::max(0.0, q0 - s0 * s0 / ns) / (ns - 1.0) / ns);
  // 5 standard errors, plus the rounding of a 200k-term mean where the samples are constant.
  auto tol = [](const Eigen::MatrixXd& se, const Eigen::MatrixXd& value) {
    return (5.0 * se.array() + 1e-11 * (1.0 + value.array().abs())).eval();
  };
  for (bool whiteInPsi0 : {false, true}) {
    PsiOptions opt;
    opt.whiteInPsi0 = whiteInPsi0;
    const PsiStatistics s = computePsiStatistics(*kernel_, mu_, S_, Z_, opt);
    const double expected0 = mc0 + (whiteInPsi0 ? kN * sw2 : 0.0);
    EXPECT_LE(std::abs(s.psi0 - expected0), 5.0 * se0 + 1e-11 * (1.0 + std::abs(expected0)));
    EXPECT_TRUE(((s.psi1 - mc1).array().abs() <= tol(se1, mc1)).all()) << "Psi1\n"
                                                                       << s.psi1 << "\nMC\n"
                                                                       << mc1 << "\nSE\n"
                                                                       << se1;
    EXPECT_TRUE(((s.psi2 - mc2).array().abs() <= tol(se2, mc2)).all()) << "Psi2\n"
                                                                       << s.psi2 << "\nMC\n"
                                                                       << mc2 << "\nSE\n"
                                                                       << se2;
  }
  // The check has teeth: the statistics at a slightly different S are rejected (rbf, linear).
  if (GetParam() == "rbf" || GetParam() == "linear") {
    const PsiStatistics wrong = computePsiStatistics(*kernel_, mu_, 1.2 * S_, Z_);
    EXPECT_FALSE(((wrong.psi2 - mc2).array().abs() <= tol(se2, mc2)).all());
  }
}

TEST_P(PsiTest, ZeroVarianceGivesThePlainKernel) {
  const Eigen::MatrixXd S0 = Eigen::MatrixXd::Zero(kN, kQ);
  const PsiStatistics s = computePsiStatistics(*kernel_, mu_, S0, Z_);
  const Eigen::MatrixXd Kfu = kernel_->K(mu_, Z_);
  EXPECT_LT((s.psi1 - Kfu).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((s.psi2 - Kfu.transpose() * Kfu).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_NEAR(s.psi0, kernel_->Kdiag(mu_).sum() - kN * whiteVariance(*kernel_), 1e-11);
  // And continuously so: a tiny S moves the statistics by O(S).
  const PsiStatistics t = computePsiStatistics(*kernel_, mu_, S0.array() + 1e-9, Z_);
  const double scale = std::max(1.0, (Kfu.transpose() * Kfu).cwiseAbs().maxCoeff());
  EXPECT_LT((t.psi1 - Kfu).cwiseAbs().maxCoeff(), 1e-6 * scale);
  EXPECT_LT((t.psi2 - Kfu.transpose() * Kfu).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

TEST_P(PsiTest, Psi2IsSymmetricPositiveSemidefinite) {
  const PsiStatistics s = computePsiStatistics(*kernel_, mu_, S_, Z_);
  EXPECT_EQ((s.psi2 - s.psi2.transpose()).cwiseAbs().maxCoeff(), 0.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s.psi2);
  EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * std::max(1.0, eig.eigenvalues().maxCoeff()));
  // Psi2 - Psi1^T Psi1 = sum_n Cov(k_u(x_n)) is PSD as well (Jensen).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> cov(s.psi2 - s.psi1.transpose() * s.psi1);
  EXPECT_GE(cov.eigenvalues().minCoeff(), -1e-12 * std::max(1.0, eig.eigenvalues().maxCoeff()));
}

INSTANTIATE_TEST_SUITE_P(PsiAll, PsiTest, ::testing::ValuesIn(kPsiKernels),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param;
                           for (char& c : s)
                             if (c == '+') c = '_';
                           return s;
                         });

// Direct per-point evaluation of MODELS.md's RBF Psi2 formula.
Eigen::MatrixXd referenceRbfPsi2(const RbfArdKernel& k, const Eigen::MatrixXd& mu,
                                 const Eigen::MatrixXd& S, const Eigen::MatrixXd& Z) {
  const Eigen::VectorXd a = k.alpha();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(Z.rows(), Z.rows());
  for (Eigen::Index n = 0; n < mu.rows(); ++n)
    for (Eigen::Index m = 0; m < Z.rows(); ++m)
      for (Eigen::Index m2 = 0; m2 < Z.rows(); ++m2) {
        double e = 0.0;
        for (Eigen::Index q = 0; q < mu.cols(); ++q) {
          const double d = 1.0 + 2.0 * a(q) * S(n, q);
          const double zbar = 0.5 * (Z(m, q) + Z(m2, q)), dz = Z(m, q) - Z(m2, q);
          e += -0.5 * std::log(d) - 0.25 * a(q) * dz * dz - a(q) * std::pow(mu(n, q) - zbar, 2) / d;
        }
        out(m, m2) += k.variance() * k.variance() * std::exp(e);
      }
  return out;
}

}  // namespace

TEST(PsiRbf, FastPsi2MatchesDirectFormulaOverManyBlocks) {
  std::mt19937 rng(9);
  const int N = 150, Q = 5, M = 13;  // several blocks of points and a partial last block
  RbfArdKernel k(Q, 1.7, randomUniform(Q, 1, rng, 0.05, 3.0).col(0));
  const Eigen::MatrixXd mu = randomNormal(N, Q, rng, 1.5), S = randomUniform(N, Q, rng, 0.01, 1.0);
  const Eigen::MatrixXd Z = randomNormal(M, Q, rng, 1.5);
  const Eigen::MatrixXd ref = referenceRbfPsi2(k, mu, S, Z);
  const PsiStatistics s = computePsiStatistics(k, mu, S, Z);
  EXPECT_LT((s.psi2 - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff());
}

TEST(PsiRbf, GradientsAcrossSeveralBlocks) {
  std::mt19937 rng(10);
  const int N = 70, Q = 2, M = 5;
  auto k = randomKernel("rbf+bias", Q, rng);
  const Eigen::MatrixXd mu = randomNormal(N, Q, rng), S = randomUniform(N, Q, rng, 0.05, 0.5);
  const Eigen::MatrixXd Z = randomNormal(M, Q, rng);
  Objective obj{0.3, randomNormal(N, M, rng), randomNormal(M, M, rng)};
  const PsiGradients g = computePsiGradients(*k, mu, S, Z, obj.g0, obj.G1, obj.G2);
  EXPECT_TRUE(gradientsMatch(
      g.dMu,
      numericGradient(
          [&](const Eigen::MatrixXd& m) { return obj(computePsiStatistics(*k, m, S, Z)); }, mu)));
  EXPECT_TRUE(gradientsMatch(
      g.dS,
      numericGradient(
          [&](const Eigen::MatrixXd& s) { return obj(computePsiStatistics(*k, mu, s, Z)); }, S)));
  EXPECT_TRUE(gradientsMatch(
      g.dZ,
      numericGradient(
          [&](const Eigen::MatrixXd& z) { return obj(computePsiStatistics(*k, mu, S, z)); }, Z)));
  auto kk = k->clone();
  EXPECT_TRUE(gradientsMatch(g.dTheta, numericGradient(
                                           [&](const Eigen::MatrixXd& u) {
                                             kk->setParams(u);
                                             return obj(computePsiStatistics(*kk, mu, S, Z));
                                           },
                                           k->params())));
}

// k + k with both copies' parameters equal is 2k, so its Psi2 (two own terms plus the cross
// term C + C^T) is exactly 4 times one kernel's: checks the cross pass against the own pass.
TEST(PsiRbf, CrossTermOfTwoEqualRbfsIsTheOwnTerm) {
  std::mt19937 rng(21);
  const int N = 90, Q = 3, M = 7;
  const Eigen::VectorXd alpha = randomUniform(Q, 1, rng, 0.2, 2.0).col(0);
  RbfArdKernel one(Q, 1.3, alpha);
  auto two = makeKernel("rbf+rbf", Q);
  Eigen::VectorXd values(2 * (Q + 1));
  values << 1.3, alpha, 1.3, alpha;
  two->setValues(values);
  const Eigen::MatrixXd mu = randomNormal(N, Q, rng), S = randomUniform(N, Q, rng, 0.05, 0.9);
  const Eigen::MatrixXd Z = randomNormal(M, Q, rng);
  const PsiStatistics a = computePsiStatistics(one, mu, S, Z);
  const PsiStatistics b = computePsiStatistics(*two, mu, S, Z);
  EXPECT_LT((b.psi2 - 4.0 * a.psi2).cwiseAbs().maxCoeff(), 1e-12 * a.psi2.cwiseAbs().maxCoeff());
  EXPECT_LT((b.psi1 - 2.0 * a.psi1).cwiseAbs().maxCoeff(), 1e-12 * a.psi1.cwiseAbs().maxCoeff());
  // Gradients w.r.t. the inputs: likewise 2x (Psi1) and 4x (Psi2).
  const Eigen::MatrixXd G1 = randomNormal(N, M, rng), G2 = randomNormal(M, M, rng);
  const PsiGradients ga1 = computePsiGradients(one, mu, S, Z, 0.0, G1, Eigen::MatrixXd::Zero(M, M));
  const PsiGradients ga2 = computePsiGradients(one, mu, S, Z, 0.0, Eigen::MatrixXd::Zero(N, M), G2);
  const PsiGradients gb = computePsiGradients(*two, mu, S, Z, 0.0, G1, G2);
  const Eigen::MatrixXd dMu = 2.0 * ga1.dMu + 4.0 * ga2.dMu, dZ = 2.0 * ga1.dZ + 4.0 * ga2.dZ;
  EXPECT_LT((gb.dMu - dMu).cwiseAbs().maxCoeff(), 1e-10 * dMu.cwiseAbs().maxCoeff());
  EXPECT_LT((gb.dZ - dZ).cwiseAbs().maxCoeff(), 1e-10 * dZ.cwiseAbs().maxCoeff());
}

TEST(PsiRbf, TranslationInvariantFarFromTheOrigin) {
  std::mt19937 rng(12);
  auto k = randomKernel("rbf+white+bias", 3, rng);
  const Eigen::MatrixXd mu = randomNormal(40, 3, rng), S = randomUniform(40, 3, rng, 0.1, 0.5);
  const Eigen::MatrixXd Z = randomNormal(6, 3, rng);
  const Eigen::RowVector3d shift(300.0, -1200.0, 5000.0);
  const PsiStatistics a = computePsiStatistics(*k, mu, S, Z);
  const PsiStatistics b = computePsiStatistics(*k, mu.rowwise() + shift, S, Z.rowwise() + shift);
  EXPECT_LT((a.psi1 - b.psi1).cwiseAbs().maxCoeff(), 1e-10 * a.psi1.cwiseAbs().maxCoeff());
  EXPECT_LT((a.psi2 - b.psi2).cwiseAbs().maxCoeff(), 1e-10 * a.psi2.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd G1 = randomNormal(40, 6, rng), G2 = randomNormal(6, 6, rng);
  const PsiGradients ga = computePsiGradients(*k, mu, S, Z, 1.0, G1, G2);
  const PsiGradients gb =
      computePsiGradients(*k, mu.rowwise() + shift, S, Z.rowwise() + shift, 1.0, G1, G2);
  EXPECT_LT((ga.dMu - gb.dMu).cwiseAbs().maxCoeff(), 1e-8 * ga.dMu.cwiseAbs().maxCoeff());
  EXPECT_LT((ga.dZ - gb.dZ).cwiseAbs().maxCoeff(), 1e-8 * ga.dZ.cwiseAbs().maxCoeff());
  EXPECT_LT((ga.dS - gb.dS).cwiseAbs().maxCoeff(), 1e-8 * ga.dS.cwiseAbs().maxCoeff());
}

TEST(PsiRbf, NarrowKernelUnderflowsToZeroWithoutNaN) {
  RbfArdKernel k(1, 1.0, Eigen::VectorXd::Constant(1, 1e4));
  const Eigen::MatrixXd mu = Eigen::MatrixXd::Constant(3, 1, 0.0);
  const Eigen::MatrixXd S = Eigen::MatrixXd::Constant(3, 1, 1e-6);
  Eigen::MatrixXd Z(2, 1);
  Z << 0.0, 10.0;  // exponent ~ -1e5 / 2: exp underflows to exactly 0
  const PsiStatistics s = computePsiStatistics(k, mu, S, Z);
  EXPECT_TRUE(s.psi1.allFinite());
  EXPECT_TRUE(s.psi2.allFinite());
  EXPECT_EQ(s.psi1(0, 1), 0.0);
  EXPECT_GT(s.psi1(0, 0), 0.9);
  const PsiGradients g = computePsiGradients(k, mu, S, Z, 1.0, Eigen::MatrixXd::Ones(3, 2),
                                             Eigen::MatrixXd::Ones(2, 2));
  EXPECT_TRUE(g.dMu.allFinite() && g.dS.allFinite() && g.dZ.allFinite() && g.dTheta.allFinite());
}

TEST(PsiSupport, UnsupportedKernelsAndBadShapesThrow) {
  const Eigen::MatrixXd mu = Eigen::MatrixXd::Zero(3, 2), S = Eigen::MatrixXd::Ones(3, 2);
  const Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(2, 2);
  for (const char* name :
       {"matern32", "matern52", "periodic", "rbf+matern32+bias", "linear+periodic"}) {
    auto k = makeKernel(name, 2);
    std::string reason;
    EXPECT_FALSE(psiStatisticsSupported(*k, &reason)) << name;
    EXPECT_FALSE(reason.empty());
    EXPECT_THROW(computePsiStatistics(*k, mu, S, Z), std::invalid_argument) << name;
    EXPECT_THROW(computePsiGradients(*k, mu, S, Z, 0.0, Eigen::MatrixXd::Zero(3, 2),
                                     Eigen::MatrixXd::Zero(2, 2)),
                 std::invalid_argument);
  }
  auto k = makeKernel("rbf+linear+bias+white", 2);
  EXPECT_TRUE(psiStatisticsSupported(*k));
  EXPECT_THROW(computePsiStatistics(*k, mu, S.topRows(2), Z), std::invalid_argument);
  EXPECT_THROW(computePsiStatistics(*k, mu, -S, Z), std::invalid_argument);
  EXPECT_THROW(computePsiStatistics(*k, mu, S, Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(computePsiGradients(*k, mu, S, Z, 0.0, Eigen::MatrixXd::Zero(2, 2),
                                   Eigen::MatrixXd::Zero(2, 2)),
               std::invalid_argument);
  EXPECT_THROW(makeKernel("rbf+nonsense", 2), std::invalid_argument);
}

TEST(PsiWhite, ConventionOnlyChangesPsi0) {
  auto k = makeKernel("rbf+white", 2);
  k->setValues(Eigen::Vector4d(1.2, 0.5, 2.0, 0.135));
  const Eigen::MatrixXd mu = Eigen::MatrixXd::Random(5, 2),
                        S = Eigen::MatrixXd::Constant(5, 2, 0.3);
  const Eigen::MatrixXd Z = Eigen::MatrixXd::Random(3, 2);
  PsiOptions gpy;
  gpy.whiteInPsi0 = true;
  const PsiStatistics matlab = computePsiStatistics(*k, mu, S, Z);
  const PsiStatistics withWhite = computePsiStatistics(*k, mu, S, Z, gpy);
  EXPECT_NEAR(matlab.psi0, 5 * 1.2, 1e-14);
  EXPECT_NEAR(withWhite.psi0, 5 * (1.2 + 0.135), 1e-14);
  EXPECT_EQ((matlab.psi1 - withWhite.psi1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((matlab.psi2 - withWhite.psi2).cwiseAbs().maxCoeff(), 0.0);
}
