// Unit tests of annealed importance sampling (core/rbm/ais.h).
#include <gtest/gtest.h>

#include <Eigen/QR>

#include <cmath>
#include <random>

#include "core/numerics/progress.h"
#include "core/rbm/ais.h"
#include "core/rbm/crbm.h"
#include "core/rbm/rbm.h"
#include "rbm_test_support.h"

using namespace motionlab;

namespace {

using motionlab::test_support::randomModel;

Eigen::MatrixXd randomBinary(int rows, int cols, double p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution on(p);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = on(rng) ? 1.0 : 0.0;
  return m;
}

class CancelImmediately : public ProgressObserver {
 public:
  bool cancelRequested() const override { return true; }
};

}  // namespace

TEST(Ais, DefaultScheduleHasTheDocumentedShape) {
  const std::vector<double> betas = defaultAisSchedule();
  ASSERT_EQ(betas.size(), 14501u);
  EXPECT_EQ(betas.front(), 0.0);
  EXPECT_EQ(betas.back(), 1.0);
  EXPECT_NEAR(betas[500], 0.5, 1e-15);
  EXPECT_NEAR(betas[4500], 0.9, 1e-15);
  EXPECT_NEAR(betas[1] - betas[0], 1e-3, 1e-15);
  EXPECT_NEAR(betas[14500] - betas[14499], 1e-5, 1e-12);
  for (std::size_t i = 1; i < betas.size(); ++i) ASSERT_GT(betas[i], betas[i - 1]);
  const std::vector<double> shortSchedule = aisSchedule(290);
  EXPECT_EQ(shortSchedule.size(), 291u);
  EXPECT_EQ(shortSchedule.back(), 1.0);
}

// Statistically meaningful: five random models with non-trivial weights, fixed seeds, and the
// exact value must lie inside AIS's own +/- 3 sigma band, which must also be narrow.
TEST(Ais, BinaryRbmAgreesWithExactEnumerationWithinItsBand) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Rbm rbm =
        randomModel(VisibleUnits::Binary, 24, 12 + static_cast<int>(seed), 0.5, 0.5, seed);
    const double exact = exactLogPartition(rbm);
    AisOptions options;
    options.chains = 100;
    options.betas = aisSchedule(4000);
    options.seed = seed;
    const AisEstimate e =
        aisBinaryRbm(rbm, baseRateVisibleBias(randomBinary(200, 24, 0.4, seed)), options);
    EXPECT_FALSE(e.cancelled);
    EXPECT_EQ(e.logWeights.size(), 100);
    EXPECT_LE(e.logZLow, exact) << "seed " << seed << " AIS " << e.logZ << " exact " << exact;
    EXPECT_GE(e.logZHigh, exact) << "seed " << seed << " AIS " << e.logZ << " exact " << exact;
    EXPECT_LT(e.logZHigh - e.logZLow, 0.5) << "band too wide to mean anything, seed " << seed;
    EXPECT_NEAR(e.logZ, exact, 0.2);
  }
}

class AisPrecisions : public ::testing::TestWithParam<AisPrecision> {};
INSTANTIATE_TEST_SUITE_P(BothPaths, AisPrecisions,
                         ::testing::Values(AisPrecision::Single, AisPrecision::Double),
                         [](const ::testing::TestParamInfo<AisPrecision>& info) {
                           return toString(info.param);
                         });

TEST_P(AisPrecisions, GaussianConditionedModelsAgreeWithClosedFormPerFrame) {
  const int D = 8, H = 12, frames = 6;
  const Rbm shared = randomModel(VisibleUnits::Gaussian, D, H, 0.3, 0.5, 21);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 0.7);
  Eigen::MatrixXd vb(frames, D), hb(frames, H);
  for (Eigen::Index i = 0; i < vb.size(); ++i) vb.data()[i] = normal(rng);
  for (Eigen::Index i = 0; i < hb.size(); ++i) hb.data()[i] = normal(rng);
  AisOptions options;
  options.chains = 100;
  options.betas = aisSchedule(3000);
  options.seed = 9;
  options.precision = GetParam();
  const AisBatchEstimate batch = aisGaussian(shared.W, vb, hb, options);
  ASSERT_EQ(batch.frames.size(), static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    Rbm frameModel = shared;
    frameModel.b = vb.row(f).transpose();
    frameModel.c = hb.row(f).transpose();
    const double exact = exactLogPartition(frameModel);
    const AisEstimate& e = batch.frames[static_cast<std::size_t>(f)];
    EXPECT_LE(e.logZLow, exact) << "frame " << f << " AIS " << e.logZ << " exact " << exact;
    EXPECT_GE(e.logZHigh, exact) << "frame " << f << " AIS " << e.logZ << " exact " << exact;
    EXPECT_LT(e.logZHigh - e.logZLow, 0.3);
  }
  // The single-model entry point.
  Rbm first = shared;
  first.b = vb.row(0).transpose();
  first.c = hb.row(0).transpose();
  const AisEstimate single = aisGaussianRbm(first, options);
  const double exact = exactLogPartition(first);
  EXPECT_LE(single.logZLow, exact);
  EXPECT_GE(single.logZHigh, exact);
}

