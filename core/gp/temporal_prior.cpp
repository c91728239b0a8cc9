// The temporal prior of VGPDS, one GP over time per latent dimension (see temporal_prior.h).
#include "core/gp/temporal_prior.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/numerics/linalg.h"
#include "core/numerics/parallel.h"

namespace motionlab {

namespace {
// Below this sqrt(lambda) the posterior's stable forms would divide by it.
constexpr double kSmallestRoot = 1e-100;
}  // namespace

TemporalPrior::TemporalPrior(const Kernel& timeKernel, const Eigen::VectorXd& times,
                             std::vector<RowRange> blocks)
    : kernel_(timeKernel.clone()), times_(times), blocks_(std::move(blocks)) {
  if (kernel_->inputDim() != 1)
    throw std::invalid_argument("the time kernel must act on 1-D inputs");
  int next = 0;
  for (const RowRange& block : blocks_) {
    if (block.start != next || block.end <= block.start)
      throw std::invalid_argument("temporal prior: sequence blocks must tile the rows in order");
    next = block.end;
  }
  if (next != times_.size())
    throw std::invalid_argument("temporal prior: blocks cover " + std::to_string(next) +
                                " rows, there are " + std::to_string(times_.size()) +
                                " time stamps");
  for (const RowRange& block : blocks_) {
    const Eigen::MatrixXd t = times_.segment(block.start, block.size());
    covariances_.push_back(kernel_->K(t));
  }
}

TemporalPrior::Posterior TemporalPrior::posterior(const Eigen::MatrixXd& mubar,
                                                  const Eigen::MatrixXd& lambda) const {
  const Eigen::Index n = times_.size(), q = mubar.cols();
  if (mubar.rows() != n || lambda.rows() != n || lambda.cols() != q)
    throw std::invalid_argument("temporal prior: mubar and lambda must be N x Q");
  Posterior result;
  result.mu.resize(n, q);
  result.S.resize(n, q);
  result.fullS.assign(blocks_.size(), std::vector<Eigen::MatrixXd>(static_cast<size_t>(q)));
  result.fullBinv = result.fullS;
  // One task per (sequence, dimension): each writes its own rows and S block; the KL terms
  // are summed afterwards in the serial order, so threads do not change a bit.
  const int tasks = static_cast<int>(blocks_.size()) * static_cast<int>(q);
  std::vector<double> kl(static_cast<size_t>(tasks), 0.0);
  parallelFor(tasks, [&](int task) {
    const size_t b = static_cast<size_t>(task) / static_cast<size_t>(q);
    const Eigen::Index j = task % q;
    const RowRange& block = blocks_[b];
    const Eigen::MatrixXd& K = covariances_[b];
    const Eigen::Index size = block.size();
    const Eigen::VectorXd mb = mubar.col(j).segment(block.start, size);
    const Eigen::VectorXd lam = lambda.col(j).segment(block.start, size);
    const Eigen::ArrayXd root = lam.array().sqrt();
    // B = I + L^1/2 K L^1/2, well conditioned while K has its white term. S = (K^-1 + L)^-1
    // = L^-1/2 (I - B^-1) L^-1/2 = L^-1/2 B^-1 L^1/2 K: the textbook K - K L^1/2 B^-1 L^1/2 K
    // cancels once lambda is large (S ~ 1/lambda far below K's entries; the optimiser pushes
    // there on wide data, where every pixel pays for latent variance) and came out <= 0.
    Eigen::MatrixXd B = (root.matrix().asDiagonal() * K * root.matrix().asDiagonal());
    B.diagonal().array() += 1.0;
    double jitter = 0.0;
    const Eigen::MatrixXd LB = jitteredCholesky(B, 0.0, jitter, "temporal B");
    Eigen::MatrixXd Linv = Eigen::MatrixXd::Identity(size, size);
    LB.triangularView<Eigen::Lower>().solveInPlace(Linv);
    Eigen::MatrixXd Binv(size, size);
    Binv.noalias() = Linv.transpose() * Linv;
    Eigen::MatrixXd S(size, size);
    if (root.minCoeff() > kSmallestRoot) {
      S.noalias() = Binv * root.matrix().asDiagonal() * K;
      S = root.inverse().matrix().asDiagonal() * S;
      S = (0.5 * (S + S.transpose())).eval();
    } else {  // lambda ~ 0 somewhere: no cancellation in the textbook form, and no 1/root
      Eigen::MatrixXd V = Linv * root.matrix().asDiagonal() * K;
      S = K;
      S.noalias() -= V.transpose() * V;
    }
    const Eigen::VectorXd diagS = S.diagonal();
    result.mu.col(j).segment(block.start, size) = K * mb;
    result.S.col(j).segment(block.start, size) = diagS;
    const double traceBInverse = Linv.squaredNorm();
    kl[static_cast<size_t>(task)] =
        0.5 * (traceBInverse + mb.dot(K * mb) - static_cast<double>(size) + logDetFromCholesky(LB));
    result.fullBinv[b][static_cast<size_t>(j)] = std::move(Binv);
    result.fullS[b][static_cast<size_t>(j)] = std::move(S);
  });
  for (const double term : kl) result.kl += term;
  if (!result.S.allFinite() || (result.S.array() <= 0).any())
    throw NumericalError("temporal prior: variational variances are not positive");
  return result;
}

void TemporalPrior::gradients(const Posterior& posterior, const Eigen::MatrixXd& mubar,
                              const Eigen::MatrixXd& lambda, const Eigen::MatrixXd& dFhatdMu,
                              const Eigen::MatrixXd& dFhatdS, Eigen::MatrixXd& dMubar,
                              Eigen::MatrixXd& dLambda) const {
  const Eigen::Index n = times_.size(), q = mubar.cols();
  dMubar.resize(n, q);
  dLambda.resize(n, q);
  parallelFor(static_cast<int>(blocks_.size()), [&](int task) {
    const size_t b = static_cast<size_t>(task);
    const RowRange& block = blocks_[b];
    const Eigen::MatrixXd& K = covariances_[b];
    for (Eigen::Index j = 0; j < q; ++j) {
      const Eigen::Index size = block.size();
      const Eigen::MatrixXd& S = posterior.fullS[b][static_cast<size_t>(j)];
      dMubar.col(j).segment(block.start, size) = K * (dFhatdMu.col(j).segment(block.start, size) -
                                                      mubar.col(j).segment(block.start, size));
      const Eigen::VectorXd inner = dFhatdS.col(j).segment(block.start, size) +
                                    0.5 * lambda.col(j).segment(block.start, size);
      dLambda.col(j).segment(block.start, size) = -(S.array().square().matrix() * inner);
    }
  });
}

void TemporalPrior::setKernelParams(const Eigen::VectorXd& params) {
  std::unique_ptr<Kernel> kernel = kernel_->clone();
  kernel->setParams(params);
  kernel_ = std::move(kernel);
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const Eigen::MatrixXd t = times_.segment(blocks_[b].start, blocks_[b].size());
    covariances_[b] = kernel_->K(t);
  }
}

