// Restricted Boltzmann machines: training, free energy, exact log Z for small ones (see rbm.h).
#include "core/rbm/rbm.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "core/numerics/progress.h"

namespace motionlab {

namespace {

constexpr double kLog2Pi = 1.8378770664093454836;

std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

void requireFinite(const Eigen::MatrixXd& m, const std::string& what) {
  if (!m.allFinite()) throw std::invalid_argument(what + " contains NaN or infinite values");
}

// In place: x <- 1 / (1 + exp(-x)); exp overflow gives 0, which is the right limit.
template <typename Derived>
void sigmoidInPlace(Eigen::MatrixBase<Derived>& x) {
  x.array() = (1.0 + (-x.array()).exp()).inverse();
}

void fillUniform(Eigen::MatrixXd& u, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double* p = u.data();
  const Eigen::Index n = u.size();
  for (Eigen::Index i = 0; i < n; ++i) p[i] = uniform(rng);
}

void fillNormal(Eigen::MatrixXd& u, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  double* p = u.data();
  const Eigen::Index n = u.size();
  for (Eigen::Index i = 0; i < n; ++i) p[i] = normal(rng);
}

// Calls visit(states) with consecutive blocks of all 2^n binary vectors (one per row).
void forEachBinaryState(int n, const std::function<void(const Eigen::MatrixXd&)>& visit) {
  const std::uint64_t total = std::uint64_t{1} << n;
  const std::uint64_t block = std::min<std::uint64_t>(total, 2048);
  Eigen::MatrixXd states(static_cast<Eigen::Index>(block), n);
  for (std::uint64_t start = 0; start < total; start += block) {
    for (std::uint64_t r = 0; r < block; ++r) {
      const std::uint64_t code = start + r;
      for (int j = 0; j < n; ++j)
        states(static_cast<Eigen::Index>(r), j) = static_cast<double>((code >> j) & 1U);
    }
    visit(states);
  }
}

// Running log-sum-exp accumulator.
struct LogSum {
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0.0;  // sum of exp(x - max)
  void add(const Eigen::VectorXd& x) {
    const double m = x.maxCoeff();
    if (m > max) {
      sum *= std::exp(max - m);
      max = m;
    }
    sum += (x.array() - max).exp().sum();
  }
  double value() const { return max + std::log(sum); }
};

void checkEnumerable(int units, const char* layer) {
  if (units > kMaxEnumeratedUnits)
    throw std::invalid_argument(std::string("exact enumeration needs at most ") +
                                std::to_string(kMaxEnumeratedUnits) + " " + layer + " units, got " +
                                std::to_string(units));
}

// Unnormalised log-probabilities of hidden states (rows of h) with the visibles summed or
// integrated out.
Eigen::VectorXd hiddenMarginalLog(const Rbm& rbm, const Eigen::MatrixXd& h) {
  Eigen::MatrixXd wh = h * rbm.W.transpose();  // states x D
  Eigen::VectorXd result = h * rbm.c;
  if (rbm.visible == VisibleUnits::Binary) {
    wh.rowwise() += rbm.b.transpose();
    result += softplus(wh).rowwise().sum();
  } else {
    result += wh * rbm.b + 0.5 * wh.rowwise().squaredNorm();
    result.array() += 0.5 * rbm.visibleCount() * kLog2Pi;
  }
  return result;
}

}  // namespace

void reportTrainingEpoch(ProgressObserver* observer, const TrainingEpoch& row, int epochs,
                         bool heldOut) {
  if (observer == nullptr) return;
  std::string message = "epoch " + std::to_string(row.epoch) + "/" + std::to_string(epochs) +
                        ": reconstruction " + formatNumber(row.reconstructionError);
  if (heldOut) message += ", free-energy gap " + formatNumber(row.freeEnergyGap);
  observer->progress(static_cast<double>(row.epoch) / epochs, message);
}

// ---- names ---------------------------------------------------------------------------------

std::string toString(VisibleUnits units) {
  return units == VisibleUnits::Binary ? "binary" : "gaussian";
}
std::string toString(CdMethod method) {
  switch (method) {
    case CdMethod::Cd:
      return "cd";
    case CdMethod::Persistent:
      return "pcd";
    case CdMethod::FastPersistent:
      return "fpcd";
  }
  return "cd";
}
std::string toString(LearningRateSchedule schedule) {
  switch (schedule) {
    case LearningRateSchedule::Constant:
      return "constant";
    case LearningRateSchedule::InverseTime:
      return "inverse-time";
    case LearningRateSchedule::Exponential:
      return "exponential";
  }
  return "constant";
}
VisibleUnits visibleUnitsFromString(const std::string& text) {
  if (text == "binary") return VisibleUnits::Binary;
  if (text == "gaussian") return VisibleUnits::Gaussian;
  throw std::invalid_argument("unknown visible unit type '" + text +
                              "' (expected binary or gaussian)");
}
CdMethod cdMethodFromString(const std::string& text) {
  if (text == "cd") return CdMethod::Cd;
  if (text == "pcd") return CdMethod::Persistent;
  if (text == "fpcd") return CdMethod::FastPersistent;
  throw std::invalid_argument("unknown training method '" + text + "' (expected cd, pcd or fpcd)");
}
LearningRateSchedule learningRateScheduleFromString(const std::string& text) {
  if (text == "constant") return LearningRateSchedule::Constant;
  if (text == "inverse-time") return LearningRateSchedule::InverseTime;
  if (text == "exponential") return LearningRateSchedule::Exponential;
  throw std::invalid_argument("unknown learning-rate schedule '" + text +
                              "' (expected constant, inverse-time or exponential)");
}

// ---- model ---------------------------------------------------------------------------------

void Rbm::validate() const {
  if (W.rows() < 1 || W.cols() < 1)
    throw std::invalid_argument("RBM weight matrix is empty (" + std::to_string(W.rows()) + " x " +
                                std::to_string(W.cols()) + ")");
  if (b.size() != W.rows())
    throw std::invalid_argument("RBM visible bias has " + std::to_string(b.size()) +
                                " entries, expected " + std::to_string(W.rows()));
  if (c.size() != W.cols())
    throw std::invalid_argument("RBM hidden bias has " + std::to_string(c.size()) +
                                " entries, expected " + std::to_string(W.cols()));
  requireFinite(W, "RBM weights");
  requireFinite(b, "RBM visible bias");
  requireFinite(c, "RBM hidden bias");
}

Rbm randomRbm(VisibleUnits visible, int visibleCount, int hiddenCount, double weightStd,
              std::uint64_t seed) {
  if (visibleCount < 1)
    throw std::invalid_argument("visible unit count must be >= 1, got " +
                                std::to_string(visibleCount));
  if (hiddenCount < 1)
    throw std::invalid_argument("hidden unit count must be >= 1, got " +
                                std::to_string(hiddenCount));
  if (!(weightStd >= 0.0) || !std::isfinite(weightStd))
    throw std::invalid_argument("initial weight std must be finite and >= 0, got " +
                                formatNumber(weightStd));
  Rbm rbm;
  rbm.visible = visible;
  std::mt19937_64 rng(seed);
  rbm.W.resize(visibleCount, hiddenCount);
  fillNormal(rbm.W, rng);
  rbm.W *= weightStd;
  rbm.b = Eigen::VectorXd::Zero(visibleCount);
  rbm.c = Eigen::VectorXd::Zero(hiddenCount);
  return rbm;
}

Eigen::MatrixXd softplus(const Eigen::MatrixXd& x) {
  // max(x, 0) + log1p(exp(-|x|)): no overflow for large |x|.
  return (x.array().max(0.0) + (-x.array().abs()).exp().log1p()).matrix();
}

double logSumExp(const Eigen::VectorXd& x) {
  if (x.size() == 0) return -std::numeric_limits<double>::infinity();
  const double m = x.maxCoeff();
  if (!std::isfinite(m)) return m;
  return m + std::log((x.array() - m).exp().sum());
}

Eigen::MatrixXd hiddenProbabilities(const Rbm& rbm, const Eigen::MatrixXd& v) {
  Eigen::MatrixXd p = v * rbm.W;
  p.rowwise() += rbm.c.transpose();
  sigmoidInPlace(p);
  return p;
}

Eigen::MatrixXd visibleMean(const Rbm& rbm, const Eigen::MatrixXd& h) {
  Eigen::MatrixXd m = h * rbm.W.transpose();
  m.rowwise() += rbm.b.transpose();
  if (rbm.visible == VisibleUnits::Binary) sigmoidInPlace(m);
  return m;
}

Eigen::VectorXd freeEnergy(const Rbm& rbm, const Eigen::MatrixXd& v) {
  Eigen::MatrixXd pre = v * rbm.W;
  pre.rowwise() += rbm.c.transpose();
  Eigen::VectorXd f = -softplus(pre).rowwise().sum();
  if (rbm.visible == VisibleUnits::Binary) {
    f -= v * rbm.b;
  } else {
    f += 0.5 * (v.rowwise() - rbm.b.transpose()).rowwise().squaredNorm();
  }
  return f;
}

double exactLogPartition(const Rbm& rbm) {
  rbm.validate();
  LogSum total;
  if (rbm.visible == VisibleUnits::Gaussian || rbm.hiddenCount() <= rbm.visibleCount()) {
    checkEnumerable(rbm.hiddenCount(), "hidden");
    forEachBinaryState(rbm.hiddenCount(),
                       [&](const Eigen::MatrixXd& h) { total.add(hiddenMarginalLog(rbm, h)); });
  } else {
    checkEnumerable(rbm.visibleCount(), "visible");
    forEachBinaryState(rbm.visibleCount(),
                       [&](const Eigen::MatrixXd& v) { total.add(-freeEnergy(rbm, v)); });
  }
  return total.value();
}

Eigen::VectorXd exactLogLikelihood(const Rbm& rbm, const Eigen::MatrixXd& v) {
  const double logZ = exactLogPartition(rbm);
  if (v.cols() != rbm.visibleCount())
    throw std::invalid_argument("data have " + std::to_string(v.cols()) + " columns, the RBM has " +
                                std::to_string(rbm.visibleCount()) + " visible units");
  return (-freeEnergy(rbm, v)).array() - logZ;
}

RbmGradient exactLogLikelihoodGradient(const Rbm& rbm, const Eigen::MatrixXd& data) {
  rbm.validate();
  if (rbm.visible != VisibleUnits::Binary)
    throw std::invalid_argument(
        "exact log-likelihood gradient is implemented for binary RBMs only");
  if (data.rows() < 1 || data.cols() != rbm.visibleCount())
    throw std::invalid_argument("gradient data must have >= 1 row and " +
                                std::to_string(rbm.visibleCount()) + " columns, got " +
                                std::to_string(data.rows()) + " x " + std::to_string(data.cols()));
  const double logZ = exactLogPartition(rbm);
  const double n = static_cast<double>(data.rows());
  const Eigen::MatrixXd hData = hiddenProbabilities(rbm, data);
  RbmGradient g;
  g.W = data.transpose() * hData / n;
  g.b = data.colwise().mean().transpose();
  g.c = hData.colwise().mean().transpose();
  // Model expectations, enumerating the smaller layer.
  Eigen::MatrixXd mW = Eigen::MatrixXd::Zero(rbm.visibleCount(), rbm.hiddenCount());
  Eigen::VectorXd mb = Eigen::VectorXd::Zero(rbm.visibleCount());
  Eigen::VectorXd mc = Eigen::VectorXd::Zero(rbm.hiddenCount());
  if (rbm.hiddenCount() <= rbm.visibleCount()) {
    checkEnumerable(rbm.hiddenCount(), "hidden");
    forEachBinaryState(rbm.hiddenCount(), [&](const Eigen::MatrixXd& h) {
      const Eigen::VectorXd p = (hiddenMarginalLog(rbm, h).array() - logZ).exp();
      const Eigen::MatrixXd ev = visibleMean(rbm, h);
      mW += ev.transpose() * p.asDiagonal() * h;
      mb += ev.transpose() * p;
      mc += h.transpose() * p;
    });
  } else {
    checkEnumerable(rbm.visibleCount(), "visible");
    forEachBinaryState(rbm.visibleCount(), [&](const Eigen::MatrixXd& v) {
      const Eigen::VectorXd p = ((-freeEnergy(rbm, v)).array() - logZ).exp();
      const Eigen::MatrixXd eh = hiddenProbabilities(rbm, v);
      mW += v.transpose() * p.asDiagonal() * eh;
      mb += v.transpose() * p;
      mc += eh.transpose() * p;
    });
  }
  g.W -= mW;
  g.b -= mb;
  g.c -= mc;
  return g;
}

// ---- contrastive divergence ----------------------------------------------------------------

void ContrastiveDivergence::run(VisibleUnits units, const Eigen::MatrixXd& W,
                                const Eigen::MatrixXd& negativeWeights, const Eigen::MatrixXd& v,
                                const Eigen::MatrixXd& visibleBias,
                                const Eigen::MatrixXd& hiddenBias, int k, Eigen::MatrixXd* chain,
                                std::mt19937_64& rng, bool sampleVisibles) {
  const bool binary = units == VisibleUnits::Binary;
  // Positive phase (probabilities) and one Bernoulli sample of it.
  pre_.noalias() = v * W;
  hPos_.noalias() = pre_ + hiddenBias;
  sigmoidInPlace(hPos_);
  uniform_.resize(hPos_.rows(), hPos_.cols());
  fillUniform(uniform_, rng);
  hSample_ = (uniform_.array() < hPos_.array()).cast<double>().matrix();

  // One-step mean-field reconstruction of the data: the monitored error (and, for CD, the
  // first step of the chain).
  vNeg_.noalias() = hSample_ * W.transpose();
  vNeg_ += visibleBias;
  if (binary) sigmoidInPlace(vNeg_);
  reconstructionError_ = (v - vNeg_).squaredNorm() / static_cast<double>(v.rows());

  auto sampleVisible = [&](Eigen::MatrixXd& target) {
    noiseV_.resize(vNeg_.rows(), vNeg_.cols());  // no-op after the first call
    if (binary) {
      fillUniform(noiseV_, rng);
      target = (noiseV_.array() < vNeg_.array()).cast<double>().matrix();
    } else {
      fillNormal(noiseV_, rng);
      target = vNeg_ + noiseV_;
    }
  };
  if (chain == nullptr) {
    // CD-k: chains start at the data; by default visibles are means (MODELS.md: the
    // reconstruction uses the mean visible, no noise).
    if (sampleVisibles) sampleVisible(vNeg_);
    for (int step = 1; step < k; ++step) {
      pre_.noalias() = vNeg_ * negativeWeights;
      pre_ += hiddenBias;
      sigmoidInPlace(pre_);
      fillUniform(uniform_, rng);
      hSample_ = (uniform_.array() < pre_.array()).cast<double>().matrix();
      vNeg_.noalias() = hSample_ * negativeWeights.transpose();
      vNeg_ += visibleBias;
      if (binary) sigmoidInPlace(vNeg_);
      if (sampleVisibles) sampleVisible(vNeg_);
    }
  } else {
    // Persistent chains must stay proper samples of the model: sampled visibles.
    for (int step = 0; step < k; ++step) {
      pre_.noalias() = *chain * negativeWeights;
      pre_ += hiddenBias;
      sigmoidInPlace(pre_);
      fillUniform(uniform_, rng);
      hSample_ = (uniform_.array() < pre_.array()).cast<double>().matrix();
      vNeg_.noalias() = hSample_ * negativeWeights.transpose();
      vNeg_ += visibleBias;
      if (binary) sigmoidInPlace(vNeg_);
      sampleVisible(*chain);
    }
    vNeg_ = *chain;
  }
  // Negative statistics under the regular weights (FPCD's fast weights only drive the chain).
  pre_.noalias() = vNeg_ * W;
  hNeg_.noalias() = pre_ + hiddenBias;
  sigmoidInPlace(hNeg_);
}

RbmGradient cdGradient(const Rbm& rbm, const Eigen::MatrixXd& data, int k, std::mt19937_64& rng,
                       bool sampleVisibles) {
  rbm.validate();
  if (k < 1) throw std::invalid_argument("CD steps must be >= 1, got " + std::to_string(k));
  if (data.rows() < 1 || data.cols() != rbm.visibleCount())
    throw std::invalid_argument("gradient data must have >= 1 row and " +
                                std::to_string(rbm.visibleCount()) + " columns, got " +
                                std::to_string(data.rows()) + " x " + std::to_string(data.cols()));
  const Eigen::MatrixXd vb = rbm.b.transpose().replicate(data.rows(), 1);
  const Eigen::MatrixXd hb = rbm.c.transpose().replicate(data.rows(), 1);
  ContrastiveDivergence cd;
  cd.run(rbm.visible, rbm.W, rbm.W, data, vb, hb, k, nullptr, rng, sampleVisibles);
  const double n = static_cast<double>(data.rows());
  RbmGradient g;
  g.W = (data.transpose() * cd.positiveHidden() -
         cd.negativeVisible().transpose() * cd.negativeHidden()) /
        n;
  g.b = (data - cd.negativeVisible()).colwise().mean().transpose();
  g.c = (cd.positiveHidden() - cd.negativeHidden()).colwise().mean().transpose();
  return g;
}

// ---- options -------------------------------------------------------------------------------

void CdTrainingOptions::validate() const {
  auto bad = [](const std::string& name, const std::string& value, const std::string& rule) {
    throw std::invalid_argument(name + " " + rule + ", got " + value);
  };
  auto finite = [](double x) { return std::isfinite(x); };
  if (cdSteps < 1) bad("CD steps", std::to_string(cdSteps), "must be >= 1");
  if (epochs < 1) bad("epochs", std::to_string(epochs), "must be >= 1");
  if (batchSize < 1) bad("batch size", std::to_string(batchSize), "must be >= 1");
  if (!(learningRate > 0.0) || !finite(learningRate))
    bad("learning rate", formatNumber(learningRate), "must be > 0");
  if (!(autoregressiveLearningRateScale >= 0.0) || !finite(autoregressiveLearningRateScale))
    bad("autoregressive learning-rate scale", formatNumber(autoregressiveLearningRateScale),
        "must be >= 0");
  if (schedule == LearningRateSchedule::InverseTime &&
      (!(learningRateDecay >= 0.0) || !finite(learningRateDecay)))
    bad("learning-rate decay", formatNumber(learningRateDecay),
        "must be >= 0 for the inverse-time schedule");
  if (schedule == LearningRateSchedule::Exponential &&
      !(learningRateDecay > 0.0 && learningRateDecay <= 1.0))
    bad("learning-rate decay", formatNumber(learningRateDecay),
        "must be in (0, 1] for the exponential schedule");
  if (!(initialMomentum >= 0.0 && initialMomentum < 1.0))
    bad("initial momentum", formatNumber(initialMomentum), "must be in [0, 1)");
  if (!(finalMomentum >= 0.0 && finalMomentum < 1.0))
    bad("final momentum", formatNumber(finalMomentum), "must be in [0, 1)");
  if (momentumSwitchEpoch < 0)
    bad("momentum switch epoch", std::to_string(momentumSwitchEpoch), "must be >= 0");
  if (!(weightDecay >= 0.0) || !finite(weightDecay))
    bad("weight decay", formatNumber(weightDecay), "must be >= 0");
  if (!(initialWeightStd >= 0.0) || !finite(initialWeightStd))
    bad("initial weight std", formatNumber(initialWeightStd), "must be >= 0");
  if (!(fastLearningRate >= 0.0) || !finite(fastLearningRate))
    bad("fast learning rate", formatNumber(fastLearningRate), "must be >= 0");
  if (!(fastWeightDecay >= 0.0 && fastWeightDecay <= 1.0))
    bad("fast weight decay", formatNumber(fastWeightDecay), "must be in [0, 1]");
  if (monitorFrames < 1) bad("monitor frames", std::to_string(monitorFrames), "must be >= 1");
}

double CdTrainingOptions::learningRateAt(int epoch) const {
  switch (schedule) {
    case LearningRateSchedule::Constant:
      return learningRate;
    case LearningRateSchedule::InverseTime:
      return learningRate / (1.0 + learningRateDecay * epoch);
    case LearningRateSchedule::Exponential:
      return learningRate * std::pow(learningRateDecay, epoch);
  }
  return learningRate;
}

double CdTrainingOptions::momentumAt(int epoch) const {
  return epoch < momentumSwitchEpoch ? initialMomentum : finalMomentum;
}

// ---- RBM training --------------------------------------------------------------------------

TrainingReport trainRbm(Rbm& rbm, const Eigen::MatrixXd& data, const CdTrainingOptions& options,
                        int hiddenCount, ProgressObserver* observer,
                        const Eigen::MatrixXd* heldOut) {
  options.validate();
  if (data.rows() < 1 || data.cols() < 1)
    throw std::invalid_argument("training data are empty (" + std::to_string(data.rows()) + " x " +
                                std::to_string(data.cols()) + ")");
  requireFinite(data, "training data");
  if (rbm.W.size() == 0) {
    rbm = randomRbm(rbm.visible, static_cast<int>(data.cols()), hiddenCount,
                    options.initialWeightStd, options.seed);
  }
  rbm.validate();
  if (data.cols() != rbm.visibleCount())
    throw std::invalid_argument("training data have " + std::to_string(data.cols()) +
                                " columns, the RBM has " + std::to_string(rbm.visibleCount()) +
                                " visible units");
  if (rbm.visible == VisibleUnits::Binary && (data.minCoeff() < 0.0 || data.maxCoeff() > 1.0))
    throw std::invalid_argument("binary RBM data must lie in [0, 1], found values in [" +
                                formatNumber(data.minCoeff()) + ", " +
                                formatNumber(data.maxCoeff()) + "]");
  if (heldOut != nullptr && (heldOut->cols() != data.cols() || heldOut->rows() < 1))
    throw std::invalid_argument(
        "held-out data must have >= 1 row and " + std::to_string(data.cols()) + " columns, got " +
        std::to_string(heldOut->rows()) + " x " + std::to_string(heldOut->cols()));

  std::mt19937_64 rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  const int n = static_cast<int>(data.rows());
  const int batch = std::min(options.batchSize, n);
  const int batches = n / batch;  // full batches only: fixed shapes, no re-allocation
  const int D = rbm.visibleCount(), H = rbm.hiddenCount();
  const bool persistent = options.method != CdMethod::Cd;

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Eigen::MatrixXd v(batch, D), incW = Eigen::MatrixXd::Zero(D, H),
                               fastW = Eigen::MatrixXd::Zero(D, H), gW(D, H), negW(D, H);
  Eigen::VectorXd incB = Eigen::VectorXd::Zero(D), incC = Eigen::VectorXd::Zero(H);
  Eigen::MatrixXd vb(batch, D), hb(batch, H), chain;
  if (persistent) {
    chain.resize(batch, D);
    std::uniform_int_distribution<int> pick(0, n - 1);
    for (int r = 0; r < batch; ++r) chain.row(r) = data.row(pick(rng));
  }
  // Fixed monitoring subsets.
  const Eigen::MatrixXd trainMonitor = data.topRows(std::min(n, options.monitorFrames));
  ContrastiveDivergence cd;
  TrainingReport report;

  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    const double lr = options.learningRateAt(epoch);
    const double momentum = options.momentumAt(epoch);
    double reconstruction = 0.0;
    for (int bi = 0; bi < batches; ++bi) {
      if (observer != nullptr && observer->cancelRequested()) {
        report.cancelled = true;
        return report;
      }
      for (int r = 0; r < batch; ++r)
        v.row(r) = data.row(order[static_cast<std::size_t>(bi * batch + r)]);
      vb.rowwise() = rbm.b.transpose();
      hb.rowwise() = rbm.c.transpose();
      if (options.method == CdMethod::FastPersistent) {
        negW = rbm.W + fastW;
      }
      const Eigen::MatrixXd& chainWeights =
          options.method == CdMethod::FastPersistent ? negW : rbm.W;
      cd.run(rbm.visible, rbm.W, chainWeights, v, vb, hb, options.cdSteps,
             persistent ? &chain : nullptr, rng, options.sampleVisibles);
      reconstruction += cd.reconstructionError();
      const double scale = lr / batch;
      gW.noalias() = v.transpose() * cd.positiveHidden();
      gW.noalias() -= cd.negativeVisible().transpose() * cd.negativeHidden();
      incW = momentum * incW + scale * gW - (lr * options.weightDecay) * rbm.W;
      rbm.W += incW;
      incB = momentum * incB + scale * (v - cd.negativeVisible()).colwise().sum().transpose();
      rbm.b += incB;
      incC = momentum * incC +
             scale * (cd.positiveHidden() - cd.negativeHidden()).colwise().sum().transpose();
      rbm.c += incC;
      if (options.method == CdMethod::FastPersistent) {
        fastW = options.fastWeightDecay * fastW + (options.fastLearningRate / batch) * gW;
      }
    }
    TrainingEpoch row;
    row.epoch = epoch + 1;
    row.reconstructionError = reconstruction / batches;
    row.trainFreeEnergy = freeEnergy(rbm, trainMonitor).mean();
    row.heldOutFreeEnergy = std::numeric_limits<double>::quiet_NaN();
    row.freeEnergyGap = std::numeric_limits<double>::quiet_NaN();
    if (heldOut != nullptr) {
      row.heldOutFreeEnergy =
          freeEnergy(
              rbm, heldOut->topRows(std::min<Eigen::Index>(heldOut->rows(), options.monitorFrames)))
              .mean();
      row.freeEnergyGap = row.heldOutFreeEnergy - row.trainFreeEnergy;
    }
    report.epochs.push_back(row);
    if (!rbm.W.allFinite())
      throw std::runtime_error("RBM training diverged at epoch " + std::to_string(epoch + 1) +
                               " (learning rate " + formatNumber(lr) + " too large?)");
    reportTrainingEpoch(observer, row, options.epochs, heldOut != nullptr);
  }
  return report;
}

}  // namespace motionlab
