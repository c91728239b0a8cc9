// Unit tests of the BVH reader and writer (io/bvh.h).
#include <gtest/gtest.h>

#include "test_support.h"

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "io/bvh.h"
#include "io/parse_error.h"

using namespace motionlab;
using motionlab::test_support::TempPath;

namespace {

std::string bvhData(const std::string& name) {
  return motionlab::test_support::testData("bvh/" + name);
}
std::string badData(const std::string& name) {
  return motionlab::test_support::testData("bad/" + name);
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

void expectSameSkeleton(const BvhSkeleton& a, const BvhSkeleton& b) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    SCOPED_TRACE("joint " + a.joints[j].name);
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);  // exact: shortest round-trip text
    EXPECT_EQ(a.joints[j].channels, b.joints[j].channels);
    EXPECT_EQ(a.joints[j].endSite, b.joints[j].endSite);
    EXPECT_EQ(a.joints[j].children, b.joints[j].children);
  }
}

void expectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                const std::string& what) {
  EXPECT_LT((actual - expected).norm(), 1e-12)
      << what << ": got " << actual.transpose() << ", expected " << expected.transpose();
}

}  // namespace

TEST(BvhReader, ReadsHierarchyChannelsAndFrames) {
  const BvhMotion motion = readBvh(bvhData("three_joints.bvh"));
  const auto& joints = motion.skeleton.joints;
  ASSERT_EQ(joints.size(), 4u);
  EXPECT_EQ(joints[0].name, "Hips");
  EXPECT_EQ(joints[1].name, "Spine");
  EXPECT_EQ(joints[2].name, "Head");
  EXPECT_EQ(joints[3].name, "Head_End");
  EXPECT_EQ(joints[0].parent, -1);
  EXPECT_EQ(joints[1].parent, 0);
  EXPECT_EQ(joints[2].parent, 1);
  EXPECT_EQ(joints[3].parent, 2);
  EXPECT_EQ(joints[0].children, std::vector<int>{1});
  EXPECT_EQ(joints[2].children, std::vector<int>{3});
  EXPECT_TRUE(joints[3].children.empty());
  EXPECT_TRUE(joints[3].endSite);
  EXPECT_FALSE(joints[2].endSite);
  EXPECT_TRUE(joints[3].channels.empty());
  EXPECT_EQ(joints[1].offset, Eigen::Vector3d(0, 10, 0));
  EXPECT_EQ(joints[3].offset, Eigen::Vector3d(0, 2, 0));
  const std::vector<BvhChannel> rootChannels{BvhChannel::Xposition, BvhChannel::Yposition,
                                             BvhChannel::Zposition, BvhChannel::Zrotation,
                                             BvhChannel::Xrotation, BvhChannel::Yrotation};
  EXPECT_EQ(joints[0].channels, rootChannels);
  EXPECT_EQ(motion.skeleton.channelCount(), 12);
  EXPECT_DOUBLE_EQ(motion.frameTime, 0.04);
  ASSERT_EQ(motion.frames.rows(), 3);
  ASSERT_EQ(motion.frames.cols(), 12);
  EXPECT_EQ(motion.frames(0, 0), 1.0);
  EXPECT_EQ(motion.frames(0, 2), 3.0);
  EXPECT_EQ(motion.frames(1, 3), 90.0);
  EXPECT_EQ(motion.frames(1, 7), 90.0);
  EXPECT_EQ(motion.frames(1, 9), 90.0);
  EXPECT_EQ(motion.frames(2, 4), 90.0);
}

// Positions worked out by hand (Rz(90): (x,y,z) -> (-y,x,z); Rx(90): (x,y,z) -> (x,-z,y)).
TEST(BvhReader, ForwardKinematicsMatchesHandComputedPositions) {
  const BvhMotion motion = readBvh(bvhData("three_joints.bvh"));
  // Frame 1: translation only.
  Pose pose = forwardKinematics(motion.skeleton, motion.frames.row(0).transpose());
  expectNear(pose.positions[0], {1, 2, 3}, "frame 1 Hips");
  expectNear(pose.positions[1], {1, 12, 3}, "frame 1 Spine");
  expectNear(pose.positions[2], {1, 17, 3}, "frame 1 Head");
  expectNear(pose.positions[3], {1, 19, 3}, "frame 1 End");
  // Frame 2: Hips Z 90, Spine X 90, Head Z 90, each joint in its parent's frame.
  pose = forwardKinematics(motion.skeleton, motion.frames.row(1).transpose());
  expectNear(pose.positions[1], {-10, 0, 0}, "frame 2 Spine");
  expectNear(pose.positions[2], {-10, 0, 5}, "frame 2 Head");
  expectNear(pose.positions[3], {-10, -2, 5}, "frame 2 End");
  // Frame 3: Hips "Zrotation 90 Xrotation 90" is Rz * Rx (X applied first); Rx * Rz would
  // put Spine at (-10, 0, 0).
  pose = forwardKinematics(motion.skeleton, motion.frames.row(2).transpose());
  expectNear(pose.positions[1], {0, 0, 10}, "frame 3 Spine");
  expectNear(pose.positions[2], {0, 0, 15}, "frame 3 Head");
  expectNear(pose.positions[3], {0, 0, 17}, "frame 3 End");
}