TEST_P(AisPrecisions, CrbmHeldOutLikelihoodMatchesExactPerFrame) {
  CdTrainingOptions init;
  init.initialWeightStd = 0.3;
  init.seed = 4;
  std::vector<Sequence> seqs(2);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (auto& s : seqs) {
    s.frames.resize(7, 5);
    for (Eigen::Index i = 0; i < s.frames.size(); ++i) s.frames.data()[i] = normal(rng);
  }
  seqs[0].name = "a";
  seqs[1].name = "b";
  const Crbm crbm = initCrbm(seqs, 2, 10, init);
  AisOptions options;
  options.chains = 100;
  options.betas = aisSchedule(2000);
  options.precision = GetParam();
  const CrbmLogLikelihood ll = crbmLogLikelihood(crbm, seqs, options);
  ASSERT_EQ(ll.logLikelihood.size(), 10);  // (7 - 2) usable frames per sequence
  const CrbmFrames frames = crbmUsableFrames(crbm, seqs);
  // Each band is a +/- 3 standard-error band, so over 10 frames one may miss by chance
  // (about 5% of seeds, measured over 40 seeds for both precisions); a biased sampler would
  // miss many and drift by more than the bands' width.
  int outside = 0;
  for (Eigen::Index t = 0; t < 10; ++t) {
    const Rbm conditioned = conditionedRbm(crbm, frames.history.row(t).transpose());
    const double exact = exactLogLikelihood(conditioned, frames.visible.row(t))(0);
    outside += ll.low(t) > exact || ll.high(t) < exact ? 1 : 0;
    EXPECT_NEAR(ll.logLikelihood(t), exact, 0.1) << t;
    EXPECT_LT(ll.high(t) - ll.low(t), 0.2) << t;
  }
  EXPECT_LE(outside, 1);
  EXPECT_NEAR(ll.meanLogLikelihood, ll.logLikelihood.mean(), 1e-12);
  EXPECT_NEAR(ll.logJacobian, -crbm.normalisation.scale.array().log().sum(), 1e-12);
}

TEST(Ais, RunsCombineIncrementallyAndDoNotDependOnThreadCount) {
  const Rbm rbm = randomModel(VisibleUnits::Binary, 16, 10, 0.5, 0.5, 3);
  const Eigen::VectorXd base = baseRateVisibleBias(randomBinary(100, 16, 0.5, 1));
  AisOptions few;
  few.chains = 30;
  few.betas = aisSchedule(1500);
  few.seed = 1;
  AisOptions more = few;
  more.chains = 300;  // two blocks of chains
  more.seed = 2;
  const AisEstimate a = aisBinaryRbm(rbm, base, few);
  AisOptions oneThread = more, twoThreads = more;
  oneThread.threads = 1;
  twoThreads.threads = 2;
  const AisEstimate b1 = aisBinaryRbm(rbm, base, oneThread);
  const AisEstimate b2 = aisBinaryRbm(rbm, base, twoThreads);
  ASSERT_EQ(b1.logWeights.size(), 300);
  EXPECT_EQ((b1.logWeights - b2.logWeights).cwiseAbs().maxCoeff(), 0.0);
  const AisEstimate both = combineAisRuns(a, b1);
  EXPECT_EQ(both.logWeights.size(), 330);
  EXPECT_NEAR(both.logZ, aisEstimateFromWeights(a.logZBase, both.logWeights).logZ, 1e-12);
  // More chains: a narrower band, and still containing the truth.
  const double exact = exactLogPartition(rbm);
  EXPECT_LT(both.logZHigh - both.logZLow, a.logZHigh - a.logZLow);
  EXPECT_LE(both.logZLow, exact);
  EXPECT_GE(both.logZHigh, exact);
}

