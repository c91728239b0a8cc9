// The CRBM row of the CMU-35 reconstruction table (core/experiments/cmu35_experiment.h): a Gaussian
// CRBM of order 3 trained with CD-1 on the 31 training trials in the 59-dim representation,
// then frames 63..124 of 35_29 with the leg or body columns missing are filled in time order
// by mean-field inference with the observed columns clamped (reconstructMissingCrbm).
#include <chrono>
#include <sstream>
#include <string>
#include <vector>

#include "core/experiments/cmu35_experiment.h"
#include "core/motion/dataset.h"
#include "core/numerics/progress.h"
#include "core/rbm/crbm.h"

namespace motionlab {

namespace {

// Maps a sub-task's 0..1 progress into [from, to] of the whole run and forwards cancellation.
class SubProgress : public ProgressObserver {
 public:
  SubProgress(ProgressObserver* parent, double from, double to)
      : parent_(parent), from_(from), to_(to) {}
  void progress(double fraction, const std::string& message) override {
    if (parent_ != nullptr)
      parent_->progress(fraction < 0.0 ? fraction : from_ + (to_ - from_) * fraction,
                        "crbm: " + message);
  }
  bool cancelRequested() const override { return parent_ != nullptr && parent_->cancelRequested(); }

 private:
  ProgressObserver* parent_;
  double from_, to_;
};

}  // namespace

Cmu35MethodResult runCmu35Crbm(const Cmu35Problem& problem, const Cmu35RunOptions& options,
                               ProgressObserver* observer) {
  const auto start = std::chrono::steady_clock::now();
  // MODELS.md §1 settings (Taylor's demos): order 3, 150 hidden units, batches of 100, lr 1e-3
  // with the autoregressive weights learning 10x slower, momentum 0.9 after epoch 5, weight
  // decay 2e-4. --quick trains fewer, smaller epochs (a few seconds).
  constexpr int kOrder = 3;
  const int hidden = options.quick ? 100 : 150;
  CdTrainingOptions training;
  training.method = CdMethod::Cd;
  training.cdSteps = 1;
  training.epochs = options.quick ? 60 : 400;
  training.batchSize = 100;
  training.learningRate = 1e-3;
  training.autoregressiveLearningRateScale = 0.1;
  training.seed = options.seed;

  const std::vector<Sequence> sequences = sequencesOf(problem.train);
  Crbm crbm = initCrbm(sequences, kOrder, hidden, training);
  SubProgress trainProgress(observer, 0.0, 0.9);
  const TrainingReport report = trainCrbm(crbm, sequences, training, &trainProgress);

  Cmu35MethodResult result;
  result.method = "crbm";
  if (report.cancelled) {
    result.notes = "cancelled during training";
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
  CrbmReconstructionOptions reconstruction;
  reconstruction.iterations = 30;
  reconstruction.meanField = true;
  reconstruction.seed = options.seed;
  const std::vector<std::string> blocks{"leg", "body"};
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (observer != nullptr) {
      if (observer->cancelRequested()) {
        result.notes = "cancelled during reconstruction";
        break;
      }
      observer->progress(0.9 + 0.05 * static_cast<double>(i), "crbm: reconstructing " + blocks[i]);
    }
    const std::vector<int> columns = cmu35MissingColumns(blocks[i]);
    const Eigen::MatrixXd masked = cmu35MaskedTest(problem, columns);
    const Eigen::MatrixXd filled = reconstructMissingCrbm(crbm, masked, reconstruction);
    (blocks[i] == "leg" ? result.leg : result.body) = cmu35Score(problem, columns, filled);
  }
  std::ostringstream notes;
  if (!result.notes.empty()) notes << result.notes << "; ";
  notes << "order " << kOrder << ", " << hidden << " hidden, CD-1, " << training.epochs
        << " epochs, final reconstruction error "
        << (report.epochs.empty() ? 0.0 : report.epochs.back().reconstructionError)
        << "; mean-field filling with observed columns clamped";
  result.notes = notes.str();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (observer != nullptr) observer->progress(1.0, "crbm: done");
  return result;
}

}  // namespace motionlab
