// The toolbox's re-optimising fixed-mask reconstruction (fixed_mask_reoptimise.h): set-up (the
// Gram matrices of the present and missing columns, the start), the bound over training and
// test rows with its gradient, and the filled frames.
#include "core/gp/fixed_mask_reoptimise.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/gp/psi_statistics.h"
#include "core/gp/temporal_prior.h"
#include "core/gp/vardtc.h"

namespace motionlab {
namespace {

constexpr Eigen::Index kChunk = 4096;

}  // namespace

struct ReoptimisingReconstructor::Unpacked {
  Eigen::MatrixXd mubar, lambda, Z;
  std::unique_ptr<Kernel> timeKernel;
  // What both the bound and the filled frames need: the joint temporal block, its
  // posterior q(X) over training then test rows, and Kuu at Z.
  std::unique_ptr<TemporalPrior> prior;
  TemporalPrior::Posterior q;
  Eigen::MatrixXd K;
};

ReoptimisingReconstructor::ReoptimisingReconstructor(const GpLatentModel& model,
                                                     const Eigen::MatrixXd& test,
                                                     const Eigen::VectorXd& testTimes)
    : model_(model), test_(test.rows()), latent_(model.latentDim()) {
  if (model.kind() != LatentModelKind::Vgpds)
    throw std::invalid_argument("re-optimising the training latents needs a VGPDS model");
  if (model.sequences().size() != 1)
    throw std::invalid_argument(
        "re-optimising the training latents needs a model of one "
        "training sequence (this one has " +
        std::to_string(model.sequences().size()) + ")");
  const Eigen::Index d = model.outputDim();
  if (test.cols() != d)
    throw std::invalid_argument("test frames have " + std::to_string(test.cols()) +
                                " values, the model " + std::to_string(d));
  if (test_ < 1) throw std::invalid_argument("no test frames");
  if (testTimes.size() != test_)
    throw std::invalid_argument("one time stamp per test frame is needed");
  fixedMaskColumns(test, present_, missing_);

  const Eigen::MatrixXd& centred = model.centredTrainingData();
  train_ = centred.rows();
  const Eigen::Index rows = train_ + test_;
  inducing_ = model.inducingInputs().rows();
  beta_ = model.noisePrecision();
  times_.resize(rows);
  times_ << model.times(), testTimes;

  // The Gram matrices, column chunk by column chunk (no (N + T) x D copy).
  auto gramOf = [&](const std::vector<int>& columns, Eigen::Index height) {
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(height, height);
    const auto count = static_cast<Eigen::Index>(columns.size());
    for (Eigen::Index first = 0; first < count; first += kChunk) {
      const Eigen::Index width = std::min(kChunk, count - first);
      Eigen::MatrixXd chunk(height, width);
      for (Eigen::Index k = 0; k < width; ++k) {
        const int c = columns[static_cast<size_t>(first + k)];
        chunk.col(k).head(train_) = centred.col(c);
        if (height > train_) chunk.col(k).tail(test_) = test.col(c).array() - model.dataMean()(c);
      }
      gram.selfadjointView<Eigen::Lower>().rankUpdate(chunk);
    }
    auto out = std::make_shared<DataGram>();
    out->yyT = gram.selfadjointView<Eigen::Lower>();
    out->columns = count;
    return out;
  };
  presentGram_ = gramOf(present_, rows);
  if (!missing_.empty()) missingGram_ = gramOf(missing_, train_);

  // Start: training rows as trained; each test row at the training row nearest on the
  // present columns (its latent mean and lambda), as the toolbox does.
  const GpLatentModelState state = model.state();
  const Eigen::MatrixXd mu = model.latentMeans();
  Eigen::MatrixXd startMu(rows, latent_), startLambda(rows, latent_);
  startMu.topRows(train_) = mu;
  startLambda.topRows(train_) = state.variationalB.array().exp();
  const Eigen::MatrixXd& gram = presentGram_->yyT;
  for (Eigen::Index r = 0; r < test_; ++r) {
    const Eigen::Index t = train_ + r;
    Eigen::Index bestRow = 0;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < train_; ++i) {
      const double distance = gram(i, i) - 2.0 * gram(i, t) + gram(t, t);
      if (distance < best) best = distance, bestRow = i;
    }
    startMu.row(t) = mu.row(bestRow);
    startLambda.row(t) = startLambda.row(bestRow);
  }
  std::unique_ptr<Kernel> timeKernel = makeKernel(model.options().timeKernel, 1);
  timeKernel->setValues(state.timeKernelValues);
  const TemporalPrior prior(*timeKernel, times_, {RowRange{0, static_cast<int>(rows)}});
  const Eigen::MatrixXd startMubar = prior.mubarFor(startMu);
  const Eigen::MatrixXd logLambda = startLambda.array().log();
  const Eigen::MatrixXd& Z = model.inducingInputs();
  const Eigen::VectorXd timeParams = timeKernel->params();
  start_.resize(2 * rows * latent_ + Z.size() + timeParams.size());
  start_ << Eigen::Map<const Eigen::VectorXd>(startMubar.data(), startMubar.size()),
      Eigen::Map<const Eigen::VectorXd>(logLambda.data(), logLambda.size()),
      Eigen::Map<const Eigen::VectorXd>(Z.data(), Z.size()), timeParams;
}

