// The conditional deep belief network: two CRBMs stacked (see conditional_dbn.h).
#include "core/rbm/conditional_dbn.h"

#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

#include "core/numerics/progress.h"

namespace motionlab {

void ConditionalDbn::validate() const {
  layer1.validate();
  layer2.validate();
  if (layer1.visible != VisibleUnits::Gaussian)
    throw std::invalid_argument("conditional DBN layer 1 must be Gaussian");
  if (layer2.visible != VisibleUnits::Binary)
    throw std::invalid_argument("conditional DBN layer 2 must be binary");
  if (layer2.visibleCount() != layer1.hiddenCount())
    throw std::invalid_argument(
        "conditional DBN layer 2 has " + std::to_string(layer2.visibleCount()) +
        " visible units, layer 1 has " + std::to_string(layer1.hiddenCount()) + " hidden units");
}

Eigen::MatrixXd crbmHiddenSequence(const Crbm& crbm, const Eigen::MatrixXd& modelFrames) {
  const CrbmFrames f = usableFrames({modelFrames}, crbm.order);
  Eigen::MatrixXd vb, hb;
  crbmDynamicBiases(crbm, f.history, vb, hb);
  Eigen::MatrixXd h = f.visible * crbm.W + hb;
  h.array() = (1.0 + (-h.array()).exp()).inverse();
  return h;
}

ConditionalDbnTrainingReport trainConditionalDbn(
    ConditionalDbn& dbn, const std::vector<Sequence>& training, int order1, int hidden1, int order2,
    int hidden2, const CdTrainingOptions& options1, const CdTrainingOptions& options2,
    ProgressObserver* observer, const RolloutSelectionOptions* selection1,
    const RolloutSelectionOptions* selection2) {
  options1.validate();
  options2.validate();
  ConditionalDbnTrainingReport report;
  dbn.layer1 = initCrbm(training, order1, hidden1, options1);
  // Layer 2's model must exist before the (long) layer-1 training so that bad layer-2
  // settings fail early.
  dbn.layer2 = initCrbmModelSpace(VisibleUnits::Binary, hidden1, order2, hidden2, options2);
  bool longEnough = false;
  for (const Sequence& s : training) longEnough = longEnough || s.frames.rows() > order1 + order2;
  if (!longEnough)
    throw std::invalid_argument("no training sequence is longer than order1 + order2 = " +
                                std::to_string(order1 + order2) + " frames");
  ScaledProgress first(observer, 0.0, 0.5, "layer 1: "), second(observer, 0.5, 0.5, "layer 2: ");
  if (selection1 != nullptr) {
    const RolloutSelectionReport chosen = trainCrbmSelectingByRollout(
        dbn.layer1, training, options1, *selection1, observer ? &first : nullptr);
    report.layer1 = chosen.training;
    report.layer1Checkpoints = chosen.checkpoints;
    report.layer1Epoch = chosen.chosenEpoch;
  } else {
    report.layer1 = trainCrbm(dbn.layer1, training, options1, observer ? &first : nullptr);
  }
  if (report.layer1.cancelled) {
    report.cancelled = true;
    return report;
  }
  std::vector<Eigen::MatrixXd> hidden;
  for (const Sequence& s : training) {
    if (s.frames.rows() <= order1) continue;
    hidden.push_back(crbmHiddenSequence(dbn.layer1, dbn.layer1.normalisation.normalise(s.frames)));
  }
  if (selection2 == nullptr) {
    report.layer2 = trainCrbmModelSpace(dbn.layer2, hidden, options2, observer ? &second : nullptr);
    report.cancelled = report.layer2.cancelled;
    return report;
  }
  // The DBN's rollout from the first sequence long enough, scored on layer 1's z-scores.
  std::vector<Eigen::MatrixXd> model;
  const Sequence* seedSequence = nullptr;
  for (const Sequence& s : training)
    if (s.frames.rows() > order1 + order2) {
      model.push_back(dbn.layer1.normalisation.normalise(s.frames));
      if (seedSequence == nullptr) seedSequence = &s;
    }
  const Eigen::VectorXd target = withinSequenceSd(model);
  const Eigen::MatrixXd seedFrames = seedSequence->frames.topRows(order1 + order2);
  CrbmGenerationOptions generation;
  generation.seed = options2.seed;
  const RolloutSelectionReport chosen = trainKeepingBestCheckpoint(
      dbn.layer2, options2, *selection2, observer ? &second : nullptr,
      [&](Crbm& layer2, const CdTrainingOptions& chunk, ProgressObserver* o) {
        return trainCrbmModelSpace(layer2, hidden, chunk, o);
      },
      [&](const Crbm& layer2) {
        const ConditionalDbn candidate{dbn.layer1, layer2};
        const Eigen::MatrixXd frames =
            generateConditionalDbn(candidate, seedFrames, selection2->rolloutFrames, generation);
        return rolloutSdErrorOf(dbn.layer1.normalisation.normalise(frames), target);
      });
  report.layer2 = chosen.training;
  report.layer2Checkpoints = chosen.checkpoints;
  report.layer2Epoch = chosen.chosenEpoch;
  report.cancelled = chosen.cancelled;
  return report;
}

Eigen::MatrixXd generateConditionalDbn(const ConditionalDbn& dbn, const Eigen::MatrixXd& seedFrames,
                                       int count, const CrbmGenerationOptions& options,
                                       ProgressObserver* observer, Eigen::MatrixXd* recognised) {
  dbn.validate();
  options.validate();
  if (count < 0)
    throw std::invalid_argument("frame count must be >= 0, got " + std::to_string(count));
  const Crbm& l1 = dbn.layer1;
  const int n1 = l1.order, n2 = dbn.layer2.order, D = l1.visibleCount();
  if (seedFrames.rows() < dbn.seedLength() || seedFrames.cols() != l1.inputDimension())
    throw std::invalid_argument(
        "conditional DBN seed must have at least " + std::to_string(dbn.seedLength()) +
        " frames of " + std::to_string(l1.inputDimension()) + " channels, got " +
        std::to_string(seedFrames.rows()) + " x " + std::to_string(seedFrames.cols()));
  const Eigen::MatrixXd seed = l1.normalisation.normalise(seedFrames.bottomRows(dbn.seedLength()));
  // Layer 2's history: the seed's recognised hidden sequence (layer2.order rows), then one
  // drawn state per generated frame. Open loop (layer 2 on its own draws, layer 1 following)
  // the two layers drifted apart: one walk in three slowed to a shuffle (docs/BENCHMARKS.md).
  Eigen::MatrixXd history(n2 + count, l1.hiddenCount());
  history.topRows(n2) = crbmHiddenSequence(l1, seed);
  Eigen::MatrixXd z(n1 + count, D);
  z.topRows(n1) = seed.bottomRows(n1);
  if (recognised != nullptr) recognised->resize(count, l1.hiddenCount());
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Eigen::MatrixXd p(1, l1.historyLength()), vb, hb, probabilities;
  const auto correct = inputUnitsCorrection(l1.normalisation, options.correctFrame);
  CrbmGenerationOptions step = options;
  step.correctFrame = nullptr;
  for (int t = 0; t < count; ++t) {
    if (observer != nullptr && t % 64 == 0) {
      if (observer->cancelRequested()) {
        if (recognised != nullptr) recognised->conservativeResize(t, l1.hiddenCount());
        return l1.normalisation.denormalise(z.middleRows(n1, t));
      }
      observer->progress(static_cast<double>(t) / std::max(1, count), "generating frames");
    }
    // Layer 2's frame: layer 1's hidden probabilities (its Gibbs chain seeded per frame).
    step.seed = options.seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(t) + 1;
    generateCrbmModelSpace(dbn.layer2, history.middleRows(t, n2), 1, step, nullptr, &probabilities);
    // Layer 1's down pass, mean field (drawn states would make every frame jitter: 7x the
    // real walks' jerk).
    for (int k = 0; k < n1; ++k) p.block(0, k * D, 1, D) = z.row(n1 + t - 1 - k);
    crbmDynamicBiases(l1, p, vb, hb);
    z.row(n1 + t) = probabilities.row(0) * l1.W.transpose() + vb;
    if (correct) correct(z.row(n1 + t));
    // What layer 1 recognises in the frame it made, drawn as a state for layer 2's history
    // (as states: its probabilities settle on a fixed cycle that no seed changes).
    Eigen::MatrixXd h = z.row(n1 + t) * l1.W + hb;
    h.array() = (1.0 + (-h.array()).exp()).inverse();
    if (recognised != nullptr) recognised->row(t) = h.row(0);
    for (Eigen::Index j = 0; j < h.cols(); ++j)
      history(n2 + t, j) = uniform(rng) < h(0, j) ? 1.0 : 0.0;
  }
  return l1.normalisation.denormalise(z.bottomRows(count));
}

void saveConditionalDbn(const ConditionalDbn& dbn, std::ostream& out) {
  dbn.validate();
  out << "motionlab-cdbn " << kConditionalDbnFormatVersion << '\n';
  saveCrbm(dbn.layer1, out);
  saveCrbm(dbn.layer2, out);
}

ConditionalDbn loadConditionalDbn(std::istream& in) {
  std::string magic;
  int version = 0;
  if (!(in >> magic) || magic != "motionlab-cdbn")
    throw std::runtime_error(
        "conditional DBN file: not a MotionLab conditional DBN file (header '" + magic + "')");
  if (!(in >> version)) throw std::runtime_error("conditional DBN file: missing format version");
  if (version > kConditionalDbnFormatVersion)
    throw std::runtime_error("conditional DBN file: format version " + std::to_string(version) +
                             " is newer than this program supports (" +
                             std::to_string(kConditionalDbnFormatVersion) + ")");
  if (version < 1)
    throw std::runtime_error("conditional DBN file: invalid format version " +
                             std::to_string(version));
  ConditionalDbn dbn;
  dbn.layer1 = loadCrbm(in);
  dbn.layer2 = loadCrbm(in);
  try {
    dbn.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("conditional DBN file: inconsistent layers: ") + e.what());
  }
  return dbn;
}

}  // namespace motionlab