Eigen::VectorXd TemporalPrior::kernelGradient(const Posterior& posterior,
                                              const Eigen::MatrixXd& mubar,
                                              const Eigen::MatrixXd& lambda,
                                              const Eigen::MatrixXd& dFhatdMu,
                                              const Eigen::MatrixXd& dFhatdS) const {
  const Eigen::Index q = mubar.cols();
  // One task per sequence, its gradient summed afterwards in the serial order.
  std::vector<Eigen::VectorXd> perBlock(blocks_.size());
  parallelFor(static_cast<int>(blocks_.size()), [&](int task) {
    const size_t b = static_cast<size_t>(task);
    const RowRange& block = blocks_[b];
    const Eigen::Index size = block.size();
    const Eigen::MatrixXd& K = covariances_[b];
    // dF/dK_t for this block, from the posterior's S = (K^-1 + Lambda)^-1 and B^-1 (no
    // factorisation repeated), in forms without cancellation when lambda is large:
    //   R = L^1/2 B^-1 L^1/2 = (K + Lambda^-1)^-1,  P = K^-1 S = (I + Lambda K)^-1 = L^1/2 B^-1
    //   L^-1/2.
    const auto mb = mubar.middleRows(block.start, size);
    Eigen::MatrixXd G = (dFhatdMu.middleRows(block.start, size) - 0.5 * mb) * mb.transpose();
    Eigen::MatrixXd R(size, size), P(size, size), BB(size, size);
    for (Eigen::Index j = 0; j < q; ++j) {
      const Eigen::ArrayXd root = lambda.col(j).segment(block.start, size).array().sqrt();
      const Eigen::VectorXd gS = dFhatdS.col(j).segment(block.start, size);
      const Eigen::MatrixXd& Binv = posterior.fullBinv[b][static_cast<size_t>(j)];
      R.noalias() = root.matrix().asDiagonal() * Binv * root.matrix().asDiagonal();
      if (root.minCoeff() > kSmallestRoot) {
        P.noalias() = root.matrix().asDiagonal() * Binv * root.inverse().matrix().asDiagonal();
      } else {
        P.noalias() = -(R * K);
        P.diagonal().array() += 1.0;
      }
      G.noalias() += P * gS.asDiagonal() * P.transpose();  // through diag(S)
      // KL = 0.5 [tr(B^-1) + mubar^T K mubar - N + log|B|]; its K-derivative is
      // 0.5 L^1/2 (B^-1 - B^-2) L^1/2.
      BB.noalias() = Binv * Binv;
      BB = Binv - BB;
      G.noalias() -= 0.5 * (root.matrix().asDiagonal() * BB * root.matrix().asDiagonal());
    }
    const Eigen::MatrixXd t = times_.segment(block.start, size);
    perBlock[b] = kernel_->gradParams(G, t);
  });
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(kernel_->numParams());
  for (const Eigen::VectorXd& term : perBlock) gradient += term;
  return gradient;
}

