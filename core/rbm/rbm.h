#pragma once
// Restricted Boltzmann machines with binary hidden units and binary or unit-variance Gaussian
// visible units (docs/MODELS.md §1), the exact oracle for small models, and the contrastive
// divergence machinery (CD-k, persistent CD, fast-weights PCD) that the CRBM and the
// conditional DBN share. Layout: one sample per ROW everywhere; W is visible x hidden.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace motionlab {

class ProgressObserver;

enum class VisibleUnits { Binary, Gaussian };
enum class CdMethod { Cd, Persistent, FastPersistent };
enum class LearningRateSchedule {
  Constant,     // lr
  InverseTime,  // lr / (1 + decay * epoch)
  Exponential,  // lr * decay^epoch, 0 < decay <= 1
};

std::string toString(VisibleUnits units);
std::string toString(CdMethod method);
std::string toString(LearningRateSchedule schedule);
// Inverse of toString; throws std::invalid_argument naming the text.
VisibleUnits visibleUnitsFromString(const std::string& text);
CdMethod cdMethodFromString(const std::string& text);
LearningRateSchedule learningRateScheduleFromString(const std::string& text);

struct Rbm {
  VisibleUnits visible = VisibleUnits::Binary;
  Eigen::MatrixXd W;  // visible x hidden
  Eigen::VectorXd b;  // visible biases
  Eigen::VectorXd c;  // hidden biases

  int visibleCount() const { return static_cast<int>(W.rows()); }
  int hiddenCount() const { return static_cast<int>(W.cols()); }
  // Throws std::invalid_argument on inconsistent sizes or non-finite parameters.
  void validate() const;
};

// W ~ N(0, weightStd^2), biases zero. Throws std::invalid_argument on sizes < 1 or weightStd < 0.
Rbm randomRbm(VisibleUnits visible, int visibleCount, int hiddenCount, double weightStd,
              std::uint64_t seed);

// Rows of v (binary: entries in [0, 1]) -> p(h = 1 | v), rows x hidden.
Eigen::MatrixXd hiddenProbabilities(const Rbm& rbm, const Eigen::MatrixXd& v);
// Rows of h -> E[v | h] (sigmoid for binary, b + W h for Gaussian), rows x visible.
Eigen::MatrixXd visibleMean(const Rbm& rbm, const Eigen::MatrixXd& h);
// F(v) per row, with p(v) = exp(-F(v)) / Z. Binary: -b.v - sum softplus(c + W^T v);
// Gaussian (sigma = 1): 0.5 ||v - b||^2 - sum softplus(c + W^T v).
Eigen::VectorXd freeEnergy(const Rbm& rbm, const Eigen::MatrixXd& v);

// Exact log Z. Binary: enumerates the smaller layer (at most kMaxEnumeratedUnits units).
// Gaussian: Z = (2 pi)^(D/2) sum_h exp(c.h + b.W h + 0.5 ||W h||^2), enumerating the hidden
// layer. Throws std::invalid_argument naming the size when the layer is too large.
constexpr int kMaxEnumeratedUnits = 20;
double exactLogPartition(const Rbm& rbm);
// log p(v) per row (exact, through exactLogPartition).
Eigen::VectorXd exactLogLikelihood(const Rbm& rbm, const Eigen::MatrixXd& v);

// Gradient of a log-likelihood (or its CD estimate), averaged over the data rows.
struct RbmGradient {
  Eigen::MatrixXd W;
  Eigen::VectorXd b;
  Eigen::VectorXd c;
};
// Exact gradient of the mean log-likelihood of the rows of `data` for a BINARY RBM (model
// expectations by enumerating the smaller layer, <= kMaxEnumeratedUnits).
RbmGradient exactLogLikelihoodGradient(const Rbm& rbm, const Eigen::MatrixXd& data);
// CD-k estimate of the same gradient: positive phase with hidden probabilities, k Gibbs steps
// started at the data (binary hidden samples; visible means, or samples when sampleVisibles),
// negative statistics with hidden probabilities.
RbmGradient cdGradient(const Rbm& rbm, const Eigen::MatrixXd& data, int k, std::mt19937_64& rng,
                       bool sampleVisibles = false);

