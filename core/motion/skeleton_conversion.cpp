#include "core/motion/skeleton_conversion.h"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace motionlab {
namespace {

// Adds the multiple of 360 degrees that brings `value` closest to `previous`: matrixToEuler
// returns angles in (-180, 180], and without this a channel that turns past 180 would jump
// by 360 between frames (the same rotation, but a discontinuity for filters and plots).
double unwrapDegrees(double value, double previous) {
  return value + 360.0 * std::round((previous - value) / 360.0);
}

std::string uniqueName(const std::string& base, std::set<std::string>& used) {
  std::string name = base;
  for (int suffix = 2; used.count(name) > 0; ++suffix) name = base + "_" + std::to_string(suffix);
  used.insert(name);
  return name;
}

BvhChannel rotationChannel(int axis) { return static_cast<BvhChannel>(3 + axis); }
BvhChannel positionChannel(int axis) { return static_cast<BvhChannel>(axis); }

// Parents first, in the order forwardKinematics(AsfSkeleton) walks the tree, so that the
// BVH joints come out depth first as a BVH file lists them.
std::vector<int> asfDepthFirst(const AsfSkeleton& skeleton) {
  const int boneCount = static_cast<int>(skeleton.bones.size());
  std::vector<int> order;
  std::vector<bool> seen(skeleton.bones.size(), false);
  std::vector<int> stack(skeleton.rootChildren.rbegin(), skeleton.rootChildren.rend());
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    if (b < 0 || b >= boneCount)
      throw std::invalid_argument("asfToBvh: bone index out of range in the hierarchy");
    if (seen[static_cast<size_t>(b)])
      throw std::invalid_argument("asfToBvh: bone '" + skeleton.bones[static_cast<size_t>(b)].name +
                                  "' is reached twice in the hierarchy");
    seen[static_cast<size_t>(b)] = true;
    order.push_back(b);
    const auto& children = skeleton.bones[static_cast<size_t>(b)].children;
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  if (order.size() != skeleton.bones.size())
    throw std::invalid_argument(
        "asfToBvh: " + std::to_string(skeleton.bones.size() - order.size()) +
        " bones are not connected to the root");
  return order;
}

bool hasTranslation(const AsfBone& bone) {
  for (Dof dof : bone.dofs)
    if (!isRotation(dof)) return true;
  return false;
}

}  // namespace

