// The conditional RBM (Taylor, Hinton & Roweis 2007): normalisation of the data, the model and
// its conditioning on the history, CD-k / PCD / FPCD training, generation, filling in missing
// channels, and the one-step prediction errors beside a linear autoregressive baseline. The
// text form of a model (save / load) is in crbm_serialisation.cpp.
#include "core/rbm/crbm.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "core/numerics/progress.h"

namespace motionlab {

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

template <typename Derived>
void sigmoidInPlace(Eigen::MatrixBase<Derived>& x) {
  x.array() = (1.0 + (-x.array()).exp()).inverse();
}

void fillNormal(Eigen::MatrixXd& m, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
}

void sampleBernoulli(const Eigen::MatrixXd& p, Eigen::MatrixXd& out, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  out.resize(p.rows(), p.cols());
  for (Eigen::Index i = 0; i < p.size(); ++i)
    out.data()[i] = uniform(rng) < p.data()[i] ? 1.0 : 0.0;
}

std::string sizeText(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

// The history row of frame t of z: [z_{t-1}, ..., z_{t-order}].
template <typename Out>
void historyRow(const Eigen::MatrixXd& z, Eigen::Index t, int order, Out&& out) {
  const Eigen::Index D = z.cols();
  for (int k = 0; k < order; ++k) out.segment(k * D, D) = z.row(t - 1 - k).transpose();
}

// Visible means given hidden states and dynamic biases.
void visibleFromHidden(const Crbm& crbm, const Eigen::MatrixXd& h, const Eigen::MatrixXd& vb,
                       Eigen::MatrixXd& v) {
  v.noalias() = h * crbm.W.transpose();
  v += vb;
  if (crbm.visible == VisibleUnits::Binary) sigmoidInPlace(v);
}

void hiddenFromVisible(const Crbm& crbm, const Eigen::MatrixXd& v, const Eigen::MatrixXd& hb,
                       Eigen::MatrixXd& h) {
  h.noalias() = v * crbm.W;
  h += hb;
  sigmoidInPlace(h);
}

}  // namespace

// ---- normalisation -------------------------------------------------------------------------

std::vector<Eigen::MatrixXd> normaliseSequences(const Crbm& crbm,
                                                const std::vector<Sequence>& sequences) {
  std::vector<Eigen::MatrixXd> out;
  out.reserve(sequences.size());
  for (const Sequence& s : sequences) {
    if (s.frames.cols() != crbm.inputDimension())
      throw std::invalid_argument(
          "sequence '" + s.name + "' has " + std::to_string(s.frames.cols()) +
          " channels, the model expects " + std::to_string(crbm.inputDimension()));
    if (!s.frames.allFinite())
      throw std::invalid_argument("sequence '" + s.name + "' contains NaN or infinite values");
    out.push_back(crbm.normalisation.normalise(s.frames));
  }
  return out;
}

Eigen::VectorXd CrbmNormalisation::keptScale() const {
  Eigen::VectorXd s(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) s(static_cast<Eigen::Index>(i)) = scale(kept[i]);
  return s;
}

Eigen::MatrixXd CrbmNormalisation::normalise(const Eigen::MatrixXd& frames) const {
  if (frames.cols() != inputDimension())
    throw std::invalid_argument("frames have " + std::to_string(frames.cols()) +
                                " columns, the normalisation expects " +
                                std::to_string(inputDimension()));
  Eigen::MatrixXd z(frames.rows(), modelDimension());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const int d = kept[i];
    z.col(static_cast<Eigen::Index>(i)) = (frames.col(d).array() - mean(d)) / scale(d);
  }
  return z;
}

Eigen::MatrixXd CrbmNormalisation::denormalise(const Eigen::MatrixXd& modelFrames) const {
  if (modelFrames.cols() != modelDimension())
    throw std::invalid_argument("model frames have " + std::to_string(modelFrames.cols()) +
                                " columns, expected " + std::to_string(modelDimension()));
  Eigen::MatrixXd x = mean.transpose().replicate(modelFrames.rows(), 1);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const int d = kept[i];
    x.col(d) = modelFrames.col(static_cast<Eigen::Index>(i)).array() * scale(d) + mean(d);
  }
  return x;
}