ReoptimisingReconstructor::Unpacked ReoptimisingReconstructor::unpack(
    const Eigen::VectorXd& x) const {
  const Eigen::Index rows = train_ + test_, block = rows * latent_, z = inducing_ * latent_;
  Unpacked u;
  u.timeKernel = makeKernel(model_.options().timeKernel, 1);
  const Eigen::Index timeParams = u.timeKernel->numParams();
  if (x.size() != 2 * block + z + timeParams)
    throw std::invalid_argument("re-optimising reconstruction: " + std::to_string(x.size()) +
                                " parameters, expected " +
                                std::to_string(2 * block + z + timeParams));
  u.mubar = Eigen::Map<const Eigen::MatrixXd>(x.data(), rows, latent_);
  u.lambda = Eigen::Map<const Eigen::MatrixXd>(x.data() + block, rows, latent_).array().exp();
  u.Z = Eigen::Map<const Eigen::MatrixXd>(x.data() + 2 * block, inducing_, latent_);
  u.timeKernel->setParams(x.tail(timeParams));
  u.prior = std::make_unique<TemporalPrior>(
      *u.timeKernel, times_, std::vector<RowRange>{RowRange{0, static_cast<int>(rows)}});
  u.q = u.prior->posterior(u.mubar, u.lambda);
  u.K = jitteredInducingCovariance(model_.kernel(), u.Z);
  return u;
}

