// PlantedRoot (core/physics/planted_root.h): on a real walk the root that follows the planted
// foot keeps the walk's pace; a known slide added to the root's steps (the feet then glide)
// is taken out again; bad options and sizes are refused with a clear message.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "core/motion/cmu35_representation.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/planted_root.h"
#include "io/asf_amc.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::cmuData;
using test_support::expectInvalid;

struct Walk {
  AsfSkeleton skeleton;
  Cmu35Gplvm59 rows;
  Cmu35RootState initial;
  double unit = 0.0;
};

// CMU 35_01 at 30 fps in the 59-dim representation, and the root state it starts from.
Walk walk01() {
  Walk walk;
  walk.skeleton = readAsf(cmuData("35.asf"));
  const Eigen::MatrixXd frames = readAmc(cmuData("35_01.amc"), walk.skeleton).frames;
  Eigen::MatrixXd raw(frames.rows() / 4, frames.cols());
  for (Eigen::Index f = 0; f < raw.rows(); ++f) raw.row(f) = frames.row(4 * f);
  walk.rows = toGplvm59({Sequence{"35_01", raw, {}}});
  walk.initial = Cmu35RootState{raw(0, 0), raw(0, 2), raw(0, 4)};  // root TX, TZ, RY
  walk.unit = asfLengthToMetres(walk.skeleton);
  return walk;
}

// Every row after the first through the planted root; `used` receives the corrector.
Eigen::MatrixXd planted(const Walk& walk, Eigen::MatrixXd rows,
                        std::optional<PlantedRoot>* used = nullptr) {
  PlantedRoot root(walk.skeleton, walk.unit, walk.rows.constantChannelValues, walk.initial,
                   walk.rows.values, 1);
  for (Eigen::Index t = 1; t < rows.rows(); ++t) root.correct(rows.row(t));
  if (used != nullptr) used->emplace(root);
  return rows;
}

// Mean horizontal root speed (m/s) of rows at 30 fps.
double rootSpeed(const Walk& walk, const Eigen::MatrixXd& rows) {
  double sum = 0.0;
  for (Eigen::Index t = 1; t < rows.rows(); ++t)
    sum += std::hypot(rows(t, kCmu35Gplvm59DxColumn), rows(t, kCmu35Gplvm59DzColumn));
  return sum / static_cast<double>(rows.rows() - 1) * walk.unit * 30.0;
}

TEST(PlantedRoot, KeepsARealWalksPace) {
  const Walk walk = walk01();
  std::optional<PlantedRoot> used;
  const Eigen::MatrixXd corrected = planted(walk, walk.rows.values, &used);
  const double real = rootSpeed(walk, walk.rows.values);
  EXPECT_NEAR(real, 1.29, 0.03);
  // The real feet roll and slip a little, so the pace moves by a few percent, not more.
  EXPECT_NEAR(rootSpeed(walk, corrected), real, 0.08 * real);
  EXPECT_GT(used->framesFollowingAFoot(), 0.9 * used->framesSeen());
  EXPECT_LT(used->meanShiftMetres(), 0.006);
  // Only the two ground-plane steps change.
  Eigen::MatrixXd others = corrected - walk.rows.values;
  others.col(kCmu35Gplvm59DxColumn).setZero();
  others.col(kCmu35Gplvm59DzColumn).setZero();
  EXPECT_EQ(others.cwiseAbs().maxCoeff(), 0.0);
}

TEST(PlantedRoot, TakesOutAKnownSlide) {
  const Walk walk = walk01();
  // The root runs 0.3 units (1.7 cm) per frame ahead of the legs: +0.5 m/s of gliding feet.
  Eigen::MatrixXd slid = walk.rows.values;
  slid.col(kCmu35Gplvm59DzColumn).array() -= 0.3;
  const double real = rootSpeed(walk, planted(walk, walk.rows.values));
  EXPECT_GT(rootSpeed(walk, slid), real + 0.4);
  const Eigen::MatrixXd corrected = planted(walk, slid);
  EXPECT_NEAR(rootSpeed(walk, corrected), real, 0.05 * real);
}

