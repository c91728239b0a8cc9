// Checkpoint selection by a rollout (core/rbm/crbm_selection.h), on rbm_test_support.h's AR
// process: the checkpoints are scored as documented, the best one is the model returned, progress
// covers the whole run, a cancel keeps the best checkpoint so far, and bad options are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rbm/conditional_dbn.h"
#include "core/rbm/crbm_selection.h"
#include "rbm_test_support.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::arSequences;
using test_support::expectInvalid;
using test_support::Recorder;

CdTrainingOptions quick() {
  CdTrainingOptions o;
  o.epochs = 20;
  o.batchSize = 50;
  o.learningRate = 0.01;
  o.seed = 3;
  return o;
}

TEST(CrbmSelection, WithinSequenceSdAveragesEachSequencesOwnSpread) {
  Eigen::MatrixXd a(3, 2), b(2, 2);
  a << 1, 0, 2, 0, 3, 0;
  b << 10, 4, 10, 6;
  const Eigen::VectorXd sd = withinSequenceSd({a, b});
  EXPECT_NEAR(sd(0), (std::sqrt(2.0 / 3.0) + 0.0) / 2.0, 1e-12);
  EXPECT_NEAR(sd(1), (0.0 + 1.0) / 2.0, 1e-12);
}

TEST(CrbmSelection, KeepsTheCheckpointWithTheBestRollout) {
  const std::vector<Sequence> train = arSequences(6, 200, 1);
  Crbm crbm = initCrbm(train, 2, 8, quick());
  RolloutSelectionOptions selection;
  selection.every = 5;
  selection.rolloutFrames = 200;
  Recorder progress;
  const RolloutSelectionReport report =
      trainCrbmSelectingByRollout(crbm, train, quick(), selection, &progress);
  ASSERT_EQ(report.checkpoints.size(), 4u);
  for (size_t i = 0; i < 4; ++i)
    EXPECT_EQ(report.checkpoints[i].epoch, 5 * (static_cast<int>(i) + 1));
  EXPECT_EQ(report.training.epochs.size(), 20u);
  EXPECT_FALSE(report.cancelled);
  double best = report.checkpoints.front().error;
  int bestEpoch = report.checkpoints.front().epoch;
  for (const RolloutCheckpoint& c : report.checkpoints)
    if (c.error < best) {
      best = c.error;
      bestEpoch = c.epoch;
    }
  EXPECT_EQ(report.chosenEpoch, bestEpoch);
  EXPECT_EQ(report.chosenError, best);
  EXPECT_EQ(crbm.trainedEpochs, bestEpoch);
  // The returned model is that checkpoint: its score, recomputed, is the chosen one.
  std::vector<Eigen::MatrixXd> model;
  for (const Sequence& s : train) model.push_back(crbm.normalisation.normalise(s.frames));
  EXPECT_EQ(rolloutSdError(crbm, model.front().topRows(2), withinSequenceSd(model), 200, 3), best);
  // Progress over the whole run: non-decreasing, ending at 1, with one line per checkpoint.
  for (size_t i = 1; i < progress.fractions.size(); ++i)
    EXPECT_GE(progress.fractions[i], progress.fractions[i - 1] - 1e-12);
  EXPECT_DOUBLE_EQ(progress.fractions.back(), 1.0);
  int lines = 0;
  for (const std::string& m : progress.messages) lines += m.rfind("checkpoint ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(lines, 4);
  EXPECT_NE(progress.messages.front().find("epochs 1-5 of 20"), std::string::npos)
      << progress.messages.front();
}

TEST(CrbmSelection, AnExplodingRolloutScoresInfinityAndACancelKeepsTheBestSoFar) {
  const std::vector<Sequence> train = arSequences(6, 200, 1);
  Crbm crbm = initCrbm(train, 2, 8, quick());
  std::vector<Eigen::MatrixXd> model;
  for (const Sequence& s : train) model.push_back(crbm.normalisation.normalise(s.frames));
  Crbm wild = crbm;
  wild.A.setZero();
  wild.A.topRows(wild.visibleCount()).diagonal().setConstant(3.0);  // gain 3 per frame: diverges
  EXPECT_TRUE(
      std::isinf(rolloutSdError(wild, model.front().topRows(2), withinSequenceSd(model), 200, 1)));

  RolloutSelectionOptions selection;
  selection.every = 5;
  selection.rolloutFrames = 100;
  Recorder cancel(8);  // stops during the second chunk (5 epoch lines + 1 checkpoint line first)
  const RolloutSelectionReport report =
      trainCrbmSelectingByRollout(crbm, train, quick(), selection, &cancel);
  EXPECT_TRUE(report.cancelled);
  ASSERT_EQ(report.checkpoints.size(), 1u);
  EXPECT_EQ(crbm.trainedEpochs, 5);
}

// The conditional DBN: layer 1 chosen by its own rollout, layer 2 (in chunks, on that layer
// 1) by the DBN's; each layer ends at its chosen checkpoint.
TEST(CrbmSelection, ConditionalDbnKeepsEachLayersBestCheckpoint) {
  const std::vector<Sequence> train = arSequences(6, 200, 2);
  RolloutSelectionOptions selection;
  selection.every = 4;
  selection.rolloutFrames = 100;
  CdTrainingOptions options = quick();
  options.epochs = 12;
  ConditionalDbn dbn;
  const ConditionalDbnTrainingReport report = trainConditionalDbn(
      dbn, train, 2, 8, 2, 6, options, options, nullptr, &selection, &selection);
  ASSERT_EQ(report.layer1Checkpoints.size(), 3u);
  ASSERT_EQ(report.layer2Checkpoints.size(), 3u);
  EXPECT_EQ(report.layer1.epochs.size(), 12u);
  EXPECT_EQ(report.layer2.epochs.size(), 12u);
  EXPECT_EQ(dbn.layer1.trainedEpochs, report.layer1Epoch);
  EXPECT_EQ(dbn.layer2.trainedEpochs, report.layer2Epoch);
  for (const auto* checkpoints : {&report.layer1Checkpoints, &report.layer2Checkpoints}) {
    double best = checkpoints->front().error;
    for (const RolloutCheckpoint& c : *checkpoints) best = std::min(best, c.error);
    int kept = 0;
    for (const RolloutCheckpoint& c : *checkpoints)
      if (c.error == best) kept = kept == 0 ? c.epoch : kept;
    EXPECT_EQ(kept,
              checkpoints == &report.layer1Checkpoints ? report.layer1Epoch : report.layer2Epoch);
  }
  EXPECT_TRUE(generateConditionalDbn(dbn, train[0].frames.topRows(4), 20, {}).allFinite());
}

TEST(CrbmSelection, RefusesBadOptions) {
  const std::vector<Sequence> train = arSequences(2, 50, 1);
  Crbm crbm = initCrbm(train, 2, 4, quick());
  RolloutSelectionOptions selection;
  selection.every = 0;
  expectInvalid([&] { trainCrbmSelectingByRollout(crbm, train, quick(), selection); },
                "checkpoint interval must be >= 1 epoch, got 0");
  selection.every = 5;
  selection.rolloutFrames = 3;
  expectInvalid([&] { trainCrbmSelectingByRollout(crbm, train, quick(), selection); },
                "rollout must have >= 4 frames, got 3");
}

}  // namespace
}  // namespace motionlab