void CrbmNormalisation::validate() const {
  if (mean.size() < 1 || scale.size() != mean.size())
    throw std::invalid_argument("normalisation has " + std::to_string(mean.size()) + " means and " +
                                std::to_string(scale.size()) + " scales");
  if (kept.empty()) throw std::invalid_argument("normalisation keeps no dimension");
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (kept[i] < 0 || kept[i] >= inputDimension() || (i > 0 && kept[i] <= kept[i - 1]))
      throw std::invalid_argument("normalisation kept-dimension list is invalid at entry " +
                                  std::to_string(i) + " (" + std::to_string(kept[i]) + ")");
  }
  if (!mean.allFinite() || !scale.allFinite() || (scale.array() <= 0.0).any())
    throw std::invalid_argument("normalisation means/scales must be finite with positive scales");
}

CrbmNormalisation CrbmNormalisation::identity(int dimension) {
  if (dimension < 1)
    throw std::invalid_argument("dimension must be >= 1, got " + std::to_string(dimension));
  CrbmNormalisation n;
  n.mean = Eigen::VectorXd::Zero(dimension);
  n.scale = Eigen::VectorXd::Ones(dimension);
  n.kept.resize(static_cast<std::size_t>(dimension));
  std::iota(n.kept.begin(), n.kept.end(), 0);
  return n;
}

CrbmNormalisation CrbmNormalisation::fit(const std::vector<Sequence>& sequences,
                                         double relativeTolerance) {
  if (sequences.empty()) throw std::invalid_argument("no training sequences");
  const Eigen::Index D = sequences.front().frames.cols();
  if (D < 1)
    throw std::invalid_argument("sequence '" + sequences.front().name + "' has no channels");
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(D);
  double n = 0;
  for (const Sequence& s : sequences) {
    if (s.frames.cols() != D)
      throw std::invalid_argument("sequence '" + s.name + "' has " +
                                  std::to_string(s.frames.cols()) + " channels, expected " +
                                  std::to_string(D));
    if (!s.frames.allFinite())
      throw std::invalid_argument("sequence '" + s.name + "' contains NaN or infinite values");
    sum += s.frames.colwise().sum().transpose();
    n += static_cast<double>(s.frames.rows());
  }
  if (n < 2)
    throw std::invalid_argument("normalisation needs at least 2 frames, got " + formatNumber(n));
  CrbmNormalisation out;
  out.mean = sum / n;
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(D);
  for (const Sequence& s : sequences)
    sq += (s.frames.rowwise() - out.mean.transpose()).colwise().squaredNorm().transpose();
  const Eigen::VectorXd sd = (sq / n).cwiseSqrt();
  out.scale = Eigen::VectorXd::Ones(D);
  for (Eigen::Index d = 0; d < D; ++d) {
    if (sd(d) > relativeTolerance * std::max(1.0, std::abs(out.mean(d)))) {
      out.kept.push_back(static_cast<int>(d));
      out.scale(d) = sd(d);
    }
  }
  if (out.kept.empty())
    throw std::invalid_argument("every channel of the training data is constant");
  return out;
}

// ---- model ---------------------------------------------------------------------------------

void Crbm::validate() const {
  if (order < 1)
    throw std::invalid_argument("CRBM order must be >= 1, got " + std::to_string(order));
  if (W.rows() < 1 || W.cols() < 1) throw std::invalid_argument("CRBM weight matrix W is empty");
  const Eigen::Index D = W.rows(), H = W.cols(), P = static_cast<Eigen::Index>(order) * D;
  if (A.rows() != P || A.cols() != D)
    throw std::invalid_argument("CRBM A is " + sizeText(A.rows(), A.cols()) + ", expected " +
                                sizeText(P, D));
  if (B.rows() != P || B.cols() != H)
    throw std::invalid_argument("CRBM B is " + sizeText(B.rows(), B.cols()) + ", expected " +
                                sizeText(P, H));
  if (b.size() != D)
    throw std::invalid_argument("CRBM b has " + std::to_string(b.size()) + " entries, expected " +
                                std::to_string(D));
  if (c.size() != H)
    throw std::invalid_argument("CRBM c has " + std::to_string(c.size()) + " entries, expected " +
                                std::to_string(H));
  normalisation.validate();
  if (normalisation.modelDimension() != D)
    throw std::invalid_argument(
        "CRBM normalisation keeps " + std::to_string(normalisation.modelDimension()) +
        " dimensions, the model has " + std::to_string(D) + " visible units");
  if (!W.allFinite() || !A.allFinite() || !B.allFinite() || !b.allFinite() || !c.allFinite())
    throw std::invalid_argument("CRBM parameters contain NaN or infinite values");
}

