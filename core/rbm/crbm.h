#pragma once
// Conditional RBM of order n (Taylor, Hinton & Roweis; docs/MODELS.md §1): visible frame v_t,
// history v_<t = [v_{t-1}, ..., v_{t-n}] (one row, n * D wide) and dynamic biases.
// Layout: one frame per ROW; with history row p, b* = b + p A and c* = c + p B, so A is
// (n D) x D and B is (n D) x H; W is D x H.
// Gaussian-visible models work in z-scored units (the normalisation is part of the model);
// binary-visible models (layer 2 of the conditional DBN) see their inputs as they are.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "core/motion/dataset.h"
#include "core/rbm/rbm.h"

namespace motionlab {

class ProgressObserver;

// Per-dimension z-scoring; dimensions whose standard deviation is below
// relativeTolerance * max(1, |mean|) are constant: the model does not see them and
// denormalise() gives back their mean.
struct CrbmNormalisation {
  Eigen::VectorXd mean;   // input dimension
  Eigen::VectorXd scale;  // input dimension: standard deviation, 1 for constant dims
  std::vector<int> kept;  // input dims the model sees, ascending

  int inputDimension() const { return static_cast<int>(mean.size()); }
  int modelDimension() const { return static_cast<int>(kept.size()); }
  Eigen::VectorXd keptScale() const;
  Eigen::MatrixXd normalise(const Eigen::MatrixXd& frames) const;  // rows x input -> rows x model
  Eigen::MatrixXd denormalise(
      const Eigen::MatrixXd& modelFrames) const;  // rows x model -> rows x input
  // Throws std::invalid_argument on inconsistent sizes.
  void validate() const;

  static CrbmNormalisation identity(int dimension);
  // Throws std::invalid_argument when the sequences are empty, differ in width or hold
  // NaN/infinite values (naming the sequence), or every dimension is constant.
  static CrbmNormalisation fit(const std::vector<Sequence>& sequences,
                               double relativeTolerance = 1e-8);
};

struct Crbm {
  VisibleUnits visible = VisibleUnits::Gaussian;
  int order = 3;
  Eigen::MatrixXd W;  // D x H
  Eigen::MatrixXd A;  // (order D) x D: history -> visible (autoregressive)
  Eigen::MatrixXd B;  // (order D) x H: history -> hidden
  Eigen::VectorXd b;  // D
  Eigen::VectorXd c;  // H
  CrbmNormalisation normalisation;
  CdTrainingOptions training;  // the settings it was (last) trained with, saved with it
  int trainedEpochs = 0;