namespace {

// A^-1 rhs through a jittered Cholesky of the symmetric positive definite A. A template, so a
// single column keeps Eigen's vector solve (a matrix right-hand side rounds differently).
template <typename Rhs>
typename Rhs::PlainObject choleskySolve(const Eigen::MatrixXd& A, const Eigen::MatrixBase<Rhs>& rhs,
                                        const char* what) {
  double jitter = 0.0;
  const Eigen::MatrixXd L = jitteredCholesky(A, 1e-8, jitter, what);
  return L.transpose().triangularView<Eigen::Upper>().solve(
      L.triangularView<Eigen::Lower>().solve(rhs));
}

}  // namespace

Eigen::MatrixXd TemporalPrior::mubarFor(const Eigen::MatrixXd& mu) const {
  Eigen::MatrixXd mubar(mu.rows(), mu.cols());
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const RowRange& block = blocks_[b];
    mubar.middleRows(block.start, block.size()) =
        choleskySolve(covariances_[b], mu.middleRows(block.start, block.size()), "K_t");
  }
  return mubar;
}

Eigen::MatrixXd TemporalPrior::smoothedMubarFor(const Eigen::MatrixXd& mu,
                                                const Eigen::VectorXd& noise) const {
  if (mu.rows() != times_.size() || noise.size() != mu.cols())
    throw std::invalid_argument("temporal prior: mu must be N x Q with one noise per column");
  if (!(noise.array() >= 0.0).all())
    throw std::invalid_argument("temporal prior: smoothing noise must be >= 0");
  Eigen::MatrixXd mubar(mu.rows(), mu.cols());
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const RowRange& block = blocks_[b];
    for (Eigen::Index j = 0; j < mu.cols(); ++j) {
      Eigen::MatrixXd K = covariances_[b];
      K.diagonal().array() += noise(j);
      mubar.col(j).segment(block.start, block.size()) =
          choleskySolve(K, mu.col(j).segment(block.start, block.size()), "K_t + noise");
    }
  }
  return mubar;
}