Crbm initCrbmModelSpace(VisibleUnits visible, int dimension, int order, int hiddenCount,
                        const CdTrainingOptions& options) {
  options.validate();
  if (order < 1)
    throw std::invalid_argument("CRBM order must be >= 1, got " + std::to_string(order));
  if (hiddenCount < 1)
    throw std::invalid_argument("hidden unit count must be >= 1, got " +
                                std::to_string(hiddenCount));
  if (dimension < 1)
    throw std::invalid_argument("visible dimension must be >= 1, got " + std::to_string(dimension));
  Crbm crbm;
  crbm.visible = visible;
  crbm.order = order;
  std::mt19937_64 rng(options.seed);
  crbm.W.resize(dimension, hiddenCount);
  crbm.A.resize(static_cast<Eigen::Index>(order) * dimension, dimension);
  crbm.B.resize(static_cast<Eigen::Index>(order) * dimension, hiddenCount);
  fillNormal(crbm.W, rng);
  fillNormal(crbm.A, rng);
  fillNormal(crbm.B, rng);
  crbm.W *= options.initialWeightStd;
  crbm.A *= options.initialWeightStd;
  crbm.B *= options.initialWeightStd;
  crbm.b = Eigen::VectorXd::Zero(dimension);
  crbm.c = Eigen::VectorXd::Zero(hiddenCount);
  crbm.normalisation = CrbmNormalisation::identity(dimension);
  crbm.training = options;
  return crbm;
}

Crbm initCrbm(const std::vector<Sequence>& training, int order, int hiddenCount,
              const CdTrainingOptions& options) {
  CrbmNormalisation normalisation = CrbmNormalisation::fit(training);
  Crbm crbm = initCrbmModelSpace(VisibleUnits::Gaussian, normalisation.modelDimension(), order,
                                 hiddenCount, options);
  crbm.normalisation = std::move(normalisation);
  return crbm;
}

CrbmFrames usableFrames(const std::vector<Eigen::MatrixXd>& sequences, int order) {
  if (order < 1)
    throw std::invalid_argument("CRBM order must be >= 1, got " + std::to_string(order));
  Eigen::Index D = -1, count = 0;
  for (const auto& z : sequences) {
    if (D < 0) D = z.cols();
    if (z.cols() != D)
      throw std::invalid_argument("sequences differ in width (" + std::to_string(z.cols()) +
                                  " vs " + std::to_string(D) + ")");
    count += std::max<Eigen::Index>(0, z.rows() - order);
  }
  if (count == 0)
    throw std::invalid_argument("no sequence is longer than the model order " +
                                std::to_string(order) + " (no usable frame)");
  CrbmFrames out;
  out.visible.resize(count, D);
  out.history.resize(count, order * D);
  Eigen::Index r = 0;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const Eigen::MatrixXd& z = sequences[s];
    for (Eigen::Index t = order; t < z.rows(); ++t, ++r) {
      out.visible.row(r) = z.row(t);
      historyRow(z, t, order, out.history.row(r).transpose());
      out.sequence.push_back(static_cast<int>(s));
      out.frame.push_back(static_cast<int>(t));
    }
  }
  return out;
}

CrbmFrames crbmUsableFrames(const Crbm& crbm, const std::vector<Sequence>& sequences) {
  return usableFrames(normaliseSequences(crbm, sequences), crbm.order);
}

void crbmDynamicBiases(const Crbm& crbm, const Eigen::MatrixXd& history,
                       Eigen::MatrixXd& visibleBias, Eigen::MatrixXd& hiddenBias) {
  if (history.cols() != crbm.historyLength())
    throw std::invalid_argument("history rows have " + std::to_string(history.cols()) +
                                " entries, expected " + std::to_string(crbm.historyLength()));
  visibleBias.noalias() = history * crbm.A;
  visibleBias.rowwise() += crbm.b.transpose();
  hiddenBias.noalias() = history * crbm.B;
  hiddenBias.rowwise() += crbm.c.transpose();
}

