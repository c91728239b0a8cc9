// Unit tests of the ASF <-> BVH conversions (core/motion/skeleton_conversion.h).
#include <gtest/gtest.h>

#include "test_support.h"

#include <cstdio>
#include <filesystem>
#include <random>

#include "core/motion/skeleton_conversion.h"
#include "io/asf_amc.h"
#include "io/bvh.h"

using namespace motionlab;
using motionlab::test_support::TempPath;

namespace {

std::string bvhData(const std::string& name) {
  return motionlab::test_support::testData("bvh/" + name);
}
using motionlab::test_support::cmuData;

double maxBoneLength(const AsfSkeleton& skeleton) {
  double scale = 0.0;
  for (const AsfBone& bone : skeleton.bones) scale = std::max(scale, bone.length);
  return scale;
}

struct Discrepancy {
  double position = 0.0;  // largest distance between corresponding points
  double rotation = 0.0;  // largest Frobenius norm of a rotation difference
};

// Compares the ASF pose with the BVH pose of an asfToBvh result: the root, the start of
// every bone (its joint), its end (every child joint / End Site of that joint) and its
// global rotation.
Discrepancy compareAsfWithBvh(const AsfSkeleton& asf, const Eigen::MatrixXd& amcFrames,
                              const BvhSkeleton& bvh, const Eigen::MatrixXd& bvhFrames) {
  Discrepancy worst;
  EXPECT_EQ(amcFrames.rows(), bvhFrames.rows());
  std::vector<int> jointOfBone;
  for (const AsfBone& bone : asf.bones) {
    jointOfBone.push_back(bvh.findJoint(bone.name));
    EXPECT_GE(jointOfBone.back(), 0) << "no BVH joint for bone " << bone.name;
    if (jointOfBone.back() < 0) return worst;
  }
  for (Eigen::Index f = 0; f < amcFrames.rows(); ++f) {
    const Pose a = forwardKinematics(asf, amcFrames.row(f).transpose());
    const Pose b = forwardKinematics(bvh, bvhFrames.row(f).transpose());
    auto position = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
      worst.position = std::max(worst.position, (p - q).norm());
    };
    auto rotation = [&](const Eigen::Matrix3d& p, const Eigen::Matrix3d& q) {
      worst.rotation = std::max(worst.rotation, (p - q).norm());
    };
    position(a.positions[0], b.positions[0]);
    rotation(a.rotations[0], b.rotations[0]);
    for (size_t bone = 0; bone < asf.bones.size(); ++bone) {
      const size_t joint = static_cast<size_t>(jointOfBone[bone]);
      const int parent = asf.bones[bone].parent;
      position(a.positions[parent < 0 ? 0 : static_cast<size_t>(parent) + 1], b.positions[joint]);
      rotation(a.rotations[bone + 1], b.rotations[joint]);
      EXPECT_FALSE(bvh.joints[joint].children.empty());
      for (int child : bvh.joints[joint].children)
        position(a.positions[bone + 1], b.positions[static_cast<size_t>(child)]);
    }
  }
  return worst;
}

// Compares a BVH pose with the pose of its bvhToAsf result. Bone b is the segment that
// ends at BVH joint b + 1 and turns with that joint's parent.
Discrepancy compareBvhWithAsf(const BvhSkeleton& bvh, const Eigen::MatrixXd& bvhFrames,
                              const AsfSkeleton& asf, const Eigen::MatrixXd& amcFrames) {
  Discrepancy worst;
  EXPECT_EQ(asf.bones.size() + 1, bvh.joints.size());
  EXPECT_EQ(amcFrames.rows(), bvhFrames.rows());
  for (Eigen::Index f = 0; f < bvhFrames.rows(); ++f) {
    const Pose b = forwardKinematics(bvh, bvhFrames.row(f).transpose());
    const Pose a = forwardKinematics(asf, amcFrames.row(f).transpose());
    worst.position = std::max(worst.position, (a.positions[0] - b.positions[0]).norm());
    worst.rotation = std::max(worst.rotation, (a.rotations[0] - b.rotations[0]).norm());
    for (size_t bone = 0; bone < asf.bones.size(); ++bone) {
      const size_t joint = bone + 1;
      const size_t parent = static_cast<size_t>(bvh.joints[joint].parent);
      worst.position =
          std::max(worst.position, (a.positions[bone + 1] - b.positions[joint]).norm());
      worst.rotation =
          std::max(worst.rotation, (a.rotations[bone + 1] - b.rotations[parent]).norm());
    }
  }
  return worst;
}