TEST(Ais, BadOptionsThrowAndCancellationIsReported) {
  const Rbm rbm = randomModel(VisibleUnits::Binary, 6, 4, 0.5, 0.5, 3);
  const Eigen::VectorXd base = Eigen::VectorXd::Zero(6);
  AisOptions o;
  o.chains = 0;
  try {
    aisBinaryRbm(rbm, base, o);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("chains must be >= 1, got 0"), std::string::npos)
        << e.what();
  }
  o = {};
  o.betas = {0.0, 0.5, 0.9};
  try {
    aisBinaryRbm(rbm, base, o);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("0 .. 0.9"), std::string::npos) << e.what();
  }
  o.betas = {0.0, 0.6, 0.5, 1.0};
  EXPECT_THROW(aisBinaryRbm(rbm, base, o), std::invalid_argument);
  EXPECT_THROW(aisBinaryRbm(rbm, Eigen::VectorXd::Zero(5), AisOptions{}), std::invalid_argument);
  EXPECT_THROW(aisGaussianRbm(rbm, AisOptions{}), std::invalid_argument);  // binary model
  EXPECT_THROW(aisSchedule(2), std::invalid_argument);
  CancelImmediately cancel;
  const AisEstimate e = aisBinaryRbm(rbm, base, AisOptions{}, &cancel);
  EXPECT_TRUE(e.cancelled);
  EXPECT_TRUE(std::isnan(e.logZ));
}

// The bulk samplers of aisGaussian (vectorised xoshiro lanes, batched polar normals, 32-bit
// Bernoulli thresholds) on shapes that leave partial SIMD groups and partial normal batches:
// odd D, H and chain counts, and several frames per block. Any bias in the random numbers
// would move the estimates out of their bands on a model this strongly coupled.
TEST_P(AisPrecisions, BulkSamplersStayExactOnOddShapes) {
  const int D = 59, H = 13, frames = 7;
  const Rbm shared = randomModel(VisibleUnits::Gaussian, D, H, 0.15, 0.5, 33);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> normal(0.0, 0.5);
  Eigen::MatrixXd vb(frames, D), hb(frames, H);
  for (Eigen::Index i = 0; i < vb.size(); ++i) vb.data()[i] = normal(rng);
  for (Eigen::Index i = 0; i < hb.size(); ++i) hb.data()[i] = normal(rng);
  AisOptions options;
  options.chains = 77;  // 6 frames per block: 462 rows, 462 x 59 normals, 462 x 13 uniforms
  options.betas = aisSchedule(3000);
  options.seed = 4;
  options.precision = GetParam();
  const AisBatchEstimate batch = aisGaussian(shared.W, vb, hb, options);
  ASSERT_EQ(batch.frames.size(), static_cast<std::size_t>(frames));
  double worst = 0.0;
  for (int f = 0; f < frames; ++f) {
    Rbm frameModel = shared;
    frameModel.b = vb.row(f).transpose();
    frameModel.c = hb.row(f).transpose();
    const double exact = exactLogPartition(frameModel);
    const AisEstimate& e = batch.frames[static_cast<std::size_t>(f)];
    EXPECT_LE(e.logZLow, exact) << "frame " << f << " AIS " << e.logZ << " exact " << exact;
    EXPECT_GE(e.logZHigh, exact) << "frame " << f << " AIS " << e.logZ << " exact " << exact;
    worst = std::max(worst, std::abs(e.logZ - exact));
  }
  EXPECT_LT(worst, 0.1);
  // Reproducible for a seed; another seed gives other (but equally good) weights.
  const AisBatchEstimate again = aisGaussian(shared.W, vb, hb, options);
  EXPECT_EQ(again.frames[3].logWeights, batch.frames[3].logWeights);
  options.seed = 5;
  const AisBatchEstimate other = aisGaussian(shared.W, vb, hb, options);
  EXPECT_NE(other.frames[3].logWeights, batch.frames[3].logWeights);
}

namespace {

// A Gaussian RBM whose weight columns are orthogonal: ||W h||^2 = sum_j h_j ||w_j||^2, so the
// hidden units decouple and log Z = D/2 log(2 pi) + sum_j softplus(c_j + b.w_j + ||w_j||^2 / 2)
// exactly, for any number of hidden units (far beyond enumeration).
Rbm orthogonalGaussianRbm(int D, int H, double columnNorm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(D, H);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(D, H);
  Rbm rbm;
  rbm.visible = VisibleUnits::Gaussian;
  rbm.W.resize(D, H);
  for (int j = 0; j < H; ++j) rbm.W.col(j) = q.col(j) * columnNorm * (0.5 + (j % 5) * 0.25);
  rbm.b.resize(D);
  rbm.c.resize(H);
  for (int i = 0; i < D; ++i) rbm.b(i) = 0.3 * normal(rng);
  for (int j = 0; j < H; ++j) rbm.c(j) = normal(rng) - 0.5 * rbm.W.col(j).squaredNorm();
  return rbm;
}

double orthogonalLogPartition(const Rbm& rbm) {
  const Eigen::VectorXd a =
      rbm.c + rbm.W.transpose() * rbm.b + 0.5 * rbm.W.colwise().squaredNorm().transpose();
  return 0.5 * rbm.visibleCount() * std::log(2.0 * M_PI) + softplus(a).sum();
}

}  // namespace