BvhConversion asfToBvh(const AsfSkeleton& skeleton, const Eigen::MatrixXd& amcFrames,
                       const std::string& order) {
  const RotationOrder listing = parseRotationOrder(order);
  // The BVH listing "ZXY" composes Rz * Rx * Ry: Y is applied first.
  const RotationOrder applied{listing[2], listing[1], listing[0]};
  if (amcFrames.cols() != skeleton.channelCount())
    throw std::invalid_argument("asfToBvh: frames have " + std::to_string(amcFrames.cols()) +
                                " columns, the skeleton has " +
                                std::to_string(skeleton.channelCount()) + " channels");
  const std::vector<int> boneOrder = asfDepthFirst(skeleton);

  BvhConversion result;
  auto& joints = result.skeleton.joints;
  std::set<std::string> used{"root"};
  for (const AsfBone& bone : skeleton.bones)
    if (!used.insert(bone.name).second)
      throw std::invalid_argument("asfToBvh: bone name '" + bone.name +
                                  "' is used twice or clashes with the root");

  BvhJoint root;
  root.name = "root";
  root.offset = skeleton.rootPosition;  // the rest position; the position channels replace it
  for (int axis = 0; axis < 3; ++axis) root.channels.push_back(positionChannel(axis));
  for (int axis : listing) root.channels.push_back(rotationChannel(axis));
  joints.push_back(root);

  // jointOfBone[b]: the BVH joint at the start of bone b. endOfBone[b]: a joint at its end
  // (a child bone's joint or the End Site), where the ASF pose puts entry 1 + b.
  std::vector<int> jointOfBone(skeleton.bones.size(), -1);
  std::vector<int> endJoints;
  for (int b : boneOrder) {
    const AsfBone& bone = skeleton.bones[static_cast<size_t>(b)];
    BvhJoint joint;
    joint.name = bone.name;
    if (bone.parent >= static_cast<int>(skeleton.bones.size()) ||
        (bone.parent >= 0 && jointOfBone[static_cast<size_t>(bone.parent)] < 0))
      throw std::invalid_argument("asfToBvh: bone '" + bone.name +
                                  "' has a parent that does not list it as a child");
    if (bone.parent >= 0) {
      const AsfBone& parent = skeleton.bones[static_cast<size_t>(bone.parent)];
      joint.parent = jointOfBone[static_cast<size_t>(bone.parent)];
      joint.offset = parent.direction * parent.length;
      // A translating parent moves this joint every frame, which only position channels express.
      if (hasTranslation(parent))
        for (int axis = 0; axis < 3; ++axis) joint.channels.push_back(positionChannel(axis));
    } else {
      joint.parent = 0;
    }
    for (int axis : listing) joint.channels.push_back(rotationChannel(axis));
    jointOfBone[static_cast<size_t>(b)] = static_cast<int>(joints.size());
    joints[static_cast<size_t>(joint.parent)].children.push_back(static_cast<int>(joints.size()));
    joints.push_back(joint);

    if (bone.children.empty()) {
      BvhJoint end;
      end.name = bone.name + "_End";
      end.parent = jointOfBone[static_cast<size_t>(b)];
      end.offset = bone.direction * bone.length;
      if (hasTranslation(bone)) {
        // An End Site cannot move; a channel-only joint can.
        for (int axis = 0; axis < 3; ++axis) end.channels.push_back(positionChannel(axis));
      } else {
        end.endSite = true;
      }
      endJoints.push_back(static_cast<int>(joints.size()));
      joints[static_cast<size_t>(end.parent)].children.push_back(static_cast<int>(joints.size()));
      joints.push_back(end);
    }
  }
  // End names are made unique only now, once every bone name is known.
  for (int end : endJoints)
    joints[static_cast<size_t>(end)].name = uniqueName(joints[static_cast<size_t>(end)].name, used);

  const std::vector<int> offsets = result.skeleton.channelOffsets();
  const Eigen::Index frameCount = amcFrames.rows();
  result.frames.resize(frameCount, result.skeleton.channelCount());
  std::vector<int> firstChannel(skeleton.bones.size());
  for (size_t b = 0; b < skeleton.bones.size(); ++b)
    firstChannel[b] = skeleton.firstChannelOfBone(static_cast<int>(b));

  // Writes the three rotation channels of a joint from its local rotation.
  auto writeRotation = [&](Eigen::Index f, int jointIndex, int firstRotationChannel,
                           const Eigen::Matrix3d& local) {
    const Eigen::Vector3d angles = matrixToEuler(local, applied);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Index column =
          offsets[static_cast<size_t>(jointIndex)] + firstRotationChannel + k;
      double value = radToDeg(angles[listing[k]]);
      if (f > 0) value = unwrapDegrees(value, result.frames(f - 1, column));
      result.frames(f, column) = value;
    }
  };

  for (Eigen::Index f = 0; f < frameCount; ++f) {
    const Eigen::VectorXd frame = amcFrames.row(f).transpose();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Vector3d rotation = skeleton.rootOrientationDegrees;
    for (size_t c = 0; c < skeleton.rootOrder.size(); ++c) {
      const Dof dof = skeleton.rootOrder[c];
      (isRotation(dof) ? rotation : translation)[dofAxis(dof)] +=
          frame[static_cast<Eigen::Index>(c)];
    }
    const Eigen::Vector3d position = skeleton.rootPosition + translation;
    for (int axis = 0; axis < 3; ++axis) result.frames(f, axis) = position[axis];
    writeRotation(f, 0, 3, eulerToMatrix(rotation * (kPi / 180.0), skeleton.rootAxisOrder));

    for (size_t b = 0; b < skeleton.bones.size(); ++b) {
      const AsfBone& bone = skeleton.bones[b];
      Eigen::Vector3d boneRotation = Eigen::Vector3d::Zero();
      Eigen::Vector3d boneTranslation = Eigen::Vector3d::Zero();
      for (size_t d = 0; d < bone.dofs.size(); ++d)
        (isRotation(bone.dofs[d]) ? boneRotation : boneTranslation)[dofAxis(bone.dofs[d])] +=
            frame[firstChannel[b] + static_cast<int>(d)];
      const int joint = jointOfBone[b];
      const bool positioned = isPosition(joints[static_cast<size_t>(joint)].channels.front());
      writeRotation(f, joint, positioned ? 3 : 0, asfBoneLocalRotation(bone, boneRotation));
      if (hasTranslation(bone)) {
        // Bone translations are in the bone's own (rotated) frame, i.e. its children's offsets.
        const Eigen::Vector3d childOffset = bone.direction * bone.length + boneTranslation;
        for (int child : joints[static_cast<size_t>(joint)].children)
          for (int axis = 0; axis < 3; ++axis)
            result.frames(f, offsets[static_cast<size_t>(child)] + axis) = childOffset[axis];
      }
    }
  }
  return result;
}

