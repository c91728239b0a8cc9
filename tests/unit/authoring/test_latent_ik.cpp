// Tests of latent IK (style-based IK) on a small model of CMU-35 walking: a target taken from a
// training frame is reached (error near zero) from a warm start elsewhere and the answer stays
// in the confident region; the CMU-35 body-frame pose function.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/authoring/latent_decoder.h"
#include "core/authoring/latent_ik.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/cmu35_representation.h"
#include "io/cmu35.h"
#include "test_support.h"

using namespace motionlab;
using motionlab::test_support::expectInvalid;

namespace {

// A Bayesian GP-LVM on the first three CMU-35 training walks (about 300 rows), trained briefly.
struct SmallCmuModel {
  Cmu35Benchmark benchmark;
  Cmu35Gplvm59 rows;
  GpLatentModel model;
};

const SmallCmuModel& smallCmuModel() {
  static const SmallCmuModel built = [] {
    Cmu35Benchmark benchmark = loadCmu35(std::string(MOTIONLAB_SOURCE_DATA_DIR) + "/cmu35");
    Cmu35Gplvm59 rows = toGplvm59({benchmark.train[0], benchmark.train[1], benchmark.train[2]});
    GpTrainingOptions options;
    options.kind = LatentModelKind::BayesianGplvm;
    options.latentDim = 3;
    options.inducing = 20;
    options.iterations = 60;
    options.fixedBetaIterations = 20;
    GpLatentModel model(rows.values, rows.ranges, rows.times, options);
    model.fit();
    return SmallCmuModel{std::move(benchmark), std::move(rows), std::move(model)};
  }();
  return built;
}

// The right hand 60 cm (about 10.6 units) above where it is at `start`: no walking pose does
// that.
EffectorTarget handHighAbove(const SmallCmuModel& cmu, const LatentIkSolver& solver,
                             const Eigen::RowVectorXd& start) {
  const int hand = asfEffectorIndex(cmu.benchmark.skeleton, "rhand");
  EffectorTarget target{hand, solver.poseAt(start).positions[static_cast<size_t>(hand)], 1.0};
  target.position.y() += 10.6;
  return target;
}

}  // namespace

