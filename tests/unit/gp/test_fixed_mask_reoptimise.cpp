// The toolbox's re-optimising fixed-mask reconstruction (core/gp/fixed_mask_reoptimise.h): its
// bound is the two VarDTC terms and the joint temporal KL computed directly, its gradient
// (latents, inducing inputs, time kernel) matches finite differences, a run raises the bound
// and fills only the missing columns better than the training mean, and it refuses what it
// cannot do.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "core/gp/fixed_mask_reoptimise.h"
#include "core/gp/gp_latent_model.h"
#include "core/gp/psi_statistics.h"
#include "core/gp/temporal_prior.h"
#include "core/gp/vardtc.h"
#include "wide_task.h"

using namespace motionlab;

namespace {

using test_support::WideTask;
using test_support::wideTask;

using test_support::trainedOnWideTask;

Eigen::VectorXd perturbed(const Eigen::VectorXd& x, unsigned seed, double sd) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, sd);
  Eigen::VectorXd out = x;
  for (Eigen::Index i = 0; i < out.size(); ++i) out(i) += normal(generator);
  return out;
}

}  // namespace

TEST(ReoptimisingReconstruction, BoundIsTheTwoVarDtcTermsLessTheJointKl) {
  const WideTask task = wideTask(12, 3, 30, 1);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::Vgpds);
  const ReoptimisingReconstructor reconstructor(model, task.test, task.testTimes);
  const Eigen::VectorXd x = perturbed(reconstructor.start(), 2, 0.1);
  // Unpack x as documented and compute F directly, with the plain (N x D) VarDTC bound.
  const Eigen::Index n = 12, t = 3, r = n + t, q = 2, m = 6;
  const Eigen::MatrixXd mubar = Eigen::Map<const Eigen::MatrixXd>(x.data(), r, q);
  const Eigen::MatrixXd lambda =
      Eigen::Map<const Eigen::MatrixXd>(x.data() + r * q, r, q).array().exp();
  const Eigen::MatrixXd Z = Eigen::Map<const Eigen::MatrixXd>(x.data() + 2 * r * q, m, q);
  std::unique_ptr<Kernel> timeKernel = makeKernel(model.options().timeKernel, 1);
  timeKernel->setParams(x.tail(timeKernel->numParams()));
  Eigen::VectorXd times(r);
  times << task.trainTimes, task.testTimes;
  const TemporalPrior prior(*timeKernel, times, {RowRange{0, static_cast<int>(r)}});
  const TemporalPrior::Posterior post = prior.posterior(mubar, lambda);
  Eigen::MatrixXd K = model.kernel().K(Z);
  K.diagonal().array() += 1e-6 * K.diagonal().mean();
  const Eigen::RowVectorXd mean = model.dataMean();
  Eigen::MatrixXd present(r, 15), missing(n, 15);
  for (int c = 0; c < 15; ++c) {
    present.col(c) << task.train.col(15 + c), task.test.col(15 + c);
    present.col(c).array() -= mean(15 + c);
    missing.col(c) = task.train.col(c).array() - mean(c);
  }
  const PsiStatistics all = computePsiStatistics(model.kernel(), post.mu, post.S, Z);
  const PsiStatistics train =
      computePsiStatistics(model.kernel(), post.mu.topRows(n), post.S.topRows(n), Z);
  const double beta = model.noisePrecision();
  const double expected = varDtcBound(all.psi0, all.psi1, all.psi2, K, present, beta).bound +
                          varDtcBound(train.psi0, train.psi1, train.psi2, K, missing, beta).bound -
                          post.kl;
  EXPECT_NEAR(reconstructor.bound(x, nullptr), expected, 1e-9 * std::abs(expected));
}

TEST(ReoptimisingReconstruction, GradientMatchesFiniteDifferences) {
  const WideTask task = wideTask(12, 3, 30, 3);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::Vgpds);
  const ReoptimisingReconstructor reconstructor(model, task.test, task.testTimes);
  const Eigen::VectorXd x = perturbed(reconstructor.start(), 4, 0.1);
  Eigen::VectorXd gradient;
  reconstructor.bound(x, &gradient);
  ASSERT_EQ(gradient.size(), x.size());
  // h = 1e-3: the bound (~1 here) is a difference of VarDTC terms of ~1e4 from Gram matrices,
  // so it carries ~1e-8 of rounding noise that smaller steps amplify (h = 1e-5: errors of
  // 4e-4); at 1e-3 the central difference agrees with the gradient to ~1e-6.
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = 1e-3;
    Eigen::VectorXd plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    const double numeric =
        (reconstructor.bound(plus, nullptr) - reconstructor.bound(minus, nullptr)) / (2 * h);
    EXPECT_NEAR(gradient(i), numeric, 2e-5 * std::max(1.0, std::abs(numeric))) << "entry " << i;
  }
}

TEST(ReoptimisingReconstruction, RaisesTheBoundAndFillsTheMissingColumns) {
  const WideTask task = wideTask(14, 3, 30, 5);
  const GpLatentModel model = trainedOnWideTask(task, LatentModelKind::Vgpds);
  const ReoptimisingReconstructor reconstructor(model, task.test, task.testTimes);
  const FixedMaskResult result = reconstructor.run(30);
  EXPECT_GE(result.report.finalBound, reconstructor.bound(reconstructor.start(), nullptr));
  double error = 0, meanError = 0;
  for (Eigen::Index c = 0; c < task.test.cols(); ++c) {
    const bool missing = std::isnan(task.test(0, c));
    for (Eigen::Index r = 0; r < task.test.rows(); ++r) {
      EXPECT_EQ(std::isfinite(result.filled(r, c)), missing) << "row " << r << " column " << c;
      if (!missing) continue;
      error += std::abs(result.filled(r, c) - task.truth(r, c));
      meanError += std::abs(task.train.col(c).mean() - task.truth(r, c));
    }
  }
  EXPECT_LT(error, meanError);
  EXPECT_EQ(result.latentMean.rows(), 3);
}

TEST(ReoptimisingReconstruction, RefusesStaticModelsAndMasksThatVary) {
  const WideTask task = wideTask(12, 3, 30, 6);
  const GpLatentModel bgplvm = trainedOnWideTask(task, LatentModelKind::BayesianGplvm);
  EXPECT_THROW(ReoptimisingReconstructor(bgplvm, task.test, task.testTimes), std::invalid_argument);
  const GpLatentModel vgpds = trainedOnWideTask(task, LatentModelKind::Vgpds);
  Eigen::MatrixXd varying = task.test;
  varying(1, 20) = std::nan("");
  EXPECT_THROW(ReoptimisingReconstructor(vgpds, varying, task.testTimes), std::invalid_argument);
  EXPECT_THROW(ReoptimisingReconstructor(vgpds, task.test, task.testTimes.head(2)),
               std::invalid_argument);
}
