#pragma once
// Skeletons as the file formats define them (Acclaim ASF and Biovision BVH), with forward
// kinematics. Nothing here knows about files: io/ fills these structures in.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "core/motion/rotation.h"

namespace motionlab {

// A degree of freedom of an ASF bone or of the ASF root.
enum class Dof { Tx, Ty, Tz, Rx, Ry, Rz };
std::string dofName(Dof dof);  // "tx", ..., "rz" (lower case, as in ASF bone dofs)
bool isRotation(Dof dof);
int dofAxis(Dof dof);  // 0, 1, 2 for X, Y, Z

// One bone of an Acclaim skeleton. Its direction is given in the global frame of the rest
// pose and it rotates about its own local axes, whose orientation is `axisDegrees` applied
// in `axisOrder`.
struct AsfBone {
  int id = 0;
  std::string name;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit vector
  double length = 0.0;
  Eigen::Vector3d axisDegrees = Eigen::Vector3d::Zero();  // about X, Y, Z
  RotationOrder axisOrder{0, 1, 2};
  std::vector<Dof> dofs;                          // in the order AMC lists the values
  std::vector<std::pair<double, double>> limits;  // one (min, max) per dof, degrees
  int parent = -1;                                // index into bones, -1 for the root
  std::vector<int> children;
};

struct AsfSkeleton {
  std::string name;
  std::string version;
  std::string documentation;
  double massUnit = 1.0;
  double lengthUnit =
      1.0;  // the ":units length" value, kept for writing; lengths are used as given
  bool anglesInDegrees = true;  // the file's angle unit; values in memory are always degrees
  std::vector<Dof> rootOrder{Dof::Tx, Dof::Ty, Dof::Tz, Dof::Rx, Dof::Ry, Dof::Rz};
  RotationOrder rootAxisOrder{0, 1, 2};
  Eigen::Vector3d rootPosition = Eigen::Vector3d::Zero();
  Eigen::Vector3d rootOrientationDegrees = Eigen::Vector3d::Zero();
  std::vector<AsfBone> bones;  // in :bonedata order; the root is not a bone here
  std::vector<int> rootChildren;

  int findBone(const std::string& boneName) const;  // -1 if absent
  // Channels of one frame: the root's dofs, then each bone's dofs in bonedata order.
  int channelCount() const;
  std::vector<std::string> channelNames() const;  // "root.TX", ..., "lfemur.rx", ...
  int firstChannelOfBone(int bone) const;         // index of the bone's first channel
};

// Pose of a skeleton at one frame: global positions and rotations.
// For an ASF skeleton entry 0 is the root and entry 1 + b the end point of bone b (the
// convention of the CMU tools); rotation 1 + b is bone b's global rotation.
// For a BVH skeleton entry j is joint j (End Sites included) in file order.
struct Pose {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Matrix3d> rotations;
};

// `frame` holds channelCount() values, rotations in degrees. Throws std::invalid_argument
// on a wrong length.
Pose forwardKinematics(const AsfSkeleton& skeleton, const Eigen::Ref<const Eigen::VectorXd>& frame);

// The local rotation of a bone for its dof values (degrees): C * M * C^-1 as in the ASF spec.
Eigen::Matrix3d asfBoneLocalRotation(const AsfBone& bone,
                                     const Eigen::Vector3d& rotationDegreesXYZ);

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
std::string bvhChannelName(BvhChannel channel);  // "Xposition", ...
bool isPosition(BvhChannel channel);
int channelAxis(BvhChannel channel);

struct BvhJoint {
  std::string name;  // End Sites are named "<parent>_End"
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;  // empty for End Sites
  bool endSite = false;
  std::vector<int> children;
};

struct BvhSkeleton {
  std::vector<BvhJoint> joints;  // depth-first, as in the file; joints[0] is the root
  int channelCount() const;
  std::vector<std::string> channelNames() const;  // "Hips.Xposition", ...
  int findJoint(const std::string& jointName) const;
  std::vector<int> channelOffsets() const;  // first channel of every joint
};

// Where a joint has position channels they replace its OFFSET (what Blender does);
// rotation channels compose in the order listed (first listed outermost).
Pose forwardKinematics(const BvhSkeleton& skeleton, const Eigen::Ref<const Eigen::VectorXd>& frame);

}  // namespace motionlab