Eigen::VectorXd crbmFreeEnergy(const Crbm& crbm, const Eigen::MatrixXd& visible,
                               const Eigen::MatrixXd& visibleBias,
                               const Eigen::MatrixXd& hiddenBias) {
  Eigen::MatrixXd pre = visible * crbm.W + hiddenBias;
  Eigen::VectorXd f = -softplus(pre).rowwise().sum();
  if (crbm.visible == VisibleUnits::Gaussian) {
    f += 0.5 * (visible - visibleBias).rowwise().squaredNorm();
  } else {
    f -= visible.cwiseProduct(visibleBias).rowwise().sum();
  }
  return f;
}

Rbm conditionedRbm(const Crbm& crbm, const Eigen::VectorXd& historyRow) {
  if (historyRow.size() != crbm.historyLength())
    throw std::invalid_argument("history row has " + std::to_string(historyRow.size()) +
                                " entries, expected " + std::to_string(crbm.historyLength()));
  Rbm rbm;
  rbm.visible = crbm.visible;
  rbm.W = crbm.W;
  rbm.b = crbm.b + crbm.A.transpose() * historyRow;
  rbm.c = crbm.c + crbm.B.transpose() * historyRow;
  return rbm;
}

// ---- training ------------------------------------------------------------------------------

TrainingReport trainCrbmModelSpace(Crbm& crbm, const std::vector<Eigen::MatrixXd>& training,
                                   const CdTrainingOptions& options, ProgressObserver* observer,
                                   const std::vector<Eigen::MatrixXd>* heldOut) {
  options.validate();
  crbm.validate();
  for (std::size_t s = 0; s < training.size(); ++s) {
    if (training[s].cols() != crbm.visibleCount())
      throw std::invalid_argument(
          "training sequence " + std::to_string(s) + " has " + std::to_string(training[s].cols()) +
          " model dimensions, expected " + std::to_string(crbm.visibleCount()));
    if (!training[s].allFinite())
      throw std::invalid_argument("training sequence " + std::to_string(s) +
                                  " contains NaN or infinite values");
  }
  const CrbmFrames frames = usableFrames(training, crbm.order);
  const RowMatrix allV = frames.visible, allP = frames.history;  // row-major: contiguous gathers
  const int n = static_cast<int>(allV.rows());
  const int batch = std::min(options.batchSize, n);
  const int batches = n / batch;
  const int D = crbm.visibleCount(), H = crbm.hiddenCount(), P = crbm.historyLength();
  const bool persistent = options.method != CdMethod::Cd;
  const bool fast = options.method == CdMethod::FastPersistent;

  // Monitoring subsets (evenly spaced, fixed).
  auto monitorSubset = [&](const CrbmFrames& f) {
    const Eigen::Index total = f.visible.rows();
    const Eigen::Index m = std::min<Eigen::Index>(total, options.monitorFrames);
    CrbmFrames out;
    out.visible.resize(m, f.visible.cols());
    out.history.resize(m, f.history.cols());
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index j = i * total / m;
      out.visible.row(i) = f.visible.row(j);
      out.history.row(i) = f.history.row(j);
    }
    return out;
  };
  const CrbmFrames trainMonitor = monitorSubset(frames);
  CrbmFrames heldOutMonitor;
  if (heldOut != nullptr) heldOutMonitor = monitorSubset(usableFrames(*heldOut, crbm.order));
  if (heldOut != nullptr && heldOutMonitor.visible.cols() != D)
    throw std::invalid_argument("held-out sequences have " +
                                std::to_string(heldOutMonitor.visible.cols()) +
                                " model dimensions, expected " + std::to_string(D));
  auto meanFreeEnergy = [&](const CrbmFrames& f) {
    Eigen::MatrixXd vb, hb;
    crbmDynamicBiases(crbm, f.history, vb, hb);
    return crbmFreeEnergy(crbm, f.visible, vb, hb).mean();
  };

  std::mt19937_64 rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  // All work matrices are sized once; the loop below only reuses them.
  Eigen::MatrixXd V(batch, D), Pm(batch, P), VB(batch, D), HB(batch, H), dV(batch, D), dH(batch, H);
  Eigen::MatrixXd gW(D, H), gA(P, D), gB(P, H), negW(D, H);
  Eigen::MatrixXd incW = Eigen::MatrixXd::Zero(D, H), incA = Eigen::MatrixXd::Zero(P, D),
                  incB = Eigen::MatrixXd::Zero(P, H), fastW = Eigen::MatrixXd::Zero(D, H);
  Eigen::VectorXd incb = Eigen::VectorXd::Zero(D), incc = Eigen::VectorXd::Zero(H);
  RowMatrix chains;
  Eigen::MatrixXd chainBatch(persistent ? batch : 0, D);
  if (persistent) chains = allV;  // one chain per usable frame, started at the data
  ContrastiveDivergence cd;
  TrainingReport report;

  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    const double lr = options.learningRateAt(crbm.trainedEpochs);
    const double lrAr = lr * options.autoregressiveLearningRateScale;
    const double momentum = options.momentumAt(crbm.trainedEpochs);
    const double scale = lr / batch, scaleAr = lrAr / batch;
    double reconstruction = 0.0;
    for (int bi = 0; bi < batches; ++bi) {
      if (observer != nullptr && observer->cancelRequested()) {
        report.cancelled = true;
        return report;
      }
      const int* idx = order.data() + static_cast<std::ptrdiff_t>(bi) * batch;
      for (int r = 0; r < batch; ++r) {
        V.row(r) = allV.row(idx[r]);
        Pm.row(r) = allP.row(idx[r]);
      }
      VB.noalias() = Pm * crbm.A;
      VB.rowwise() += crbm.b.transpose();
      HB.noalias() = Pm * crbm.B;
      HB.rowwise() += crbm.c.transpose();
      if (fast) negW = crbm.W + fastW;
      if (persistent)
        for (int r = 0; r < batch; ++r) chainBatch.row(r) = chains.row(idx[r]);
      cd.run(crbm.visible, crbm.W, fast ? negW : crbm.W, V, VB, HB, options.cdSteps,
             persistent ? &chainBatch : nullptr, rng, options.sampleVisibles);
      if (persistent)
        for (int r = 0; r < batch; ++r) chains.row(idx[r]) = chainBatch.row(r);
      reconstruction += cd.reconstructionError();

      dV = V - cd.negativeVisible();
      dH = cd.positiveHidden() - cd.negativeHidden();
      gW.noalias() = V.transpose() * cd.positiveHidden();
      gW.noalias() -= cd.negativeVisible().transpose() * cd.negativeHidden();
      gA.noalias() = Pm.transpose() * dV;
      gB.noalias() = Pm.transpose() * dH;
      // Fused momentum + decay + step: one pass over each parameter.
      incW = momentum * incW + scale * gW - (lr * options.weightDecay) * crbm.W;
      crbm.W += incW;
      incA = momentum * incA + scaleAr * gA - (lrAr * options.weightDecay) * crbm.A;
      crbm.A += incA;
      incB = momentum * incB + scaleAr * gB - (lrAr * options.weightDecay) * crbm.B;
      crbm.B += incB;
      incb = momentum * incb + scale * dV.colwise().sum().transpose();
      crbm.b += incb;
      incc = momentum * incc + scale * dH.colwise().sum().transpose();
      crbm.c += incc;
      if (fast) fastW = options.fastWeightDecay * fastW + (options.fastLearningRate / batch) * gW;
    }
    ++crbm.trainedEpochs;
    if (!crbm.W.allFinite() || !crbm.A.allFinite() || !crbm.B.allFinite())
      throw std::runtime_error("CRBM training diverged at epoch " + std::to_string(epoch + 1) +
                               " (learning rate " + formatNumber(lr) + " too large?)");
    TrainingEpoch row;
    row.epoch = epoch + 1;
    row.reconstructionError = reconstruction / batches;
    row.trainFreeEnergy = meanFreeEnergy(trainMonitor);
    row.heldOutFreeEnergy = std::numeric_limits<double>::quiet_NaN();
    row.freeEnergyGap = std::numeric_limits<double>::quiet_NaN();
    if (heldOut != nullptr) {
      row.heldOutFreeEnergy = meanFreeEnergy(heldOutMonitor);
      row.freeEnergyGap = row.heldOutFreeEnergy - row.trainFreeEnergy;
    }
    report.epochs.push_back(row);
    reportTrainingEpoch(observer, row, options.epochs, heldOut != nullptr);
  }
  crbm.training = options;
  return report;
}

