#pragma once
// Training a CRBM to generate: checkpoints chosen by a free-running rollout. A CRBM of the
// CMU-35 walks behaves like a nearly linear oscillator whose damping drifts with training
// (docs/BENCHMARKS.md, gait): at some epochs its generated swing decays, at others it grows,
// and where depends on the seed. So training runs in chunks of epochs and keeps the
// checkpoint whose rollout (generated from the first training sequence's first frames) has,
// over its second half, per-dimension standard deviations closest to the training sequences'
// own within-sequence ones: the mean over model dimensions of |log(rollout sd / data sd)|.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/motion/dataset.h"
#include "core/numerics/progress.h"
#include "core/rbm/crbm.h"

namespace motionlab {

struct RolloutSelectionOptions {
  int every = 25;           // epochs per chunk; a checkpoint is scored after each
  int rolloutFrames = 600;  // frames generated per score (20 s at 30 fps)
  // Throws std::invalid_argument naming the option when one is below 1 (frames: below 4).
  void validate() const;
};

struct RolloutCheckpoint {
  int epoch = 0;
  double error = 0.0;  // the score above; +inf when the rollout left the data's scale
};

struct RolloutSelectionReport {
  std::vector<RolloutCheckpoint> checkpoints;  // in training order
  int chosenEpoch = 0;
  double chosenError = 0.0;
  TrainingReport training;  // every epoch trained (all chunks)
  bool cancelled = false;   // then `crbm` holds the best checkpoint scored so far
};

// Within-sequence standard deviation of each column, averaged over the sequences.
Eigen::VectorXd withinSequenceSd(const std::vector<Eigen::MatrixXd>& sequences);

// The score of `crbm` (model space): a rollout of `frames` frames from `seedModelFrames` with
// generation seed `seed`, against `targetSd`. +inf when it is not finite or leaves |z| <= 50.
double rolloutSdError(const Crbm& crbm, const Eigen::MatrixXd& seedModelFrames,
                      const Eigen::VectorXd& targetSd, int frames, std::uint64_t seed);

// The score of a rollout already made (model-space rows): the mean over dimensions of
// |log(sd of its second half / targetSd)|; +inf when it is not finite or leaves |z| <= 50.
double rolloutSdErrorOf(const Eigen::MatrixXd& rolloutModelFrames, const Eigen::VectorXd& targetSd);

// The chunked loop itself, for any model with a CRBM inside (the conditional DBN's layer 2):
// `trainChunk` trains `crbm` for the chunk's options.epochs epochs with the observer it is
// given (returning its report); `score` rates a checkpoint (lower is better).
using ChunkTrainer =
    std::function<TrainingReport(Crbm&, const CdTrainingOptions&, ProgressObserver*)>;
RolloutSelectionReport trainKeepingBestCheckpoint(Crbm& crbm, const CdTrainingOptions& options,
                                                  const RolloutSelectionOptions& selection,
                                                  ProgressObserver* observer,
                                                  const ChunkTrainer& trainChunk,
                                                  const std::function<double(const Crbm&)>& score);

// Trains `crbm` (initialised, e.g. by initCrbm) for options.epochs epochs in chunks of
// selection.every, scoring each checkpoint with generation seed options.seed, and leaves the
// best checkpoint in `crbm` (its trainedEpochs says which). Momentum and learning-rate
// schedules follow crbm.trainedEpochs across chunks; the momentum's running update starts
// afresh in each chunk. Observer: the epochs' progress over the whole run, then one call per
// checkpoint ("checkpoint 50: rollout error 0.46"); cancellation between mini-batches.
// heldOut: as trainCrbm's (the free-energy gap per epoch). Throws std::invalid_argument on bad
// options or data (as trainCrbm).
RolloutSelectionReport trainCrbmSelectingByRollout(Crbm& crbm,
                                                   const std::vector<Sequence>& training,
                                                   const CdTrainingOptions& options,
                                                   const RolloutSelectionOptions& selection,
                                                   ProgressObserver* observer = nullptr,
                                                   const std::vector<Sequence>* heldOut = nullptr);

}  // namespace motionlab
