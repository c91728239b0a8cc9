// ASF/AMC as the specification reads them: an independent forward kinematics here composes
// each bone's rotation dofs in the order its `dof` line lists them (and the root's in its
// `order` line), first listed applied first, with `axis` only the local frame's preset. The
// files MotionLab writes from a BVH must pose identically under it, and MotionLab must read
// files whose root `order` differs from its `axis` (Softimage's) as that reading says.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/motion/skeleton_conversion.h"
#include "io/asf_amc.h"
#include "io/bvh.h"
#include "io/parse_error.h"

using namespace motionlab;
namespace fs = std::filesystem;

namespace {

const std::string kData = MOTIONLAB_TEST_DATA_DIR;

class SpecTempDir {
 public:
  SpecTempDir() {
    std::random_device device;
    path_ = fs::temp_directory_path() /
            ("motionlab_spec_" + std::to_string(device()) + std::to_string(device()));
    fs::create_directories(path_);
  }
  ~SpecTempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  SpecTempDir(const SpecTempDir&) = delete;
  SpecTempDir& operator=(const SpecTempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Rotation of a dof list: the first listed applies first (is rightmost).
Eigen::Matrix3d listedRotation(const std::vector<Dof>& dofs, const Eigen::VectorXd& frame,
                               int first) {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  for (size_t d = 0; d < dofs.size(); ++d)
    if (isRotation(dofs[d]))
      rotation =
          axisRotation(dofAxis(dofs[d]), degToRad(frame[first + static_cast<int>(d)])) * rotation;
  return rotation;
}

// The specification's pose: entry 0 the root, entry 1 + b the end of bone b.
std::vector<Eigen::Vector3d> specificationPose(const AsfSkeleton& asf,
                                               const Eigen::VectorXd& frame) {
  std::vector<Eigen::Vector3d> positions(asf.bones.size() + 1);
  std::vector<Eigen::Matrix3d> rotations(asf.bones.size() + 1);
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  for (size_t c = 0; c < asf.rootOrder.size(); ++c)
    if (!isRotation(asf.rootOrder[c]))
      translation[dofAxis(asf.rootOrder[c])] += frame[static_cast<int>(c)];
  positions[0] = asf.rootPosition + translation;
  rotations[0] = eulerToMatrix(asf.rootOrientationDegrees * (kPi / 180.0), asf.rootAxisOrder) *
                 listedRotation(asf.rootOrder, frame, 0);
  std::vector<int> stack(asf.rootChildren.begin(), asf.rootChildren.end());
  while (!stack.empty()) {
    const size_t b = static_cast<size_t>(stack.back());
    stack.pop_back();
    const AsfBone& bone = asf.bones[b];
    const size_t parent = bone.parent < 0 ? 0 : static_cast<size_t>(bone.parent) + 1;
    const Eigen::Matrix3d c = eulerToMatrix(bone.axisDegrees * (kPi / 180.0), bone.axisOrder);
    const Eigen::Matrix3d m =
        listedRotation(bone.dofs, frame, asf.firstChannelOfBone(static_cast<int>(b)));
    rotations[b + 1] = rotations[parent] * c * m * c.transpose();
    positions[b + 1] = positions[parent] + rotations[b + 1] * bone.direction * bone.length;
    stack.insert(stack.end(), bone.children.begin(), bone.children.end());
  }
  return positions;
}

double sizeOf(const BvhSkeleton& skeleton, const Eigen::MatrixXd& frames) {
  double size = 0.0;
  for (Eigen::Index f = 0; f < frames.rows(); ++f)
    for (const Eigen::Vector3d& p :
         forwardKinematics(skeleton, frames.row(f).transpose()).positions)
      for (const Eigen::Vector3d& q :
           forwardKinematics(skeleton, frames.row(0).transpose()).positions)
        size = std::max(size, (p - q).norm());
  return size;
}

// Converts a BVH file to ASF/AMC files and reads them back; the worst distance between the
// specification pose of the files and the BVH pose, relative to the skeleton's size.
double worstRelativeError(const std::string& bvhPath, AsfSkeleton* written = nullptr) {
  const BvhMotion motion = readBvh(bvhPath);
  const AsfConversion converted = bvhToAsf(motion.skeleton, motion.frames);
  const SpecTempDir dir;
  writeAsfAmcFiles(dir.file("c.asf"), dir.file("c.amc"), converted.skeleton, converted.frames);
  const AsfSkeleton asf = readAsf(dir.file("c.asf"));
  const AmcMotion amc = readAmc(dir.file("c.amc"), asf);
  if (written) *written = asf;
  const double size = sizeOf(motion.skeleton, motion.frames);
  double worst = 0.0;
  for (Eigen::Index f = 0; f < motion.frames.rows(); ++f) {
    const Pose bvh = forwardKinematics(motion.skeleton, motion.frames.row(f).transpose());
    const std::vector<Eigen::Vector3d> spec = specificationPose(asf, amc.frames.row(f).transpose());
    const Pose ours = forwardKinematics(asf, amc.frames.row(f).transpose());
    worst = std::max(worst, (spec[0] - bvh.positions[0]).norm());
    for (size_t b = 0; b < asf.bones.size(); ++b) {
      worst = std::max(worst, (spec[b + 1] - bvh.positions[b + 1]).norm());
      worst = std::max(worst, (ours.positions[b + 1] - spec[b + 1]).norm());
    }
  }
  return worst / size;
}

}  // namespace

TEST(AsfSpecification, ConvertedBvhFilesPoseIdenticallyUnderTheSpecification) {
  for (const char* name :
       {"three_joints.bvh", "yxz_order.bvh", "crlf_tabs.bvh", "names_and_constant_offsets.bvh"}) {
    SCOPED_TRACE(name);
    EXPECT_LT(worstRelativeError(kData + "/bvh/" + name), 1e-6);
  }
}

TEST(AsfSpecification, NamesWithSpacesAreMappedAndListedAndConstantOffsetsFolded) {
  AsfSkeleton asf;
  ASSERT_LT(worstRelativeError(kData + "/bvh/names_and_constant_offsets.bvh", &asf), 1e-6);
  EXPECT_GE(asf.findBone("left_thigh"), 0);
  EXPECT_GE(asf.findBone("_#spine"), 0);
  EXPECT_NE(asf.documentation.find("bone left_thigh is BVH 'left thigh'"), std::string::npos)
      << asf.documentation;
  // The thigh's constant position channels became its offset: no translation dofs anywhere.
  for (const AsfBone& bone : asf.bones)
    for (Dof dof : bone.dofs) EXPECT_TRUE(isRotation(dof)) << bone.name;
}

TEST(AsfSpecification, TheRootRotationSequenceIsReadFromOrder) {
  // Softimage's root: order ... RZ RY RX with axis XYZ. The spec applies z first.
  std::ifstream in(kData + "/asf/tiny.asf");
  std::stringstream text;
  text << in.rdbuf();
  std::string asfText = text.str();
  asfText.replace(asfText.find("order TX TY TZ RX RY RZ"), 23, "order TX TY TZ RZ RY RX");
  const SpecTempDir dir;
  std::ofstream(dir.file("soft.asf")) << asfText;
  std::ofstream(dir.file("soft.amc")) << "1\nroot 1 2 3 30 -40 50\nthigh 10 20 30\nshin 40\n";
  const AsfSkeleton asf = readAsf(dir.file("soft.asf"));
  const AmcMotion amc = readAmc(dir.file("soft.amc"), asf);
  const Eigen::VectorXd frame = amc.frames.row(0).transpose();
  const std::vector<Eigen::Vector3d> spec = specificationPose(asf, frame);
  const Pose ours = forwardKinematics(asf, frame);
  for (size_t k = 0; k < spec.size(); ++k)
    EXPECT_LT((ours.positions[k] - spec[k]).norm(), 1e-9) << k;
}

TEST(AsfSpecification, ABoneWhoseDofsAndTiltedAxisDisagreeIsRefused) {
  std::ifstream in(kData + "/asf/tiny.asf");
  std::stringstream text;
  text << in.rdbuf();
  std::string asfText = text.str();
  asfText.replace(asfText.find("dof rx ry rz"), 12, "dof rz rx ry");
  const SpecTempDir dir;
  std::ofstream(dir.file("tilted.asf")) << asfText;
  try {
    readAsf(dir.file("tilted.asf"));
    FAIL() << "no error";
  } catch (const ParseError& error) {
    EXPECT_NE(std::string(error.what()).find("rotates in dof order rz rx ry"), std::string::npos)
        << error.what();
  }
}