double bvhScale(const BvhSkeleton& skeleton) {
  double scale = 0.0;
  for (const BvhJoint& joint : skeleton.joints) scale = std::max(scale, joint.offset.norm());
  return scale;
}

// Root plus a chain of two bones with non-zero axis angles (dofs rx ry rz, then rx alone)
// and a second, dof-less branch: small enough to reason about, with every rotation path
// of the conversion exercised.
AsfSkeleton syntheticSkeleton() {
  AsfSkeleton skeleton;
  skeleton.name = "synthetic";
  skeleton.rootOrder = {Dof::Tx, Dof::Ty, Dof::Tz, Dof::Rz, Dof::Rx, Dof::Ry};
  skeleton.rootAxisOrder = parseRotationOrder("ZYX");
  skeleton.rootPosition = Eigen::Vector3d(0.5, 1.0, -0.25);
  skeleton.rootOrientationDegrees = Eigen::Vector3d(10.0, -5.0, 30.0);

  AsfBone upper;
  upper.id = 1;
  upper.name = "upper";
  upper.direction = Eigen::Vector3d(1.0, 2.0, 0.5).normalized();
  upper.length = 3.0;
  upper.axisDegrees = Eigen::Vector3d(10.0, -20.0, 30.0);
  upper.axisOrder = parseRotationOrder("XYZ");
  upper.dofs = {Dof::Rx, Dof::Ry, Dof::Rz};
  upper.limits.assign(3, {-180.0, 180.0});
  upper.parent = -1;
  upper.children = {1};

  AsfBone lower;
  lower.id = 2;
  lower.name = "lower";
  lower.direction = Eigen::Vector3d(0.0, -1.0, 0.0);
  lower.length = 2.0;
  lower.axisDegrees = Eigen::Vector3d(-15.0, 25.0, 40.0);
  lower.axisOrder = parseRotationOrder("ZXY");
  lower.dofs = {Dof::Rx};
  lower.limits.assign(1, {-180.0, 180.0});
  lower.parent = 0;

  AsfBone side;
  side.id = 3;
  side.name = "side";
  side.direction = Eigen::Vector3d(0.0, 0.0, 1.0);
  side.length = 1.5;
  side.parent = -1;

  skeleton.bones = {upper, lower, side};
  skeleton.rootChildren = {0, 2};
  return skeleton;
}

Eigen::MatrixXd randomFrames(const AsfSkeleton& skeleton, int count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  std::uniform_real_distribution<double> offset(-5.0, 5.0);
  const std::vector<std::string> names = skeleton.channelNames();
  Eigen::MatrixXd frames(count, skeleton.channelCount());
  for (int f = 0; f < count; ++f)
    for (int c = 0; c < frames.cols(); ++c) {
      const std::string& name = names[static_cast<size_t>(c)];
      const char kind = name[name.size() - 2];  // 't' or 'r' (root channels are upper case)
      frames(f, c) = (kind == 't' || kind == 'T') ? offset(generator) : angle(generator);
    }
  // Gimbal lock of the BVH decomposition must not break the agreement either.
  frames.row(0).setZero();
  return frames;
}

void report(const char* what, const Discrepancy& d, double scale) {
  std::printf(
      "[ precision] %s: max position error %.3g (%.3g of scale %.4g), max rotation error %.3g\n",
      what, d.position, d.position / scale, scale, d.rotation);
}

}  // namespace

TEST(Conversion, AsfToBvhLayoutFollowsTheBones) {
  const AsfSkeleton asf = syntheticSkeleton();
  const BvhConversion bvh = asfToBvh(asf, randomFrames(asf, 3, 1));
  std::vector<std::string> names;
  for (const BvhJoint& joint : bvh.skeleton.joints) names.push_back(joint.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"root", "upper", "lower", "lower_End", "side", "side_End"}));
  const auto& joints = bvh.skeleton.joints;
  // The default rotation order is ZYX (Blender imports it most exactly).
  const std::vector<BvhChannel> rootChannels{BvhChannel::Xposition, BvhChannel::Yposition,
                                             BvhChannel::Zposition, BvhChannel::Zrotation,
                                             BvhChannel::Yrotation, BvhChannel::Xrotation};
  EXPECT_EQ(joints[0].channels, rootChannels);
  EXPECT_EQ(joints[0].offset, asf.rootPosition);
  const std::vector<BvhChannel> zyx{BvhChannel::Zrotation, BvhChannel::Yrotation,
                                    BvhChannel::Xrotation};
  EXPECT_EQ(joints[1].channels, zyx);
  EXPECT_EQ(joints[2].channels, zyx);
  // A bone's joint sits at the end of its parent bone; children of the root at the root.
  EXPECT_EQ(joints[1].offset, Eigen::Vector3d::Zero());
  EXPECT_EQ(joints[2].offset, asf.bones[0].direction * asf.bones[0].length);
  EXPECT_TRUE(joints[3].endSite);
  EXPECT_EQ(joints[3].offset, asf.bones[1].direction * asf.bones[1].length);
  EXPECT_EQ(joints[0].children, (std::vector<int>{1, 4}));
  EXPECT_EQ(bvh.frames.cols(), bvh.skeleton.channelCount());
  EXPECT_EQ(bvh.frames.rows(), 3);
}

