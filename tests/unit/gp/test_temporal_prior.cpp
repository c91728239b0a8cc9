// Unit tests of the VGPDS temporal prior (core/gp/temporal_prior.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/gp/kernel.h"
#include "core/gp/temporal_prior.h"

using namespace motionlab;

namespace {

std::unique_ptr<Kernel> timeKernel() {
  auto kernel = makeKernel("rbf+bias+white", 1);
  Eigen::VectorXd values(4);
  values << 1.0, 1.1534, 0.135, 0.135;  // rbf variance, rbf inverse width, bias, white
  kernel->setValues(values);
  return kernel;
}

struct PriorSetup {
  Eigen::VectorXd times;
  std::vector<RowRange> blocks;
  Eigen::MatrixXd mubar, lambda;
};

PriorSetup randomSetup(unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  PriorSetup s;
  const int lengths[] = {5, 4};
  int row = 0;
  s.times.resize(9);
  for (int length : lengths) {
    for (int i = 0; i < length; ++i) s.times(row + i) = 0.05 * 4 * i;
    s.blocks.push_back(RowRange{row, row + length});
    row += length;
  }
  s.mubar.resize(9, 2);
  s.lambda.resize(9, 2);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 2; ++j) {
      s.mubar(i, j) = normal(generator);
      s.lambda(i, j) = std::exp(0.5 * normal(generator));
    }
  return s;
}

// A data term with known derivatives: Fhat = sum a.mu + 0.5 sum b.mu^2 + sum c.log S.
struct DataTerm {
  Eigen::MatrixXd a, b, c;
  static DataTerm random(unsigned seed) {
    std::mt19937 generator(seed);
    std::normal_distribution<double> normal;
    DataTerm term;
    term.a = Eigen::MatrixXd::NullaryExpr(9, 2, [&] { return normal(generator); });
    term.b = Eigen::MatrixXd::NullaryExpr(9, 2, [&] { return normal(generator); });
    term.c = Eigen::MatrixXd::NullaryExpr(9, 2, [&] { return normal(generator); });
    return term;
  }
  // dFhat/dmu and dFhat/dS at the posterior p.
  void gradients(const TemporalPrior::Posterior& p, Eigen::MatrixXd& dMu,
                 Eigen::MatrixXd& dS) const {
    dMu = a.array() + b.array() * p.mu.array();
    dS = c.array() / p.S.array();
  }
  double value(const TemporalPrior::Posterior& p) const {
    return (a.array() * p.mu.array() + 0.5 * b.array() * p.mu.array().square() +
            c.array() * p.S.array().log())
        .sum();
  }
};

double objective(const TemporalPrior& prior, const DataTerm& term, const Eigen::MatrixXd& mubar,
                 const Eigen::MatrixXd& lambda) {
  const auto p = prior.posterior(mubar, lambda);
  return term.value(p) - p.kl;
}

// The time kernel's gradient of term - KL at (mubar, lambda) against central differences in
// its parameters, to `tolerance` relative.
void expectTimeKernelGradient(const TemporalPrior& prior, const DataTerm& term,
                              const Eigen::MatrixXd& mubar, const Eigen::MatrixXd& lambda,
                              double tolerance) {
  const auto p = prior.posterior(mubar, lambda);
  Eigen::MatrixXd dMu, dS;
  term.gradients(p, dMu, dS);
  const Eigen::VectorXd gradient = prior.kernelGradient(p, mubar, lambda, dMu, dS);
  const Eigen::VectorXd params = prior.kernel().params();
  for (Eigen::Index i = 0; i < params.size(); ++i) {
    const double h = 1e-6;
    Eigen::VectorXd plus = params, minus = params;
    plus(i) += h;
    minus(i) -= h;
    TemporalPrior up = prior, down = prior;
    up.setKernelParams(plus);
    down.setKernelParams(minus);
    const double numeric =
        (objective(up, term, mubar, lambda) - objective(down, term, mubar, lambda)) / (2 * h);
    EXPECT_NEAR(gradient(i), numeric, tolerance * std::max(1.0, std::abs(numeric)))
        << "time kernel parameter " << i;
  }
}

}  // namespace

