// Unit tests of the RBM (core/rbm/rbm.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/numerics/progress.h"
#include "core/rbm/rbm.h"
#include "rbm_test_support.h"

using namespace motionlab;

namespace {

using motionlab::test_support::randomModel;

Eigen::VectorXd bits(int code, int n) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = (code >> i) & 1;
  return v;
}

// Z by summing the joint over every (v, h): independent of the free-energy code.
double bruteForceLogZ(const Rbm& rbm) {
  const int d = rbm.visibleCount(), h = rbm.hiddenCount();
  double z = 0.0;
  for (int cv = 0; cv < (1 << d); ++cv)
    for (int ch = 0; ch < (1 << h); ++ch) {
      const Eigen::VectorXd v = bits(cv, d), hh = bits(ch, h);
      z += std::exp(rbm.b.dot(v) + rbm.c.dot(hh) + v.dot(rbm.W * hh));
    }
  return std::log(z);
}

// Structured binary data: two prototypes with 10% bit flips.
Eigen::MatrixXd prototypeData(int rows, int d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution flip(0.1), which(0.5);
  Eigen::MatrixXd data(rows, d);
  for (int r = 0; r < rows; ++r) {
    const bool first = which(rng);
    for (int i = 0; i < d; ++i) {
      const bool on = first ? (i < d / 2) : (i % 2 == 0);
      data(r, i) = (on != flip(rng)) ? 1.0 : 0.0;
    }
  }
  return data;
}

double meanLogLikelihood(const Rbm& rbm, const Eigen::MatrixXd& data) {
  return exactLogLikelihood(rbm, data).mean();
}

class CancelAfter : public ProgressObserver {
 public:
  explicit CancelAfter(int calls) : calls_(calls) {}
  void progress(double, const std::string& message) override {
    ++seen;
    last = message;
  }
  bool cancelRequested() const override { return seen >= calls_; }
  int seen = 0;
  std::string last;

 private:
  int calls_;
};

}  // namespace

TEST(Rbm, ExactLogPartitionMatchesBruteForceEnumeratingEitherLayer) {
  for (auto [d, h] : {std::pair{3, 5}, std::pair{6, 2}, std::pair{4, 4}}) {
    const Rbm rbm = randomModel(VisibleUnits::Binary, d, h, 1.0, 0.5, 7 + d);
    EXPECT_NEAR(exactLogPartition(rbm), bruteForceLogZ(rbm), 1e-10) << d << " x " << h;
  }
}

TEST(Rbm, BinaryLikelihoodSumsToOne) {
  const Rbm rbm = randomModel(VisibleUnits::Binary, 5, 7, 1.5, 1.0, 3);
  Eigen::MatrixXd all(32, 5);
  for (int code = 0; code < 32; ++code) all.row(code) = bits(code, 5).transpose();
  EXPECT_NEAR(exactLogLikelihood(rbm, all).array().exp().sum(), 1.0, 1e-12);
}

TEST(Rbm, GaussianClosedFormMatchesNumericalIntegration) {
  // D = 2, H = 3: integrate exp(-F(v)) on a fine grid; the closed form must agree.
  const Rbm rbm = randomModel(VisibleUnits::Gaussian, 2, 3, 0.8, 0.5, 11);
  const double step = 0.02, lo = -12.0;
  const int n = 1200;
  Eigen::MatrixXd grid(n, 2);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      grid(j, 0) = lo + i * step;
      grid(j, 1) = lo + j * step;
    }
    sum += (-freeEnergy(rbm, grid)).array().exp().sum();
  }
  EXPECT_NEAR(exactLogPartition(rbm), std::log(sum * step * step), 1e-6);
}

TEST(Rbm, ExactGradientMatchesFiniteDifferencesOfExactLikelihood) {
  const Rbm rbm = randomModel(VisibleUnits::Binary, 4, 3, 0.8, 0.4, 5);
  const Eigen::MatrixXd data = prototypeData(20, 4, 2);
  const RbmGradient g = exactLogLikelihoodGradient(rbm, data);
  const double eps = 1e-5;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      Rbm plus = rbm, minus = rbm;
      plus.W(i, j) += eps;
      minus.W(i, j) -= eps;
      const double numeric =
          (meanLogLikelihood(plus, data) - meanLogLikelihood(minus, data)) / (2 * eps);
      EXPECT_NEAR(g.W(i, j), numeric, 1e-7);
    }
  for (int i = 0; i < 4; ++i) {
    Rbm plus = rbm, minus = rbm;
    plus.b(i) += eps;
    minus.b(i) -= eps;
    EXPECT_NEAR(g.b(i),
                (meanLogLikelihood(plus, data) - meanLogLikelihood(minus, data)) / (2 * eps), 1e-7);
  }
  for (int j = 0; j < 3; ++j) {
    Rbm plus = rbm, minus = rbm;
    plus.c(j) += eps;
    minus.c(j) -= eps;
    EXPECT_NEAR(g.c(j),
                (meanLogLikelihood(plus, data) - meanLogLikelihood(minus, data)) / (2 * eps), 1e-7);
  }
}