TEST(Conversion, SyntheticAsfToBvhReproducesPositionsAndRotationsInEveryOrder) {
  const AsfSkeleton asf = syntheticSkeleton();
  const Eigen::MatrixXd frames = randomFrames(asf, 200, 5);
  const double scale = maxBoneLength(asf);
  for (const char* order : {"ZXY", "XYZ", "XZY", "YXZ", "YZX", "ZYX"}) {
    SCOPED_TRACE(order);
    const BvhConversion bvh = asfToBvh(asf, frames, order);
    const Discrepancy memory = compareAsfWithBvh(asf, frames, bvh.skeleton, bvh.frames);
    EXPECT_LT(memory.position, 1e-9 * scale);
    EXPECT_LT(memory.rotation, 1e-9);

    TempPath path(std::string("synthetic_") + order + ".bvh");
    writeBvhFile(path.str(), BvhMotion{bvh.skeleton, bvh.frames, 1.0 / 120.0});
    const BvhMotion read = readBvh(path.str());
    const Discrepancy file = compareAsfWithBvh(asf, frames, read.skeleton, read.frames);
    EXPECT_LT(file.position, 1e-9 * scale);
    EXPECT_LT(file.rotation, 1e-9);
    if (std::string(order) == "ZXY") report("synthetic ASF -> BVH file", file, scale);
  }
}

TEST(Conversion, AsfBoneTranslationDofsBecomePositionChannels) {
  AsfSkeleton asf = syntheticSkeleton();
  asf.bones[1].dofs = {Dof::Rx, Dof::Tx, Dof::Tz};  // the leaf translates: no End Site then
  asf.bones[1].limits.assign(3, {-180.0, 180.0});
  asf.bones[0].dofs = {Dof::Ty, Dof::Rz};
  asf.bones[0].limits.assign(2, {-180.0, 180.0});
  const Eigen::MatrixXd frames = randomFrames(asf, 50, 9);
  const BvhConversion bvh = asfToBvh(asf, frames);
  const int lower = bvh.skeleton.findJoint("lower");
  const int lowerEnd = bvh.skeleton.findJoint("lower_End");
  ASSERT_GE(lower, 0);
  ASSERT_GE(lowerEnd, 0);
  EXPECT_TRUE(isPosition(bvh.skeleton.joints[static_cast<size_t>(lower)].channels.front()));
  EXPECT_FALSE(bvh.skeleton.joints[static_cast<size_t>(lowerEnd)].endSite);
  const Discrepancy d = compareAsfWithBvh(asf, frames, bvh.skeleton, bvh.frames);
  EXPECT_LT(d.position, 1e-9 * maxBoneLength(asf));
  EXPECT_LT(d.rotation, 1e-9);
  // Such a BVH has position channels below the root, which ASF cannot express.
  EXPECT_THROW(bvhToAsf(bvh.skeleton, bvh.frames), std::invalid_argument);
}

// matrixToEuler answers in (-180, 180]; the converter adds turns so channels stay continuous.
TEST(Conversion, AsfToBvhChannelsDoNotJumpByFullTurns) {
  AsfSkeleton asf = syntheticSkeleton();
  asf.rootOrientationDegrees.setZero();
  Eigen::MatrixXd frames = Eigen::MatrixXd::Zero(100, asf.channelCount());
  for (Eigen::Index f = 0; f < frames.rows(); ++f) {
    frames(f, 3) = 150.0 + 1.0 * static_cast<double>(f);   // root Z turns through 180 towards 250
    frames(f, 6) = -170.0 - 0.5 * static_cast<double>(f);  // upper.rx turns the other way
  }
  const BvhConversion bvh = asfToBvh(asf, frames);
  for (Eigen::Index f = 1; f < frames.rows(); ++f)
    for (Eigen::Index c = 0; c < bvh.frames.cols(); ++c)
      EXPECT_LT(std::abs(bvh.frames(f, c) - bvh.frames(f - 1, c)), 10.0)
          << "frame " << f << " channel " << c;
  EXPECT_NEAR(bvh.frames(frames.rows() - 1, 3), 249.0, 1e-9);  // root Zrotation, unwrapped
}

