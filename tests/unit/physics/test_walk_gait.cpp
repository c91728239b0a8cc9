// gaitOfMotion (core/physics/walk_gait.h): the gait of a real walk through its own contact
// detection equals the gait report fed with the physics report's contacts, and holds the
// figures of CMU 35_01 at 30 fps; a skeleton without feet is refused. The stride a walk
// model's period starts from: two steps at the walks' mean cadence, in model time units.
#include <gtest/gtest.h>

#include "core/motion/skeleton_conversion.h"
#include "core/physics/physics_report.h"
#include "core/physics/walk_gait.h"
#include "io/asf_amc.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::cmuData;
using test_support::expectInvalid;

PhysicsMotion walk01At30() {
  PhysicsMotion motion;
  motion.skeleton = readAsf(cmuData("35.asf"));
  const Eigen::MatrixXd frames = readAmc(cmuData("35_01.amc"), motion.skeleton).frames;
  motion.frames.resize(frames.rows() / 4, frames.cols());
  for (Eigen::Index f = 0; f < motion.frames.rows(); ++f) motion.frames.row(f) = frames.row(4 * f);
  motion.frameRate = 30.0;
  motion.metresPerUnit = asfLengthToMetres(motion.skeleton);
  return motion;
}

TEST(WalkGait, RealWalkThroughItsOwnContacts) {
  const PhysicsMotion motion = walk01At30();
  const GaitReport gait = gaitOfMotion(motion);
  // The figures of GaitReport.RealWalkAtThirtyFramesPerSecond (the same walk, the same code).
  EXPECT_NEAR(gait.tail.rootSpeed, 1.2877, 0.001);
  EXPECT_NEAR(gait.tail.cadence, 125.0, 0.01);
  EXPECT_NEAR(gait.tail.stepLength, 0.6181, 0.001);
  EXPECT_NEAR(gait.tail.kneeRange, 55.28, 0.01);
  std::array<FootTrack, 2> tracks;
  physicsReport(motion, {}, &tracks);
  const GaitReport fromTracks = gaitOfMotion(motion, tracks);
  EXPECT_EQ(fromTracks.tail.cadence, gait.tail.cadence);
  EXPECT_EQ(fromTracks.tail.kneeRange, gait.tail.kneeRange);
  // Stricter contacts (2 cm) find fewer or the same strikes, never a different root speed.
  ContactOptions strict;
  strict.heightThreshold = 0.02;
  EXPECT_EQ(gaitOfMotion(motion, strict).tail.rootSpeed, gait.tail.rootSpeed);
}

TEST(WalkGait, RefusesBadOptionsAndSkeletonsWithoutFeet) {
  const PhysicsMotion motion = walk01At30();
  ContactOptions bad;
  bad.heightThreshold = -0.05;
  expectInvalid([&] { gaitOfMotion(motion, bad); }, "contact height threshold must be positive");
  PhysicsMotion footless = motion;
  for (AsfBone& bone : footless.skeleton.bones)
    if (bone.name.find("foot") != std::string::npos) bone.name = "paw";
  expectInvalid([&] { gaitOfMotion(footless); }, "the skeleton has no left foot");
}

TEST(WalkGait, StrideIsTwoStepsAtTheMeanCadenceInModelTimeUnits) {
  // 120 steps/min: a stride of 1 s = 30 rows at 30 rows/s, 0.05 time units per row.
  EXPECT_DOUBLE_EQ(strideTimePeriod(120.0, 30.0, 0.05), 1.5);
  EXPECT_DOUBLE_EQ(strideTimePeriod(60.0, 120.0, 1.0 / 120.0), 2.0);
  EXPECT_THROW(strideTimePeriod(0.0, 30.0, 0.05), std::invalid_argument);
  EXPECT_THROW(strideTimePeriod(120.0, -30.0, 0.05), std::invalid_argument);
  EXPECT_THROW(strideTimePeriod(std::nan(""), 30.0, 0.05), std::invalid_argument);
  // The mean over walks of their tail cadences; a motion too short to step adds nothing.
  const PhysicsMotion walk = walk01At30();
  PhysicsMotion still = walk;
  still.frames = walk.frames.topRows(5);
  EXPECT_NEAR(meanWalkCadence({walk, walk, still}), gaitOfMotion(walk).tail.cadence, 1e-12);
  EXPECT_TRUE(std::isnan(meanWalkCadence({})));
}

}  // namespace
}  // namespace motionlab