TrainingReport trainCrbm(Crbm& crbm, const std::vector<Sequence>& training,
                         const CdTrainingOptions& options, ProgressObserver* observer,
                         const std::vector<Sequence>* heldOut) {
  crbm.validate();
  if (training.empty()) throw std::invalid_argument("no training sequences");
  const std::vector<Eigen::MatrixXd> z = normaliseSequences(crbm, training);
  if (heldOut == nullptr) return trainCrbmModelSpace(crbm, z, options, observer, nullptr);
  const std::vector<Eigen::MatrixXd> zHeld = normaliseSequences(crbm, *heldOut);
  return trainCrbmModelSpace(crbm, z, options, observer, &zHeld);
}

// ---- generation ----------------------------------------------------------------------------

void CrbmGenerationOptions::validate() const {
  if (gibbsSteps < 1)
    throw std::invalid_argument("Gibbs steps per frame must be >= 1, got " +
                                std::to_string(gibbsSteps));
  if (!(initialNoise >= 0.0) || !std::isfinite(initialNoise))
    throw std::invalid_argument("initial noise must be finite and >= 0, got " +
                                formatNumber(initialNoise));
}

namespace {

// generateCrbmModelSpace with a hook on each new model-space frame before it joins the history.
Eigen::MatrixXd generateWithCorrection(const Crbm& crbm, const Eigen::MatrixXd& seedModelFrames,
                                       int count, const CrbmGenerationOptions& options,
                                       ProgressObserver* observer,
                                       const FrameCorrection& correctModelFrame,
                                       Eigen::MatrixXd* means = nullptr) {
  crbm.validate();
  options.validate();
  if (count < 0)
    throw std::invalid_argument("frame count must be >= 0, got " + std::to_string(count));
  if (seedModelFrames.rows() < crbm.order || seedModelFrames.cols() != crbm.visibleCount())
    throw std::invalid_argument("seed must have at least " + std::to_string(crbm.order) +
                                " frames of " + std::to_string(crbm.visibleCount()) +
                                " model dimensions, got " +
                                sizeText(seedModelFrames.rows(), seedModelFrames.cols()));
  if (!seedModelFrames.allFinite())
    throw std::invalid_argument("seed frames contain NaN or infinite values");
  const int n = crbm.order, D = crbm.visibleCount();
  std::mt19937_64 rng(options.seed);
  Eigen::MatrixXd z(n + count, D);
  z.topRows(n) = seedModelFrames.bottomRows(n);
  Eigen::MatrixXd p(1, crbm.historyLength()), vb(1, D), hb(1, crbm.hiddenCount()), v(1, D), h, hs,
      vs, noise(1, D);
  // Binary visibles (layer 2 of a conditional DBN: layer 1's hidden units) are drawn, as the
  // states they were trained on: their means drift to a fixed point within a second.
  const bool binary = crbm.visible == VisibleUnits::Binary;
  if (means != nullptr) means->resize(count, D);
  for (int t = n; t < n + count; ++t) {
    if (observer != nullptr && (t - n) % 64 == 0) {
      if (observer->cancelRequested()) {
        if (means != nullptr) means->conservativeResize(t - n, D);
        return z.middleRows(n, t - n);
      }
      observer->progress(static_cast<double>(t - n) / std::max(1, count), "generating frames");
    }
    historyRow(z, t, n, p.row(0).transpose());
    crbmDynamicBiases(crbm, p, vb, hb);
    fillNormal(noise, rng);
    v = z.row(t - 1) + options.initialNoise * noise;
    for (int s = 0; s < options.gibbsSteps; ++s) {
      hiddenFromVisible(crbm, v, hb, h);
      sampleBernoulli(h, hs, rng);
      visibleFromHidden(crbm, hs, vb, v);
      if (binary) {
        sampleBernoulli(v, vs, rng);
        v = vs;
      }
    }
    hiddenFromVisible(crbm, v, hb, h);
    visibleFromHidden(crbm, h, vb, v);  // final mean-field visible
    if (means != nullptr) means->row(t - n) = v.row(0);
    if (binary) {
      sampleBernoulli(v, vs, rng);
      v = vs;
    }
    if (correctModelFrame) correctModelFrame(v.row(0));
    z.row(t) = v;
  }
  return z.bottomRows(count);
}

}  // namespace