// The negative phase of CD-k / PCD / FPCD on a batch whose rows carry their own biases (the
// dynamic biases of a CRBM; an RBM's constant biases broadcast). Owns its work matrices, so
// repeated calls with the same batch shape allocate nothing.
class ContrastiveDivergence {
 public:
  // v: batch x D data; visibleBias: batch x D; hiddenBias: batch x H. negativeWeights is the
  // W used for the negative chain (W + fast weights for FPCD, W otherwise). When `chain` is
  // given it holds the chains' visible starting states (batch x D) and receives their end
  // states (persistent CD); otherwise the chains start at the data (CD-k). sampleVisibles:
  // CD-k chains draw their visibles (Bernoulli / N(mean, 1)) instead of using the means, so
  // that CD-k tends to the maximum-likelihood gradient as k grows; persistent chains always
  // sample.
  void run(VisibleUnits units, const Eigen::MatrixXd& W, const Eigen::MatrixXd& negativeWeights,
           const Eigen::MatrixXd& v, const Eigen::MatrixXd& visibleBias,
           const Eigen::MatrixXd& hiddenBias, int k, Eigen::MatrixXd* chain, std::mt19937_64& rng,
           bool sampleVisibles = false);

  const Eigen::MatrixXd& positiveHidden() const { return hPos_; }   // p(h | data)
  const Eigen::MatrixXd& negativeVisible() const { return vNeg_; }  // chain end, mean visible
  const Eigen::MatrixXd& negativeHidden() const { return hNeg_; }   // p(h | chain end)
  // Mean over rows of ||v - mean-field one-step reconstruction||^2 (with CD it is the chain end
  // after one step; computed separately for PCD so that the number means the same thing).
  double reconstructionError() const { return reconstructionError_; }

 private:
  Eigen::MatrixXd hPos_, hSample_, vNeg_, hNeg_, pre_, uniform_, noiseV_;
  double reconstructionError_ = 0.0;
};

// Settings shared by RBM, CRBM and conditional-DBN training (MODELS.md §1 defaults).
struct CdTrainingOptions {
  CdMethod method = CdMethod::Cd;
  int cdSteps = 1;
  bool sampleVisibles = false;  // CD-k only: sampled instead of mean visibles in the chain
  int epochs = 100;
  int batchSize = 100;
  double learningRate = 1e-3;
  // CRBM only: the autoregressive (A) and past->hidden (B) weights use learningRate * scale.
  double autoregressiveLearningRateScale = 1.0;
  LearningRateSchedule schedule = LearningRateSchedule::Constant;
  double learningRateDecay = 0.0;  // InverseTime: >= 0; Exponential: in (0, 1]
  double initialMomentum = 0.5;
  double finalMomentum = 0.9;
  int momentumSwitchEpoch = 5;  // epochs before this one use initialMomentum
  double weightDecay = 2e-4;    // on W (and A, B), never on biases
  double initialWeightStd = 0.01;
  // FPCD (Tieleman & Hinton 2009): fast weights learn at this rate and shrink by this factor
  // after every update.
  double fastLearningRate = 1e-2;
  double fastWeightDecay = 19.0 / 20.0;
  std::uint64_t seed = 1;
  // Free-energy gap is measured on at most this many training / held-out frames.
  int monitorFrames = 1000;

  // Throws std::invalid_argument naming the first bad value.
  void validate() const;
  double learningRateAt(int epoch) const;
  double momentumAt(int epoch) const;
};

// One row of a training curve.
struct TrainingEpoch {
  int epoch = 0;                   // 1-based
  double reconstructionError = 0;  // mean squared one-step reconstruction error per frame
  double trainFreeEnergy = 0;      // mean F on (a subset of) the training frames
  double heldOutFreeEnergy = 0;    // NaN without held-out data
  double freeEnergyGap = 0;  // heldOut - train (NaN without held-out data); growing = overfitting
};
struct TrainingReport {
  std::vector<TrainingEpoch> epochs;
  bool cancelled = false;
};
// The observer's progress call for a finished epoch of `epochs` ("epoch 3/100: reconstruction
// 0.12", plus ", free-energy gap 0.5" with held-out data); shared by RBM and CRBM training.
void reportTrainingEpoch(ProgressObserver* observer, const TrainingEpoch& row, int epochs,
                         bool heldOut);

// Trains on the rows of `data` (binary: entries in [0, 1]). Observer: one progress call per
// epoch ("epoch 3/100: reconstruction 0.12, free-energy gap 0.5"), cancellation checked between
// mini-batches (the model keeps the last completed update). Initialises the weights only when
// rbm has no parameters yet (W empty), using `hiddenCount`. Throws std::invalid_argument on bad
// options or data (naming the value).
TrainingReport trainRbm(Rbm& rbm, const Eigen::MatrixXd& data, const CdTrainingOptions& options,
                        int hiddenCount, ProgressObserver* observer = nullptr,
                        const Eigen::MatrixXd* heldOut = nullptr);

// Small numerical helpers, exposed for the CRBM and AIS code.
Eigen::MatrixXd softplus(const Eigen::MatrixXd& x);
double logSumExp(const Eigen::VectorXd& x);

}  // namespace motionlab
