// The fixed-mask decoupled reconstruction of fixed_mask_reconstruction.h: one-off set-up (the
// trained posterior, the products with the present test entries, the test latents' prior),
// the D-independent objective and its gradient, and the filled frames.
#include "core/gp/fixed_mask_reconstruction.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/gp/psi_statistics.h"
#include "core/gp/temporal_prior.h"
#include "core/gp/vardtc.h"
#include "core/motion/rotation.h"  // kPi
#include "core/numerics/optimizer.h"

namespace motionlab {
namespace {

double median(Eigen::VectorXd v) {
  std::nth_element(v.data(), v.data() + v.size() / 2, v.data() + v.size());
  return v(v.size() / 2);
}

}  // namespace

FixedMaskReconstructor::FixedMaskReconstructor(const GpLatentModel& model,
                                               const Eigen::MatrixXd& test,
                                               const Eigen::VectorXd& testTimes,
                                               ReconstructionVariant variant)
    : model_(model), variant_(variant), rows_(test.rows()), latent_(model.latentDim()) {
  const Eigen::Index d = model.outputDim();
  if (test.cols() != d)
    throw std::invalid_argument("test frames have " + std::to_string(test.cols()) +
                                " values, the model " + std::to_string(d));
  if (rows_ < 1) throw std::invalid_argument("no test frames");
  fixedMaskColumns(test, present_, missing_);
  if (model.kind() == LatentModelKind::Vgpds && testTimes.size() != rows_)
    throw std::invalid_argument("one time stamp per test frame is needed");

  const Kernel& kernel = model.kernel();
  Z_ = model.inducingInputs();
  beta_ = model.noisePrecision();
  const Eigen::MatrixXd mu = model.latentMeans(), S = model.latentVariances();
  const PsiStatistics train = computePsiStatistics(kernel, mu, S, Z_);
  const Eigen::MatrixXd K = model.kuu();
  // The model's centred data, read in place: no N x D copy here, and the posterior's alpha
  // (M x D) is formed in column chunks straight into its present / missing parts.
  const Eigen::MatrixXd& centred = model.centredTrainingData();
  const Eigen::Index m = Z_.rows(), p = static_cast<Eigen::Index>(present_.size());
  const Eigen::Index n = centred.rows();
  Eigen::MatrixXd y(rows_, p);
  for (Eigen::Index k = 0; k < p; ++k) {
    const int c = present_[static_cast<size_t>(k)];
    y.col(k) = test.col(c).array() - model.dataMean()(c);
  }
  Eigen::MatrixXd alphaPresent(m, p);
  alphaMissing_.resize(m, static_cast<Eigen::Index>(missing_.size()));
  Eigen::MatrixXd jointGram;
  if (variant_ == ReconstructionVariant::Joint)
    jointGram = Eigen::MatrixXd::Zero(n + rows_, n + rows_);
  constexpr Eigen::Index kChunk = 4096;
  auto posteriorOfColumns = [&](const std::vector<int>& columns, Eigen::MatrixXd& alpha,
                                bool present) {
    const auto count = static_cast<Eigen::Index>(columns.size());
    for (Eigen::Index first = 0; first < count; first += kChunk) {
      const Eigen::Index width = std::min(kChunk, count - first);
      // Training rows, then (joint, present columns) the test rows below them.
      Eigen::MatrixXd chunk(present && jointGram.size() ? n + rows_ : n, width);
      for (Eigen::Index k = 0; k < width; ++k)
        chunk.col(k).head(n) = centred.col(columns[static_cast<size_t>(first + k)]);
      const VarDtcPosterior posterior =
          varDtcPosterior(train.psi1, train.psi2, K, chunk.topRows(n), beta_);
      alpha.middleCols(first, width) = posterior.alpha;
      if (residualVariance_.size() == 0)
        residualVariance_ = posterior.kuuInverse - posterior.sigmaInverse;
      if (present && jointGram.size()) {
        chunk.bottomRows(rows_) = y.middleCols(first, width);
        jointGram.selfadjointView<Eigen::Lower>().rankUpdate(chunk);
      }
    }
  };
  posteriorOfColumns(present_, alphaPresent, true);  // present_ is not empty: sets residual
  posteriorOfColumns(missing_, alphaMissing_, false);
  if (variant_ == ReconstructionVariant::Joint) {
    trainPsi0_ = train.psi0;
    trainPsi1_ = train.psi1;
    trainPsi2_ = train.psi2;
    kuu_ = K;
    DataGram gram;
    gram.yyT = jointGram.selfadjointView<Eigen::Lower>();
    gram.columns = p;
    presentGram_ = std::make_shared<const DataGram>(std::move(gram));
  }
  presentSquares_ = y.squaredNorm();
  presentCross_ = y * alphaPresent.transpose();
  presentOuter_ = alphaPresent * alphaPresent.transpose();

  // The test latents' prior.
  if (model.kind() == LatentModelKind::Vgpds) {
    const GpLatentModelState state = model.state();
    std::unique_ptr<Kernel> timeKernel = makeKernel(model.options().timeKernel, 1);
    timeKernel->setValues(state.timeKernelValues);
    const TemporalPrior prior(*timeKernel, model.times(), model.sequences());
    prior.predict(model.sequences().size() - 1, testTimes, state.variationalA,
                  state.variationalB.array().exp().matrix(), priorMean_, priorVariance_);
    priorVariance_ = priorVariance_.cwiseMax(1e-8);
  } else {
    priorMean_ = Eigen::MatrixXd::Zero(rows_, latent_);
    priorVariance_ = Eigen::MatrixXd::Ones(rows_, latent_);
  }

  // Start: the latent mean of the training frame nearest on the present columns.
  Eigen::MatrixXd startMu(rows_, latent_), startS(rows_, latent_);
  for (Eigen::Index r = 0; r < rows_; ++r) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index bestRow = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      double distance = 0;
      for (Eigen::Index k = 0; k < p; ++k) {
        const double diff = centred(i, present_[static_cast<size_t>(k)]) - y(r, k);
        distance += diff * diff;
      }
      if (distance < best) best = distance, bestRow = i;
    }
    startMu.row(r) = mu.row(bestRow);
  }
  for (Eigen::Index q = 0; q < latent_; ++q) {
    const double trained = median(S.col(q));
    for (Eigen::Index r = 0; r < rows_; ++r)
      startS(r, q) = model.kind() == LatentModelKind::Vgpds
                         ? std::min(priorVariance_(r, q), std::max(trained, 1e-6))
                         : std::max(trained, 1e-6);
  }
  start_.resize(2 * rows_ * latent_);
  start_.head(rows_ * latent_) = Eigen::Map<const Eigen::VectorXd>(startMu.data(), startMu.size());
  const Eigen::MatrixXd logS = startS.array().log();
  start_.tail(rows_ * latent_) = Eigen::Map<const Eigen::VectorXd>(logS.data(), logS.size());
}

