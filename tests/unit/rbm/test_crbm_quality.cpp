// Unit tests of the CRBM quality measures (core/rbm/crbm_quality.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "core/rbm/crbm.h"
#include "core/rbm/crbm_quality.h"
#include "test_support.h"

using namespace motionlab;

using motionlab::test_support::expectInvalid;

namespace {

constexpr double kLog2Pi = 1.8378770664093454836;

// log N(x; mean, cov) written out with the inverse and the determinant (not the Cholesky
// route the baselines use).
double directLogDensity(const Eigen::VectorXd& x, const Eigen::VectorXd& mean,
                        const Eigen::MatrixXd& cov) {
  const Eigen::VectorXd r = x - mean;
  return -0.5 * (static_cast<double>(x.size()) * kLog2Pi + std::log(cov.determinant()) +
                 r.dot(cov.inverse() * r));
}

// A known vector AR(2) process in D = 3: v_t = A1 v_{t-1} + A2 v_{t-2} + mu + L e_t.
struct KnownVar2 {
  Eigen::Matrix3d A1, A2, L;
  Eigen::Vector3d mu;
  KnownVar2() {
    A1 << 0.9, 0.2, 0.0, -0.1, 0.6, 0.3, 0.0, 0.1, 1.1;
    A2 << -0.3, 0.0, 0.1, 0.05, 0.2, 0.0, 0.0, 0.0, -0.35;
    L << 0.5, 0.0, 0.0, 0.2, 0.3, 0.0, -0.1, 0.15, 0.4;
    mu << 1.0, -0.5, 2.0;
  }
  std::vector<Eigen::MatrixXd> sample(int sequences, int length, std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<Eigen::MatrixXd> out;
    for (int s = 0; s < sequences; ++s) {
      Eigen::MatrixXd z(length, 3);
      Eigen::Vector3d v1 = Eigen::Vector3d::Zero(), v2 = Eigen::Vector3d::Zero();
      for (int t = -100; t < length; ++t) {
        const Eigen::Vector3d e(normal(rng), normal(rng), normal(rng));
        const Eigen::Vector3d v = A1 * v1 + A2 * v2 + mu + L * e;
        v2 = v1;
        v1 = v;
        if (t >= 0) z.row(t) = v.transpose();
      }
      out.push_back(z);
    }
    return out;
  }
};

}  // namespace

TEST(CrbmQuality, LinearArBaselineRecoversAKnownProcessAndItsLikelihoodIsExact) {
  const KnownVar2 truth;
  const std::vector<Eigen::MatrixXd> train = truth.sample(4, 5000, 1);
  const LinearArBaseline ar = fitLinearArBaseline(train, 2);
  ASSERT_EQ(ar.ar.coefficients.rows(), 7);
  ASSERT_EQ(ar.ar.coefficients.cols(), 3);
  // Layout: v_t = [v_{t-1}, v_{t-2}, 1] C, so C = [A1^T; A2^T; mu^T].
  EXPECT_LT((ar.ar.coefficients.topRows(3) - truth.A1.transpose()).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((ar.ar.coefficients.middleRows(3, 3) - truth.A2.transpose()).cwiseAbs().maxCoeff(),
            0.02);
  EXPECT_LT((ar.ar.coefficients.row(6) - truth.mu.transpose()).cwiseAbs().maxCoeff(), 0.1);
  const Eigen::Matrix3d sigma = truth.L * truth.L.transpose();
  EXPECT_LT((ar.residualCovariance - sigma).cwiseAbs().maxCoeff(), 0.01);

  // Held-out log-likelihood per frame: the direct formula with the fitted parameters, and
  // close to the true process's expected value -0.5 (D log 2 pi + log det Sigma + D).
  const std::vector<Eigen::MatrixXd> test = truth.sample(1, 3000, 2);
  const CrbmFrames frames = usableFrames(test, 2);
  const Eigen::VectorXd ll = ar.logDensity(frames.history, frames.visible);
  ASSERT_EQ(ll.size(), 2998);
  for (Eigen::Index t : {0, 1, 500, 2997}) {
    const Eigen::VectorXd mean = ar.ar.predict(frames.history.row(t)).transpose();
    EXPECT_NEAR(ll(t),
                directLogDensity(frames.visible.row(t).transpose(), mean, ar.residualCovariance),
                1e-9)
        << t;
  }
  const double expected = -0.5 * (3 * kLog2Pi + std::log(sigma.determinant()) + 3);
  EXPECT_NEAR(ll.mean(), expected, 0.05);
  // A Gaussian on single frames knows nothing of the dynamics: far below.
  Eigen::MatrixXd all(20000, 3);
  for (int s = 0; s < 4; ++s) all.middleRows(s * 5000, 5000) = train[static_cast<std::size_t>(s)];
  const GaussianBaseline g = fitGaussianBaseline(all, false);
  EXPECT_LT(g.logDensity(frames.visible).mean(), ll.mean() - 1.0);
}

TEST(CrbmQuality, GaussianBaselineFitsMomentsAndMatchesTheDirectDensity) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix3d L;
  L << 1.0, 0.0, 0.0, 0.8, 0.5, 0.0, -0.3, 0.2, 0.1;
  const Eigen::Vector3d mu(0.5, -1.0, 3.0);
  Eigen::MatrixXd rows(40000, 3);
  for (Eigen::Index i = 0; i < rows.rows(); ++i)
    rows.row(i) = (mu + L * Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).transpose();
  const GaussianBaseline full = fitGaussianBaseline(rows, false);
  EXPECT_LT((full.mean - mu).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((full.covariance - L * L.transpose()).cwiseAbs().maxCoeff(), 0.03);
  const Eigen::MatrixXd probe = rows.topRows(5);
  const Eigen::VectorXd ll = full.logDensity(probe);
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(ll(i), directLogDensity(probe.row(i).transpose(), full.mean, full.covariance),
                1e-9);
  // Diagonal: the sum of the univariate densities; the correlated channels make it worse.
  const GaussianBaseline diagonal = fitGaussianBaseline(rows, true);
  EXPECT_EQ((diagonal.covariance - Eigen::MatrixXd(diagonal.covariance.diagonal().asDiagonal()))
                .cwiseAbs()
                .maxCoeff(),
            0.0);
  const Eigen::VectorXd lld = diagonal.logDensity(probe);
  for (int i = 0; i < 5; ++i) {
    double sum = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double var = diagonal.covariance(d, d), r = probe(i, d) - diagonal.mean(d);
      sum += -0.5 * (kLog2Pi + std::log(var) + r * r / var);
    }
    EXPECT_NEAR(lld(i), sum, 1e-9);
  }
  EXPECT_LT(diagonal.logDensity(rows).mean(), full.logDensity(rows).mean() - 0.5);
  expectInvalid([&] { fitGaussianBaseline(rows.topRows(1), false); }, "at least 2 rows");
  expectInvalid([&] { fitGaussianBaseline(rows, false, -1.0); }, "ridge");
  expectInvalid([&] { full.logDensity(Eigen::MatrixXd::Zero(2, 4)); }, "dimension 3");
  expectInvalid([&] { fitLinearArBaseline({rows.topRows(6)}, 2); }, "usable frames");
}