TEST(BvhReader, CrlfTabsAndInlineBracesReadLikeTheStandardLayout) {
  const BvhMotion standard = readBvh(bvhData("three_joints.bvh"));
  const BvhMotion compact = readBvh(bvhData("crlf_tabs.bvh"));
  expectSameSkeleton(compact.skeleton, standard.skeleton);
  EXPECT_EQ(compact.frames, standard.frames);
  EXPECT_EQ(compact.frameTime, standard.frameTime);
}

TEST(BvhReader, PositionChannelsOnAJointReplaceItsOffset) {
  const BvhMotion motion = readBvh(bvhData("position_channels.bvh"));
  ASSERT_EQ(motion.skeleton.joints.size(), 3u);
  EXPECT_EQ(motion.skeleton.channelCount(), 9);
  // Root without position channels sits at its OFFSET.
  Pose pose = forwardKinematics(motion.skeleton, motion.frames.row(0).transpose());
  expectNear(pose.positions[0], {5, 5, 5}, "frame 1 root");
  // Zero position channels still replace the (0, 10, 0) OFFSET.
  expectNear(pose.positions[1], {5, 5, 5}, "frame 1 Slider");
  expectNear(pose.positions[2], {5, 5, 8}, "frame 1 End");
  pose = forwardKinematics(motion.skeleton, motion.frames.row(1).transpose());
  expectNear(pose.positions[1], {6, 9, 3}, "frame 2 Slider");
  expectNear(pose.positions[2], {6, 6, 3}, "frame 2 End");  // Rx(90) turns (0,0,3) into (0,-3,0)
}

// Root "Yrotation Xrotation Zrotation", joint "Xrotation Yrotation Zrotation": both compose
// in the listed order (Ry(90): (x,y,z) -> (z,y,-x)).
TEST(BvhReader, YxzAndXyzChannelOrdersComposeInListedOrder) {
  const BvhMotion motion = readBvh(bvhData("yxz_order.bvh"));
  const std::vector<BvhChannel> armChannels{BvhChannel::Xrotation, BvhChannel::Yrotation,
                                            BvhChannel::Zrotation};
  EXPECT_EQ(motion.skeleton.joints[1].channels, armChannels);
  const Pose pose = forwardKinematics(motion.skeleton, motion.frames.row(0).transpose());
  expectNear(pose.positions[0], {0.5, 0, 0}, "Pelvis");
  expectNear(pose.positions[1], {10.5, 0, 0}, "Arm");  // Rx * Ry would give (0.5, 0, 10)
  expectNear(pose.positions[2], {14.5, 0, 0}, "End");  // Rz * Ry * Rx would give (10.5, 4, 0)
  const Eigen::Matrix3d expectedArm = axisRotation(1, kPi / 2) * axisRotation(0, kPi / 2) *
                                      axisRotation(1, kPi / 2) * axisRotation(2, kPi / 2);
  EXPECT_LT((pose.rotations[1] - expectedArm).norm(), 1e-12);
}