TEST(TemporalPrior, MatchesTheDirectFormulas) {
  const PriorSetup s = randomSetup(1);
  const TemporalPrior prior(*timeKernel(), s.times, s.blocks);
  const auto p = prior.posterior(s.mubar, s.lambda);
  double kl = 0;
  for (size_t b = 0; b < s.blocks.size(); ++b) {
    const RowRange& r = s.blocks[b];
    const Eigen::MatrixXd K = prior.blockCovariance(b);
    for (int j = 0; j < 2; ++j) {
      const Eigen::VectorXd lam = s.lambda.col(j).segment(r.start, r.size());
      const Eigen::MatrixXd S = (K.inverse() + Eigen::MatrixXd(lam.asDiagonal())).inverse();
      const Eigen::VectorXd mu = K * s.mubar.col(j).segment(r.start, r.size());
      EXPECT_LT((p.mu.col(j).segment(r.start, r.size()) - mu).norm(), 1e-10);
      EXPECT_LT((p.S.col(j).segment(r.start, r.size()) - S.diagonal()).norm(), 1e-10);
      // KL(N(mu, S) || N(0, K)).
      kl += 0.5 * ((K.inverse() * S).trace() + mu.dot(K.inverse() * mu) - r.size() +
                   std::log(K.determinant()) - std::log(S.determinant()));
    }
  }
  EXPECT_NEAR(p.kl, kl, 1e-9 * std::abs(kl));
}

TEST(TemporalPrior, ChainRuleMatchesFiniteDifferences) {
  const PriorSetup s = randomSetup(2);
  const TemporalPrior prior(*timeKernel(), s.times, s.blocks);
  const DataTerm term = DataTerm::random(9);
  const auto p = prior.posterior(s.mubar, s.lambda);
  Eigen::MatrixXd dMu, dS;
  term.gradients(p, dMu, dS);
  Eigen::MatrixXd dMubar, dLambda;
  prior.gradients(p, s.mubar, s.lambda, dMu, dS, dMubar, dLambda);
  const double h = 1e-6;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 2; ++j) {
      Eigen::MatrixXd plus = s.mubar, minus = s.mubar;
      plus(i, j) += h;
      minus(i, j) -= h;
      const double numeric =
          (objective(prior, term, plus, s.lambda) - objective(prior, term, minus, s.lambda)) /
          (2 * h);
      EXPECT_NEAR(dMubar(i, j), numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
          << "mubar " << i << "," << j;
      Eigen::MatrixXd lplus = s.lambda, lminus = s.lambda;
      lplus(i, j) += h;
      lminus(i, j) -= h;
      const double numericL =
          (objective(prior, term, s.mubar, lplus) - objective(prior, term, s.mubar, lminus)) /
          (2 * h);
      EXPECT_NEAR(dLambda(i, j), numericL, 1e-6 * std::max(1.0, std::abs(numericL)))
          << "lambda " << i << "," << j;
    }
}

TEST(TemporalPrior, CalibrationAndInitialisationInvertTheReparameterisation) {
  const PriorSetup s = randomSetup(3);
  const TemporalPrior prior(*timeKernel(), s.times, s.blocks);
  const double lambda = prior.calibrateLambda(0.18);
  const auto p = prior.posterior(s.mubar, Eigen::MatrixXd::Constant(9, 2, lambda));
  std::vector<double> values(p.S.data(), p.S.data() + p.S.size());
  std::sort(values.begin(), values.end());
  EXPECT_NEAR(values[values.size() / 2], 0.18, 1e-6);
  const Eigen::MatrixXd mu = Eigen::MatrixXd::Random(9, 2);
  const auto back = prior.posterior(prior.mubarFor(mu), s.lambda);
  EXPECT_LT((back.mu - mu).norm(), 1e-6);
}