// The baselines of a CRBM live in its normalised units on its usable frames, and adding the
// model's log-Jacobian gives what the same models fitted in the data's own units give.
TEST(CrbmQuality, CrbmBaselinesUseTheModelsUnitsFramesAndJacobian) {
  const KnownVar2 truth;
  std::vector<Sequence> train, test;
  for (const Eigen::MatrixXd& z : truth.sample(5, 400, 4)) {
    Eigen::MatrixXd frames(z.rows(), 4);
    frames << 10.0 * z, Eigen::VectorXd::Constant(z.rows(), 7.0);  // plus a constant channel
    train.push_back(Sequence{"train" + std::to_string(train.size()), frames, {}});
  }
  for (const Eigen::MatrixXd& z : truth.sample(2, 60, 5)) {
    Eigen::MatrixXd frames(z.rows(), 4);
    frames << 10.0 * z, Eigen::VectorXd::Constant(z.rows(), 7.0);
    test.push_back(Sequence{"test" + std::to_string(test.size()), frames, {}});
  }
  CdTrainingOptions options;
  const Crbm crbm = initCrbm(train, 2, 8, options);
  ASSERT_EQ(crbm.normalisation.modelDimension(), 3);  // the constant channel is not modelled
  const CrbmBaselineLogLikelihoods b = crbmBaselineLogLikelihoods(crbm, train, test);
  const CrbmFrames frames = crbmUsableFrames(crbm, test);
  ASSERT_EQ(b.gaussianFull.size(), frames.visible.rows());
  ASSERT_EQ(b.linearAr.size(), 2 * (60 - 2));
  EXPECT_NEAR(b.logJacobian, -crbm.normalisation.keptScale().array().log().sum(), 1e-12);
  EXPECT_NEAR(b.meanLinearAr, b.linearAr.mean(), 1e-12);

  // The same models fitted on the raw channels 0..2 (data units).
  std::vector<Eigen::MatrixXd> rawTrain, rawTest;
  for (const Sequence& s : train) rawTrain.push_back(s.frames.leftCols(3));
  for (const Sequence& s : test) rawTest.push_back(s.frames.leftCols(3));
  Eigen::MatrixXd all(5 * 400, 3);
  for (int s = 0; s < 5; ++s) all.middleRows(s * 400, 400) = rawTrain[static_cast<std::size_t>(s)];
  const CrbmFrames raw = usableFrames(rawTest, 2);
  const double rawGaussian = fitGaussianBaseline(all, false, 0.0).logDensity(raw.visible).mean();
  const double rawAr =
      fitLinearArBaseline(rawTrain, 2, 0.0).logDensity(raw.history, raw.visible).mean();
  EXPECT_NEAR(b.meanGaussianFull + b.logJacobian, rawGaussian, 1e-3);
  EXPECT_NEAR(b.meanLinearAr + b.logJacobian, rawAr, 1e-3);
  EXPECT_GT(b.meanLinearAr, b.meanGaussianFull + 1.0);
  // Diagonal residuals: the product of the per-channel AR densities, below the full one.
  const LinearArBaseline diagonal = fitLinearArBaseline(rawTrain, 2, 0.0, true);
  EXPECT_EQ((diagonal.residualCovariance -
             Eigen::MatrixXd(diagonal.residualCovariance.diagonal().asDiagonal()))
                .cwiseAbs()
                .maxCoeff(),
            0.0);
  EXPECT_NEAR(b.meanLinearArDiagonal + b.logJacobian,
              diagonal.logDensity(raw.history, raw.visible).mean(), 1e-3);
  EXPECT_LT(b.meanLinearArDiagonal, b.meanLinearAr);
  EXPECT_GT(b.meanGaussianFull, b.meanGaussianDiagonal);
}

