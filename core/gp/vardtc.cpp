// The collapsed variational (VarDTC) bound and its gradients (see vardtc.h).
#include "core/gp/vardtc.h"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "core/numerics/linalg.h"

namespace motionlab {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;

void checkSizes(const Eigen::MatrixXd& Psi1, const Eigen::MatrixXd& Psi2,
                const Eigen::MatrixXd& Kuu, const Eigen::Ref<const Eigen::MatrixXd>& Y,
                double beta) {
  const Eigen::Index m = Kuu.rows();
  if (Kuu.cols() != m || Psi2.rows() != m || Psi2.cols() != m || Psi1.cols() != m)
    throw std::invalid_argument("VarDTC: inducing sizes disagree (Kuu " + std::to_string(m) +
                                ", Psi1 " + std::to_string(Psi1.cols()) + " columns, Psi2 " +
                                std::to_string(Psi2.rows()) + ")");
  if (Psi1.rows() != Y.rows())
    throw std::invalid_argument("VarDTC: Psi1 has " + std::to_string(Psi1.rows()) +
                                " rows, Y has " + std::to_string(Y.rows()));
  if (!(beta > 0) || !std::isfinite(beta))
    throw std::invalid_argument("VarDTC: noise precision beta must be positive");
}

// The factorisations both the bound and the posterior need.
struct Factors {
  Eigen::MatrixXd L;   // chol(Kuu)
  Eigen::MatrixXd A;   // beta L^-1 Psi2 L^-T
  Eigen::MatrixXd LB;  // chol(I + A)
  Eigen::MatrixXd W;   // L LB = chol(Kuu + beta Psi2)
  double jitter = 0.0;
};

Factors factorise(const Eigen::MatrixXd& Psi2, const Eigen::MatrixXd& Kuu, double beta) {
  Factors f;
  f.L = jitteredCholesky(Kuu, 0.0, f.jitter, "Kuu");
  const auto L = f.L.triangularView<Eigen::Lower>();
  Eigen::MatrixXd tmp = L.solve(Psi2);
  f.A = beta * L.solve(tmp.transpose());
  f.A = 0.5 * (f.A + f.A.transpose());
  const Eigen::Index m = Kuu.rows();
  double unused = 0.0;
  f.LB = jitteredCholesky(Eigen::MatrixXd::Identity(m, m) + f.A, 0.0, unused, "I + A");
  f.W = f.L * f.LB;
  return f;
}

}  // namespace

VarDtcGradients varDtcBound(double psi0, const Eigen::MatrixXd& Psi1, const Eigen::MatrixXd& Psi2,
                            const Eigen::MatrixXd& Kuu, const Eigen::Ref<const Eigen::MatrixXd>& Y,
                            double beta) {
  checkSizes(Psi1, Psi2, Kuu, Y, beta);
  const double n = static_cast<double>(Y.rows()), d = static_cast<double>(Y.cols());
  const Factors f = factorise(Psi2, Kuu, beta);
  const auto L = f.L.triangularView<Eigen::Lower>();
  const auto LB = f.LB.triangularView<Eigen::Lower>();
  const auto W = f.W.triangularView<Eigen::Lower>();

  const double yy = Y.squaredNorm();
  const Eigen::MatrixXd P = Psi1.transpose() * Y;           // M x D
  const Eigen::MatrixXd c = beta * LB.solve(L.solve(P));    // M x D
  const Eigen::MatrixXd E = W.transpose().solve(c) / beta;  // Sigma^-1 P
  const double traceA = f.A.trace();

  VarDtcGradients g;
  g.jitter = f.jitter;
  g.alpha = beta * E;
  g.bound = -0.5 * n * d * kLog2Pi + 0.5 * n * d * std::log(beta) - 0.5 * beta * yy -
            0.5 * d * (beta * psi0 - traceA) - d * f.LB.diagonal().array().log().sum() +
            0.5 * c.squaredNorm();

  const Eigen::MatrixXd kuuInverse = inverseFromCholesky(f.L);
  const Eigen::MatrixXd sigmaInverse = inverseFromCholesky(f.W);
  const Eigen::MatrixXd EEt = E * E.transpose();
  // Kuu^-1 Psi2 Kuu^-1 = L^-T (A / beta) L^-1.
  Eigen::MatrixXd kPsi2k = L.transpose().solve(L.transpose().solve(f.A / beta).transpose());
  kPsi2k = 0.5 * (kPsi2k + kPsi2k.transpose());

  g.dPsi0 = -0.5 * d * beta;
  g.dPsi1 = (beta * beta) * (Y * E.transpose());
  g.dPsi2 = 0.5 * d * beta * (kuuInverse - sigmaInverse) - 0.5 * beta * beta * beta * EEt;
  g.dKuu = 0.5 * d * (kuuInverse - sigmaInverse - beta * kPsi2k) - 0.5 * beta * beta * EEt;
  g.dBeta = 0.5 * n * d / beta - 0.5 * yy - 0.5 * d * psi0 + 0.5 * d * traceA / beta -
            0.5 * d * (sigmaInverse.cwiseProduct(Psi2)).sum() + beta * P.cwiseProduct(E).sum() -
            0.5 * beta * beta * (E.transpose() * Psi2 * E).trace();
  return g;
}

VarDtcPosterior varDtcPosterior(const Eigen::MatrixXd& Psi1, const Eigen::MatrixXd& Psi2,
                                const Eigen::MatrixXd& Kuu,
                                const Eigen::Ref<const Eigen::MatrixXd>& Y, double beta) {
  checkSizes(Psi1, Psi2, Kuu, Y, beta);
  const Factors f = factorise(Psi2, Kuu, beta);
  const auto W = f.W.triangularView<Eigen::Lower>();
  VarDtcPosterior posterior;
  posterior.alpha = beta * W.transpose().solve(W.solve(Psi1.transpose() * Y));
  posterior.kuuInverse = inverseFromCholesky(f.L);
  posterior.sigmaInverse = inverseFromCholesky(f.W);
  return posterior;
}

}  // namespace motionlab