TEST(BvhReader, EndSiteNamesStayUniqueAndChildrenAreOrdered) {
  TempPath path("end_names.bvh");
  writeText(
      path.str(),
      "HIERARCHY\nROOT Hand\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n"
      "JOINT Hand_End\n{\nOFFSET 1 0 0\nCHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n"
      "End Site\n{\nOFFSET 0 1 0\n}\nEnd Site\n{\nOFFSET 0 0 1\n}\n}\n"
      "MOTION\nFrames: 0\nFrame Time: 0.1\n");
  const BvhMotion motion = readBvh(path.str());
  std::vector<std::string> names;
  for (const BvhJoint& joint : motion.skeleton.joints) names.push_back(joint.name);
  // The real joint keeps its name; the End Sites of Hand get suffixes to avoid it.
  EXPECT_EQ(names, (std::vector<std::string>{"Hand", "Hand_End", "Hand_End_End", "Hand_End2",
                                             "Hand_End3"}));
  EXPECT_EQ(motion.skeleton.joints[0].children, (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(motion.frames.rows(), 0);
  EXPECT_EQ(motion.frames.cols(), 4);
}

namespace {
struct BadCase {
  const char* file;
  int line;              // expected ":<line>:" in the message; 0 when no line applies
  const char* fragment;  // part of the explanation
};
}  // namespace

TEST(BvhReader, RejectsEveryFileOfTheBadInputCorpusNamingFileAndLine) {
  const BadCase cases[] = {
      {"bvh_truncated.bvh", 10, "file ends inside End Site of joint 'Spine'"},
      {"bvh_missing_brace.bvh", 7, "expected '{' after joint 'Spine'"},
      {"bvh_missing_close_brace.bvh", 15, "missing '}'"},
      {"bvh_wrong_channel_count.bvh", 9, "CHANNELS count is 3 but 2 channel names follow"},
      {"bvh_bad_channel_name.bvh", 9, "unknown channel 'Wrotation'"},
      {"bvh_absurd_channels.bvh", 9, "CHANNELS count 7 is more than 6"},
      {"bvh_negative_channels.bvh", 9, "is negative"},
      {"bvh_unknown_keyword.bvh", 9, "unknown keyword 'SCALE'"},
      {"bvh_two_roots.bvh", 16, "only one skeleton per BVH file"},
      {"bvh_duplicate_joint.bvh", 6, "duplicate joint name 'Hips'"},
      {"bvh_nan_value.bvh", 20, "'nan' is not a finite number"},
      {"bvh_inf_value.bvh", 20, "'-inf' is not a finite number"},
      {"bvh_non_numeric_value.bvh", 20, "'8,5' is not a number"},
      {"bvh_too_few_frames.bvh", 20,
       "file ends after 2 frames, but 'Frames:' on line 17 announces 3"},
      {"bvh_too_many_frames.bvh", 22, "more frame lines than the 3 announced"},
      {"bvh_too_many_values.bvh", 20, "frame 2 has 10 values, the hierarchy has 9 channels"},
      {"bvh_too_few_values.bvh", 19, "frame 1 has 8 values"},
      {"bvh_absurd_frames.bvh", 17, "more than the limit"},
      {"bvh_negative_frames.bvh", 17, "is negative"},
      {"bvh_negative_frame_time.bvh", 18, "Frame Time -0.04 is not positive"},
      {"bvh_zero_frame_time.bvh", 18, "is not positive"},
      {"bvh_missing_frame_time.bvh", 18, "expected 'Frame Time: <seconds>'"},
      {"bvh_ends_after_motion.bvh", 16, "missing 'Frames:'"},
      {"bvh_not_bvh.bvh", 1, "expected HIERARCHY"},
      {"bvh_binary_garbage.bvh", 2, "binary data"},
      {"bvh_empty.bvh", 0, "file is empty"},
      {"bvh_frames_without_channels.bvh", 8, "no channels to animate"},
  };
  std::set<std::string> covered;
  for (const BadCase& bad : cases) {
    SCOPED_TRACE(bad.file);
    covered.insert(bad.file);
    try {
      readBvh(badData(bad.file));
      ADD_FAILURE() << "no error for " << bad.file;
    } catch (const ParseError& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(bad.file), std::string::npos) << what;
      EXPECT_NE(what.find(bad.fragment), std::string::npos) << what;
      EXPECT_EQ(error.line(), bad.line) << what;
      if (bad.line > 0) {
        EXPECT_NE(what.find(":" + std::to_string(bad.line) + ":"), std::string::npos) << what;
      }
    }
  }
  // Every bvh_* file of the corpus must have its expectation here.
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MOTIONLAB_TEST_DATA_DIR) + "/bad")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("bvh_", 0) == 0) {
      EXPECT_EQ(covered.count(name), 1u) << name << " has no expectation";
    }
  }
}

TEST(BvhReader, MissingFileIsAParseError) {
  EXPECT_THROW(readBvh(bvhData("no_such_file.bvh")), ParseError);
}

TEST(BvhWriter, WritesTheStandardLayout) {
  const BvhMotion motion = readBvh(bvhData("yxz_order.bvh"));
  std::ostringstream out;
  writeBvh(out, motion);
  EXPECT_EQ(out.str(),
            "HIERARCHY\n"
            "ROOT Pelvis\n"
            "{\n"
            "\tOFFSET 0 0 0\n"
            "\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\n"
            "\tJOINT Arm\n"
            "\t{\n"
            "\t\tOFFSET 0 10 0\n"
            "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
            "\t\tEnd Site\n"
            "\t\t{\n"
            "\t\t\tOFFSET 4 0 0\n"
            "\t\t}\n"
            "\t}\n"
            "}\n"
            "MOTION\n"
            "Frames: 1\n"
            "Frame Time: 0.01\n"
            "0.5 0 0 90 90 0 0 90 90\n");
}