  int visibleCount() const { return static_cast<int>(W.rows()); }
  int hiddenCount() const { return static_cast<int>(W.cols()); }
  int historyLength() const { return order * visibleCount(); }
  int inputDimension() const { return normalisation.inputDimension(); }
  // Throws std::invalid_argument naming the inconsistent part.
  void validate() const;
};

// A new Gaussian-visible CRBM for these data: fits the normalisation and draws W, A, B from
// N(0, options.initialWeightStd^2) with options.seed. Throws std::invalid_argument on
// order < 1, hiddenCount < 1, bad data, or no sequence longer than the order.
Crbm initCrbm(const std::vector<Sequence>& training, int order, int hiddenCount,
              const CdTrainingOptions& options);
// Same on model-space (already normalised, or binary) sequences, identity normalisation.
Crbm initCrbmModelSpace(VisibleUnits visible, int dimension, int order, int hiddenCount,
                        const CdTrainingOptions& options);

// The usable frames (those whose `order` predecessors lie in the same sequence) in model
// space, with their history rows.
struct CrbmFrames {
  Eigen::MatrixXd visible;  // usable frames x D
  Eigen::MatrixXd history;  // usable frames x (order D)
  std::vector<int> sequence;
  std::vector<int> frame;  // row index within its sequence
};
CrbmFrames crbmUsableFrames(const Crbm& crbm, const std::vector<Sequence>& sequences);
// The sequences in the model's normalised units; std::invalid_argument naming a sequence with
// the wrong channel count or a NaN / infinite value.
std::vector<Eigen::MatrixXd> normaliseSequences(const Crbm& crbm,
                                                const std::vector<Sequence>& sequences);
CrbmFrames usableFrames(const std::vector<Eigen::MatrixXd>& modelSpaceSequences, int order);

// visibleBias = b + history A, hiddenBias = c + history B (rows of history).
void crbmDynamicBiases(const Crbm& crbm, const Eigen::MatrixXd& history,
                       Eigen::MatrixXd& visibleBias, Eigen::MatrixXd& hiddenBias);
// Free energy of each row given its dynamic biases (the conditioned RBM's F).
Eigen::VectorXd crbmFreeEnergy(const Crbm& crbm, const Eigen::MatrixXd& visible,
                               const Eigen::MatrixXd& visibleBias,
                               const Eigen::MatrixXd& hiddenBias);
// The conditioned RBM of one usable frame (for the exact oracle and AIS tests).
Rbm conditionedRbm(const Crbm& crbm, const Eigen::VectorXd& historyRow);

// CD-k / PCD / FPCD training over mini-batches of shuffled usable frames (full batches only,
// so every batch has the same shape; at least one batch). PCD keeps one persistent chain per
// usable frame, so each chain always sees its own history. One observer call per epoch with
// the reconstruction error and, if heldOut is given, the free-energy gap; cancellation is
// checked between mini-batches. Throws std::invalid_argument on bad options or data.
TrainingReport trainCrbm(Crbm& crbm, const std::vector<Sequence>& training,
                         const CdTrainingOptions& options, ProgressObserver* observer = nullptr,
                         const std::vector<Sequence>* heldOut = nullptr);
TrainingReport trainCrbmModelSpace(Crbm& crbm, const std::vector<Eigen::MatrixXd>& training,
                                   const CdTrainingOptions& options,
                                   ProgressObserver* observer = nullptr,
                                   const std::vector<Eigen::MatrixXd>* heldOut = nullptr);

// One frame (a row of a matrix, any stride) that a FrameCorrection may change in place.
using FrameRef = Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>>;
using FrameCorrection = std::function<void(FrameRef)>;

struct CrbmGenerationOptions {
  int gibbsSteps = 30;         // alternating Gibbs steps per frame
  double initialNoise = 0.01;  // std of the noise added to the previous frame to start a frame
  std::uint64_t seed = 1;
  // Called on each new frame, in input units, before it joins the history, so the model is
  // conditioned on the corrected frame (core/physics/planted_root.h moves the root so a
  // planted foot stays put). Used by generateCrbm and generateConditionalDbn (layer 1's
  // frames); empty: the model's frames as they are.
  FrameCorrection correctFrame;
  void validate() const;
};
// Seeds with the last `order` rows of seedFrames (input units, at least `order` rows) and
// returns `count` new frames (input units). Reproducible for a given seed.
Eigen::MatrixXd generateCrbm(const Crbm& crbm, const Eigen::MatrixXd& seedFrames, int count,
                             const CrbmGenerationOptions& options,
                             ProgressObserver* observer = nullptr);
// The same in model space: each frame is the final mean-field visible; binary visibles (layer
// 2 of a conditional DBN) are drawn from it, in the Gibbs steps as well. correctFrame is not
// called (model-space frames are not in input units). `means`, when given, receives each
// frame's final mean-field visible (for binary visibles, the probabilities the frame was
// drawn from; count x visibles).
Eigen::MatrixXd generateCrbmModelSpace(const Crbm& crbm, const Eigen::MatrixXd& seedModelFrames,
                                       int count, const CrbmGenerationOptions& options,
                                       ProgressObserver* observer = nullptr,
                                       Eigen::MatrixXd* means = nullptr);

// A model-space hook that runs `correctFrame` on the frame in input units (empty when it is):
// for generators that step in model space (the conditional DBN's layer 1). Keeps references.
FrameCorrection inputUnitsCorrection(const CrbmNormalisation& normalisation,
                                     const FrameCorrection& correctFrame);

struct CrbmReconstructionOptions {
  int iterations = 30;
  bool meanField = true;  // false: Gibbs with sampled hiddens, final step mean-field
  std::uint64_t seed = 1;
  void validate() const;
};
// NaN entries of `frames` (input units, one sequence) are missing. Frames are filled in time
// order, each conditioned on the already-completed history; observed entries are clamped.
// Missing entries of the first `order` frames (no full history) get the training mean.
// Returns the completed frames. Throws std::invalid_argument on a width mismatch or infinities.
Eigen::MatrixXd reconstructMissingCrbm(const Crbm& crbm, const Eigen::MatrixXd& frames,
                                       const CrbmReconstructionOptions& options = {});

// Least-squares linear autoregressive model of a given order on model-space sequences:
// v_t ~ [history, 1] coefficients (ridge-regularised).
struct LinearArModel {
  int order = 0;
  Eigen::MatrixXd coefficients;  // (order D + 1) x D, last row = intercept
  Eigen::MatrixXd predict(const Eigen::MatrixXd& history) const;
};
LinearArModel fitLinearAr(const std::vector<Eigen::MatrixXd>& modelSpaceSequences, int order,
                          double ridge = 1e-6);

// N-step-ahead prediction from every position of the test sequences that has `order` frames
// of history and N frames ahead. Entry s-1 is the mean squared error per dimension (model,
// i.e. z-scored, units) of the s-step-ahead prediction. CRBM: mean-field iterations
// (options.gibbsSteps) started from the last frame; repeat-last-frame; linear AR of the same
// order fitted on `training`.
struct PredictionErrors {
  std::vector<double> crbm;
  std::vector<double> repeatLast;
  std::vector<double> linearAr;
  int positions = 0;
};
PredictionErrors crbmPredictionErrors(const Crbm& crbm, const std::vector<Sequence>& training,
                                      const std::vector<Sequence>& test, int steps,
                                      const CrbmGenerationOptions& options = {});

// Versioned text format ("motionlab-crbm <version>"), all doubles round-trip exactly.
constexpr int kCrbmFormatVersion = 1;
void saveCrbm(const Crbm& crbm, std::ostream& out);
// Throws std::runtime_error naming what is wrong (bad header, newer version, damaged or
// truncated section).
Crbm loadCrbm(std::istream& in);

}  // namespace motionlab
