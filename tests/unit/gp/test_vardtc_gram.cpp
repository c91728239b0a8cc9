// The Y Y^T form of the VarDTC bound (core/gp/vardtc_gram.h): the same value and gradients as
// the plain bound, and the wide-data path of GpLatentModel that uses it (D > N).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/gp/gp_latent_model.h"
#include "core/gp/kernel.h"
#include "core/gp/psi_statistics.h"
#include "core/gp/vardtc.h"
#include "core/gp/vardtc_gram.h"

using namespace motionlab;

namespace {

Eigen::MatrixXd randomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& generator,
                             double sd = 1.0) {
  std::normal_distribution<double> normal(0.0, sd);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(generator);
  return m;
}

// Smooth wide data: N frames of D pixels driven by two latent paths, plus noise.
Eigen::MatrixXd wideData(int n, int d, unsigned seed) {
  std::mt19937 generator(seed);
  const Eigen::MatrixXd weights = randomMatrix(3, d, generator);
  Eigen::MatrixXd latent(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 0.3 * i;
    latent.row(i) << std::sin(t), std::cos(0.7 * t), 0.2 * t;
  }
  return (latent * weights).array().tanh().matrix() + randomMatrix(n, d, generator, 0.05);
}

}  // namespace

TEST(VarDtcGram, EqualsThePlainBoundAndItsGradients) {
  std::mt19937 generator(4);
  const int n = 12, m = 5, q = 3, d = 40;
  auto kernel = makeKernel("rbf+bias+white", q);
  const Eigen::MatrixXd mu = randomMatrix(n, q, generator);
  const Eigen::MatrixXd S = randomMatrix(n, q, generator).array().square() * 0.2 + 0.05;
  const Eigen::MatrixXd Z = randomMatrix(m, q, generator);
  const PsiStatistics psi = computePsiStatistics(*kernel, mu, S, Z);
  Eigen::MatrixXd K = kernel->K(Z);
  K.diagonal().array() += 1e-6;
  const Eigen::MatrixXd Y = randomMatrix(n, d, generator);
  const double beta = 3.7;
  const VarDtcGradients plain = varDtcBound(psi.psi0, psi.psi1, psi.psi2, K, Y, beta);
  const DataGram gram = dataGram(Y);
  EXPECT_EQ(gram.columns, d);
  EXPECT_LT((gram.yyT - Y * Y.transpose()).norm(), 1e-12 * (Y * Y.transpose()).norm());
  const VarDtcGradients fast = varDtcBoundFromGram(psi.psi0, psi.psi1, psi.psi2, K, gram, beta);
  EXPECT_NEAR(fast.bound, plain.bound, 1e-9 * std::abs(plain.bound));
  EXPECT_NEAR(fast.dPsi0, plain.dPsi0, 1e-9 * std::abs(plain.dPsi0));
  EXPECT_NEAR(fast.dBeta, plain.dBeta, 1e-9 * std::max(1.0, std::abs(plain.dBeta)));
  EXPECT_LT((fast.dPsi1 - plain.dPsi1).norm(), 1e-9 * plain.dPsi1.norm());
  EXPECT_LT((fast.dPsi2 - plain.dPsi2).norm(), 1e-9 * plain.dPsi2.norm());
  EXPECT_LT((fast.dKuu - plain.dKuu).norm(), 1e-9 * plain.dKuu.norm());
  EXPECT_EQ(fast.alpha.size(), 0);  // the posterior is formed separately, once
}

TEST(VarDtcGram, RejectsAGramOfTheWrongSize) {
  std::mt19937 generator(5);
  const Eigen::MatrixXd Psi1 = randomMatrix(6, 3, generator);
  const Eigen::MatrixXd Psi2 = Psi1.transpose() * Psi1;
  const Eigen::MatrixXd K = Psi2 + Eigen::MatrixXd::Identity(3, 3);
  const DataGram gram = dataGram(randomMatrix(5, 20, generator));
  EXPECT_THROW(varDtcBoundFromGram(1.0, Psi1, Psi2, K, gram, 1.0), std::invalid_argument);
}

TEST(VarDtcGram, WideModelBoundIsThePlainBoundMinusTheKl) {
  const Eigen::MatrixXd Y = wideData(14, 60, 6);
  GpTrainingOptions options;
  options.kind = LatentModelKind::BayesianGplvm;
  options.latentDim = 3;
  options.inducing = 6;
  options.kernel = "rbf+bias+white";
  const GpLatentModel model(Y, {}, Eigen::VectorXd(), options);
  ASSERT_TRUE(model.usesDataGram());
  const Eigen::MatrixXd mu = model.latentMeans(), S = model.latentVariances();
  const PsiStatistics psi = computePsiStatistics(model.kernel(), mu, S, model.inducingInputs());
  Eigen::MatrixXd K = model.kernel().K(model.inducingInputs());
  K.diagonal().array() += 1e-6 * K.diagonal().mean();
  const Eigen::MatrixXd centred = Y.rowwise() - Y.colwise().mean();
  const double kl = 0.5 * (mu.array().square() + S.array() - S.array().log() - 1.0).sum();
  const double plain =
      varDtcBound(psi.psi0, psi.psi1, psi.psi2, K, centred, model.noisePrecision()).bound - kl;
  EXPECT_NEAR(model.bound(), plain, 1e-9 * std::abs(plain));
  // Tall data keep the plain path.
  const GpLatentModel tall(Y.leftCols(10), {}, Eigen::VectorXd(), options);
  EXPECT_FALSE(tall.usesDataGram());
}

TEST(VarDtcGram, WideVgpdsGradientMatchesFiniteDifferences) {
  const Eigen::MatrixXd Y = wideData(10, 45, 7);
  GpTrainingOptions options;
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = 2;
  options.inducing = 5;
  options.kernel = "rbf+bias+white";
  options.timeKernel = "rbf+periodic+bias+white";
  const GpLatentModel model(Y, {}, Eigen::VectorXd(), options);
  ASSERT_TRUE(model.usesDataGram());
  std::mt19937 generator(8);
  std::normal_distribution<double> normal(0.0, 0.1);
  Eigen::VectorXd x = model.parameters();
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += normal(generator);
  Eigen::VectorXd gradient;
  model.bound(x, &gradient);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = 1e-5;
    Eigen::VectorXd plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    const double numeric = (model.bound(plus, nullptr) - model.bound(minus, nullptr)) / (2 * h);
    EXPECT_NEAR(gradient(i), numeric, 2e-5 * std::max(1.0, std::abs(numeric)))
        << "parameter " << i << " of " << x.size();
  }
}
