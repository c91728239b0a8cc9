// Unit tests of the ASF / AMC reader and writer (io/asf_amc.h).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/asf_amc.h"
#include "io/parse_error.h"

using namespace motionlab;

namespace {

const std::string kCmuDir = std::string(MOTIONLAB_SOURCE_DATA_DIR) + "/cmu35";
const std::string kTestData = MOTIONLAB_TEST_DATA_DIR;

Eigen::Matrix3d rot(int axis, double degrees) { return axisRotation(axis, degrees * kPi / 180.0); }

std::filesystem::path tempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("motionlab_test_" + name);
}

}  // namespace

TEST(AsfReader, ReadsCmuSubject35Skeleton) {
  const AsfSkeleton skeleton = readAsf(kCmuDir + "/35.asf");
  EXPECT_EQ(skeleton.name, "VICON");
  EXPECT_EQ(skeleton.version, "1.10");
  EXPECT_DOUBLE_EQ(skeleton.lengthUnit, 0.45);
  EXPECT_TRUE(skeleton.anglesInDegrees);
  ASSERT_EQ(skeleton.bones.size(), 30u);
  EXPECT_EQ(skeleton.channelCount(), 62);
  EXPECT_EQ(skeleton.rootOrder.size(), 6u);

  const AsfBone& femur = skeleton.bones[static_cast<size_t>(skeleton.findBone("lfemur"))];
  EXPECT_EQ(femur.id, 2);
  EXPECT_NEAR(femur.direction.x(), 0.34202, 1e-6);
  EXPECT_NEAR(femur.direction.y(), -0.939693, 1e-6);
  EXPECT_NEAR(femur.direction.norm(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(femur.length, 7.41015);
  EXPECT_EQ(femur.axisDegrees, Eigen::Vector3d(0, 0, 20));
  EXPECT_EQ(femur.axisOrder, parseRotationOrder("XYZ"));
  ASSERT_EQ(femur.dofs.size(), 3u);
  EXPECT_EQ(femur.dofs[2], Dof::Rz);
  ASSERT_EQ(femur.limits.size(), 3u);
  EXPECT_EQ(femur.limits[0], std::make_pair(-160.0, 20.0));
  EXPECT_EQ(femur.limits[2], std::make_pair(-60.0, 70.0));
  EXPECT_EQ(skeleton.bones[static_cast<size_t>(femur.parent)].name, "lhipjoint");

  const AsfBone& humerus = skeleton.bones[static_cast<size_t>(skeleton.findBone("rhumerus"))];
  EXPECT_EQ(humerus.axisDegrees, Eigen::Vector3d(180, 30, 90));

  ASSERT_EQ(skeleton.rootChildren.size(), 3u);
  EXPECT_EQ(skeleton.bones[static_cast<size_t>(skeleton.rootChildren[2])].name, "lowerback");
  const AsfBone& thorax = skeleton.bones[static_cast<size_t>(skeleton.findBone("thorax"))];
  ASSERT_EQ(thorax.children.size(), 3u);

  // Channel layout equals the benchmark's 62 columns.
  std::ifstream names(kCmuDir + "/channel_names_62.txt");
  std::vector<std::string> expected;
  for (int index; names >> index;) {
    std::string name;
    names >> name;
    expected.push_back(name);
  }
  EXPECT_EQ(skeleton.channelNames(), expected);
}

TEST(AmcReader, ReadsKnownFramesOfCmuTrial) {
  const AsfSkeleton skeleton = readAsf(kCmuDir + "/35.asf");
  const AmcMotion motion = readAmc(kCmuDir + "/35_01.amc", skeleton);
  ASSERT_EQ(motion.frames.rows(), 358);
  ASSERT_EQ(motion.frames.cols(), 62);
  EXPECT_EQ(motion.firstFrameNumber, 1);
  // Frame 1, as printed in the file (root first, bones in file order, stored in ASF order).
  const Eigen::VectorXd first = motion.frames.row(0);
  EXPECT_DOUBLE_EQ(first[0], 4.40047);
  EXPECT_DOUBLE_EQ(first[5], -7.42612);
  const int lfemur = skeleton.firstChannelOfBone(skeleton.findBone("lfemur"));
  EXPECT_DOUBLE_EQ(first[lfemur], -27.9936);
  EXPECT_DOUBLE_EQ(first[lfemur + 2], -9.04925);
  const int rclavicle = skeleton.firstChannelOfBone(skeleton.findBone("rclavicle"));
  EXPECT_DOUBLE_EQ(first[rclavicle + 1], 1.78906e-014);
  // Frame 357: "lfoot -7.74235 -10.8415", "ltoes -24.3226".
  const int lfoot = skeleton.firstChannelOfBone(skeleton.findBone("lfoot"));
  EXPECT_DOUBLE_EQ(motion.frames(356, lfoot), -7.74235);
  EXPECT_DOUBLE_EQ(motion.frames(356, lfoot + 1), -10.8415);
  EXPECT_DOUBLE_EQ(motion.frames(356, lfoot + 2), -24.3226);
}

TEST(AmcReader, AnyBoneOrderRadiansAndCrlf) {
  const AsfSkeleton skeleton = readAsf(kTestData + "/asf/tiny.asf");
  EXPECT_EQ(skeleton.documentation, "made for the MotionLab tests");
  ASSERT_EQ(skeleton.channelCount(), 10);
  EXPECT_TRUE(std::isinf(skeleton.bones[1].limits[0].first));
  const AmcMotion motion = readAmc(kTestData + "/asf/tiny.amc", skeleton);
  ASSERT_EQ(motion.frames.rows(), 2);
  Eigen::VectorXd second(10);
  second << 1, 2, 3, 0, 90, 0, 10, 20, 30, 0;
  EXPECT_EQ(Eigen::VectorXd(motion.frames.row(1)), second);

  const AmcMotion radians = readAmc(kTestData + "/asf/tiny_radians_crlf.amc", skeleton);
  ASSERT_EQ(radians.frames.rows(), 1);
  EXPECT_NEAR(radians.frames(0, 4), 90.0, 1e-12);
  EXPECT_NEAR(radians.frames(0, 6), radToDeg(0.5), 1e-12);
  EXPECT_NEAR(radians.frames(0, 9), radToDeg(1.0), 1e-12);
  EXPECT_EQ(radians.frames(0, 0), 0.0);
}

TEST(AsfKinematics, HandComputedPositions) {
  const AsfSkeleton skeleton = readAsf(kTestData + "/asf/tiny.asf");
  const AmcMotion motion = readAmc(kTestData + "/asf/tiny.amc", skeleton);
  // Frame 1: root at (1,2,3), thigh at rest, shin rx = 90 about its own axis (tilted 20
  // degrees about Z): local rotation C Rx(90) C^-1 with C = Rz(20).
  const Pose pose = forwardKinematics(skeleton, motion.frames.row(0).transpose());
  const Eigen::Vector3d root(1, 2, 3);
  const Eigen::Vector3d knee = root + Eigen::Vector3d(0, -2, 0);
  const Eigen::Matrix3d shinLocal = rot(2, 20) * rot(0, 90) * rot(2, -20);
  const Eigen::Vector3d ankle = knee + shinLocal * Eigen::Vector3d(0, -3, 0);
  EXPECT_LT((pose.positions[0] - root).norm(), 1e-14);
  EXPECT_LT((pose.positions[1] - knee).norm(), 1e-14);
  EXPECT_LT((pose.positions[2] - ankle).norm(), 1e-14);
  EXPECT_LT((pose.positions[3] - (root + Eigen::Vector3d(0, 1, 0))).norm(), 1e-14);
  EXPECT_LT((pose.rotations[2] - shinLocal).norm(), 1e-14);

  // Frame 2: root yaw 90 degrees, thigh (10, 20, 30) in XYZ order about its tilted axes.
  const Pose turned = forwardKinematics(skeleton, motion.frames.row(1).transpose());
  const Eigen::Matrix3d rootRotation = rot(1, 90);
  const Eigen::Matrix3d thighLocal =
      rot(2, 20) * (rot(2, 30) * rot(1, 20) * rot(0, 10)) * rot(2, -20);
  const Eigen::Vector3d knee2 = root + rootRotation * thighLocal * Eigen::Vector3d(0, -2, 0);
  const Eigen::Vector3d ankle2 = knee2 + rootRotation * thighLocal * Eigen::Vector3d(0, -3, 0);
  EXPECT_LT((turned.positions[1] - knee2).norm(), 1e-13);
  EXPECT_LT((turned.positions[2] - ankle2).norm(), 1e-13);
  EXPECT_LT((turned.positions[3] - (root + rootRotation * Eigen::Vector3d(0, 1, 0))).norm(), 1e-14);

  EXPECT_THROW(forwardKinematics(skeleton, Eigen::VectorXd::Zero(9)), std::invalid_argument);
}

TEST(AsfKinematics, CmuWalkKeepsBoneLengthsAndFeetOnOneGround) {
  const AsfSkeleton skeleton = readAsf(kCmuDir + "/35.asf");
  const AmcMotion motion = readAmc(kCmuDir + "/35_01.amc", skeleton);
  const size_t ltoes = static_cast<size_t>(skeleton.findBone("ltoes")) + 1;
  const size_t rtoes = static_cast<size_t>(skeleton.findBone("rtoes")) + 1;
  const size_t head = static_cast<size_t>(skeleton.findBone("head")) + 1;
  double minLeft = 1e9, minRight = 1e9, lowestOther = 1e9;
  for (Eigen::Index f = 0; f < motion.frames.rows(); ++f) {
    const Pose pose = forwardKinematics(skeleton, motion.frames.row(f).transpose());
    for (size_t b = 0; b < skeleton.bones.size(); ++b) {
      const AsfBone& bone = skeleton.bones[b];
      const Eigen::Vector3d start =
          pose.positions[bone.parent < 0 ? 0 : static_cast<size_t>(bone.parent) + 1];
      ASSERT_NEAR((pose.positions[b + 1] - start).norm(), bone.length, 1e-9) << bone.name;
      // Knees and everything above them (tibia ends are ankles, close to the floor).
      const std::string& n = bone.name;
      if (n.find("foot") == std::string::npos && n.find("toes") == std::string::npos &&
          n.find("tibia") == std::string::npos)
        lowestOther = std::min(lowestOther, pose.positions[b + 1].y());
    }
    minLeft = std::min(minLeft, pose.positions[ltoes].y());
    minRight = std::min(minRight, pose.positions[rtoes].y());
    // Upright walking (Y up): the head stays well above both feet.
    EXPECT_GT(pose.positions[head].y() - pose.positions[ltoes].y(), 20.0);
  }
  // Both feet reach the same floor, and nothing but the feet goes that low.
  EXPECT_LT(std::abs(minLeft - minRight), 0.5);
  EXPECT_GT(lowestOther, std::max(minLeft, minRight) + 5.0);
}

TEST(AsfAmcWriter, RoundTripsSkeletonAndFramesExactly) {
  const AsfSkeleton skeleton = readAsf(kCmuDir + "/35.asf");
  const AmcMotion motion = readAmc(kCmuDir + "/35_02.amc", skeleton);
  const auto asfPath = tempPath("roundtrip.asf"), amcPath = tempPath("roundtrip.amc");
  writeAsfFile(asfPath.string(), skeleton);
  writeAmcFile(amcPath.string(), skeleton, motion.frames);
  const AsfSkeleton again = readAsf(asfPath.string());
  ASSERT_EQ(again.bones.size(), skeleton.bones.size());
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const AsfBone &x = skeleton.bones[b], &y = again.bones[b];
    EXPECT_EQ(x.name, y.name);
    EXPECT_LT((x.direction - y.direction).norm(), 1e-15);  // renormalised on reading
    EXPECT_EQ(x.length, y.length);
    EXPECT_EQ(x.axisDegrees, y.axisDegrees);
    EXPECT_EQ(x.axisOrder, y.axisOrder);
    EXPECT_EQ(x.dofs, y.dofs);
    EXPECT_EQ(x.limits, y.limits);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.children, y.children);
  }
  EXPECT_EQ(again.documentation, skeleton.documentation);
  EXPECT_EQ(again.channelNames(), skeleton.channelNames());
  const AmcMotion reread = readAmc(amcPath.string(), again);
  EXPECT_EQ(reread.frames, motion.frames);
  std::filesystem::remove(asfPath);
  std::filesystem::remove(amcPath);
}

