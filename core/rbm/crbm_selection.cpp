// Checkpoint selection of CRBM training by a rollout (crbm_selection.h).
#include "core/rbm/crbm_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace motionlab {

void RolloutSelectionOptions::validate() const {
  if (every < 1)
    throw std::invalid_argument("checkpoint interval must be >= 1 epoch, got " +
                                std::to_string(every));
  if (rolloutFrames < 4)
    throw std::invalid_argument("rollout must have >= 4 frames, got " +
                                std::to_string(rolloutFrames));
}

Eigen::VectorXd withinSequenceSd(const std::vector<Eigen::MatrixXd>& sequences) {
  if (sequences.empty()) throw std::invalid_argument("withinSequenceSd: no sequences");
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(sequences.front().cols());
  for (const Eigen::MatrixXd& z : sequences) {
    if (z.cols() != sum.size() || z.rows() < 1)
      throw std::invalid_argument("withinSequenceSd: sequences of different widths or empty");
    const Eigen::RowVectorXd mean = z.colwise().mean();
    sum += ((z.rowwise() - mean).colwise().squaredNorm() / static_cast<double>(z.rows()))
               .cwiseSqrt()
               .transpose();
  }
  return sum / static_cast<double>(sequences.size());
}

double rolloutSdErrorOf(const Eigen::MatrixXd& z, const Eigen::VectorXd& targetSd) {
  if (z.rows() < 4 || z.cols() != targetSd.size())
    throw std::invalid_argument("rollout score: " + std::to_string(z.rows()) + " x " +
                                std::to_string(z.cols()) + " rollout for " +
                                std::to_string(targetSd.size()) + " target dimensions");
  if (!z.allFinite() || z.cwiseAbs().maxCoeff() > 50.0)
    return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd half = z.bottomRows(z.rows() / 2);
  const Eigen::RowVectorXd mean = half.colwise().mean();
  const Eigen::VectorXd sd =
      ((half.rowwise() - mean).colwise().squaredNorm() / static_cast<double>(half.rows()))
          .cwiseSqrt()
          .transpose();
  // The normalisation drops constant dimensions, so targetSd > 0; 1e-6 keeps a frozen
  // dimension's log finite.
  return ((sd.array() + 1e-6) / targetSd.array()).log().abs().mean();
}

double rolloutSdError(const Crbm& crbm, const Eigen::MatrixXd& seedModelFrames,
                      const Eigen::VectorXd& targetSd, int frames, std::uint64_t seed) {
  CrbmGenerationOptions generation;
  generation.seed = seed;
  return rolloutSdErrorOf(generateCrbmModelSpace(crbm, seedModelFrames, frames, generation),
                          targetSd);
}

RolloutSelectionReport trainKeepingBestCheckpoint(Crbm& crbm, const CdTrainingOptions& options,
                                                  const RolloutSelectionOptions& selection,
                                                  ProgressObserver* observer,
                                                  const ChunkTrainer& trainChunk,
                                                  const std::function<double(const Crbm&)>& score) {
  options.validate();
  selection.validate();
  RolloutSelectionReport report;
  Crbm best = crbm;
  double bestError = std::numeric_limits<double>::infinity();
  const int start = crbm.trainedEpochs;
  while (crbm.trainedEpochs - start < options.epochs) {
    CdTrainingOptions chunk = options;
    chunk.epochs = std::min(selection.every, options.epochs - (crbm.trainedEpochs - start));
    // The chunk counts its own epochs ("epoch 3/25"): say where the chunk lies in the run.
    const int done = crbm.trainedEpochs - start;
    ScaledProgress progress(observer, static_cast<double>(done) / options.epochs,
                            static_cast<double>(chunk.epochs) / options.epochs,
                            "epochs " + std::to_string(done + 1) + "-" +
                                std::to_string(done + chunk.epochs) + " of " +
                                std::to_string(options.epochs) + ", ");
    const TrainingReport part = trainChunk(crbm, chunk, &progress);
    report.training.epochs.insert(report.training.epochs.end(), part.epochs.begin(),
                                  part.epochs.end());
    if (part.cancelled) {
      report.cancelled = report.training.cancelled = true;
      break;
    }
    const double error = score(crbm);
    report.checkpoints.push_back({crbm.trainedEpochs, error});
    if (observer != nullptr)
      observer->progress(static_cast<double>(crbm.trainedEpochs - start) / options.epochs,
                         "checkpoint " + std::to_string(crbm.trainedEpochs) + ": rollout error " +
                             std::to_string(error));
    if (error < bestError || report.checkpoints.size() == 1) {
      bestError = error;
      best = crbm;
    }
  }
  if (!report.checkpoints.empty()) crbm = best;
  report.chosenEpoch = crbm.trainedEpochs;
  report.chosenError = bestError;
  return report;
}

RolloutSelectionReport trainCrbmSelectingByRollout(Crbm& crbm,
                                                   const std::vector<Sequence>& training,
                                                   const CdTrainingOptions& options,
                                                   const RolloutSelectionOptions& selection,
                                                   ProgressObserver* observer,
                                                   const std::vector<Sequence>* heldOut) {
  options.validate();
  selection.validate();
  crbm.validate();
  std::vector<Eigen::MatrixXd> model;
  for (const Sequence& s : training)
    if (s.frames.rows() > crbm.order) model.push_back(crbm.normalisation.normalise(s.frames));
  if (model.empty())
    throw std::invalid_argument("rollout selection needs a sequence longer than the order (" +
                                std::to_string(crbm.order) + " frames)");
  const Eigen::VectorXd target = withinSequenceSd(model);
  if (!(target.array() > 0.0).all())
    throw std::invalid_argument(
        "rollout selection: a model dimension is constant in every sequence");
  const Eigen::MatrixXd seed = model.front().topRows(crbm.order);
  return trainKeepingBestCheckpoint(
      crbm, options, selection, observer,
      [&](Crbm& c, const CdTrainingOptions& chunk, ProgressObserver* o) {
        return trainCrbm(c, training, chunk, o, heldOut);
      },
      [&](const Crbm& c) {
        return rolloutSdError(c, seed, target, selection.rolloutFrames, options.seed);
      });
}

}  // namespace motionlab