Eigen::MatrixXd generateCrbmModelSpace(const Crbm& crbm, const Eigen::MatrixXd& seedModelFrames,
                                       int count, const CrbmGenerationOptions& options,
                                       ProgressObserver* observer, Eigen::MatrixXd* means) {
  return generateWithCorrection(crbm, seedModelFrames, count, options, observer, {}, means);
}

FrameCorrection inputUnitsCorrection(const CrbmNormalisation& normalisation,
                                     const FrameCorrection& correctFrame) {
  if (!correctFrame) return {};
  return [&normalisation, &correctFrame](FrameRef modelFrame) {
    Eigen::MatrixXd input = normalisation.denormalise(modelFrame);
    correctFrame(input.row(0));
    modelFrame = normalisation.normalise(input).row(0);
  };
}

Eigen::MatrixXd generateCrbm(const Crbm& crbm, const Eigen::MatrixXd& seedFrames, int count,
                             const CrbmGenerationOptions& options, ProgressObserver* observer) {
  crbm.validate();
  if (seedFrames.cols() != crbm.inputDimension())
    throw std::invalid_argument("seed frames have " + std::to_string(seedFrames.cols()) +
                                " channels, the model expects " +
                                std::to_string(crbm.inputDimension()));
  const Eigen::MatrixXd z = generateWithCorrection(
      crbm, crbm.normalisation.normalise(seedFrames), count, options, observer,
      inputUnitsCorrection(crbm.normalisation, options.correctFrame));
  return crbm.normalisation.denormalise(z);
}