TEST(BvhWriter, ReadWriteReadIsExactForEveryFixture) {
  for (const char* name :
       {"three_joints.bvh", "crlf_tabs.bvh", "position_channels.bvh", "yxz_order.bvh"}) {
    SCOPED_TRACE(name);
    const BvhMotion original = readBvh(bvhData(name));
    TempPath path(name);
    writeBvhFile(path.str(), original);
    const BvhMotion again = readBvh(path.str());
    expectSameSkeleton(again.skeleton, original.skeleton);
    EXPECT_EQ(again.frames, original.frames);
    EXPECT_EQ(again.frameTime, original.frameTime);
  }
}

// Values with no short decimal form (1/3, 1e-300, huge, negative zero) survive bit for bit.
TEST(BvhWriter, RandomValuesRoundTripBitForBit) {
  BvhMotion motion = readBvh(bvhData("three_joints.bvh"));
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> angle(-720.0, 720.0);
  motion.frames.resize(50, motion.skeleton.channelCount());
  for (Eigen::Index f = 0; f < motion.frames.rows(); ++f)
    for (Eigen::Index c = 0; c < motion.frames.cols(); ++c) motion.frames(f, c) = angle(generator);
  motion.frames(0, 0) = 1.0 / 3.0;
  motion.frames(0, 1) = 1e-300;
  motion.frames(0, 2) = -0.0;
  motion.frames(0, 3) = 1.7976931348623157e308;
  motion.skeleton.joints[1].offset = Eigen::Vector3d(0.1, -2.0 / 3.0, 1e-17);
  motion.frameTime = 1.0 / 120.0;
  std::stringstream text;
  writeBvh(text, motion);
  TempPath path("random.bvh");
  writeText(path.str(), text.str());
  const BvhMotion again = readBvh(path.str());
  EXPECT_EQ(again.frames, motion.frames);
  EXPECT_TRUE(std::signbit(again.frames(0, 2)));
  EXPECT_EQ(again.skeleton.joints[1].offset, motion.skeleton.joints[1].offset);
  EXPECT_EQ(again.frameTime, motion.frameTime);
}

TEST(BvhWriter, InvalidMotionThrowsAndLeavesExistingFileUntouched) {
  TempPath path("existing.bvh");
  writeText(path.str(), "previous content");
  BvhMotion motion = readBvh(bvhData("three_joints.bvh"));

  BvhMotion wrongColumns = motion;
  wrongColumns.frames.conservativeResize(Eigen::NoChange, 5);
  EXPECT_THROW(writeBvhFile(path.str(), wrongColumns), std::invalid_argument);

  BvhMotion notFinite = motion;
  notFinite.frames(1, 1) = std::nan("");
  EXPECT_THROW(writeBvhFile(path.str(), notFinite), std::invalid_argument);

  BvhMotion badName = motion;
  badName.skeleton.joints[1].name = "Spine {";
  EXPECT_THROW(writeBvhFile(path.str(), badName), std::invalid_argument);

  BvhMotion badTime = motion;
  badTime.frameTime = 0.0;
  EXPECT_THROW(writeBvhFile(path.str(), badTime), std::invalid_argument);

  // Joints out of depth-first order would scramble the frame columns.
  BvhMotion badOrder = motion;
  badOrder.skeleton.joints[0].children = {2};
  EXPECT_THROW(writeBvhFile(path.str(), badOrder), std::invalid_argument);

  std::ifstream in(path.str());
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "previous content");
  // No temporary files are left beside the target.
  const std::filesystem::path target(path.str());
  for (const auto& entry : std::filesystem::directory_iterator(target.parent_path()))
    EXPECT_EQ(entry.path().filename().string().rfind(target.filename().string() + ".tmp", 0),
              std::string::npos);
}

TEST(BvhWriter, WriteFileReplacesExistingFile) {
  TempPath path("replace.bvh");
  writeText(path.str(), "previous content");
  const BvhMotion motion = readBvh(bvhData("position_channels.bvh"));
  writeBvhFile(path.str(), motion);
  const BvhMotion again = readBvh(path.str());
  expectSameSkeleton(again.skeleton, motion.skeleton);
  EXPECT_EQ(again.frames, motion.frames);
}

// Hostile nesting must end in a ParseError, not in a stack overflow of the recursive parser.
TEST(BvhReader, RejectsAbsurdNestingDepth) {
  TempPath path("deep.bvh");
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\n";
  const int depth = 5000;
  for (int j = 1; j < depth; ++j) text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n";
  for (int j = 0; j < depth; ++j) text += "}\n";
  text += "MOTION\nFrames: 0\nFrame Time: 0.1\n";
  writeText(path.str(), text);
  try {
    readBvh(path.str());
    ADD_FAILURE() << "no error";
  } catch (const ParseError& error) {
    EXPECT_NE(std::string(error.what()).find("nested more than"), std::string::npos)
        << error.what();
    EXPECT_GT(error.line(), 0);
  }
}
