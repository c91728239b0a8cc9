// The gait phase and support states: the phase between known strikes (and its extrapolation
// and refusals), support from planted flags, and the whole computation on CMU 35_01, where
// the right foot lands half-way through each left stride.
#include <gtest/gtest.h>

#include <cmath>

#include "core/motion/skeleton_conversion.h"
#include "core/physics/gait_phase.h"
#include "io/asf_amc.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::cmuData;
using test_support::expectInvalid;

TEST(GaitPhase, RisesLinearlyBetweenStrikesAndContinuesOneStrideBeyond) {
  const Eigen::VectorXd phase = phaseBetweenStrikes({10, 20, 40}, 70);
  ASSERT_EQ(phase.size(), 70);
  EXPECT_DOUBLE_EQ(phase(10), 0.0);
  EXPECT_DOUBLE_EQ(phase(15), 0.5);
  EXPECT_DOUBLE_EQ(phase(19), 0.9);
  EXPECT_DOUBLE_EQ(phase(20), 0.0);
  EXPECT_DOUBLE_EQ(phase(30), 0.5);  // the second stride is twice as long
  // Before the first strike: the first stride's period backwards, one stride at most.
  EXPECT_DOUBLE_EQ(phase(5), 0.5);
  EXPECT_DOUBLE_EQ(phase(1), 0.1);
  EXPECT_TRUE(std::isnan(phase(0)));
  // After the last: the last stride's period (20 frames) forwards.
  EXPECT_DOUBLE_EQ(phase(50), 0.5);
  EXPECT_DOUBLE_EQ(phase(59), 0.95);
  EXPECT_TRUE(std::isnan(phase(60)));
  EXPECT_TRUE(std::isnan(phase(69)));
  for (int f = 1; f < 60; ++f) {
    EXPECT_GE(phase(f), 0.0) << f;
    EXPECT_LT(phase(f), 1.0) << f;
  }
}

TEST(GaitPhase, FewerThanTwoStrikesGiveNoPhaseAndBadStrikesAreRefused) {
  EXPECT_TRUE(phaseBetweenStrikes({}, 5).array().isNaN().all());
  EXPECT_TRUE(phaseBetweenStrikes({3}, 5).array().isNaN().all());
  expectInvalid([] { phaseBetweenStrikes({4, 2}, 10); }, "not increasing at frame 2");
  expectInvalid([] { phaseBetweenStrikes({2, 10}, 10); }, "strike frame 10 outside 0..9");
  expectInvalid([] { phaseBetweenStrikes({-1, 3}, 10); }, "strike frame -1");
}

TEST(GaitPhase, SupportFollowsThePlantedFeet) {
  const std::vector<Support> support =
      supportStates({true, true, false, false}, {true, false, true, false});
  ASSERT_EQ(support.size(), 4u);
  EXPECT_EQ(support[0], Support::Double);
  EXPECT_EQ(support[1], Support::Left);
  EXPECT_EQ(support[2], Support::Right);
  EXPECT_EQ(support[3], Support::Flight);
  EXPECT_EQ(supportName(Support::Double), "double support");
  expectInvalid([] { supportStates({true}, {}); }, "1 left and 0 right frames");
}

// A real walk: the phase is 0 at each left strike, the right foot lands near the middle of
// the left stride, both feet are down for part of the cycle and the body is never in flight
// for long (it walks, it does not run).
TEST(GaitPhase, RightFootLandsHalfWayThroughTheLeftStrideOfARealWalk) {
  PhysicsMotion walk;
  walk.skeleton = readAsf(cmuData("35.asf"));
  walk.frames = readAmc(cmuData("35_01.amc"), walk.skeleton).frames;
  walk.frameRate = 120.0;
  walk.metresPerUnit = asfLengthToMetres(walk.skeleton);
  const GaitPhase gait = gaitPhase(walk);
  const int frames = static_cast<int>(walk.frames.rows());
  ASSERT_EQ(gait.phase.size(), frames);
  ASSERT_EQ(static_cast<int>(gait.support.size()), frames);
  ASSERT_GE(gait.strikes[0].size(), 2u);
  for (int strike : gait.strikes[0]) EXPECT_DOUBLE_EQ(gait.phase(strike), 0.0);
  int between = 0;
  for (int strike : gait.strikes[1]) {
    if (strike <= gait.strikes[0].front() || strike >= gait.strikes[0].back()) continue;
    ++between;
    EXPECT_GT(gait.phase(strike), 0.35) << "right strike at frame " << strike;
    EXPECT_LT(gait.phase(strike), 0.65) << "right strike at frame " << strike;
  }
  EXPECT_GE(between, 1);
  int counts[4] = {0, 0, 0, 0};
  for (Support s : gait.support) ++counts[static_cast<int>(s)];
  EXPECT_GT(counts[static_cast<int>(Support::Double)], frames / 20);
  EXPECT_GT(counts[static_cast<int>(Support::Left)], frames / 10);
  EXPECT_GT(counts[static_cast<int>(Support::Right)], frames / 10);
  EXPECT_LT(counts[static_cast<int>(Support::Flight)], frames / 4);
  // Inside the strikes' span, the phase rises by 1 / stride length per frame.
  for (std::size_t i = 0; i + 1 < gait.strikes[0].size(); ++i) {
    const int a = gait.strikes[0][i], b = gait.strikes[0][i + 1];
    EXPECT_NEAR(gait.phase(b - 1), 1.0 - 1.0 / (b - a), 1e-12);
  }
  PhysicsMotion noRate = walk;
  noRate.frameRate = 0.0;
  expectInvalid([&] { gaitPhase(noRate); }, "frame rate must be positive");
}

}  // namespace
}  // namespace motionlab
