// Analytic two-bone leg IK on the CMU-35 skeleton, and the BVH <-> ASF channel recovery.
#include <gtest/gtest.h>

#include <random>

#include "core/motion/skeleton_conversion.h"
#include "core/physics/bvh_channels.h"
#include "core/physics/foot_cleanup.h"
#include "core/physics/leg_ik.h"
#include "io/asf_amc.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::cmuData;

struct Cmu {
  AsfSkeleton skeleton = readAsf(cmuData("35.asf"));
  Eigen::MatrixXd frames = readAmc(cmuData("35_01.amc"), skeleton).frames;
};
const Cmu& cmu() {
  static const Cmu data;
  return data;
}

double distance(const Pose& pose, int a, int b) {
  return (pose.positions[static_cast<size_t>(a)] - pose.positions[static_cast<size_t>(b)]).norm();
}

TEST(LegIk, ReachesReachableTargetsAndKeepsBoneLengths) {
  const AsfSkeleton& skeleton = cmu().skeleton;
  const auto feet = findFeet(skeleton);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd start = cmu().frames.row(trial % cmu().frames.rows()).transpose();
    const FootChain& leg = feet[static_cast<size_t>(trial % 2)];
    // A reachable target: the ankle of the same frame with the leg's dofs drawn within limits.
    Eigen::VectorXd drawn = start;
    for (int bone : {leg.femur, leg.tibia}) {
      const AsfBone& b = skeleton.bones[static_cast<size_t>(bone)];
      const int first = skeleton.firstChannelOfBone(bone);
      for (size_t d = 0; d < b.dofs.size(); ++d) {
        const auto [low, high] = b.limits[d];
        drawn[first + static_cast<int>(d)] = low + (high - low) * unit(random);
      }
    }
    const Eigen::Vector3d target =
        forwardKinematics(skeleton, drawn).positions[static_cast<size_t>(leg.ankleSlot())];
    Eigen::VectorXd frame = start;
    const double residual = solveLegIk(skeleton, leg, frame, target);
    const Pose pose = forwardKinematics(skeleton, frame);
    EXPECT_LT(residual, 1e-6) << "trial " << trial;
    EXPECT_LT((pose.positions[static_cast<size_t>(leg.ankleSlot())] - target).norm(), 1e-6);
    const AsfBone& femur = skeleton.bones[static_cast<size_t>(leg.femur)];
    const AsfBone& tibia = skeleton.bones[static_cast<size_t>(leg.tibia)];
    EXPECT_NEAR(distance(pose, femur.parent + 1, leg.femur + 1), femur.length, 1e-9);
    EXPECT_NEAR(distance(pose, leg.femur + 1, leg.tibia + 1), tibia.length, 1e-9);
    // Only the leg's own channels moved.
    for (Eigen::Index c = 0; c < frame.size(); ++c) {
      const int femurFirst = skeleton.firstChannelOfBone(leg.femur);
      const int tibiaFirst = skeleton.firstChannelOfBone(leg.tibia);
      const bool leg3 = (c >= femurFirst && c < femurFirst + 3) || c == tibiaFirst;
      if (!leg3) {
        EXPECT_EQ(frame[c], start[c]);
      }
    }
    ++solved;
  }
  EXPECT_EQ(solved, 200);
}

TEST(LegIk, StopsAtTheLegsReachAndKeepsTheKneeSide) {
  const AsfSkeleton& skeleton = cmu().skeleton;
  const FootChain leg = findFeet(skeleton)[0];
  Eigen::VectorXd frame = cmu().frames.row(40).transpose();
  const Pose pose = forwardKinematics(skeleton, frame);
  const AsfBone& femur = skeleton.bones[static_cast<size_t>(leg.femur)];
  const Eigen::Vector3d hip = pose.positions[static_cast<size_t>(femur.parent) + 1];
  const double reach = legReach(skeleton, leg, frame);
  EXPECT_LE(reach, femur.length + skeleton.bones[static_cast<size_t>(leg.tibia)].length + 1e-9);
  const Eigen::Vector3d far = hip + 1.5 * reach * Eigen::Vector3d(0, -1, 0);
  const double residual = solveLegIk(skeleton, leg, frame, far);
  EXPECT_NEAR(residual, 0.5 * reach, 1e-6 * reach);
  // A bent target: the knee stays in front (same side as the original knee's bend).
  Eigen::VectorXd bent = cmu().frames.row(40).transpose();
  const double kneeBefore = bent[skeleton.firstChannelOfBone(leg.tibia)];
  const Eigen::Vector3d near = hip + 0.8 * reach * Eigen::Vector3d(0, -1, 0);
  EXPECT_LT(solveLegIk(skeleton, leg, bent, near), 1e-6);
  const double kneeAfter = bent[skeleton.firstChannelOfBone(leg.tibia)];
  EXPECT_GT(kneeBefore * kneeAfter, 0.0) << kneeBefore << " -> " << kneeAfter;
}