// Model sizes like the CMU-35 CRBM's (D = 59, H = 60..150 hidden units, every group and
// register tail of the table lookups; D = 150 > 128 runs the portable lookup of the float
// path), checked against the exact factorised log Z of orthogonal weights.
TEST_P(AisPrecisions, LargeOrthogonalModelsAgreeWithTheirExactPartitionFunction) {
  struct Shape {
    int D, H;
  };
  for (const Shape shape : {Shape{59, 59}, Shape{64, 61}, Shape{150, 150}, Shape{7, 5}}) {
    const Rbm rbm = orthogonalGaussianRbm(shape.D, shape.H, 1.5, 11 + shape.H);
    const double exact = orthogonalLogPartition(rbm);
    AisOptions options;
    options.chains = 64;
    options.betas = aisSchedule(3000);
    options.precision = GetParam();
    const AisEstimate e = aisGaussianRbm(rbm, options);
    EXPECT_LE(e.logZLow, exact) << shape.D << "x" << shape.H << ": AIS " << e.logZ << " exact "
                                << exact;
    EXPECT_GE(e.logZHigh, exact) << shape.D << "x" << shape.H << ": AIS " << e.logZ << " exact "
                                 << exact;
    EXPECT_LT(e.logZHigh - e.logZLow, 0.5) << shape.D << "x" << shape.H;
  }
}

TEST(Ais, SingleAndDoublePrecisionAgreeWithinTheirBandsAndPrecisionNamesRoundTrip) {
  const Rbm rbm = randomModel(VisibleUnits::Gaussian, 59, 16, 0.2, 0.5, 41);
  const double exact = exactLogPartition(rbm);
  AisOptions options;
  options.chains = 200;
  options.betas = aisSchedule(2000);
  options.precision = AisPrecision::Single;
  const AisEstimate single = aisGaussianRbm(rbm, options);
  options.precision = AisPrecision::Double;
  const AisEstimate reference = aisGaussianRbm(rbm, options);
  for (const AisEstimate* e : {&single, &reference}) {
    EXPECT_LE(e->logZLow, exact);
    EXPECT_GE(e->logZHigh, exact);
  }
  EXPECT_NEAR(single.logZ, reference.logZ, 0.05);
  EXPECT_EQ(aisPrecisionFromString("single"), AisPrecision::Single);
  EXPECT_EQ(aisPrecisionFromString(toString(AisPrecision::Double)), AisPrecision::Double);
  EXPECT_THROW(aisPrecisionFromString("half"), std::invalid_argument);
}

// The vectorised samplers themselves: a million normal variates have the moments and the
// central and tail masses of N(0, 1), and Bernoulli bits the frequencies sigmoid(logit), each
// within 5 standard errors (a 1% error in the normals' spread or a 1% bias of the uniforms
// is far outside).
TEST_P(AisPrecisions, SamplersHaveTheirExactDistributions) {
  const Eigen::Index n = 1 << 20;
  const Eigen::VectorXd z = aisNormalVariates(n, GetParam(), 7);
  ASSERT_EQ(z.size(), n);
  ASSERT_TRUE(z.allFinite());
  const double sn = std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(z.mean(), 0.0, 5.0 / sn);
  EXPECT_NEAR(z.array().square().mean(), 1.0, 5.0 * std::sqrt(2.0) / sn);
  EXPECT_NEAR(z.array().pow(4).mean(), 3.0, 5.0 * std::sqrt(96.0) / sn);
  for (const double edge : {0.5, 1.0, 2.0, 3.0}) {
    const double p = std::erf(edge / std::sqrt(2.0));
    const double inside = (z.array().abs() < edge).cast<double>().mean();
    EXPECT_NEAR(inside, p, 5.0 * std::sqrt(p * (1.0 - p)) / sn) << "|z| < " << edge;
  }
  EXPECT_NE(aisNormalVariates(16, GetParam(), 8), aisNormalVariates(16, GetParam(), 7).head(16));

  const std::vector<double> levels{-9.0, -4.0, -1.5, -0.2, 0.0, 0.7, 2.5, 6.0, 12.0};
  const int per = 60000;
  Eigen::VectorXd logits(static_cast<Eigen::Index>(levels.size()) * per);
  for (Eigen::Index i = 0; i < logits.size(); ++i)
    logits(i) = levels[static_cast<std::size_t>(i) % levels.size()];  // interleaved
  const Eigen::VectorXd bits = aisBernoulliVariates(logits, GetParam(), 3);
  for (std::size_t l = 0; l < levels.size(); ++l) {
    double ones = 0.0;
    for (int k = 0; k < per; ++k) ones += bits(static_cast<Eigen::Index>(k * levels.size() + l));
    const double p = 1.0 / (1.0 + std::exp(-levels[l]));
    EXPECT_NEAR(ones / per, p, 5.0 * std::sqrt(p * (1.0 - p) / per) + 1e-9)
        << "logit " << levels[l];
  }
}
