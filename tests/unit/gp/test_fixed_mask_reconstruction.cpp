// The fixed-mask decoupled reconstruction for wide data (core/gp/fixed_mask_reconstruction.h):
// its objective is the model's decoupled objective (static model), its gradient matches finite
// differences (VGPDS), and it refuses a mask that is not fixed.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "core/gp/fixed_mask_reconstruction.h"
#include "core/gp/gp_latent_model.h"
#include "wide_task.h"

using namespace motionlab;

namespace {

using test_support::WideTask;
using test_support::wideTask;

using test_support::trainedOnWideTask;

// The bound's gradient at the start moved by N(0, 0.2^2) noise (from `seed`) against central
// differences, entry by entry.
void expectGradientMatchesFiniteDifferences(const FixedMaskReconstructor& reconstructor,
                                            unsigned seed) {
  Eigen::VectorXd x = reconstructor.start();
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 0.2);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += normal(generator);
  Eigen::VectorXd gradient;
  reconstructor.bound(x, &gradient);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = 1e-5;
    Eigen::VectorXd plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    const double numeric =
        (reconstructor.bound(plus, nullptr) - reconstructor.bound(minus, nullptr)) / (2 * h);
    EXPECT_NEAR(gradient(i), numeric, 2e-5 * std::max(1.0, std::abs(numeric))) << "entry " << i;
  }
}

}  // namespace

TEST(FixedMaskReconstruction, StaticObjectiveIsTheModelsDecoupledObjective) {
  const WideTask task = wideTask(12, 3, 30, 1);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::BayesianGplvm);
  ASSERT_TRUE(model.usesDataGram());
  const FixedMaskReconstructor reconstructor(model, task.test, task.testTimes);
  Eigen::VectorXd x = reconstructor.start();
  std::mt19937 generator(2);
  std::normal_distribution<double> normal(0.0, 0.2);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += normal(generator);
  const double expected = model.reconstructionBound(task.test, task.testTimes, x, nullptr,
                                                    ReconstructionVariant::Decoupled);
  EXPECT_NEAR(reconstructor.bound(x, nullptr), expected, 1e-9 * std::abs(expected));
}

TEST(FixedMaskReconstruction, VgpdsGradientMatchesFiniteDifferences) {
  const WideTask task = wideTask(12, 3, 30, 3);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::Vgpds);
  const FixedMaskReconstructor reconstructor(model, task.test, task.testTimes);
  EXPECT_EQ(reconstructor.priorMean().rows(), 3);
  EXPECT_TRUE((reconstructor.priorVariance().array() > 0).all());
  expectGradientMatchesFiniteDifferences(reconstructor, 4);
}

TEST(FixedMaskReconstruction, FillsOnlyTheMissingColumnsAndRaisesTheObjective) {
  const WideTask task = wideTask(14, 3, 30, 5);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::Vgpds);
  const FixedMaskReconstructor reconstructor(model, task.test, task.testTimes);
  const FixedMaskResult result = reconstructor.run(20);
  EXPECT_GE(result.report.finalBound, reconstructor.bound(reconstructor.start(), nullptr));
  for (Eigen::Index c = 0; c < task.test.cols(); ++c) {
    const bool missing = std::isnan(task.test(0, c));
    for (Eigen::Index r = 0; r < task.test.rows(); ++r)
      EXPECT_EQ(std::isfinite(result.filled(r, c)), missing) << "row " << r << " column " << c;
  }
}

TEST(FixedMaskReconstruction, RefusesAMaskThatVariesBetweenFrames) {
  const WideTask task = wideTask(12, 3, 30, 6);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::BayesianGplvm);
  Eigen::MatrixXd test = task.test;
  test(1, 20) = std::nan("");
  EXPECT_THROW(FixedMaskReconstructor(model, test, task.testTimes), std::invalid_argument);
}

TEST(FixedMaskReconstruction, JointObjectiveDiffersFromTheModelsJointObjectiveByAConstant) {
  // The model's joint objective also holds the missing columns' term, which involves the
  // training rows only: the two differ by the same constant at every point. (The Y Y^T form
  // cancels large terms, -beta/2 tr(YY^T) against the fit: noisier data keep beta moderate.)
  const WideTask task = wideTask(12, 3, 30, 7, 0.3);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::BayesianGplvm);
  const FixedMaskReconstructor reconstructor(model, task.test, task.testTimes,
                                             ReconstructionVariant::Joint);
  std::mt19937 generator(8);
  std::normal_distribution<double> normal(0.0, 0.3);
  Eigen::VectorXd a = reconstructor.start(), b = reconstructor.start();
  for (Eigen::Index i = 0; i < a.size(); ++i) a(i) += normal(generator), b(i) += normal(generator);
  auto full = [&](const Eigen::VectorXd& x) {
    return model.reconstructionBound(task.test, task.testTimes, x, nullptr,
                                     ReconstructionVariant::Joint);
  };
  const double difference = reconstructor.bound(a, nullptr) - reconstructor.bound(b, nullptr);
  EXPECT_NEAR(difference, full(a) - full(b), 1e-9 * std::abs(full(a)));
  EXPECT_GT(std::abs(difference), 1e-3);  // the two points do differ
}

TEST(FixedMaskReconstruction, JointVgpdsGradientMatchesFiniteDifferences) {
  const WideTask task = wideTask(12, 3, 30, 9, 0.3);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::Vgpds);
  const FixedMaskReconstructor reconstructor(model, task.test, task.testTimes,
                                             ReconstructionVariant::Joint);
  expectGradientMatchesFiniteDifferences(reconstructor, 10);
}
