#pragma once
// Two-layer conditional deep belief net (Taylor et al.; docs/MODELS.md §1): layer 1 is a
// Gaussian-visible CRBM on the motion, layer 2 a binary-visible CRBM trained on layer 1's
// hidden probabilities (each training sequence becomes a sequence of hidden-probability
// vectors, shorter by layer 1's order). Generation runs layer 2, then one mean-field down pass
// through layer 1.
#include <Eigen/Core>
#include <istream>
#include <ostream>
#include <vector>

#include "core/rbm/crbm.h"
#include "core/rbm/crbm_selection.h"

namespace motionlab {

class ProgressObserver;

struct ConditionalDbn {
  Crbm layer1;  // Gaussian visibles, input units <-> z-scores
  Crbm layer2;  // binary visibles = layer 1's hidden units
  // Seed frames needed to start generation: layer1.order + layer2.order.
  int seedLength() const { return layer1.order + layer2.order; }
  void validate() const;
};

// Layer 1's hidden probabilities p(h | v_t, v_<t) for the usable frames of one model-space
// sequence (rows: frames order..T-1).
Eigen::MatrixXd crbmHiddenSequence(const Crbm& crbm, const Eigen::MatrixXd& modelFrames);

struct ConditionalDbnTrainingReport {
  TrainingReport layer1;
  TrainingReport layer2;
  bool cancelled = false;
  // With checkpoint selection: each layer's scored checkpoints and the epochs kept.
  std::vector<RolloutCheckpoint> layer1Checkpoints, layer2Checkpoints;
  int layer1Epoch = 0, layer2Epoch = 0;
};
// Trains layer 1 (initCrbm + trainCrbm) and then layer 2 on its hidden probabilities. The
// observer sees layer 1's epochs as fractions 0..0.5 and layer 2's as 0.5..1. With
// `selection1` (crbm_selection.h), layer 1 keeps the checkpoint whose CRBM rollout swings
// like the data; with `selection2`, layer 2, trained in chunks on that layer 1, the
// checkpoint whose DBN rollout (from the first training sequence, generation seed
// options2.seed) does, by the same score on layer 1's z-scores. Throws std::invalid_argument
// on bad options or data, including no sequence longer than order1 + order2.
ConditionalDbnTrainingReport trainConditionalDbn(
    ConditionalDbn& dbn, const std::vector<Sequence>& training, int order1, int hidden1, int order2,
    int hidden2, const CdTrainingOptions& options1, const CdTrainingOptions& options2,
    ProgressObserver* observer = nullptr, const RolloutSelectionOptions* selection1 = nullptr,
    const RolloutSelectionOptions* selection2 = nullptr);

// Seeds with the last seedLength() rows of seedFrames (input units) and returns `count` new
// frames (input units); reproducible for a given seed. Closed loop, frame by frame: layer 2
// makes the frame's layer-1 hidden probabilities from its history (Gibbs, final mean field),
// layer 1's down pass turns them into the visible frame, and layer 2's next history row is a
// binary state drawn from what layer 1 recognises in that frame, P(h1 | frame, its history),
// as layer 2 was trained on layer 1's recognition of real frames. `recognised`, when given,
// receives those probabilities (count x layer-1 hidden units).
Eigen::MatrixXd generateConditionalDbn(const ConditionalDbn& dbn, const Eigen::MatrixXd& seedFrames,
                                       int count, const CrbmGenerationOptions& options,
                                       ProgressObserver* observer = nullptr,
                                       Eigen::MatrixXd* recognised = nullptr);

// "motionlab-cdbn 1" followed by the two CRBM sections.
constexpr int kConditionalDbnFormatVersion = 1;
void saveConditionalDbn(const ConditionalDbn& dbn, std::ostream& out);
ConditionalDbn loadConditionalDbn(std::istream& in);  // throws std::runtime_error

}  // namespace motionlab
