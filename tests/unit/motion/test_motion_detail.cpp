// Detail transfer (core/motion/motion_detail.h) on CMU subject 35's walks at 30 fps: a motion
// given its own detail is unchanged, the root's detail turns with the heading, a smoothed walk
// gets back the jerk of real walks while its low band stays, and bad input is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "core/motion/motion_detail.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/foot_cleanup.h"
#include "core/physics/physics_motion.h"
#include "core/physics/physics_report.h"
#include "io/asf_amc.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::cmuData;
using test_support::expectInvalid;

const AsfSkeleton& skeleton() {
  static const AsfSkeleton s = readAsf(cmuData("35.asf"));
  return s;
}
// A walk at 30 fps: every 4th frame of its 120 fps AMC, as the CMU-35 benchmark was made.
Eigen::MatrixXd walk(const std::string& name) {
  const Eigen::MatrixXd all = readAmc(cmuData(name + ".amc"), skeleton()).frames;
  Eigen::MatrixXd out((all.rows() + 3) / 4, all.cols());
  for (Eigen::Index f = 0; f < out.rows(); ++f) out.row(f) = all.row(4 * f);
  return out;
}
double jerkOf(const Eigen::MatrixXd& frames) {
  PhysicsMotion motion{skeleton(), frames, 30.0, asfLengthToMetres(skeleton()), ""};
  return meanJerk(computePositions(motion), 30.0);
}

TEST(MotionDetail, AMotionGivenItsOwnDetailIsUnchanged) {
  const Eigen::MatrixXd motion = walk("35_01");
  const DetailResult result = transferDetail(motion, {motion}, detailChannels(skeleton()));
  const Eigen::Index n = motion.rows();
  // The filter's reach (2) and a crossfade (3) from either end, the path runs through itself.
  for (Eigen::Index t = 6; t + 6 < n; ++t) {
    EXPECT_EQ(result.sourceFrame[static_cast<size_t>(t)], t);
    EXPECT_LE((result.frames.row(t) - motion.row(t)).cwiseAbs().maxCoeff(), 1e-9) << t;
  }
  EXPECT_LT(result.meanMatchDistance, 0.2);
}

// A walk turned 90 degrees about the vertical, given the detail of the walk as it was: the
// horizontal detail of the root must turn with it, so the turned walk is left as it is.
TEST(MotionDetail, RootDetailTurnsWithTheHeading) {
  const DetailChannels channels = detailChannels(skeleton());
  ASSERT_EQ(channels.rootX, 0);
  ASSERT_EQ(channels.rootZ, 2);
  ASSERT_EQ(channels.heading, 4);
  Eigen::MatrixXd source = walk("35_02");
  source.col(3).setZero();  // no tilt: the heading is then a rotation about the vertical
  source.col(5).setZero();
  Eigen::MatrixXd turned = source;
  const double angle = 90.0, c = std::cos(angle * M_PI / 180.0), s = std::sin(angle * M_PI / 180.0);
  turned.col(0) = c * source.col(0) + s * source.col(2);
  turned.col(2) = -s * source.col(0) + c * source.col(2);
  turned.col(4).array() += angle;
  // The turn is the one forward kinematics makes of a heading 90 degrees on.
  PhysicsMotion a{skeleton(), source, 30.0, 1.0, ""}, b{skeleton(), turned, 30.0, 1.0, ""};
  const auto pa = computePositions(a), pb = computePositions(b);
  const Eigen::Vector3d head = pa.positions[10].col(16), root = pa.positions[10].col(0);
  const Eigen::Vector3d headTurned = pb.positions[10].col(16), rootTurned = pb.positions[10].col(0);
  const Eigen::Vector3d offset = head - root, offsetTurned = headTurned - rootTurned;
  EXPECT_NEAR(offsetTurned.x(), c * offset.x() + s * offset.z(), 1e-6);
  EXPECT_NEAR(offsetTurned.z(), -s * offset.x() + c * offset.z(), 1e-6);

  const DetailResult result = transferDetail(turned, {source}, channels);
  for (Eigen::Index t = 6; t + 6 < turned.rows(); ++t)
    EXPECT_LE((result.frames.row(t) - turned.row(t)).cwiseAbs().maxCoeff(), 1e-6) << t;
}