// The expected CD-1 gradient (mean-field reconstruction) by enumerating the sampled hidden
// state h0 for every data row.
RbmGradient expectedCd1Gradient(const Rbm& rbm, const Eigen::MatrixXd& data) {
  const int d = rbm.visibleCount(), h = rbm.hiddenCount();
  RbmGradient g{Eigen::MatrixXd::Zero(d, h), Eigen::VectorXd::Zero(d), Eigen::VectorXd::Zero(h)};
  const Eigen::MatrixXd hData = hiddenProbabilities(rbm, data);
  for (Eigen::Index r = 0; r < data.rows(); ++r) {
    const Eigen::VectorXd v = data.row(r).transpose(), p = hData.row(r).transpose();
    for (int code = 0; code < (1 << h); ++code) {
      const Eigen::VectorXd h0 = bits(code, h);
      const double prob = (h0.array() * p.array() + (1 - h0.array()) * (1 - p.array())).prod();
      const Eigen::VectorXd v1 = visibleMean(rbm, h0.transpose()).transpose();
      const Eigen::VectorXd h1 = hiddenProbabilities(rbm, v1.transpose()).transpose();
      g.W += prob * (v * p.transpose() - v1 * h1.transpose());
      g.b += prob * (v - v1);
      g.c += prob * (p - h1);
    }
  }
  g.W /= static_cast<double>(data.rows());
  g.b /= static_cast<double>(data.rows());
  g.c /= static_cast<double>(data.rows());
  return g;
}

TEST(Rbm, CdGradientsMatchTheirExactExpectationsAndLongChainsTheLikelihoodGradient) {
  const Rbm rbm = randomModel(VisibleUnits::Binary, 4, 3, 0.8, 0.4, 5);
  const Eigen::MatrixXd small = prototypeData(8, 4, 3);
  // 40,000 chains: Monte Carlo error of each statistic ~ 0.5 / sqrt(40000) = 0.0025.
  const Eigen::MatrixXd data = small.replicate(5000, 1);
  const RbmGradient exact = exactLogLikelihoodGradient(rbm, data);
  std::mt19937_64 rng(42);
  // CD-k with sampled visibles is a proper Gibbs chain: for large k it gives the ML gradient.
  const RbmGradient longCd = cdGradient(rbm, data, 100, rng, true);
  EXPECT_LT((longCd.W - exact.W).cwiseAbs().maxCoeff(), 0.015);
  EXPECT_LT((longCd.b - exact.b).cwiseAbs().maxCoeff(), 0.015);
  EXPECT_LT((longCd.c - exact.c).cwiseAbs().maxCoeff(), 0.015);
  // CD-1 (mean-field reconstruction) matches its own expectation, which differs from the ML
  // gradient but points the same way.
  const RbmGradient cd1 = cdGradient(rbm, data, 1, rng);
  const RbmGradient cd1Expected = expectedCd1Gradient(rbm, small);
  EXPECT_LT((cd1.W - cd1Expected.W).cwiseAbs().maxCoeff(), 0.015);
  EXPECT_LT((cd1.b - cd1Expected.b).cwiseAbs().maxCoeff(), 0.015);
  EXPECT_LT((cd1.c - cd1Expected.c).cwiseAbs().maxCoeff(), 0.015);
  Eigen::VectorXd a(12 + 4 + 3), e(12 + 4 + 3);
  a << Eigen::Map<const Eigen::VectorXd>(cd1.W.data(), 12), cd1.b, cd1.c;
  e << Eigen::Map<const Eigen::VectorXd>(exact.W.data(), 12), exact.b, exact.c;
  EXPECT_GT(a.dot(e) / (a.norm() * e.norm()), 0.5);
  EXPECT_GT((cd1Expected.b - exact.b).norm(), 0.02);  // the bias is real, not noise
}