double TemporalPrior::calibrateLambda(double medianS) const {
  const Eigen::Index n = times_.size();
  auto median = [&](double lambda) {
    const Posterior p =
        posterior(Eigen::MatrixXd::Zero(n, 1), Eigen::MatrixXd::Constant(n, 1, lambda));
    std::vector<double> values(p.S.data(), p.S.data() + p.S.size());
    std::nth_element(values.begin(),
                     values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    return values[values.size() / 2];
  };
  // diag(S) falls monotonically from k(t, t) towards 0 as lambda grows: bisect on log lambda.
  double low = std::log(1e-8), high = std::log(1e8);
  if (median(std::exp(low)) < medianS) return std::exp(low);
  if (median(std::exp(high)) > medianS) return std::exp(high);
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double mid = 0.5 * (low + high);
    (median(std::exp(mid)) > medianS ? low : high) = mid;
  }
  return std::exp(0.5 * (low + high));
}

Eigen::MatrixXd TemporalPrior::crossSolve(size_t block, const Eigen::VectorXd& lambda,
                                          const Eigen::MatrixXd& kStar) const {
  // (K + Lambda^-1)^-1 = L^1/2 B^-1 L^1/2 with B = I + L^1/2 K L^1/2.
  const RowRange& range = blocks_.at(block);
  const Eigen::ArrayXd root = lambda.segment(range.start, range.size()).array().sqrt();
  Eigen::MatrixXd B = root.matrix().asDiagonal() * covariances_[block] * root.matrix().asDiagonal();
  B.diagonal().array() += 1.0;
  double jitter = 0.0;
  const Eigen::MatrixXd LB = jitteredCholesky(B, 0.0, jitter, "temporal B");
  Eigen::MatrixXd W = (kStar * root.matrix().asDiagonal()).transpose();
  LB.triangularView<Eigen::Lower>().solveInPlace(W);
  return W;
}

void TemporalPrior::predict(size_t block, const Eigen::VectorXd& newTimes,
                            const Eigen::MatrixXd& mubar, const Eigen::MatrixXd& lambda,
                            Eigen::MatrixXd& mean, Eigen::MatrixXd& variance) const {
  const RowRange& range = blocks_.at(block);
  const Eigen::MatrixXd t = times_.segment(range.start, range.size());
  const Eigen::MatrixXd ts = newTimes;
  const Eigen::MatrixXd kStar = kernel_->K(ts, t);  // cross covariance: no white term
  const Eigen::VectorXd kStarStar = kernel_->Kdiag(ts);
  const Eigen::Index q = mubar.cols();
  mean.resize(newTimes.size(), q);
  variance.resize(newTimes.size(), q);
  for (Eigen::Index j = 0; j < q; ++j) {
    mean.col(j) = kStar * mubar.col(j).segment(range.start, range.size());
    const Eigen::MatrixXd W = crossSolve(block, lambda.col(j), kStar);
    variance.col(j) = kStarStar - W.colwise().squaredNorm().transpose();
  }
}

Eigen::MatrixXd TemporalPrior::sample(size_t block, const Eigen::VectorXd& newTimes,
                                      const Eigen::MatrixXd& mubar, const Eigen::MatrixXd& lambda,
                                      const Eigen::MatrixXd& normals, Draw kind) const {
  const RowRange& range = blocks_.at(block);
  const Eigen::Index q = mubar.cols(), m = newTimes.size();
  if (normals.rows() != m || normals.cols() != q)
    throw std::invalid_argument("temporal prior: one normal number per new time and dimension");
  const Eigen::MatrixXd t = times_.segment(range.start, range.size());
  const Eigen::MatrixXd ts = newTimes;
  const Eigen::MatrixXd kStar = kernel_->K(ts, t);
  // K(ts) has the white term on its diagonal; the cross form K(ts, ts) leaves it out.
  const Eigen::MatrixXd kStarStar = kind == Draw::Smooth ? kernel_->K(ts, ts) : kernel_->K(ts);
  Eigen::MatrixXd draw(m, q);
  for (Eigen::Index j = 0; j < q; ++j) {
    const Eigen::MatrixXd W = crossSolve(block, lambda.col(j), kStar);
    double jitter = 0.0;
    Eigen::MatrixXd covariance = kStarStar;
    covariance.noalias() -= W.transpose() * W;
    const Eigen::MatrixXd L = jitteredCholesky(covariance, 1e-10, jitter, "latent sample");
    draw.col(j) = kStar * mubar.col(j).segment(range.start, range.size()) + L * normals.col(j);
  }
  return draw;
}

}  // namespace motionlab