TEST(Conversion, AsfToBvhRejectsInvalidInput) {
  const AsfSkeleton asf = syntheticSkeleton();
  EXPECT_THROW(asfToBvh(asf, Eigen::MatrixXd::Zero(2, asf.channelCount() + 1)),
               std::invalid_argument);
  EXPECT_THROW(asfToBvh(asf, Eigen::MatrixXd::Zero(2, asf.channelCount()), "XXY"),
               std::invalid_argument);
  AsfSkeleton clash = asf;
  clash.bones[2].name = "root";
  EXPECT_THROW(asfToBvh(clash, Eigen::MatrixXd::Zero(2, clash.channelCount())),
               std::invalid_argument);
  AsfSkeleton orphan = asf;
  orphan.rootChildren = {0};  // "side" is no longer reachable
  EXPECT_THROW(asfToBvh(orphan, Eigen::MatrixXd::Zero(2, orphan.channelCount())),
               std::invalid_argument);
}

TEST(Conversion, BvhFixturesToAsfReproduceBvhForwardKinematics) {
  for (const char* name : {"three_joints.bvh", "yxz_order.bvh"}) {
    SCOPED_TRACE(name);
    const BvhMotion bvh = readBvh(bvhData(name));
    const AsfConversion asf = bvhToAsf(bvh.skeleton, bvh.frames);
    EXPECT_EQ(asf.frames.cols(), asf.skeleton.channelCount());
    const Discrepancy d = compareBvhWithAsf(bvh.skeleton, bvh.frames, asf.skeleton, asf.frames);
    EXPECT_LT(d.position, 1e-12 * bvhScale(bvh.skeleton));
    EXPECT_LT(d.rotation, 1e-12);
  }
}

TEST(Conversion, BvhToAsfNamesBonesAfterSegments) {
  const BvhMotion bvh = readBvh(bvhData("three_joints.bvh"));
  const AsfConversion asf = bvhToAsf(bvh.skeleton, bvh.frames);
  ASSERT_EQ(asf.skeleton.bones.size(), 3u);
  // Each of these joints has a single child, so the bone takes the parent joint's name.
  EXPECT_EQ(asf.skeleton.bones[0].name, "Hips");
  EXPECT_EQ(asf.skeleton.bones[1].name, "Spine");
  EXPECT_EQ(asf.skeleton.bones[2].name, "Head");
  EXPECT_TRUE(asf.skeleton.bones[0].dofs.empty());  // turns with the root
  // BVH "Zrotation Xrotation Yrotation" applies Y first: the ASF lists its dofs in the order
  // they apply (the specification's reading), with the axis in the same order.
  const std::vector<Dof> yxz{Dof::Ry, Dof::Rx, Dof::Rz};
  EXPECT_EQ(asf.skeleton.bones[1].dofs, yxz);
  EXPECT_EQ(asf.skeleton.bones[1].axisOrder, parseRotationOrder("YXZ"));  // applied order
  EXPECT_DOUBLE_EQ(asf.skeleton.bones[1].length, 5.0);
  EXPECT_EQ(asf.skeleton.rootOrder,
            (std::vector<Dof>{Dof::Tx, Dof::Ty, Dof::Tz, Dof::Ry, Dof::Rx, Dof::Rz}));
  EXPECT_EQ(asf.skeleton.rootChildren, std::vector<int>{0});

  // A joint with several children yields one bone per child, named "<parent>_<child>".
  BvhSkeleton branched = bvh.skeleton;
  BvhJoint extra;
  extra.name = "Spine_End";
  extra.parent = 1;
  extra.endSite = true;
  extra.offset = Eigen::Vector3d(1, 0, 0);
  branched.joints.push_back(extra);
  branched.joints[1].children.push_back(4);
  const AsfConversion split = bvhToAsf(branched, bvh.frames);
  EXPECT_EQ(split.skeleton.bones[1].name, "Spine_Head");
  EXPECT_EQ(split.skeleton.bones[3].name, "Spine_End");
  EXPECT_EQ(split.skeleton.bones[3].dofs, yxz);
}

TEST(Conversion, BvhToAsfRejectsPositionChannelsBelowTheRoot) {
  const BvhMotion bvh = readBvh(bvhData("position_channels.bvh"));
  try {
    bvhToAsf(bvh.skeleton, bvh.frames);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("Slider"), std::string::npos) << error.what();
  }
  EXPECT_THROW(bvhToAsf(bvh.skeleton, Eigen::MatrixXd::Zero(1, 3)), std::invalid_argument);
}

