// ASF and BVH skeletons and their forward kinematics (see skeleton.h).
#include "core/motion/skeleton.h"

#include <stdexcept>

namespace motionlab {

std::string dofName(Dof dof) {
  static const char* const names[] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  return names[static_cast<int>(dof)];
}

bool isRotation(Dof dof) { return dof == Dof::Rx || dof == Dof::Ry || dof == Dof::Rz; }

int dofAxis(Dof dof) { return static_cast<int>(dof) % 3; }

int AsfSkeleton::findBone(const std::string& boneName) const {
  for (size_t b = 0; b < bones.size(); ++b)
    if (bones[b].name == boneName) return static_cast<int>(b);
  return -1;
}

int AsfSkeleton::channelCount() const {
  int count = static_cast<int>(rootOrder.size());
  for (const AsfBone& bone : bones) count += static_cast<int>(bone.dofs.size());
  return count;
}

std::vector<std::string> AsfSkeleton::channelNames() const {
  std::vector<std::string> names;
  names.reserve(static_cast<size_t>(channelCount()));
  for (Dof dof : rootOrder) {
    std::string upper = dofName(dof);
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    names.push_back("root." + upper);
  }
  for (const AsfBone& bone : bones)
    for (Dof dof : bone.dofs) names.push_back(bone.name + "." + dofName(dof));
  return names;
}

int AsfSkeleton::firstChannelOfBone(int bone) const {
  int channel = static_cast<int>(rootOrder.size());
  for (int b = 0; b < bone; ++b)
    channel += static_cast<int>(bones[static_cast<size_t>(b)].dofs.size());
  return channel;
}

Eigen::Matrix3d asfBoneLocalRotation(const AsfBone& bone,
                                     const Eigen::Vector3d& rotationDegreesXYZ) {
  const Eigen::Vector3d axisRadians = bone.axisDegrees * (kPi / 180.0);
  const Eigen::Matrix3d c = eulerToMatrix(axisRadians, bone.axisOrder);
  const Eigen::Matrix3d m = eulerToMatrix(rotationDegreesXYZ * (kPi / 180.0), bone.axisOrder);
  return c * m * c.transpose();
}

Pose forwardKinematics(const AsfSkeleton& skeleton,
                       const Eigen::Ref<const Eigen::VectorXd>& frame) {
  if (frame.size() != skeleton.channelCount())
    throw std::invalid_argument("ASF forward kinematics: frame has " +
                                std::to_string(frame.size()) + " values, skeleton has " +
                                std::to_string(skeleton.channelCount()) + " channels");
  Pose pose;
  const size_t boneCount = skeleton.bones.size();
  pose.positions.resize(boneCount + 1);
  pose.rotations.resize(boneCount + 1);

  Eigen::Vector3d rootTranslation = Eigen::Vector3d::Zero();
  Eigen::Vector3d rootRotation = skeleton.rootOrientationDegrees;
  int channel = 0;
  for (Dof dof : skeleton.rootOrder) {
    (isRotation(dof) ? rootRotation : rootTranslation)[dofAxis(dof)] += frame[channel++];
  }
  pose.positions[0] = skeleton.rootPosition + rootTranslation;
  pose.rotations[0] = eulerToMatrix(rootRotation * (kPi / 180.0), skeleton.rootAxisOrder);

  std::vector<int> firstChannel(boneCount);
  for (size_t b = 0; b < boneCount; ++b) {
    firstChannel[b] = channel;
    channel += static_cast<int>(skeleton.bones[b].dofs.size());
  }
  // Bones are processed parents first; :hierarchy may list a child before its parent in
  // bonedata order, so walk the tree explicitly.
  std::vector<int> stack(skeleton.rootChildren.rbegin(), skeleton.rootChildren.rend());
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    const AsfBone& bone = skeleton.bones[static_cast<size_t>(b)];
    Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    for (size_t d = 0; d < bone.dofs.size(); ++d) {
      const double value = frame[firstChannel[static_cast<size_t>(b)] + static_cast<int>(d)];
      (isRotation(bone.dofs[d]) ? rotation : translation)[dofAxis(bone.dofs[d])] += value;
    }
    const size_t parentSlot = bone.parent < 0 ? 0 : static_cast<size_t>(bone.parent) + 1;
    const Eigen::Matrix3d global =
        pose.rotations[parentSlot] * asfBoneLocalRotation(bone, rotation);
    pose.rotations[static_cast<size_t>(b) + 1] = global;
    pose.positions[static_cast<size_t>(b) + 1] =
        pose.positions[parentSlot] + global * (bone.direction * bone.length + translation);
    for (auto child = bone.children.rbegin(); child != bone.children.rend(); ++child)
      stack.push_back(*child);
  }
  return pose;
}

std::string bvhChannelName(BvhChannel channel) {
  static const char* const names[] = {"Xposition", "Yposition", "Zposition",
                                      "Xrotation", "Yrotation", "Zrotation"};
  return names[static_cast<int>(channel)];
}

bool isPosition(BvhChannel channel) { return static_cast<int>(channel) < 3; }

int channelAxis(BvhChannel channel) { return static_cast<int>(channel) % 3; }

int BvhSkeleton::channelCount() const {
  int count = 0;
  for (const BvhJoint& joint : joints) count += static_cast<int>(joint.channels.size());
  return count;
}

std::vector<std::string> BvhSkeleton::channelNames() const {
  std::vector<std::string> names;
  for (const BvhJoint& joint : joints)
    for (BvhChannel channel : joint.channels)
      names.push_back(joint.name + "." + bvhChannelName(channel));
  return names;
}

int BvhSkeleton::findJoint(const std::string& jointName) const {
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == jointName) return static_cast<int>(j);
  return -1;
}

std::vector<int> BvhSkeleton::channelOffsets() const {
  std::vector<int> offsets(joints.size());
  int channel = 0;
  for (size_t j = 0; j < joints.size(); ++j) {
    offsets[j] = channel;
    channel += static_cast<int>(joints[j].channels.size());
  }
  return offsets;
}

Pose forwardKinematics(const BvhSkeleton& skeleton,
                       const Eigen::Ref<const Eigen::VectorXd>& frame) {
  if (frame.size() != skeleton.channelCount())
    throw std::invalid_argument("BVH forward kinematics: frame has " +
                                std::to_string(frame.size()) + " values, skeleton has " +
                                std::to_string(skeleton.channelCount()) + " channels");
  Pose pose;
  pose.positions.resize(skeleton.joints.size());
  pose.rotations.resize(skeleton.joints.size());
  int channel = 0;
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const BvhJoint& joint = skeleton.joints[j];
    bool hasPosition = false;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
    for (BvhChannel c : joint.channels) {
      const double value = frame[channel++];
      if (isPosition(c)) {
        hasPosition = true;
        position[channelAxis(c)] = value;
      } else {
        local = local * axisRotation(channelAxis(c), value * (kPi / 180.0));
      }
    }
    const Eigen::Vector3d translation = hasPosition ? position : joint.offset;
    if (joint.parent < 0) {
      pose.positions[j] = translation;
      pose.rotations[j] = local;
    } else {
      const size_t p = static_cast<size_t>(joint.parent);
      pose.positions[j] = pose.positions[p] + pose.rotations[p] * translation;
      pose.rotations[j] = pose.rotations[p] * local;
    }
  }
  return pose;
}

}  // namespace motionlab