TEST(Cmu35PoseFunction, PutsTheRootAtTheOriginFacingZero) {
  const SmallCmuModel& cmu = smallCmuModel();
  const Eigen::RowVectorXd row = cmu.rows.values.row(10);
  const Eigen::VectorXd channels = cmu35BodyFrameChannels(row, cmu.rows.constantChannelValues);
  ASSERT_EQ(channels.size(), kCmu35RawChannels);
  EXPECT_EQ(channels(0), 0.0);
  EXPECT_EQ(channels(2), 0.0);
  EXPECT_EQ(channels(4), 0.0);
  EXPECT_NEAR(channels(1), row(52), 1e-12);  // root height
  const Pose pose = cmu35PoseFunction(cmu.benchmark.skeleton, cmu.rows.constantChannelValues)(row);
  EXPECT_NEAR(pose.positions[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(pose.positions[0].z(), 0.0, 1e-12);
  // The feet are below the root, about a leg's length (CMU units: ~5.6 cm each).
  const int foot = asfEffectorIndex(cmu.benchmark.skeleton, "lfoot");
  const double drop = (pose.positions[0].y() - pose.positions[static_cast<size_t>(foot)].y()) *
                      cmu35CentimetresPerUnit(cmu.benchmark.skeleton);
  EXPECT_GT(drop, 60.0);
  EXPECT_LT(drop, 110.0);
  expectInvalid([&] { asfEffectorIndex(cmu.benchmark.skeleton, "tail"); }, "no bone 'tail'");
}

TEST(LatentIk, ReachesATargetTakenFromATrainingFrame) {
  const SmallCmuModel& cmu = smallCmuModel();
  const LatentDecoder decoder(cmu.model);
  const LatentIkSolver solver(
      decoder, cmu35PoseFunction(cmu.benchmark.skeleton, cmu.rows.constantChannelValues));
  const AsfSkeleton& skeleton = cmu.benchmark.skeleton;
  const double cm = cmu35CentimetresPerUnit(skeleton);
  const double p95 = decoder.trainingVarianceQuantile(0.95);
  for (const int frame : {30, 140, 250}) {
    const Eigen::RowVectorXd goal = decoder.trainingLatents().row(frame);
    const Pose pose = solver.poseAt(goal);
    std::vector<EffectorTarget> targets;
    for (const char* bone : {"lfoot", "rfoot", "lhand", "rhand"}) {
      const int joint = asfEffectorIndex(skeleton, bone);
      targets.push_back({joint, pose.positions[static_cast<size_t>(joint)], 1.0});
    }
    // Warm start: the latent point of a frame 8 frames later (another phase of the step).
    const Eigen::RowVectorXd start = decoder.trainingLatents().row(frame + 8);
    double startError = 0;
    const Pose startPose = solver.poseAt(start);
    for (const EffectorTarget& t : targets)
      startError = std::max(
          startError, (startPose.positions[static_cast<size_t>(t.joint)] - t.position).norm());
    const LatentIkResult result = solver.solve(targets, start);
    EXPECT_GT(startError * cm, 5.0) << "frame " << frame << ": the start is already there";
    EXPECT_LT(result.maxError * cm, 0.5)
        << "frame " << frame << ", from " << startError * cm << " cm, " << result.stopReason;
    EXPECT_LE(result.variance, p95) << "frame " << frame;
    EXPECT_LE(result.objective, solver.objective(targets, start, {}));
    // The reported error is the decoded answer's own.
    const Pose answer = solver.poseAt(result.point);
    EXPECT_NEAR(
        (answer.positions[static_cast<size_t>(targets[0].joint)] - targets[0].position).norm(),
        result.errors[0], 1e-12);
  }
}

TEST(LatentIk, PlausibilityKeepsAnUnreachableTargetConfident) {
  const SmallCmuModel& cmu = smallCmuModel();
  const LatentDecoder decoder(cmu.model);
  const LatentIkSolver solver(
      decoder, cmu35PoseFunction(cmu.benchmark.skeleton, cmu.rows.constantChannelValues));
  const Eigen::RowVectorXd start = decoder.trainingLatents().row(50);
  const EffectorTarget target = handHighAbove(cmu, solver, start);
  LatentIkOptions plausible;
  plausible.targetSd = 1.0;
  LatentIkOptions free = plausible;
  free.plausibilityWeight = 0.0;
  const LatentIkResult kept = solver.solve({target}, start, plausible);
  const LatentIkResult loose = solver.solve({target}, start, free);
  EXPECT_LE(kept.variance, loose.variance);
  EXPECT_LE(kept.variance, 2.0 * decoder.trainingVarianceQuantile(0.95));
  EXPECT_LE(loose.maxError, kept.maxError + 1e-9);
  expectInvalid([&] { solver.solve({}, start); }, "at least one target");
  expectInvalid([&] { solver.solve({{999, target.position, 1.0}}, start); }, "joint 999");
  expectInvalid([&] { solver.solve({target}, Eigen::RowVectorXd::Zero(2)); }, "3 finite");
}

TEST(LatentIk, AVarianceCeilingKeepsAnAnswerUnderIt) {
  const SmallCmuModel& cmu = smallCmuModel();
  const LatentDecoder decoder(cmu.model);
  const LatentIkSolver solver(
      decoder, cmu35PoseFunction(cmu.benchmark.skeleton, cmu.rows.constantChannelValues));
  const Eigen::RowVectorXd start = decoder.trainingLatents().row(50);
  // The hand 60 cm above where it is, the targets alone (no plausibility term): the answer
  // follows it out of the confident region; with the window's ceiling (0.9 x the training
  // p95) it does not.
  const EffectorTarget target = handHighAbove(cmu, solver, start);
  LatentIkOptions plain;
  plain.targetSd = 0.05;
  plain.plausibilityWeight = 0.0;
  LatentIkOptions walled = confidentLatentIkOptions(decoder);
  walled.targetSd = 0.05;
  walled.plausibilityWeight = 0.0;
  const double p95 = decoder.trainingVarianceQuantile(0.95);
  EXPECT_DOUBLE_EQ(walled.varianceCeiling, 0.9 * p95);
  const LatentIkResult free = solver.solve({target}, start, plain);
  const LatentIkResult kept = solver.solve({target}, start, walled);
  EXPECT_GT(free.variance, p95) << "the test needs a target that leaves the confident region";
  EXPECT_LE(kept.variance, p95);
  // The wall is only felt above the ceiling.
  LatentIkOptions high = plain;
  high.varianceCeiling = 1e6;
  EXPECT_DOUBLE_EQ(solver.objective({target}, start, high),
                   solver.objective({target}, start, plain));
  LatentIkOptions bad = plain;
  bad.varianceCeiling = -1.0;
  expectInvalid([&] { solver.solve({target}, start, bad); }, "varianceCeiling");
}
