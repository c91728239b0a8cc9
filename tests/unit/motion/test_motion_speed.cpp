// Frame speeds by central differences (a known uniform and accelerating motion), the root
// translation channels of ASF and BVH layouts, the root's horizontal speed in m/s, refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "core/motion/motion_speed.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::expectInvalid;

TEST(MotionSpeed, CentralDifferencesOfAKnownMotion) {
  // x = 3 t, y = 4 t at 10 fps: 5 units per second everywhere.
  Eigen::MatrixXd uniform(6, 2);
  for (int f = 0; f < 6; ++f) uniform.row(f) << 0.3 * f, 0.4 * f;
  const Eigen::VectorXd speed = frameSpeed(uniform, 10.0);
  ASSERT_EQ(speed.size(), 6);
  for (int f = 0; f < 6; ++f) EXPECT_NEAR(speed(f), 5.0, 1e-12) << f;
  // x = t^2 at 1 fps: the central difference is exact inside (2 t), one-sided at the ends.
  Eigen::MatrixXd accelerating(5, 1);
  for (int f = 0; f < 5; ++f) accelerating(f, 0) = f * f;
  const Eigen::VectorXd v = frameSpeed(accelerating, 1.0);
  EXPECT_DOUBLE_EQ(v(0), 1.0);
  EXPECT_DOUBLE_EQ(v(2), 4.0);
  EXPECT_DOUBLE_EQ(v(4), 7.0);
  EXPECT_EQ(frameSpeed(Eigen::MatrixXd::Ones(1, 3), 30.0).size(), 1);
  EXPECT_DOUBLE_EQ(frameSpeed(Eigen::MatrixXd::Ones(1, 3), 30.0)(0), 0.0);
  expectInvalid([&] { frameSpeed(uniform, 0.0); }, "frame rate must be positive");
  Eigen::MatrixXd bad = uniform;
  bad(2, 1) = std::nan("");
  expectInvalid([&] { frameSpeed(bad, 10.0); }, "NaN");
}

TEST(MotionSpeed, FindsTheRootTranslationChannels) {
  const std::array<int, 3> asf =
      rootTranslationChannels({"root.TX", "root.TY", "root.TZ", "root.RX", "lfemur.rx"});
  EXPECT_EQ(asf, (std::array<int, 3>{0, 1, 2}));
  const std::array<int, 3> bvh = rootTranslationChannels(
      {"Hips.Zrotation", "Hips.Xposition", "Hips.Yposition", "Hips.Zposition", "Knee.Xposition"});
  EXPECT_EQ(bvh, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(rootTranslationChannels({"a", "b", "root.TX"}), (std::array<int, 3>{-1, -1, -1}));
}

TEST(MotionSpeed, RootHorizontalSpeedIgnoresHeightAndConvertsUnits) {
  // Root moves 2 units per frame along z and bobs in y; 30 fps, 0.5 m per unit: 30 m/s.
  Eigen::MatrixXd frames = Eigen::MatrixXd::Zero(4, 4);
  for (int f = 0; f < 4; ++f) frames.row(f) << 0.0, (f % 2) * 7.0, 2.0 * f, 1.0;
  const Eigen::VectorXd speed = rootHorizontalSpeed(frames, {0, 1, 2}, 30.0, 0.5);
  for (int f = 0; f < 4; ++f) EXPECT_NEAR(speed(f), 30.0, 1e-12) << f;
  expectInvalid(
      [&] {
        rootHorizontalSpeed(frames, {0, 1, 5}, 30.0, 0.5);
      },
      "channel 5 outside the 4 channels");
  expectInvalid(
      [&] {
        rootHorizontalSpeed(frames, {0, 1, 2}, 30.0, -1.0);
      },
      "metres per unit must be positive");
}

}  // namespace
}  // namespace motionlab