TEST(CrbmQuality, GenerationRangeReportFlagsFrozenAndDivergingChannels) {
  const int T = 200, G = 600;
  Eigen::MatrixXd training(T, 5), generated(G, 5);
  for (int t = 0; t < T; ++t) {
    const double phase = 0.1 * t;
    training.row(t) << std::sin(phase), 2.0 + std::cos(phase), 0.5 * std::sin(phase), 0.1 * t / T,
        3.0;
  }
  for (int t = 0; t < G; ++t) {
    const double phase = 0.1 * t;
    generated(t, 0) = 0.9 * std::sin(phase);                      // inside: ok
    generated(t, 1) = t < G / 2 ? 2.0 + std::cos(phase) : 2.3;    // settles: frozen
    generated(t, 2) = 0.5 * std::sin(phase) * (1.0 + t / 100.0);  // grows: diverges
    generated(t, 3) = 0.1 * (t % T) / T;                          // the training values: ok
    generated(t, 4) = 3.0;  // constant in training too: not frozen
  }
  const std::vector<std::string> names{"a", "b", "c", "d", "e"};
  GenerationRangeReport r = generationRangeReport(training, generated, names);
  ASSERT_EQ(r.channels.size(), 5u);
  EXPECT_EQ(r.frames, G);
  EXPECT_NEAR(r.channels[1].trainMin, 1.0, 1e-3);
  EXPECT_NEAR(r.channels[1].trainMax, 3.0, 1e-3);
  EXPECT_EQ(r.channels[2].generatedMax, generated.col(2).maxCoeff());
  EXPECT_EQ(r.channels[2].generatedMin, generated.col(2).minCoeff());
  EXPECT_FALSE(r.channels[0].frozen || r.channels[0].diverged);
  EXPECT_TRUE(r.channels[1].frozen);
  EXPECT_FALSE(r.channels[1].diverged);
  EXPECT_LT(r.channels[1].lastHalfStd, 1e-12);
  EXPECT_TRUE(r.channels[2].diverged);
  EXPECT_FALSE(r.channels[3].frozen || r.channels[3].diverged);
  EXPECT_FALSE(r.channels[4].frozen || r.channels[4].diverged);
  EXPECT_EQ(r.frozen, 1);
  EXPECT_EQ(r.diverged, 1);
  // Within 1.5x the range about its centre (-1..1 here) is inside; beyond it is not (and a
  // constant channel is frozen as well).
  generated.col(0).setConstant(1.45);
  EXPECT_FALSE(generationRangeReport(training, generated, names).channels[0].diverged);
  generated(7, 0) = 1.55;
  EXPECT_TRUE(generationRangeReport(training, generated, names).channels[0].diverged);
  generated(9, 3) = std::numeric_limits<double>::quiet_NaN();
  r = generationRangeReport(training, generated, names);
  EXPECT_TRUE(r.channels[3].diverged);
  const std::string text = formatGenerationRangeReport(r);
  EXPECT_NE(text.find("5 channels over 600 generated frames: 2 frozen, 3 diverged"),
            std::string::npos)
      << text;

  EXPECT_NE(text.find("FROZEN"), std::string::npos);
  EXPECT_NE(text.find("DIVERGES"), std::string::npos);
  // A channel that blew up keeps its row narrow (scientific notation) and aligned.
  generated(9, 2) = 4.5e300;
  const std::string wide =
      formatGenerationRangeReport(generationRangeReport(training, generated, names));
  std::istringstream rows(wide);
  std::string header, row;
  std::getline(rows, header);
  EXPECT_NE(wide.find(" 4.500e+300 "), std::string::npos) << wide;
  EXPECT_NE(wide.find("nan"), std::string::npos) << wide;
  while (std::getline(rows, row)) EXPECT_LE(row.size(), header.size() + 4) << row;
  expectInvalid([&] { generationRangeReport(training, generated.leftCols(4), names); },
                "5 training channels, 4 generated");
  expectInvalid([&] { generationRangeReport(training, generated.topRows(1), names); },
                "at least 2 generated frames");
  GenerationRangeOptions bad;
  bad.divergeFactor = 0.5;
  expectInvalid([&] { generationRangeReport(training, generated, names, bad); }, "diverge factor");
}
