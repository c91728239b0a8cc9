// The VGPDS row of `reproduce cmu35` starts where the original CMU-35 demo
// (demCmu35gplvmVargplvm3.m) starts: the values below were read from that demo run under
// Octave (../shared/docs/MODELS.md section 4). A wrong initialisation (beta, kernel
// variances, the time kernel's width, the lambda calibration) would show here long before it
// showed as a worse reconstruction error after minutes of training.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/gp/gp_latent_model.h"
#include "core/motion/cmu35_representation.h"
#include "io/cmu35.h"

using namespace motionlab;

namespace {

GpLatentModel demoStart(unsigned seed) {
  static const Cmu35Gplvm59Split split = [] {
    const Cmu35Benchmark benchmark = loadCmu35(std::string(MOTIONLAB_SOURCE_DATA_DIR) + "/cmu35");
    return cmu35Gplvm59Split(benchmark.train, benchmark.test);
  }();
  GpTrainingOptions options;  // the defaults are the demo's set-up
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = 9;
  options.inducing = 100;
  options.kernel = "rbf+white";
  options.timeKernel = "rbf+bias+white";
  options.seed = seed;
  return GpLatentModel(split.train.values, split.train.ranges, split.train.times, options);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

TEST(Cmu35VgpdsSetup, HyperparametersStartAtTheOriginalDemosValues) {
  const GpLatentModel model = demoStart(1);
  const GpLatentModelState state = model.state();
  const int q = model.latentDim();
  // Mapping kernel rbf + white: [rbf variance, q inverse squared lengthscales, white].
  ASSERT_EQ(state.kernelValues.size(), q + 2);
  EXPECT_NEAR(state.kernelValues(0), 0.0219, 0.00005);  // var of the centred data
  EXPECT_NEAR(state.kernelValues(q + 1), 0.135, 1e-12);
  // beta = 1 / (0.01 var). The demo's var runs over all N D entries (divisor N D - 1), ours
  // is the mean of the column variances (divisor N - 1): 0.04% apart, left as is so that the
  // figures measured with it stay reproducible. Undo that factor and the two agree.
  const double n = model.rows(), d = model.outputDim();
  EXPECT_NEAR(model.noisePrecision() * (n * d - 1) / (d * (n - 1)), 4569.5, 0.05);
  // Time kernel rbf + bias + white: [rbf variance, inverse width, bias, white]; the width is
  // 30 / range(t)^2 of the last training sequence (5.1 s), as in the demo.
  ASSERT_EQ(state.timeKernelValues.size(), 4);
  EXPECT_NEAR(state.timeKernelValues(0), 1.0, 1e-12);
  EXPECT_NEAR(state.timeKernelValues(1), 1.1534, 0.00005);
  EXPECT_NEAR(state.timeKernelValues(2), 0.135, 1e-12);
  EXPECT_NEAR(state.timeKernelValues(3), 0.135, 1e-12);
}

TEST(Cmu35VgpdsSetup, LatentStartIsUnitVariancePcaWithCalibratedVariances) {
  const GpLatentModel model = demoStart(1);
  const Eigen::MatrixXd mu = model.latentMeans();
  const Eigen::MatrixXd S = model.latentVariances();
  ASSERT_EQ(mu.rows(), 2613);
  for (Eigen::Index j = 0; j < mu.cols(); ++j) {
    const double mean = mu.col(j).mean();
    const double variance = (mu.col(j).array() - mean).square().mean();
    EXPECT_NEAR(mean, 0.0, 1e-6) << "latent dimension " << j;
    EXPECT_NEAR(variance, 1.0, 0.01) << "latent dimension " << j;
  }
  // PCA directions are uncorrelated; the scaling keeps them so.
  const Eigen::MatrixXd centred = mu.rowwise() - mu.colwise().mean();
  const Eigen::MatrixXd correlation = centred.transpose() * centred / double(mu.rows());
  EXPECT_LT((correlation - Eigen::MatrixXd::Identity(mu.cols(), mu.cols())).cwiseAbs().maxCoeff(),
            0.01);
  EXPECT_NEAR(median(std::vector<double>(S.data(), S.data() + S.size())), 0.18, 0.005);
}

TEST(Cmu35VgpdsSetup, InitialBoundMatchesTheOriginalDemo) {
  // The demo printed -4,949,337.25 for its random choice of inducing inputs, in the MATLAB
  // convention, which reports the bound shifted by +Q N / 2. Ours for three other random
  // choices: the inducing inputs move it by ~2%, a wrong beta or data term by far more.
  const double published = -4949337.25;
  for (unsigned seed : {1u, 2u, 3u}) {
    const GpLatentModel model = demoStart(seed);
    const double matlabConvention = model.bound() + 0.5 * model.latentDim() * model.rows();
    EXPECT_NEAR(matlabConvention / published, 1.0, 0.03)
        << "seed " << seed << ": " << matlabConvention;
  }
}
