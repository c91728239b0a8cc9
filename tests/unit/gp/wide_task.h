#pragma once
// Wide synthetic data for the fixed-mask reconstruction tests: frames of D values on smooth
// 2-D latent paths, and a small model trained on them.
#include <Eigen/Core>
#include <cmath>
#include <random>

#include "core/gp/gp_latent_model.h"

namespace motionlab::test_support {

struct WideTask {
  Eigen::MatrixXd train, test, truth;  // test: truth with its first D / 2 columns NaN
  Eigen::VectorXd trainTimes, testTimes;
};

// N training frames of D values, then `test` frames whose first D / 2 columns are missing.
inline WideTask wideTask(int n, int test, int d, unsigned seed, double noise = 0.05) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd weights(2, d);
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights.data()[i] = normal(generator);
  Eigen::MatrixXd Y(n + test, d);
  Eigen::VectorXd t(n + test);
  for (int i = 0; i < n + test; ++i) {
    t(i) = 0.2 * i;
    Eigen::RowVector2d x(std::sin(t(i)), std::cos(1.3 * t(i)));
    Y.row(i) = (x * weights).array().tanh().matrix();
    for (int c = 0; c < d; ++c) Y(i, c) += noise * normal(generator);
  }
  WideTask task{Y.topRows(n), Y.bottomRows(test), Y.bottomRows(test), t.head(n), t.tail(test)};
  for (int c = 0; c < d / 2; ++c) task.test.col(c).setConstant(std::nan(""));
  return task;
}

// Q 2, M 6, ARD RBF + bias + white, 15 iterations (5 with the noise fixed).
inline GpLatentModel trainedOnWideTask(const WideTask& task, LatentModelKind kind) {
  GpTrainingOptions options;
  options.kind = kind;
  options.latentDim = 2;
  options.inducing = 6;
  options.kernel = "rbf+bias+white";
  options.iterations = 15;
  options.fixedBetaIterations = 5;
  GpLatentModel model(task.train, {}, task.trainTimes, options);
  model.fit();
  return model;
}

}  // namespace motionlab::test_support