double FixedMaskReconstructor::bound(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const {
  const Eigen::Index block = rows_ * latent_;
  if (x.size() != 2 * block)
    throw std::invalid_argument("reconstruction parameters: " + std::to_string(x.size()) +
                                " values, expected " + std::to_string(2 * block));
  const Eigen::MatrixXd mu = Eigen::Map<const Eigen::MatrixXd>(x.data(), rows_, latent_);
  const Eigen::MatrixXd S =
      Eigen::Map<const Eigen::MatrixXd>(x.data() + block, rows_, latent_).array().exp();
  const Kernel& kernel = model_.kernel();
  const PsiStatistics psi = computePsiStatistics(kernel, mu, S, Z_);
  const Eigen::ArrayXXd diff = (mu - priorMean_).array(), v = priorVariance_.array();
  const double kl = 0.5 * ((S.array() + diff.square()) / v - 1.0 - S.array().log() + v.log()).sum();
  const double p = static_cast<double>(present_.size()), t = static_cast<double>(rows_);
  double value = -kl;
  double dPsi0 = 0;
  Eigen::MatrixXd dPsi1, dPsi2;
  if (variant_ == ReconstructionVariant::Joint) {
    Eigen::MatrixXd psi1(trainPsi1_.rows() + rows_, trainPsi1_.cols());
    psi1 << trainPsi1_, psi.psi1;
    const VarDtcGradients g = varDtcBoundFromGram(
        trainPsi0_ + psi.psi0, psi1, trainPsi2_ + psi.psi2, kuu_, *presentGram_, beta_);
    value += g.bound;
    dPsi0 = g.dPsi0;
    dPsi1 = g.dPsi1.bottomRows(rows_);
    dPsi2 = g.dPsi2;
  } else {
    const double squared = presentSquares_ - 2.0 * psi.psi1.cwiseProduct(presentCross_).sum() +
                           presentOuter_.cwiseProduct(psi.psi2).sum() +
                           p * (psi.psi0 - residualVariance_.cwiseProduct(psi.psi2).sum());
    value += -0.5 * t * p * std::log(2.0 * kPi / beta_) - 0.5 * beta_ * squared;
    dPsi0 = -0.5 * beta_ * p;
    dPsi1 = beta_ * presentCross_;
    dPsi2 = -0.5 * beta_ * (presentOuter_ - p * residualVariance_);
  }
  if (!gradient) return value;
  const PsiGradients pg = computePsiGradients(kernel, mu, S, Z_, dPsi0, dPsi1, dPsi2);
  const Eigen::MatrixXd dMu = pg.dMu - (diff / v).matrix();
  const Eigen::MatrixXd dLogS =
      ((pg.dS.array() - 0.5 * (1.0 / v - 1.0 / S.array())) * S.array()).matrix();
  gradient->resize(x.size());
  gradient->head(block) = Eigen::Map<const Eigen::VectorXd>(dMu.data(), block);
  gradient->tail(block) = Eigen::Map<const Eigen::VectorXd>(dLogS.data(), block);
  return value;
}

FixedMaskResult FixedMaskReconstructor::fill(const Eigen::VectorXd& x) const {
  const Eigen::Index block = rows_ * latent_;
  FixedMaskResult result;
  result.latentMean = Eigen::Map<const Eigen::MatrixXd>(x.data(), rows_, latent_);
  result.latentVariance =
      Eigen::Map<const Eigen::MatrixXd>(x.data() + block, rows_, latent_).array().exp();
  const PsiStatistics psi =
      computePsiStatistics(model_.kernel(), result.latentMean, result.latentVariance, Z_);
  const Eigen::MatrixXd predicted = psi.psi1 * alphaMissing_;
  result.filled = Eigen::MatrixXd::Constant(rows_, model_.outputDim(),
                                            std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < missing_.size(); ++k)
    result.filled.col(missing_[k]) =
        predicted.col(static_cast<Eigen::Index>(k)).array() + model_.dataMean()(missing_[k]);
  return result;
}

FitReport maximiseReconstructionBound(const ReconstructionObjective& bound, Eigen::VectorXd& x,
                                      int iterations, ProgressObserver* observer) {
  const auto startTime = std::chrono::steady_clock::now();
  FitReport report;
  OptimiserOptions options;
  options.maxIterations = iterations;
  const OptimiserResult run = minimise(
      [&](const Eigen::VectorXd& point, Eigen::VectorXd& gradient) {
        const double value = bound(point, &gradient);
        gradient = -gradient;
        return -value;
      },
      x, options,
      [&](int evaluation, double value) {
        report.boundTrace.push_back(-value);
        if (observer)
          observer->progress(optimiserProgress(evaluation, iterations),
                             "bound " + std::to_string(-value));
      },
      observer);
  report.iterations = run.iterations;
  report.evaluations = run.evaluations;
  report.cancelled = run.cancelled;
  report.stopReason = run.stopReason;
  report.finalBound = -run.value;
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - startTime).count();
  return report;
}

void fixedMaskColumns(const Eigen::MatrixXd& test, std::vector<int>& present,
                      std::vector<int>& missing) {
  present.clear();
  missing.clear();
  for (Eigen::Index c = 0; c < test.cols(); ++c) {
    const bool absent = std::isnan(test(0, c));
    for (Eigen::Index r = 1; r < test.rows(); ++r)
      if (std::isnan(test(r, c)) != absent)
        throw std::invalid_argument("the mask is not fixed: column " + std::to_string(c + 1) +
                                    " is missing on some test frames only");
    (absent ? missing : present).push_back(static_cast<int>(c));
  }
  if (present.empty()) throw std::invalid_argument("no present columns in the test frames");
}

FixedMaskResult FixedMaskReconstructor::run(int iterations, ProgressObserver* observer) const {
  Eigen::VectorXd x = start_;
  FitReport report = maximiseReconstructionBound(
      [this](const Eigen::VectorXd& point, Eigen::VectorXd* gradient) {
        return bound(point, gradient);
      },
      x, iterations, observer);
  FixedMaskResult result = fill(x);
  result.report = std::move(report);
  return result;
}

}  // namespace motionlab
