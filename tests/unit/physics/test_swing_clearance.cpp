// The swing clearance of real walks (the ball's height over the phase of a swing) and the lift
// of swings to a clearance, on CMU-35 walks at 30 fps.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/motion/skeleton_conversion.h"
#include "core/physics/swing_clearance.h"
#include "io/asf_amc.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::cmuData;

PhysicsMotion walkAt30(const std::string& name) {
  PhysicsMotion motion;
  motion.skeleton = readAsf(cmuData("35.asf"));
  const Eigen::MatrixXd at120 = readAmc(cmuData(name + ".amc"), motion.skeleton).frames;
  motion.frames.resize(at120.rows() / 4, at120.cols());
  for (Eigen::Index f = 0; f < motion.frames.rows(); ++f) motion.frames.row(f) = at120.row(4 * f);
  motion.frameRate = 30.0;
  motion.metresPerUnit = asfLengthToMetres(motion.skeleton);
  return motion;
}

struct Scene {
  PhysicsMotion motion = walkAt30("35_01");
  std::array<FootChain, 2> feet = findFeet(motion.skeleton);
  MotionPositions positions = computePositions(motion);
  GroundModel ground = fitGround(positions, feet);
  std::array<FootTrack, 2> tracks = detectContacts(motion, positions, feet, ground, {});
  std::array<std::vector<ContactSpan>, 2> spans{tracks[0].spans, tracks[1].spans};
};
const Scene& scene() {
  static const Scene s;
  return s;
}

bool inSpan(const std::vector<ContactSpan>& spans, int frame) {
  for (const ContactSpan& span : spans)
    if (frame >= span.start && frame < span.end) return true;
  return false;
}

TEST(SwingClearance, RealSwingsRiseAndFall) {
  const SwingProfile profile =
      swingProfile({walkAt30("35_01"), walkAt30("35_02"), walkAt30("35_03")}, {});
  ASSERT_EQ(profile.height.size(), 20u);
  EXPECT_GE(profile.swings, 12);  // three walks, both feet, several steps each
  for (double h : profile.height) EXPECT_GE(h, 0.0);
  // The ball leaves the floor and comes back: higher at mid-swing than at either end.
  EXPECT_GT(profile.at(0.5), profile.at(0.02) + 0.02);
  EXPECT_GT(profile.at(0.5), profile.at(0.98) + 0.02);
  EXPECT_LT(profile.at(0.5), 0.3);
  // at(): a bin centre gives the bin, halfway between two centres their mean.
  EXPECT_DOUBLE_EQ(profile.at(0.125), profile.height[2]);
  EXPECT_DOUBLE_EQ(profile.at(0.15), 0.5 * (profile.height[2] + profile.height[3]));
  EXPECT_THROW(swingProfile({}, {}), std::invalid_argument);
  EXPECT_THROW(swingProfile({walkAt30("35_01")}, {}, 1), std::invalid_argument);
  EXPECT_THROW(swingProfile({walkAt30("35_01")}, {}, 20, 1.5), std::invalid_argument);
}

TEST(SwingClearance, SwingsAlreadyClearAreLeftUnchanged) {
  const Scene& s = scene();
  SwingProfile below;
  below.height.assign(20, -1.0);  // a metre below the floor: every swing is clear of it
  Eigen::MatrixXd frames = s.motion.frames;
  const SwingLift lift = liftSwings(s.motion, frames, s.feet, s.ground, s.spans, below);
  EXPECT_EQ(lift.framesLifted, 0);
  EXPECT_EQ(frames, s.motion.frames);
}

TEST(SwingClearance, LowSwingsAreLiftedToTheClearance) {
  const Scene& s = scene();
  SwingProfile high;
  high.height.assign(20, 0.15);  // above most of this walk's swing
  const int taper = 3;           // frames at 30 fps
  Eigen::MatrixXd frames = s.motion.frames;
  const SwingLift lift = liftSwings(s.motion, frames, s.feet, s.ground, s.spans, high, 0.1);
  ASSERT_GT(lift.framesLifted, 0);
  PhysicsMotion after = s.motion;
  after.frames = frames;
  const MotionPositions lifted = computePositions(after);
  int checked = 0;
  for (size_t side = 0; side < 2; ++side) {
    const FootChain& leg = s.feet[side];
    const double rest = s.ground.floorHeight + s.ground.soleOffsets[side][1];
    const std::vector<ContactSpan>& spans = s.spans[side];
    for (size_t i = 0; i + 1 < spans.size(); ++i) {
      const int start = spans[i].end, end = spans[i + 1].start;
      if (end - start < 2 || end - start > 30) continue;
      // Past the taper the ball is at least at the clearance, the foot as oriented as before.
      for (int f = start + taper; f < end - taper; ++f) {
        const size_t frame = static_cast<size_t>(f);
        EXPECT_GE(lifted.positions[frame](1, leg.ballSlot()) - rest, 0.15 - 1e-4)
            << side << " frame " << f;
        // Straight up: the ball keeps its horizontal place.
        const Eigen::Vector3d moved = lifted.positions[frame].col(leg.ballSlot()) -
                                      s.positions.positions[frame].col(leg.ballSlot());
        EXPECT_LT(std::hypot(moved.x(), moved.z()), 1e-4) << side << " frame " << f;
        // The foot keeps its orientation as far as its two dofs allow (within a few degrees).
        const Eigen::Matrix3d turn = lifted.rotations[frame][leg.ballSlot()].transpose() *
                                     s.positions.rotations[frame][leg.ballSlot()];
        EXPECT_LT(Eigen::AngleAxisd(turn).angle(), 8.0 * M_PI / 180.0) << side << " frame " << f;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20);
  // Only a lifted leg's femur, tibia and foot change, and a leg never in its planted frames.
  std::vector<int> legOf(static_cast<size_t>(frames.cols()), -1);
  for (size_t side = 0; side < 2; ++side)
    for (int bone : {s.feet[side].femur, s.feet[side].tibia, s.feet[side].foot}) {
      const int first = s.motion.skeleton.firstChannelOfBone(bone);
      for (size_t d = 0; d < s.motion.skeleton.bones[static_cast<size_t>(bone)].dofs.size(); ++d)
        legOf[static_cast<size_t>(first) + d] = static_cast<int>(side);
    }
  for (Eigen::Index f = 0; f < frames.rows(); ++f)
    for (Eigen::Index c = 0; c < frames.cols(); ++c) {
      const int side = legOf[static_cast<size_t>(c)];
      if (side < 0 || inSpan(s.spans[static_cast<size_t>(side)], static_cast<int>(f))) {
        EXPECT_EQ(frames(f, c), s.motion.frames(f, c)) << "frame " << f << " channel " << c;
      }
    }
  EXPECT_LE(lift.maxLift, 0.15 + 0.05);
}

}  // namespace
}  // namespace motionlab