// A knee at or a little past straight (a generated walk's planted leg, tibia rx -2 within its
// -10 limit) has no bend to show the knee's side: the IK must still bend it the anatomical way
// and keep the femur's twist, not turn the thigh half round (a DBN walk's cleanup once left a
// femur at (-186, -15, 160) deg, 90 deg past its limit, this way).
TEST(LegIk, BendsAStraightKneeForwardWithoutTurningTheThigh) {
  const AsfSkeleton& skeleton = cmu().skeleton;
  const auto feet = findFeet(skeleton);
  int checked = 0;
  for (int row = 0; row < cmu().frames.rows(); row += 7)
    for (const FootChain& leg : feet)
      for (double knee : {-2.0, 0.0, 0.5}) {
        Eigen::VectorXd frame = cmu().frames.row(row).transpose();
        const int femurFirst = skeleton.firstChannelOfBone(leg.femur);
        const int tibiaFirst = skeleton.firstChannelOfBone(leg.tibia);
        frame[tibiaFirst] = knee;
        const Eigen::Vector3d femurBefore = frame.segment<3>(femurFirst);
        const Pose pose = forwardKinematics(skeleton, frame);
        const AsfBone& femur = skeleton.bones[static_cast<size_t>(leg.femur)];
        const Eigen::Vector3d hip = pose.positions[static_cast<size_t>(femur.parent) + 1];
        const Eigen::Vector3d ankle = pose.positions[static_cast<size_t>(leg.ankleSlot())];
        // The ankle drawn 10% of the way towards the hip: the knee must bend about 50 deg.
        const Eigen::Vector3d target = hip + 0.9 * (ankle - hip);
        EXPECT_LT(solveLegIk(skeleton, leg, frame, target), 1e-6) << row;
        const auto [kneeLow, kneeHigh] = skeleton.bones[static_cast<size_t>(leg.tibia)].limits[0];
        EXPECT_GT(frame[tibiaFirst], 20.0) << "row " << row << ", knee " << knee;
        EXPECT_LE(frame[tibiaFirst], kneeHigh);
        EXPECT_GE(frame[tibiaFirst], kneeLow);
        for (int d = 0; d < 3; ++d)
          EXPECT_LT(std::abs(frame[femurFirst + d] - femurBefore[d]), 45.0)
              << "row " << row << ", knee " << knee << ", femur dof " << d << ": "
              << femurBefore.transpose() << " -> " << frame.segment<3>(femurFirst).transpose();
        ++checked;
      }
  EXPECT_GT(checked, 100);
}