// ---- missing data --------------------------------------------------------------------------

void CrbmReconstructionOptions::validate() const {
  if (iterations < 1)
    throw std::invalid_argument("reconstruction iterations must be >= 1, got " +
                                std::to_string(iterations));
}

Eigen::MatrixXd reconstructMissingCrbm(const Crbm& crbm, const Eigen::MatrixXd& frames,
                                       const CrbmReconstructionOptions& options) {
  crbm.validate();
  options.validate();
  if (frames.cols() != crbm.inputDimension())
    throw std::invalid_argument("frames have " + std::to_string(frames.cols()) +
                                " channels, the model expects " +
                                std::to_string(crbm.inputDimension()));
  if ((frames.array().isInf()).any())
    throw std::invalid_argument("frames contain infinite values (use NaN for missing)");
  const int n = crbm.order, D = crbm.visibleCount();
  Eigen::MatrixXd z = crbm.normalisation.normalise(frames);  // NaN stays NaN
  const Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> missing = z.array().isNaN();
  std::mt19937_64 rng(options.seed);
  Eigen::MatrixXd p(1, crbm.historyLength()), vb(1, D), hb(1, crbm.hiddenCount()), v(1, D),
      vm(1, D), h, hs;
  for (Eigen::Index t = 0; t < z.rows(); ++t) {
    if (!missing.row(t).any()) continue;
    if (t < n) {
      for (int d = 0; d < D; ++d)
        if (missing(t, d)) z(t, d) = 0.0;  // the training mean
      continue;
    }
    historyRow(z, t, n, p.row(0).transpose());
    crbmDynamicBiases(crbm, p, vb, hb);
    v = z.row(t);
    for (int d = 0; d < D; ++d)
      if (missing(t, d)) v(0, d) = z(t - 1, d);
    for (int it = 0; it < options.iterations; ++it) {
      hiddenFromVisible(crbm, v, hb, h);
      const bool last = it + 1 == options.iterations;
      if (!options.meanField && !last) {
        sampleBernoulli(h, hs, rng);
        visibleFromHidden(crbm, hs, vb, vm);
      } else {
        visibleFromHidden(crbm, h, vb, vm);
      }
      for (int d = 0; d < D; ++d)
        if (missing(t, d)) v(0, d) = vm(0, d);  // observed entries stay clamped
    }
    z.row(t) = v;
  }
  Eigen::MatrixXd out = crbm.normalisation.denormalise(z);
  for (Eigen::Index i = 0; i < frames.rows(); ++i)
    for (Eigen::Index j = 0; j < frames.cols(); ++j)
      if (!std::isnan(frames(i, j))) out(i, j) = frames(i, j);  // exact observed values
  return out;
}

// ---- prediction ----------------------------------------------------------------------------

