// The VarDTC bound and its gradients from Y Y^T (vardtc_gram.h), term by term the formulas of
// vardtc.cpp with every product involving Y rewritten through G = Psi1^T Y Y^T Psi1.
#include "core/gp/vardtc_gram.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/numerics/linalg.h"

namespace motionlab {
namespace {
constexpr double kLog2Pi = 1.8378770664093454835606594728112;
}

DataGram dataGram(const Eigen::Ref<const Eigen::MatrixXd>& Y) {
  DataGram gram;
  gram.columns = Y.cols();
  gram.yyT = Eigen::MatrixXd::Zero(Y.rows(), Y.rows());
  gram.yyT.selfadjointView<Eigen::Lower>().rankUpdate(Y);
  gram.yyT = gram.yyT.selfadjointView<Eigen::Lower>();
  return gram;
}

VarDtcGradients varDtcBoundFromGram(double psi0, const Eigen::MatrixXd& Psi1,
                                    const Eigen::MatrixXd& Psi2, const Eigen::MatrixXd& Kuu,
                                    const DataGram& gram, double beta) {
  const Eigen::Index m = Kuu.rows();
  if (Kuu.cols() != m || Psi2.rows() != m || Psi2.cols() != m || Psi1.cols() != m)
    throw std::invalid_argument("VarDTC (Gram): inducing sizes disagree (Kuu " + std::to_string(m) +
                                ", Psi1 " + std::to_string(Psi1.cols()) + " columns, Psi2 " +
                                std::to_string(Psi2.rows()) + ")");
  if (gram.yyT.rows() != Psi1.rows() || gram.yyT.cols() != Psi1.rows())
    throw std::invalid_argument("VarDTC (Gram): Psi1 has " + std::to_string(Psi1.rows()) +
                                " rows, Y Y^T is " + std::to_string(gram.yyT.rows()) + " x " +
                                std::to_string(gram.yyT.cols()));
  if (!(beta > 0) || !std::isfinite(beta))
    throw std::invalid_argument("VarDTC: noise precision beta must be positive");
  const double n = static_cast<double>(Psi1.rows()), d = static_cast<double>(gram.columns);

  VarDtcGradients g;
  const Eigen::MatrixXd L = jitteredCholesky(Kuu, 0.0, g.jitter, "Kuu");
  const auto Lt = L.triangularView<Eigen::Lower>();
  Eigen::MatrixXd A = beta * Lt.solve(Lt.solve(Psi2).transpose());
  A = 0.5 * (A + A.transpose());
  double unused = 0.0;
  const Eigen::MatrixXd LB =
      jitteredCholesky(Eigen::MatrixXd::Identity(m, m) + A, 0.0, unused, "I + A");
  const Eigen::MatrixXd W = L * LB;  // chol(Sigma)

  const double yy = gram.yyT.trace();
  const Eigen::MatrixXd yyPsi1 = gram.yyT * Psi1;  // N x M
  Eigen::MatrixXd G = Psi1.transpose() * yyPsi1;   // M x M
  G = 0.5 * (G + G.transpose());
  const Eigen::MatrixXd kuuInverse = inverseFromCholesky(L);
  const Eigen::MatrixXd sigmaInverse = inverseFromCholesky(W);
  // Triangular solves with W = chol(Sigma) rather than products with Sigma^-1, as vardtc.cpp
  // does for c and E: Sigma is ill-conditioned when beta is large.
  const auto Wt = W.triangularView<Eigen::Lower>();
  Eigen::MatrixXd C = Wt.solve(Wt.solve(G).transpose());  // W^-1 G W^-T
  C = 0.5 * (C + C.transpose());
  Eigen::MatrixXd EEt = Wt.transpose().solve(Wt.transpose().solve(C).transpose());
  EEt = 0.5 * (EEt + EEt.transpose());
  const double traceSigmaG = C.trace();  // tr(P^T Sigma^-1 P)
  const double traceA = A.trace();

  g.bound = -0.5 * n * d * kLog2Pi + 0.5 * n * d * std::log(beta) - 0.5 * beta * yy -
            0.5 * d * (beta * psi0 - traceA) - d * LB.diagonal().array().log().sum() +
            0.5 * beta * beta * traceSigmaG;

  Eigen::MatrixXd kPsi2k = Lt.transpose().solve(Lt.transpose().solve(A / beta).transpose());
  kPsi2k = 0.5 * (kPsi2k + kPsi2k.transpose());
  g.dPsi0 = -0.5 * d * beta;
  g.dPsi1 = (beta * beta) * Wt.transpose().solve(Wt.solve(yyPsi1.transpose())).transpose();
  g.dPsi2 = 0.5 * d * beta * (kuuInverse - sigmaInverse) - 0.5 * beta * beta * beta * EEt;
  g.dKuu = 0.5 * d * (kuuInverse - sigmaInverse - beta * kPsi2k) - 0.5 * beta * beta * EEt;
  g.dBeta = 0.5 * n * d / beta - 0.5 * yy - 0.5 * d * psi0 + 0.5 * d * traceA / beta -
            0.5 * d * (sigmaInverse.cwiseProduct(Psi2)).sum() + beta * traceSigmaG -
            0.5 * beta * beta * Psi2.cwiseProduct(EEt).sum();
  return g;
}

}  // namespace motionlab