TEST(AsfAmcWriter, RefusesNonFiniteFramesAndLeavesNoFile) {
  const AsfSkeleton skeleton = readAsf(kTestData + "/asf/tiny.asf");
  Eigen::MatrixXd frames = Eigen::MatrixXd::Zero(2, skeleton.channelCount());
  frames(1, 3) = std::nan("");
  const auto path = tempPath("nan.amc");
  std::filesystem::remove(path);
  EXPECT_THROW(writeAmcFile(path.string(), skeleton, frames), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(writeAmcFile(path.string(), skeleton, Eigen::MatrixXd::Zero(2, 3)),
               std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// Every file of the bad-input corpus gives a ParseError naming the file (and the line
// where there is one), never a crash or a silent result.
struct BadFile {
  const char* name;
  int line;  // expected line, 0 when the error is about the file as a whole
  const char* fragment;
};

// Runs `read` on a corpus file and checks the ParseError it must throw.
template <typename Read>
void expectClearError(const BadFile& bad, Read read) {
  const std::string path = kTestData + "/bad/" + bad.name;
  try {
    read(path);
    FAIL() << "no error for " << path;
  } catch (const ParseError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find(bad.name), std::string::npos) << what;
    EXPECT_EQ(error.line(), bad.line) << what;
    EXPECT_NE(what.find(bad.fragment), std::string::npos) << what;
  }
}

class AsfBadInput : public ::testing::TestWithParam<BadFile> {};

TEST_P(AsfBadInput, GivesClearError) {
  expectClearError(GetParam(), [](const std::string& path) { readAsf(path); });
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, AsfBadInput,
    ::testing::Values(BadFile{"asf_truncated.asf", 43, "unbalanced"},
                      BadFile{"asf_short_direction.asf", 19, "needs 3 numbers"},
                      BadFile{"asf_nonnumeric_length.asf", 31, "not a number"},
                      BadFile{"asf_nan_length.asf", 31, "not a finite number"},
                      BadFile{"asf_unknown_bone_in_hierarchy.asf", 46, "unknown bone 'knee'"},
                      BadFile{"asf_unknown_dof.asf", 33, "unknown dof 'qq'"},
                      BadFile{"asf_duplicate_bone.asf", 35, "used twice"},
                      BadFile{"asf_missing_limit.asf", 26, "3 dofs but only 2 limits"},
                      BadFile{"asf_bad_axis_order.asf", 21, "not a permutation"},
                      BadFile{"asf_no_hierarchy.asf", 0, "no :hierarchy"},
                      BadFile{"asf_two_parents.asf", 46, "bone 'spine' has two parents"},
                      BadFile{"asf_empty.asf", 0, "empty"}, BadFile{"asf_binary.asf", 1, "binary"},
                      BadFile{"asf_radians_overflow.asf", 21, "too large to express in degrees"}),
    [](const auto& info) {
      std::string name = info.param.name;
      return name.substr(0, name.find('.'));
    });

class AmcBadInput : public ::testing::TestWithParam<BadFile> {};

TEST_P(AmcBadInput, GivesClearError) {
  const AsfSkeleton skeleton = readAsf(kTestData + "/asf/tiny.asf");
  expectClearError(GetParam(), [&](const std::string& path) { readAmc(path, skeleton); });
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, AmcBadInput,
    ::testing::Values(BadFile{"amc_wrong_dof_count.amc", 5, "needs 3 values, found 2"},
                      BadFile{"amc_unknown_bone.amc", 6, "unknown bone 'knee'"},
                      BadFile{"amc_nonnumeric.amc", 5, "not a number"},
                      BadFile{"amc_nan.amc", 5, "not a finite number"},
                      BadFile{"amc_inf.amc", 5, "not a finite number"},
                      BadFile{"amc_overflow.amc", 5, "not a finite number"},
                      BadFile{"amc_truncated_frame.amc", 9,
                              "lacks bones the first frame lists: shin"},
                      BadFile{"amc_skipped_frame.amc", 7, "where 2 was expected"},
                      BadFile{"amc_repeated_bone.amc", 6, "appears twice"},
                      BadFile{"amc_no_frame_number.amc", 3, "before the first frame number"},
                      BadFile{"amc_absurd_frame_number.amc", 3, "out of range"},
                      BadFile{"amc_no_frames.amc", 0, "no frames"},
                      BadFile{"amc_empty.amc", 0, "empty"}, BadFile{"amc_binary.amc", 2, "binary"},
                      BadFile{"amc_radians_overflow.amc", 9, "too large to express in degrees"}),
    [](const auto& info) {
      std::string name = info.param.name;
      return name.substr(0, name.find('.'));
    });