Eigen::MatrixXd LinearArModel::predict(const Eigen::MatrixXd& history) const {
  const Eigen::Index P = coefficients.rows() - 1;
  if (history.cols() != P)
    throw std::invalid_argument("AR history has " + std::to_string(history.cols()) +
                                " entries, expected " + std::to_string(P));
  Eigen::MatrixXd out = history * coefficients.topRows(P);
  out.rowwise() += coefficients.row(P);
  return out;
}

LinearArModel fitLinearAr(const std::vector<Eigen::MatrixXd>& sequences, int order, double ridge) {
  if (!(ridge >= 0.0) || !std::isfinite(ridge))
    throw std::invalid_argument("AR ridge must be >= 0, got " + formatNumber(ridge));
  const CrbmFrames f = usableFrames(sequences, order);
  const Eigen::Index N = f.visible.rows(), P = f.history.cols();
  Eigen::MatrixXd X(N, P + 1);
  X << f.history, Eigen::VectorXd::Ones(N);
  Eigen::MatrixXd G = X.transpose() * X;
  G.diagonal().array() += ridge * std::max(1.0, G.diagonal().mean());
  LinearArModel model;
  model.order = order;
  model.coefficients = G.ldlt().solve(X.transpose() * f.visible);
  return model;
}

PredictionErrors crbmPredictionErrors(const Crbm& crbm, const std::vector<Sequence>& training,
                                      const std::vector<Sequence>& test, int steps,
                                      const CrbmGenerationOptions& options) {
  crbm.validate();
  options.validate();
  if (steps < 1)
    throw std::invalid_argument("prediction steps must be >= 1, got " + std::to_string(steps));
  const int n = crbm.order, D = crbm.visibleCount();
  const LinearArModel ar = fitLinearAr(normaliseSequences(crbm, training), n);
  const std::vector<Eigen::MatrixXd> zs = normaliseSequences(crbm, test);
  // Start positions t: history t-n..t-1, targets t..t+steps-1.
  std::vector<std::pair<int, int>> starts;
  for (std::size_t s = 0; s < zs.size(); ++s)
    for (Eigen::Index t = n; t + steps <= zs[s].rows(); ++t)
      starts.emplace_back(static_cast<int>(s), static_cast<int>(t));
  if (starts.empty())
    throw std::invalid_argument("no test sequence has " + std::to_string(n) +
                                " history frames plus " + std::to_string(steps) + " frames ahead");
  const Eigen::Index M = static_cast<Eigen::Index>(starts.size());
  Eigen::MatrixXd hist(M, crbm.historyLength()), last(M, D);
  for (Eigen::Index m = 0; m < M; ++m) {
    const auto& [s, t] = starts[static_cast<std::size_t>(m)];
    historyRow(zs[static_cast<std::size_t>(s)], t, n, hist.row(m).transpose());
    last.row(m) = zs[static_cast<std::size_t>(s)].row(t - 1);
  }
  auto truthAt = [&](int step) {
    Eigen::MatrixXd y(M, D);
    for (Eigen::Index m = 0; m < M; ++m) {
      const auto& [s, t] = starts[static_cast<std::size_t>(m)];
      y.row(m) = zs[static_cast<std::size_t>(s)].row(t + step);
    }
    return y;
  };
  auto shift = [&](Eigen::MatrixXd& h, const Eigen::MatrixXd& v) {
    if (n > 1) h.rightCols((n - 1) * D) = h.leftCols((n - 1) * D).eval();
    h.leftCols(D) = v;
  };
  PredictionErrors out;
  out.positions = static_cast<int>(M);
  Eigen::MatrixXd histC = hist, histAr = hist, v = last, vb, hb, hProb;
  const double denom = static_cast<double>(M) * D;
  for (int s = 0; s < steps; ++s) {
    const Eigen::MatrixXd y = truthAt(s);
    crbmDynamicBiases(crbm, histC, vb, hb);
    for (int it = 0; it < options.gibbsSteps; ++it) {
      hiddenFromVisible(crbm, v, hb, hProb);
      visibleFromHidden(crbm, hProb, vb, v);
    }
    out.crbm.push_back((v - y).squaredNorm() / denom);
    shift(histC, v);
    out.repeatLast.push_back((last - y).squaredNorm() / denom);
    const Eigen::MatrixXd a = ar.predict(histAr);
    out.linearAr.push_back((a - y).squaredNorm() / denom);
    shift(histAr, a);
  }
  return out;
}

}  // namespace motionlab