TEST(Rbm, TrainingWithEachMethodRaisesExactLikelihood) {
  const Eigen::MatrixXd data = prototypeData(400, 10, 9);
  for (CdMethod method : {CdMethod::Cd, CdMethod::Persistent, CdMethod::FastPersistent}) {
    CdTrainingOptions options;
    options.method = method;
    options.epochs = 30;
    options.batchSize = 20;
    options.learningRate = method == CdMethod::Cd ? 0.05 : 0.01;
    options.fastLearningRate = 0.01;
    options.seed = 3;
    Rbm rbm;
    rbm = randomRbm(VisibleUnits::Binary, 10, 8, 0.01, 1);
    const double before = meanLogLikelihood(rbm, data);
    const TrainingReport report = trainRbm(rbm, data, options, 8);
    ASSERT_EQ(report.epochs.size(), 30u);
    const double after = meanLogLikelihood(rbm, data);
    // Two prototypes with 10% noise: the entropy bound is ~ -10 * H(0.1) - log 2 = -3.94.
    EXPECT_GT(after, before + 2.0) << toString(method);
    EXPECT_GT(after, -6.0) << toString(method);
    EXPECT_LT(report.epochs.back().reconstructionError, report.epochs.front().reconstructionError);
  }
}

TEST(Rbm, HeldOutFreeEnergyGapIsReportedAndTrainingCancels) {
  const Eigen::MatrixXd data = prototypeData(200, 8, 1), held = prototypeData(50, 8, 2);
  CdTrainingOptions options;
  options.epochs = 10;
  options.batchSize = 10;
  options.learningRate = 0.05;
  CancelAfter observer(3);
  Rbm rbm;
  const TrainingReport report = trainRbm(rbm, data, options, 6, &observer, &held);
  EXPECT_TRUE(report.cancelled);
  EXPECT_EQ(report.epochs.size(), 3u);
  EXPECT_TRUE(std::isfinite(report.epochs.back().freeEnergyGap));
  EXPECT_NE(observer.last.find("free-energy gap"), std::string::npos) << observer.last;
}

TEST(Rbm, BadOptionsAndDataThrowNamingTheValue) {
  const Eigen::MatrixXd data = prototypeData(20, 4, 1);
  auto expectMessage = [&](CdTrainingOptions options, const std::string& fragment) {
    Rbm rbm;
    try {
      trainRbm(rbm, data, options, 3);
      ADD_FAILURE() << "no exception for " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  CdTrainingOptions o;
  o.batchSize = 0;
  expectMessage(o, "batch size must be >= 1, got 0");
  o = {};
  o.learningRate = -0.5;
  expectMessage(o, "learning rate must be > 0, got -0.5");
  o = {};
  o.finalMomentum = 1.5;
  expectMessage(o, "final momentum must be in [0, 1), got 1.5");
  o = {};
  o.cdSteps = 0;
  expectMessage(o, "CD steps must be >= 1, got 0");
  o = {};
  o.schedule = LearningRateSchedule::Exponential;
  o.learningRateDecay = 2.0;
  expectMessage(o, "learning-rate decay must be in (0, 1]");

  Rbm rbm;
  Eigen::MatrixXd bad = data;
  bad(3, 2) = 2.0;
  EXPECT_THROW(trainRbm(rbm, bad, CdTrainingOptions{}, 3), std::invalid_argument);
  bad(3, 2) = std::nan("");
  EXPECT_THROW(trainRbm(rbm, bad, CdTrainingOptions{}, 3), std::invalid_argument);

  const Rbm big = randomRbm(VisibleUnits::Binary, 21, 22, 0.1, 1);
  try {
    exactLogPartition(big);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("got 21"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cdMethodFromString("cd2"), std::invalid_argument);
  EXPECT_EQ(cdMethodFromString(toString(CdMethod::FastPersistent)), CdMethod::FastPersistent);
}

TEST(Rbm, LearningRateScheduleAndMomentum) {
  CdTrainingOptions o;
  o.learningRate = 0.1;
  o.schedule = LearningRateSchedule::InverseTime;
  o.learningRateDecay = 1.0;
  EXPECT_DOUBLE_EQ(o.learningRateAt(0), 0.1);
  EXPECT_DOUBLE_EQ(o.learningRateAt(4), 0.02);
  o.schedule = LearningRateSchedule::Exponential;
  o.learningRateDecay = 0.5;
  EXPECT_DOUBLE_EQ(o.learningRateAt(3), 0.0125);
  EXPECT_DOUBLE_EQ(o.momentumAt(4), 0.5);
  EXPECT_DOUBLE_EQ(o.momentumAt(5), 0.9);
}