// A root without position channels sits at its OFFSET, which becomes the ASF root position.
TEST(Conversion, BvhRootWithoutPositionChannelsKeepsItsOffset) {
  BvhMotion bvh = readBvh(bvhData("three_joints.bvh"));
  bvh.skeleton.joints[0].offset = Eigen::Vector3d(1, 2, 3);
  bvh.skeleton.joints[0].channels = {BvhChannel::Yrotation,
                                     BvhChannel::Xrotation};  // two rotations only
  Eigen::MatrixXd frames(bvh.frames.rows(), bvh.skeleton.channelCount());
  frames << bvh.frames.col(3), bvh.frames.col(4), bvh.frames.rightCols(6);
  const AsfConversion asf = bvhToAsf(bvh.skeleton, frames);
  EXPECT_EQ(asf.skeleton.rootPosition, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(asf.skeleton.rootOrder, (std::vector<Dof>{Dof::Rx, Dof::Ry}));  // applied order
  const Discrepancy d = compareBvhWithAsf(bvh.skeleton, frames, asf.skeleton, asf.frames);
  EXPECT_LT(d.position, 1e-12 * bvhScale(bvh.skeleton));
  EXPECT_LT(d.rotation, 1e-12);
}

TEST(ConversionCmu, AsfAmcToBvhReproducesEveryFrameInMemoryAndThroughAFile) {
  const AsfSkeleton asf = readAsf(cmuData("35.asf"));
  const AmcMotion amc = readAmc(cmuData("35_01.amc"), asf);
  ASSERT_GT(amc.frames.rows(), 100);
  const double scale = maxBoneLength(asf);

  const BvhConversion bvh = asfToBvh(asf, amc.frames);
  const Discrepancy memory = compareAsfWithBvh(asf, amc.frames, bvh.skeleton, bvh.frames);
  EXPECT_LT(memory.position, 1e-6 * scale);
  EXPECT_LT(memory.rotation, 1e-6);
  report("CMU 35_01 ASF -> BVH in memory", memory, scale);

  TempPath path("35_01.bvh");
  writeBvhFile(path.str(), BvhMotion{bvh.skeleton, bvh.frames, 1.0 / 120.0});
  const BvhMotion read = readBvh(path.str());
  ASSERT_EQ(read.frames.rows(), amc.frames.rows());
  const Discrepancy file = compareAsfWithBvh(asf, amc.frames, read.skeleton, read.frames);
  EXPECT_LT(file.position, 1e-6 * scale);
  EXPECT_LT(file.rotation, 1e-6);
  report("CMU 35_01 ASF -> BVH file -> read", file, scale);

  // And back: the BVH read from the file, converted to ASF, moves like the BVH.
  const AsfConversion back = bvhToAsf(read.skeleton, read.frames);
  const Discrepancy again =
      compareBvhWithAsf(read.skeleton, read.frames, back.skeleton, back.frames);
  EXPECT_LT(again.position, 1e-6 * scale);
  EXPECT_LT(again.rotation, 1e-6);
  report("CMU 35_01 BVH -> ASF", again, scale);
}

// BVH -> ASF/AMC files -> read back: the written skeleton (infinite limits, identity axes)
// and motion still reproduce the BVH.
TEST(ConversionCmu, BvhToAsfSurvivesWritingAsfAndAmcFiles) {
  const AsfSkeleton cmu = readAsf(cmuData("35.asf"));
  const AmcMotion amc = readAmc(cmuData("35_01.amc"), cmu);
  const BvhConversion bvh = asfToBvh(cmu, amc.frames, "YXZ");
  const AsfConversion asf = bvhToAsf(bvh.skeleton, bvh.frames);
  TempPath asfPath("converted.asf");
  TempPath amcPath("converted.amc");
  writeAsfFile(asfPath.str(), asf.skeleton);
  writeAmcFile(amcPath.str(), asf.skeleton, asf.frames);
  const AsfSkeleton skeleton = readAsf(asfPath.str());
  const AmcMotion motion = readAmc(amcPath.str(), skeleton);
  ASSERT_EQ(skeleton.bones.size(), asf.skeleton.bones.size());
  ASSERT_EQ(motion.frames.rows(), bvh.frames.rows());
  const Discrepancy d = compareBvhWithAsf(bvh.skeleton, bvh.frames, skeleton, motion.frames);
  const double scale = maxBoneLength(cmu);
  EXPECT_LT(d.position, 1e-6 * scale);
  EXPECT_LT(d.rotation, 1e-6);
  report("CMU 35_01 BVH -> ASF/AMC files -> read", d, scale);
}