AsfConversion bvhToAsf(const BvhSkeleton& skeleton, const Eigen::MatrixXd& bvhFrames) {
  const auto& joints = skeleton.joints;
  if (joints.empty() || joints[0].parent != -1)
    throw std::invalid_argument("bvhToAsf: joints[0] must be the root");
  if (bvhFrames.cols() != skeleton.channelCount())
    throw std::invalid_argument("bvhToAsf: frames have " + std::to_string(bvhFrames.cols()) +
                                " columns, the skeleton has " +
                                std::to_string(skeleton.channelCount()) + " channels");
  // Per joint: its rotation axes in listing order, and the matching ASF axis order (applied
  // order = listing reversed, a missing axis appended; its angle is always 0).
  std::vector<std::vector<int>> rotationAxes(joints.size());
  std::vector<RotationOrder> appliedOrder(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    const BvhJoint& joint = joints[j];
    if (j > 0 && (joint.parent < 0 || static_cast<size_t>(joint.parent) >= j))
      throw std::invalid_argument("bvhToAsf: joint '" + joint.name +
                                  "' does not come after its parent");
    bool seen[3] = {false, false, false};
    for (BvhChannel channel : joint.channels) {
      if (isPosition(channel)) {
        if (j > 0)
          throw std::invalid_argument(
              "bvhToAsf: joint '" + joint.name +
              "' has position channels; ASF/AMC can only translate the root");
        continue;
      }
      const int axis = channelAxis(channel);
      if (seen[axis])
        throw std::invalid_argument("bvhToAsf: joint '" + joint.name +
                                    "' rotates about the same axis twice");
      seen[axis] = true;
      rotationAxes[j].push_back(axis);
    }
    std::vector<int> order(rotationAxes[j].rbegin(), rotationAxes[j].rend());
    for (int axis = 0; axis < 3; ++axis)
      if (!seen[axis]) order.push_back(axis);
    appliedOrder[j] = {order[0], order[1], order[2]};
  }

  AsfConversion result;
  AsfSkeleton& asf = result.skeleton;
  asf.name = joints[0].name;
  asf.version = "1.10";
  asf.documentation = "Converted from BVH by MotionLab";
  asf.rootOrder.clear();
  bool rootHasPosition = false;
  for (BvhChannel channel : joints[0].channels) {
    const int axis = channelAxis(channel);
    rootHasPosition = rootHasPosition || isPosition(channel);
    asf.rootOrder.push_back(isPosition(channel) ? static_cast<Dof>(axis)
                                                : static_cast<Dof>(3 + axis));
  }
  asf.rootAxisOrder = appliedOrder[0];
  // BVH position channels replace the OFFSET (axes without a channel become 0).
  asf.rootPosition = rootHasPosition ? Eigen::Vector3d::Zero() : Eigen::Vector3d(joints[0].offset);

  // Bone b is the segment from joints[b + 1]'s parent to joints[b + 1], so bone order
  // follows joint order and ASF pose entry 1 + b is BVH joint b + 1.
  std::set<std::string> used{"root"};
  std::vector<int> boneOfJoint(joints.size(), -1);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  for (size_t j = 1; j < joints.size(); ++j) {
    const BvhJoint& joint = joints[j];
    const size_t p = static_cast<size_t>(joint.parent);
    const BvhJoint& parent = joints[p];
    AsfBone bone;
    bone.id = static_cast<int>(j);
    // One child: the bone is the parent joint's; several: named by segment ("Spine_Neck",
    // "Spine_End" for an End Site).
    const std::string base = parent.children.size() == 1 ? parent.name
                             : joint.endSite             ? parent.name + "_End"
                                                         : parent.name + "_" + joint.name;
    bone.name = uniqueName(base, used);
    bone.length = joint.offset.norm();
    bone.direction =
        bone.length > 0.0 ? Eigen::Vector3d(joint.offset / bone.length) : Eigen::Vector3d::UnitZ();
    if (p > 0) {
      // Rotates with the parent joint: C = I, M = the parent's channels in their order.
      bone.axisOrder = appliedOrder[p];
      for (int axis : rotationAxes[p]) {
        bone.dofs.push_back(static_cast<Dof>(3 + axis));
        bone.limits.emplace_back(-kInfinity, kInfinity);
      }
      bone.parent = boneOfJoint[p];
    }
    boneOfJoint[j] = static_cast<int>(asf.bones.size());
    if (bone.parent >= 0)
      asf.bones[static_cast<size_t>(bone.parent)].children.push_back(boneOfJoint[j]);
    else
      asf.rootChildren.push_back(boneOfJoint[j]);
    asf.bones.push_back(std::move(bone));
  }

  const std::vector<int> offsets = skeleton.channelOffsets();
  result.frames.resize(bvhFrames.rows(), asf.channelCount());
  // Root channels copy one to one (same order); a bone copies its parent joint's rotations.
  std::vector<std::pair<int, int>> copies;  // (AMC column, BVH column)
  for (int c = 0; c < static_cast<int>(joints[0].channels.size()); ++c) copies.emplace_back(c, c);
  int column = static_cast<int>(asf.rootOrder.size());
  for (size_t j = 1; j < joints.size(); ++j) {
    const size_t p = static_cast<size_t>(joints[j].parent);
    if (p == 0) continue;
    for (size_t c = 0; c < joints[p].channels.size(); ++c)
      copies.emplace_back(column++, offsets[p] + static_cast<int>(c));
  }
  for (const auto& [to, from] : copies) result.frames.col(to) = bvhFrames.col(from);
  return result;
}

}  // namespace motionlab