// Without preceding rows (a sample from the trial's first time stamp) the first frame has
// nothing to follow: it is kept, and anchors the second.
TEST(PlantedRoot, WithoutPrecedingRowsTheFirstFrameIsKept) {
  const Walk walk = walk01();
  Eigen::MatrixXd slid = walk.rows.values;
  slid.col(kCmu35Gplvm59DzColumn).array() -= 0.3;
  PlantedRoot root(walk.skeleton, walk.unit, walk.rows.constantChannelValues, walk.initial,
                   walk.rows.values, 0);
  Eigen::MatrixXd corrected = slid;
  for (Eigen::Index t = 0; t < corrected.rows(); ++t) root.correct(corrected.row(t));
  EXPECT_EQ(corrected.row(0), slid.row(0));
  EXPECT_EQ(root.framesSeen(), corrected.rows());
  EXPECT_LE(root.framesFollowingAFoot(), root.framesSeen() - 1);
  EXPECT_GT(root.framesFollowingAFoot(), 0.9 * root.framesSeen());
  EXPECT_NEAR(rootSpeed(walk, corrected), rootSpeed(walk, planted(walk, walk.rows.values)), 0.1);
}

// The pass over a whole clip: the change to the steps smoothed over 0.6 frame keeps the pace
// and the total change, and its frame-to-frame jumps shrink; smoothing 0 is the plain pass.
TEST(PlantedRoot, TheSmoothedPassKeepsThePaceAndSoftensTheJolts) {
  const Walk walk = walk01();
  Eigen::MatrixXd slid = walk.rows.values;
  slid.col(kCmu35Gplvm59DzColumn).array() -= 0.3;
  auto pass = [&](double smoothing) {
    PlantedRoot root(walk.skeleton, walk.unit, walk.rows.constantChannelValues, walk.initial,
                     walk.rows.values, 1);
    Eigen::MatrixXd rows = slid.bottomRows(slid.rows() - 1);
    applyPlantedRoot(root, rows, smoothing);
    return rows;
  };
  const Eigen::MatrixXd plain = pass(0.0), smooth = pass(kPlantedRootSmoothingFrames);
  EXPECT_EQ(plain, planted(walk, slid).bottomRows(slid.rows() - 1));
  EXPECT_NEAR(rootSpeed(walk, smooth), rootSpeed(walk, plain), 0.01 * rootSpeed(walk, plain));
  auto jolts = [](const Eigen::MatrixXd& rows) {
    const Eigen::MatrixXd steps = rows.middleCols(kCmu35Gplvm59DxColumn, 2);
    return (steps.bottomRows(steps.rows() - 1) - steps.topRows(steps.rows() - 1)).norm();
  };
  EXPECT_LT(jolts(smooth), 0.8 * jolts(plain));
  // Only the steps change, as in the plain pass.
  Eigen::MatrixXd others = smooth - plain;
  others.middleCols(kCmu35Gplvm59DxColumn, 2).setZero();
  EXPECT_EQ(others.cwiseAbs().maxCoeff(), 0.0);
  Eigen::MatrixXd rows = slid;
  PlantedRoot root(walk.skeleton, walk.unit, walk.rows.constantChannelValues, walk.initial,
                   walk.rows.values, 1);
  expectInvalid([&] { applyPlantedRoot(root, rows, -1.0); }, "smoothing must be >= 0 frames");
  Eigen::MatrixXd narrow = Eigen::MatrixXd::Zero(3, 10);
  expectInvalid([&] { smoothRootSteps(narrow, 1.0); }, "rows of 10 columns, expected 59");
}

TEST(PlantedRoot, RefusesBadOptionsAndSizes) {
  const Walk walk = walk01();
  const Eigen::VectorXd& constants = walk.rows.constantChannelValues;
  PlantedRootOptions negative;
  negative.heightThreshold = -0.01;
  expectInvalid(
      [&] {
        PlantedRoot(walk.skeleton, walk.unit, constants, walk.initial, walk.rows.values, 1,
                    negative);
      },
      "height threshold must be >= 0");
  PlantedRootOptions fade;
  fade.fadeHeight = 0.01;
  expectInvalid(
      [&] {
        PlantedRoot(walk.skeleton, walk.unit, constants, walk.initial, walk.rows.values, 1, fade);
      },
      "fade height must be finite and at least the height threshold");
  expectInvalid(
      [&] { PlantedRoot(walk.skeleton, walk.unit, constants, walk.initial, walk.rows.values, -1); },
      "-1 preceding rows");
  PlantedRoot root(walk.skeleton, walk.unit, constants, walk.initial, walk.rows.values, 1);
  Eigen::RowVectorXd shortRow = Eigen::RowVectorXd::Zero(10);
  expectInvalid([&] { root.correct(shortRow); }, "a row of 10 values, expected 59");
}

}  // namespace
}  // namespace motionlab
