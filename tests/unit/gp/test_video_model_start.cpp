// The start of a GP latent model on wide data (raw-pixel video, D > N, the Y Y^T path): the
// PCA start from the eigen-decomposition of Y Y^T equals the thin-SVD scores of the centred
// data up to each column's sign, the seeded initial jitter makes seeds differ (and only then),
// the one stored N x D copy still gives back the training data, and the fixed-mask
// reconstruction's column-chunked set-up (more columns than one chunk) keeps its objective.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "core/gp/fixed_mask_reconstruction.h"
#include "core/gp/gp_latent_model.h"

using namespace motionlab;

namespace {

// n frames of d values on two smooth latent paths, plus noise.
Eigen::MatrixXd wideFrames(int n, int d, unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd weights(2, d);
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights.data()[i] = normal(generator);
  Eigen::MatrixXd Y(n, d);
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVector2d x(std::sin(0.3 * i), std::cos(0.4 * i));
    Y.row(i) = (x * weights).array().tanh().matrix();
    for (int c = 0; c < d; ++c) Y(i, c) += 0.05 * normal(generator);
  }
  return Y;
}

GpTrainingOptions staticOptions(int q, int m, unsigned seed, double jitter) {
  GpTrainingOptions options;
  options.kind = LatentModelKind::BayesianGplvm;
  options.latentDim = q;
  options.inducing = m;
  options.kernel = "rbf+bias+white";
  options.seed = seed;
  options.initialJitter = jitter;
  return options;
}

}  // namespace

TEST(VideoModelStart, GramPcaStartIsTheSvdStartUpToSigns) {
  const Eigen::MatrixXd Y = wideFrames(10, 200, 1);
  const GpLatentModel model(Y, {}, {}, staticOptions(3, 10, 1, 0.0));
  ASSERT_TRUE(model.usesDataGram());
  const Eigen::MatrixXd centred = Y.rowwise() - Y.colwise().mean();
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinU);
  const Eigen::MatrixXd X = model.latentMeans();
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd expected = svd.matrixU().col(j) * svd.singularValues()(j);
    expected /= std::sqrt((expected.array() - expected.mean()).square().sum() / 9.0);
    const double sign = expected.dot(X.col(j)) >= 0 ? 1.0 : -1.0;
    EXPECT_LT((X.col(j) - sign * expected).cwiseAbs().maxCoeff(), 1e-8) << "dimension " << j;
  }
}

TEST(VideoModelStart, SeededJitterSeparatesSeedsAndOnlyWithJitter) {
  const Eigen::MatrixXd Y = wideFrames(10, 200, 2);
  // Without jitter, M = N inducing points are a permutation of the same start: the seed only
  // reorders Z, the latent start is the same.
  const GpLatentModel plain1(Y, {}, {}, staticOptions(3, 10, 1, 0.0));
  const GpLatentModel plain2(Y, {}, {}, staticOptions(3, 10, 2, 0.0));
  EXPECT_EQ((plain1.latentMeans() - plain2.latentMeans()).cwiseAbs().maxCoeff(), 0.0);
  const GpLatentModel a(Y, {}, {}, staticOptions(3, 10, 1, 0.1));
  const GpLatentModel again(Y, {}, {}, staticOptions(3, 10, 1, 0.1));
  const GpLatentModel b(Y, {}, {}, staticOptions(3, 10, 2, 0.1));
  EXPECT_EQ((a.latentMeans() - again.latentMeans()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((a.inducingInputs() - again.inducingInputs()).cwiseAbs().maxCoeff(), 0.0);
  const double apart = (a.latentMeans() - b.latentMeans()).cwiseAbs().maxCoeff();
  EXPECT_GT(apart, 0.01);
  // The perturbation has the asked size: its sd over the entries is about 0.1.
  const Eigen::MatrixXd noise = a.latentMeans() - plain1.latentMeans();
  const double sd = std::sqrt(noise.squaredNorm() / static_cast<double>(noise.size()));
  EXPECT_GT(sd, 0.05);
  EXPECT_LT(sd, 0.2);
  // Z is not just the jittered latent rows: it has noise of its own.
  bool ownNoise = true;
  for (Eigen::Index m = 0; m < a.inducingInputs().rows(); ++m)
    for (Eigen::Index n = 0; n < a.latentMeans().rows(); ++n)
      if ((a.inducingInputs().row(m) - a.latentMeans().row(n)).cwiseAbs().maxCoeff() < 1e-12)
        ownNoise = false;
  EXPECT_TRUE(ownNoise);
  GpTrainingOptions bad = staticOptions(3, 10, 1, -1.0);
  EXPECT_THROW(GpLatentModel(Y, {}, {}, bad), std::invalid_argument);
}

TEST(VideoModelStart, WideModelGivesBackItsTrainingData) {
  const Eigen::MatrixXd Y = wideFrames(8, 300, 3);
  const GpLatentModel model(Y, {}, {}, staticOptions(2, 8, 1, 0.0));
  ASSERT_TRUE(model.usesDataGram());
  EXPECT_LT((model.trainingData() - Y).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT(
      (model.centredTrainingData() - (Y.rowwise() - Y.colwise().mean())).cwiseAbs().maxCoeff(),
      1e-15);
}

TEST(VideoModelStart, ChunkedReconstructionSetUpKeepsTheDecoupledObjective) {
  // 9,000 columns: the set-up forms the posterior in chunks of 4,096 columns.
  const int n = 10, test = 2, d = 9000;
  const Eigen::MatrixXd all = wideFrames(n + test, d, 4);
  GpTrainingOptions options = staticOptions(2, 6, 1, 0.0);
  options.iterations = 5;
  options.fixedBetaIterations = 2;
  GpLatentModel model(all.topRows(n), {}, {}, options);
  model.fit();
  Eigen::MatrixXd observed = all.bottomRows(test);
  for (int c = 0; c < d; c += 3) observed.col(c).setConstant(std::nan(""));  // scattered mask
  const Eigen::VectorXd times = Eigen::VectorXd::Zero(test);
  const FixedMaskReconstructor reconstructor(model, observed, times);
  Eigen::VectorXd x = reconstructor.start();
  std::mt19937 generator(5);
  std::normal_distribution<double> normal(0.0, 0.2);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += normal(generator);
  const double expected =
      model.reconstructionBound(observed, times, x, nullptr, ReconstructionVariant::Decoupled);
  EXPECT_NEAR(reconstructor.bound(x, nullptr), expected, 1e-9 * std::abs(expected));
  // The filled columns are the model's own prediction at the same latent points.
  const FixedMaskResult filled = reconstructor.run(3);
  Eigen::MatrixXd mean;
  model.predict(filled.latentMean, filled.latentVariance, mean);
  double worst = 0;
  for (int c = 0; c < d; c += 3)
    worst = std::max(worst, (filled.filled.col(c) - mean.col(c)).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-9);
}