// Targets the analytic IK reaches only past a limit (the hip extended beyond its 20 deg, as a
// planted foot left behind at toe-off asks): the bounded solve stays inside every limit and
// gets closer than clamping the analytic solution; targets reachable within the limits are
// reached as before.
TEST(LegIk, WithinLimitsStaysInsideAndBeatsClamping) {
  const AsfSkeleton& skeleton = cmu().skeleton;
  const auto feet = findFeet(skeleton);
  auto inside = [&](const FootChain& leg, const Eigen::VectorXd& frame) {
    for (int bone : {leg.femur, leg.tibia}) {
      const AsfBone& b = skeleton.bones[static_cast<size_t>(bone)];
      const int first = skeleton.firstChannelOfBone(bone);
      for (size_t d = 0; d < b.dofs.size(); ++d) {
        const double v = frame[first + static_cast<int>(d)];
        if (v < b.limits[d].first - 1e-12 || v > b.limits[d].second + 1e-12) return false;
      }
    }
    return true;
  };
  int beyond = 0;
  for (int row = 0; row < cmu().frames.rows(); row += 11)
    for (const FootChain& leg : feet) {
      const Eigen::VectorXd start = cmu().frames.row(row).transpose();
      const int femurFirst = skeleton.firstChannelOfBone(leg.femur);
      const int tibiaFirst = skeleton.firstChannelOfBone(leg.tibia);
      // The ankle where a hip extended 12 deg past its limit (knee at 5 deg) would put it.
      Eigen::VectorXd extended = start;
      extended[femurFirst] = skeleton.bones[static_cast<size_t>(leg.femur)].limits[0].second + 12;
      extended[tibiaFirst] = 5.0;
      const Eigen::Vector3d target =
          forwardKinematics(skeleton, extended).positions[static_cast<size_t>(leg.ankleSlot())];
      Eigen::VectorXd analytic = start;
      solveLegIk(skeleton, leg, analytic, target);
      if (inside(leg, analytic)) continue;  // another pose reached it within the limits
      ++beyond;
      Eigen::MatrixXd clamped = analytic.transpose();
      clampToLimits(skeleton, clamped);
      const double clampedMiss = (forwardKinematics(skeleton, clamped.row(0).transpose())
                                      .positions[static_cast<size_t>(leg.ankleSlot())] -
                                  target)
                                     .norm();
      Eigen::VectorXd bounded = start;
      const double miss = solveLegIkWithinLimits(skeleton, leg, bounded, target);
      EXPECT_TRUE(inside(leg, bounded)) << "row " << row;
      EXPECT_NEAR(
          miss,
          (forwardKinematics(skeleton, bounded).positions[static_cast<size_t>(leg.ankleSlot())] -
           target)
              .norm(),
          1e-12);
      EXPECT_LT(miss, 0.5 * clampedMiss) << "row " << row << ": clamping misses by " << clampedMiss;
      for (Eigen::Index c = 0; c < bounded.size(); ++c)
        if (c < femurFirst || (c >= femurFirst + 3 && c != tibiaFirst)) {
          EXPECT_EQ(bounded[c], start[c]);
        }
    }
  EXPECT_GT(beyond, 10);
  // Reachable within the limits: the same answer as the analytic IK.
  int reached = 0;
  for (int row = 0; row < cmu().frames.rows(); row += 13) {
    const FootChain& leg = feet[static_cast<size_t>(row % 2)];
    Eigen::VectorXd frame = cmu().frames.row(row).transpose();
    const Pose pose = forwardKinematics(skeleton, frame);
    const Eigen::Vector3d target =
        pose.positions[static_cast<size_t>(leg.ankleSlot())] + Eigen::Vector3d(0.3, 0.2, -0.4);
    Eigen::VectorXd analytic = frame;
    const double free = solveLegIk(skeleton, leg, analytic, target);
    if (!inside(leg, analytic) || free > 1e-6) continue;
    EXPECT_LT(solveLegIkWithinLimits(skeleton, leg, frame, target), 1e-6);
    EXPECT_EQ(frame, analytic);
    ++reached;
  }
  EXPECT_GT(reached, 5);
}

TEST(BvhChannels, RecoversAmcChannelsFromTheBvhOfAnAsf) {
  const AsfSkeleton& skeleton = cmu().skeleton;
  const Eigen::MatrixXd frames = cmu().frames.topRows(50);
  for (const std::string order : {"ZXY", "XYZ"}) {
    const BvhConversion bvh = asfToBvh(skeleton, frames, order);
    std::string found;
    ASSERT_TRUE(bvhMatchesAsf(bvh.skeleton, skeleton, &found));
    EXPECT_EQ(found, order);
    const Eigen::MatrixXd back = asfFramesFromBvh(skeleton, bvh.skeleton, bvh.frames);
    ASSERT_EQ(back.cols(), frames.cols());
    EXPECT_LT((back - frames).cwiseAbs().maxCoeff(), 1e-6) << order;
  }
  // Another skeleton's BVH is refused by name.
  AsfSkeleton other = skeleton;
  other.bones[3].length *= 1.1;
  const BvhConversion bvh = asfToBvh(other, frames);
  EXPECT_FALSE(bvhMatchesAsf(bvh.skeleton, skeleton));
  test_support::expectInvalid([&] { asfFramesFromBvh(skeleton, bvh.skeleton, bvh.frames); },
                              "not the one asfToBvh writes");
}

TEST(BvhChannels, WritesEditsOfBvhToAsfChannelsBack) {
  const BvhConversion bvh = asfToBvh(cmu().skeleton, cmu().frames.topRows(20));
  const AsfConversion asf = bvhToAsf(bvh.skeleton, bvh.frames);
  Eigen::MatrixXd edited = asf.frames;
  edited(3, 0) += 1.5;   // a root channel
  edited(5, 10) -= 7.0;  // a joint channel
  const Eigen::MatrixXd back = bvhFramesFromBvhToAsf(bvh.skeleton, bvh.frames, edited);
  const AsfConversion again = bvhToAsf(bvh.skeleton, back);
  EXPECT_LT((again.frames.row(3) - edited.row(3)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(
      (again.frames.row(5).segment(10, 1) - edited.row(5).segment(10, 1)).cwiseAbs().maxCoeff(),
      1e-12);
  EXPECT_EQ((back - bvh.frames).cwiseAbs().maxCoeff() > 0.0, true);
  EXPECT_LT((bvhFramesFromBvhToAsf(bvh.skeleton, bvh.frames, asf.frames) - bvh.frames)
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

}  // namespace
}  // namespace motionlab
