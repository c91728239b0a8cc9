// Unit tests of the Euler-angle conventions (core/motion/rotation.h).
#include <gtest/gtest.h>

#include <random>

#include "core/motion/rotation.h"

using namespace motionlab;

TEST(Rotation, ParsesOrdersAndRejectsNonPermutations) {
  EXPECT_EQ(parseRotationOrder("xyz"), (RotationOrder{0, 1, 2}));
  EXPECT_EQ(parseRotationOrder("ZXY"), (RotationOrder{2, 0, 1}));
  EXPECT_EQ(rotationOrderName({1, 2, 0}), "YZX");
  EXPECT_THROW(parseRotationOrder("XXY"), std::invalid_argument);
  EXPECT_THROW(parseRotationOrder("XY"), std::invalid_argument);
  EXPECT_THROW(parseRotationOrder("XYW"), std::invalid_argument);
}

TEST(Rotation, XyzMeansXAppliedFirst) {
  const Eigen::Vector3d angles(0.3, -0.7, 1.1);
  const Eigen::Matrix3d expected =
      axisRotation(2, 1.1) * axisRotation(1, -0.7) * axisRotation(0, 0.3);
  EXPECT_LT((eulerToMatrix(angles, parseRotationOrder("XYZ")) - expected).norm(), 1e-15);
}

TEST(Rotation, EulerRoundTripInEveryOrderIncludingGimbalLock) {
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(-kPi, kPi);
  for (const char* name : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    const RotationOrder order = parseRotationOrder(name);
    for (int trial = 0; trial < 500; ++trial) {
      Eigen::Vector3d angles(uniform(generator), uniform(generator), uniform(generator));
      if (trial % 4 == 0) angles[order[1]] = (trial % 8 == 0 ? 1 : -1) * kPi / 2;  // exact lock
      if (trial % 4 == 1) angles[order[1]] = kPi / 2 - 1e-9;                       // near lock
      const Eigen::Matrix3d rotation = eulerToMatrix(angles, order);
      const Eigen::Vector3d recovered = matrixToEuler(rotation, order);
      EXPECT_LT((eulerToMatrix(recovered, order) - rotation).norm(), 1e-13)
          << name << " trial " << trial;
      EXPECT_LE(std::abs(recovered[order[1]]), kPi / 2 + 1e-12);
    }
  }
}