TEST(TemporalPrior, SmoothedStartIsTheGpPosteriorMeanOfNoisyPoints) {
  const PriorSetup s = randomSetup(5);
  const TemporalPrior prior(*timeKernel(), s.times, s.blocks);
  Eigen::MatrixXd mu = Eigen::MatrixXd::Random(9, 2);
  // No noise: the exact interpolation of mubarFor.
  EXPECT_LT((prior.smoothedMubarFor(mu, Eigen::Vector2d::Zero()) - prior.mubarFor(mu)).norm(),
            1e-6 * prior.mubarFor(mu).norm());
  const Eigen::Vector2d noise(0.3, 0.05);
  const Eigen::MatrixXd mubar = prior.smoothedMubarFor(mu, noise);
  const Eigen::MatrixXd exact = prior.mubarFor(mu);
  for (std::size_t b = 0; b < s.blocks.size(); ++b) {
    const RowRange& r = s.blocks[b];
    const Eigen::MatrixXd t = s.times.segment(r.start, r.size());
    const Eigen::MatrixXd K = timeKernel()->K(t);
    for (Eigen::Index j = 0; j < 2; ++j) {
      const Eigen::VectorXd m = mu.col(j).segment(r.start, r.size());
      const Eigen::VectorXd mb = mubar.col(j).segment(r.start, r.size());
      // K mubar = K (K + noise I)^-1 mu, the posterior mean, directly.
      Eigen::MatrixXd Kn = K;
      Kn.diagonal().array() += noise(j);
      EXPECT_LT((K * mb - K * Kn.ldlt().solve(m)).norm(), 1e-6 * m.norm()) << b << "," << j;
      // Smoother than the exact interpolation: a smaller prior energy mubar^T K mubar.
      const Eigen::VectorXd me = exact.col(j).segment(r.start, r.size());
      EXPECT_LT(mb.dot(K * mb), me.dot(K * me)) << b << "," << j;
    }
  }
  EXPECT_THROW(prior.smoothedMubarFor(mu, Eigen::Vector2d(-1.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(prior.smoothedMubarFor(mu, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(TemporalPrior, PredictionAtTrainingTimesReproducesThePosteriorMean) {
  const PriorSetup s = randomSetup(4);
  const TemporalPrior prior(*timeKernel(), s.times, s.blocks);
  const auto p = prior.posterior(s.mubar, s.lambda);
  Eigen::MatrixXd mean, variance;
  const RowRange& r = s.blocks[1];
  prior.predict(1, s.times.segment(r.start, r.size()), s.mubar, s.lambda, mean, variance);
  // The cross covariance has no white term, so the mean differs from K_t mubar by white * mubar.
  const Eigen::MatrixXd expected =
      p.mu.middleRows(r.start, r.size()) - 0.135 * s.mubar.middleRows(r.start, r.size());
  EXPECT_LT((mean - expected).norm(), 1e-10);
  EXPECT_TRUE((variance.array() > 0).all());
  EXPECT_THROW(TemporalPrior(*timeKernel(), s.times, {RowRange{0, 4}, RowRange{5, 9}}),
               std::invalid_argument);
}

TEST(TemporalPrior, TimeKernelGradientMatchesFiniteDifferences) {
  const PriorSetup s = randomSetup(5);
  const TemporalPrior prior(*timeKernel(), s.times, s.blocks);
  expectTimeKernelGradient(prior, DataTerm::random(10), s.mubar, s.lambda, 1e-6);
}

// Draws with the white term have predict()'s mean and variance; smooth draws (the default)
// the same mean and that variance less the white variance (0.135) at every time.
TEST(TemporalPrior, SamplesHaveThePredictiveMeanAndVariance) {
  const PriorSetup s = randomSetup(6);
  const TemporalPrior prior(*timeKernel(), s.times, s.blocks);
  Eigen::VectorXd newTimes(3);
  newTimes << 0.3, 0.7, 2.5;  // inside block 1's span, just past it, far past it
  Eigen::MatrixXd mean, variance;
  prior.predict(1, newTimes, s.mubar, s.lambda, mean, variance);
  const double white = 0.135;
  for (const TemporalPrior::Draw draw :
       {TemporalPrior::Draw::WithWhiteNoise, TemporalPrior::Draw::Smooth}) {
    const bool smooth = draw == TemporalPrior::Draw::Smooth;
    std::mt19937_64 generator(11);
    std::normal_distribution<double> normal;
    const int draws = 4000;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(3, 2), sumSquares = Eigen::MatrixXd::Zero(3, 2);
    for (int k = 0; k < draws; ++k) {
      const Eigen::MatrixXd normals =
          Eigen::MatrixXd::NullaryExpr(3, 2, [&] { return normal(generator); });
      const Eigen::MatrixXd x = prior.sample(1, newTimes, s.mubar, s.lambda, normals, draw);
      sum += x;
      sumSquares += x.cwiseProduct(x);
    }
    const Eigen::MatrixXd sampleMean = sum / draws;
    const Eigen::MatrixXd sampleVariance = sumSquares / draws - sampleMean.cwiseProduct(sampleMean);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 2; ++j) {
        const double expected = variance(i, j) - (smooth ? white : 0.0);
        ASSERT_GT(expected, 0.0);
        EXPECT_NEAR(sampleMean(i, j), mean(i, j), 4.0 * std::sqrt(variance(i, j) / draws))
            << (smooth ? "smooth" : "with white noise");
        EXPECT_NEAR(sampleVariance(i, j), expected, 0.1 * expected)
            << (smooth ? "smooth" : "with white noise");
      }
  }
  // Far from the data the posterior is the prior: rbf 1 + bias 0.135 + white 0.135.
  EXPECT_NEAR(variance(2, 0), 1.27, 0.05);
  EXPECT_THROW(prior.sample(1, newTimes, s.mubar, s.lambda, Eigen::MatrixXd::Zero(2, 2)),
               std::invalid_argument);
}

// With lambda = l I the posterior commutes with K: in K's eigenbasis S has k / (1 + l k) and
// KL = 0.5 sum [1 / (1 + l k) - 1 + log(1 + l k)] + 0.5 mubar^T K mubar. A large l (the
// optimiser drives latent variances towards 0 on wide data) made the textbook
// S = K - K L^1/2 B^-1 L^1/2 K cancel to <= 0; a tiny one must not divide by sqrt(l).
TEST(TemporalPrior, LargeAndTinyLambdaKeepTheVariancesAccurate) {
  const PriorSetup s = randomSetup(7);
  const TemporalPrior prior(*timeKernel(), s.times, s.blocks);
  for (const double l : {1e12, 1e6, 1e-250}) {
    const Eigen::MatrixXd lambda = Eigen::MatrixXd::Constant(9, 2, l);
    const auto p = prior.posterior(s.mubar, lambda);
    double kl = 0;
    for (size_t b = 0; b < s.blocks.size(); ++b) {
      const RowRange& r = s.blocks[b];
      const Eigen::MatrixXd K = prior.blockCovariance(b);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(K);
      const Eigen::ArrayXd k = eigen.eigenvalues().array();
      const Eigen::MatrixXd S = eigen.eigenvectors() * (k / (1 + l * k)).matrix().asDiagonal() *
                                eigen.eigenvectors().transpose();
      for (int j = 0; j < 2; ++j) {
        const Eigen::VectorXd mb = s.mubar.col(j).segment(r.start, r.size());
        for (Eigen::Index i = 0; i < r.size(); ++i)
          EXPECT_NEAR(p.S(r.start + i, j), S(i, i), 1e-9 * S(i, i)) << "lambda " << l;
        kl += 0.5 * ((1 / (1 + l * k)).sum() - static_cast<double>(r.size()) +
                     (l * k).log1p().sum() + mb.dot(K * mb));
      }
    }
    EXPECT_NEAR(p.kl, kl, 1e-9 * std::abs(kl)) << "lambda " << l;
  }
  // The kernel gradient through both forms (one column large, the other tiny).
  Eigen::MatrixXd lambda(9, 2);
  lambda.col(0).setConstant(1e6);
  lambda.col(1).setConstant(1e-250);
  expectTimeKernelGradient(prior, DataTerm::random(12), s.mubar, lambda, 1e-5);
}