double ReoptimisingReconstructor::bound(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const {
  const Unpacked u = unpack(x);
  const Eigen::Index rows = train_ + test_;
  const TemporalPrior& prior = *u.prior;
  const TemporalPrior::Posterior& q = u.q;
  const Eigen::MatrixXd& K = u.K;
  const Kernel& kernel = model_.kernel();
  // Psi statistics of the training and the test rows apart: the present columns' term sums
  // both, the missing columns' term takes the training rows only.
  const Eigen::MatrixXd muTrain = q.mu.topRows(train_), sTrain = q.S.topRows(train_);
  const Eigen::MatrixXd muTest = q.mu.bottomRows(test_), sTest = q.S.bottomRows(test_);
  const PsiStatistics psiTrain = computePsiStatistics(kernel, muTrain, sTrain, u.Z);
  const PsiStatistics psiTest = computePsiStatistics(kernel, muTest, sTest, u.Z);
  Eigen::MatrixXd psi1(rows, inducing_);
  psi1 << psiTrain.psi1, psiTest.psi1;
  const VarDtcGradients present = varDtcBoundFromGram(
      psiTrain.psi0 + psiTest.psi0, psi1, psiTrain.psi2 + psiTest.psi2, K, *presentGram_, beta_);
  double value = present.bound - q.kl;
  VarDtcGradients missing;
  if (missingGram_) {
    missing =
        varDtcBoundFromGram(psiTrain.psi0, psiTrain.psi1, psiTrain.psi2, K, *missingGram_, beta_);
    value += missing.bound;
  }
  if (!gradient) return value;

  const bool both = missingGram_ != nullptr;
  const PsiGradients gTrain = computePsiGradients(
      kernel, muTrain, sTrain, u.Z, present.dPsi0 + (both ? missing.dPsi0 : 0.0),
      both ? Eigen::MatrixXd(present.dPsi1.topRows(train_) + missing.dPsi1)
           : Eigen::MatrixXd(present.dPsi1.topRows(train_)),
      both ? Eigen::MatrixXd(present.dPsi2 + missing.dPsi2) : present.dPsi2);
  const PsiGradients gTest = computePsiGradients(kernel, muTest, sTest, u.Z, present.dPsi0,
                                                 present.dPsi1.bottomRows(test_), present.dPsi2);
  Eigen::MatrixXd dMu(rows, latent_), dS(rows, latent_);
  dMu << gTrain.dMu, gTest.dMu;
  dS << gTrain.dS, gTest.dS;
  Eigen::MatrixXd dMubar, dLambda;
  prior.gradients(q, u.mubar, u.lambda, dMu, dS, dMubar, dLambda);
  const Eigen::MatrixXd dK = inducingCovarianceGradient(
      both ? Eigen::MatrixXd(present.dKuu + missing.dKuu) : present.dKuu);
  const Eigen::MatrixXd dZ = gTrain.dZ + gTest.dZ + kernel.gradX(dK, u.Z);
  const Eigen::VectorXd dTime = prior.kernelGradient(q, u.mubar, u.lambda, dMu, dS);
  const Eigen::MatrixXd dLogLambda = dLambda.cwiseProduct(u.lambda);
  gradient->resize(x.size());
  *gradient << Eigen::Map<const Eigen::VectorXd>(dMubar.data(), dMubar.size()),
      Eigen::Map<const Eigen::VectorXd>(dLogLambda.data(), dLogLambda.size()),
      Eigen::Map<const Eigen::VectorXd>(dZ.data(), dZ.size()), dTime;
  return value;
}

FixedMaskResult ReoptimisingReconstructor::fill(const Eigen::VectorXd& x) const {
  const Unpacked u = unpack(x);
  const TemporalPrior::Posterior& q = u.q;
  const Eigen::MatrixXd& K = u.K;
  const Kernel& kernel = model_.kernel();
  const PsiStatistics psiTrain =
      computePsiStatistics(kernel, q.mu.topRows(train_), q.S.topRows(train_), u.Z);
  FixedMaskResult result;
  result.latentMean = q.mu.bottomRows(test_);
  result.latentVariance = q.S.bottomRows(test_);
  const PsiStatistics psiTest =
      computePsiStatistics(kernel, result.latentMean, result.latentVariance, u.Z);
  result.filled = Eigen::MatrixXd::Constant(test_, model_.outputDim(),
                                            std::numeric_limits<double>::quiet_NaN());
  // The missing columns' posterior given the training rows, chunk by chunk.
  const Eigen::MatrixXd& centred = model_.centredTrainingData();
  const auto count = static_cast<Eigen::Index>(missing_.size());
  for (Eigen::Index first = 0; first < count; first += kChunk) {
    const Eigen::Index width = std::min(kChunk, count - first);
    Eigen::MatrixXd chunk(train_, width);
    for (Eigen::Index k = 0; k < width; ++k)
      chunk.col(k) = centred.col(missing_[static_cast<size_t>(first + k)]);
    const VarDtcPosterior posterior =
        varDtcPosterior(psiTrain.psi1, psiTrain.psi2, K, chunk, beta_);
    const Eigen::MatrixXd predicted = psiTest.psi1 * posterior.alpha;
    for (Eigen::Index k = 0; k < width; ++k) {
      const int c = missing_[static_cast<size_t>(first + k)];
      result.filled.col(c) = predicted.col(k).array() + model_.dataMean()(c);
    }
  }
  return result;
}

FixedMaskResult ReoptimisingReconstructor::run(int iterations, ProgressObserver* observer) const {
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