// A real walk smoothed by the detail's own low-pass (its jerk falls to under 60%, the models'
// walks are at 55-60%), given the detail of four other real walks: its jerk comes back to
// within 20% of its own as captured, and its low band (the gait) moves by little.
TEST(MotionDetail, ASmoothedWalkGetsTheJerkOfRealWalksBack) {
  const Eigen::MatrixXd real = walk("35_03");
  const DetailChannels channels = detailChannels(skeleton());
  const Eigen::MatrixXd smooth = lowBand(real, 2);
  const double realJerk = jerkOf(real), smoothJerk = jerkOf(smooth);
  EXPECT_LT(smoothJerk, 0.6 * realJerk);
  const DetailResult result = transferDetail(
      smooth, {walk("35_01"), walk("35_02"), walk("35_04"), walk("35_05")}, channels);
  const double textured = jerkOf(result.frames);
  EXPECT_GT(textured, 0.8 * realJerk) << smoothJerk << " -> " << textured;
  EXPECT_LT(textured, 1.2 * realJerk) << smoothJerk << " -> " << textured;
  EXPECT_GE(result.segments, 1);
  EXPECT_LT(result.segments, real.rows() / 4);  // runs, not a jump every frame
  const Eigen::MatrixXd lowBefore = lowBand(smooth, 2), lowAfter = lowBand(result.frames, 2);
  double gap = 0.0;
  for (int c : channels.matched)
    gap += (lowAfter.col(c) - lowBefore.col(c)).cwiseAbs().mean() / channels.matched.size();
  EXPECT_LT(gap, 1.0);  // degrees, mean over frames and bone channels
  // Cleaned up, its own contacts do not slide: the detail's kinks near a landing do not
  // leave a planted span unpinned.
  PhysicsMotion motion{skeleton(), result.frames, 30.0, asfLengthToMetres(skeleton()), ""};
  motion.frames = cleanupMotion(motion).frames;
  const PhysicsReport cleaned = physicsReport(motion);
  EXPECT_LE(std::max(cleaned.feet[0].maxDrift, cleaned.feet[1].maxDrift), 2.0);
}

// A real walk given seven other walks' detail keeps its jerk (it trades captured detail for
// captured detail) and matches well; a jog against the walks matches poorly.
TEST(MotionDetail, ARealWalkKeepsItsJerkAndAJogMatchesPoorly) {
  const DetailChannels channels = detailChannels(skeleton());
  std::vector<Eigen::MatrixXd> walks;
  for (const char* name : {"35_01", "35_02", "35_03", "35_04", "35_05", "35_06", "35_07"})
    walks.push_back(walk(name));
  const Eigen::MatrixXd real = walk("35_08");
  const DetailResult walked = transferDetail(real, walks, channels);
  EXPECT_NEAR(jerkOf(walked.frames), jerkOf(real), 0.05 * jerkOf(real));
  EXPECT_LT(walked.meanMatchDistance, 1.0);
  const DetailResult jogged = transferDetail(walk("35_17"), walks, channels);
  EXPECT_GT(jogged.meanMatchDistance, kPoorDetailMatch);
}

TEST(MotionDetail, UnwrapsHeadingsAndRefusesBadInput) {
  Eigen::MatrixXd wrapped(4, 1);
  wrapped << 170.0, -175.0, -160.0, 178.0;
  const Eigen::MatrixXd unwrapped = unwrapDegrees(wrapped, {0});
  EXPECT_DOUBLE_EQ(unwrapped(1, 0), 185.0);
  EXPECT_DOUBLE_EQ(unwrapped(2, 0), 200.0);
  EXPECT_DOUBLE_EQ(unwrapped(3, 0), 178.0);

  const DetailChannels channels = detailChannels(skeleton());
  const Eigen::MatrixXd motion = walk("35_01");
  expectInvalid([&] { transferDetail(motion, {motion.leftCols(10)}, channels); },
                "source sequence 0 has 10 channels, the motion 62");
  expectInvalid([&] { transferDetail(motion, {motion.topRows(5)}, channels); },
                "no source sequence of at least 8 finite frames");
  DetailOptions options;
  options.jumpCost = -1.0;
  expectInvalid([&] { transferDetail(motion, {motion}, channels, options); }, "jump cost");
  options = DetailOptions{};
  options.smoothingPasses = 0;
  expectInvalid([&] { transferDetail(motion, {motion}, channels, options); }, "smoothing passes");
  // A motion too long for the path's bound is refused, naming the most it could take.
  options = DetailOptions{};
  // The source's frames but the filter's reach (2) at either end are candidates.
  const Eigen::Index candidates = motion.rows() - 4;
  options.maxPathBits = 1000.0 * static_cast<double>(candidates);
  Eigen::MatrixXd longer(1001, motion.cols());
  for (Eigen::Index f = 0; f < longer.rows(); ++f) longer.row(f) = motion.row(f % motion.rows());
  expectInvalid([&] { transferDetail(longer, {motion}, channels, options); },
                "1001 frames against " + std::to_string(candidates) +
                    " source frames is too long for one path (at most 1000 frames");
  EXPECT_NO_THROW(transferDetail(longer.topRows(1000), {motion}, channels, options));
  Eigen::MatrixXd broken = motion;
  broken(3, 7) = std::nan("");
  expectInvalid([&] { transferDetail(broken, {motion}, channels); }, "not finite");
}

}  // namespace
}  // namespace motionlab
