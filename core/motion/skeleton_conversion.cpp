// ASF <-> BVH skeleton conversions that keep every joint position (see skeleton_conversion.h).
#include "core/motion/skeleton_conversion.h"

#include <algorithm>
#include <cctype>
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

// An ASF name is one token that cannot start a comment or a section: white space becomes
// '_', a leading '#' or ':' gets a '_' before it. BVH names may hold spaces (Blender joins
// the tokens of "JOINT left thigh").
std::string asfName(const std::string& bvhName) {
  std::string name = bvhName.empty() ? std::string("joint") : bvhName;
  for (char& c : name)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  if (name.front() == '#' || name.front() == ':') name.insert(name.begin(), '_');
  return name;
}

// Position channels below the root that hold one value over the whole clip (MakeHuman's and
// Truebones' exports) are an OFFSET written as channels: they become the OFFSET (a position
// channel replaces the OFFSET, an axis without one is 0) and the channels go. Ones that move
// cannot be expressed in ASF/AMC and are refused.
void foldConstantPositionChannels(BvhSkeleton& skeleton, Eigen::MatrixXd& frames) {
  const std::vector<int> offsets = skeleton.channelOffsets();
  std::vector<Eigen::Index> keptColumns;
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    BvhJoint& joint = skeleton.joints[j];
    const bool hasPosition = std::any_of(joint.channels.begin(), joint.channels.end(), isPosition);
    std::vector<BvhChannel> kept;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const Eigen::Index column = offsets[j] + static_cast<Eigen::Index>(c);
      const BvhChannel channel = joint.channels[c];
      if (j == 0 || !isPosition(channel)) {
        kept.push_back(channel);
        keptColumns.push_back(column);
        continue;
      }
      const double first =
          frames.rows() > 0 ? frames(0, column) : joint.offset[channelAxis(channel)];
      const double spread =
          frames.rows() > 0 ? frames.col(column).maxCoeff() - frames.col(column).minCoeff() : 0.0;
      if (spread > 1e-12 * std::max(1.0, std::abs(first)))
        throw std::invalid_argument("bvhToAsf: joint '" + joint.name + "' has " +
                                    bvhChannelName(channel) +
                                    " values that change over the clip; ASF/AMC can only "
                                    "translate the root");
      offset[channelAxis(channel)] = first;
    }
    if (j > 0 && hasPosition) joint.offset = offset;
    joint.channels = std::move(kept);
  }
  Eigen::MatrixXd folded(frames.rows(), static_cast<Eigen::Index>(keptColumns.size()));
  for (size_t k = 0; k < keptColumns.size(); ++k)
    folded.col(static_cast<Eigen::Index>(k)) = frames.col(keptColumns[k]);
  frames = std::move(folded);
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

void scaleBvhLengths(BvhSkeleton& skeleton, Eigen::MatrixXd& frames, double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor))
    throw std::invalid_argument("scaleBvhLengths: the factor must be a positive number");
  if (frames.cols() != skeleton.channelCount())
    throw std::invalid_argument("scaleBvhLengths: frames do not match the skeleton");
  const std::vector<int> offsets = skeleton.channelOffsets();
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    BvhJoint& joint = skeleton.joints[j];
    joint.offset *= factor;
    for (size_t c = 0; c < joint.channels.size(); ++c)
      if (isPosition(joint.channels[c])) frames.col(offsets[j] + static_cast<int>(c)) *= factor;
  }
}

double asfLengthToMetres(const AsfSkeleton& skeleton) {
  if (!(skeleton.lengthUnit > 0.0))
    throw std::invalid_argument("asfLengthToMetres: the skeleton's length unit is not positive");
  return 0.0254 / skeleton.lengthUnit;
}

AsfConversion bvhToAsf(const BvhSkeleton& bvhSkeleton, const Eigen::MatrixXd& originalFrames) {
  if (bvhSkeleton.joints.empty() || bvhSkeleton.joints[0].parent != -1)
    throw std::invalid_argument("bvhToAsf: joints[0] must be the root");
  if (originalFrames.cols() != bvhSkeleton.channelCount())
    throw std::invalid_argument("bvhToAsf: frames have " + std::to_string(originalFrames.cols()) +
                                " columns, the skeleton has " +
                                std::to_string(bvhSkeleton.channelCount()) + " channels");
  BvhSkeleton skeleton = bvhSkeleton;
  Eigen::MatrixXd bvhFrames = originalFrames;
  foldConstantPositionChannels(skeleton, bvhFrames);
  const auto& joints = skeleton.joints;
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
      if (isPosition(channel)) continue;  // the root's only, after folding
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
  asf.name = asfName(joints[0].name);
  asf.version = "1.10";
  asf.documentation = "Converted from BVH by MotionLab";
  // The specification composes the rotation dofs in the order the `order` (root) and `dof`
  // (bones) lines list them, first listed applied first: the reverse of a BVH CHANNELS line,
  // whose first rotation is outermost. `axis` stays the orientation preset of the bone's
  // local frame (0 0 0 here), written in the same order so that readers agree either way.
  // copies: (AMC column, BVH column), the root's translations first.
  std::vector<std::pair<int, int>> copies;
  asf.rootOrder.clear();
  bool rootHasPosition = false;
  for (size_t c = 0; c < joints[0].channels.size(); ++c) {
    const BvhChannel channel = joints[0].channels[c];
    if (!isPosition(channel)) continue;
    rootHasPosition = true;
    copies.emplace_back(static_cast<int>(asf.rootOrder.size()), static_cast<int>(c));
    asf.rootOrder.push_back(static_cast<Dof>(channelAxis(channel)));
  }
  for (size_t c = joints[0].channels.size(); c-- > 0;) {
    const BvhChannel channel = joints[0].channels[c];
    if (isPosition(channel)) continue;
    copies.emplace_back(static_cast<int>(asf.rootOrder.size()), static_cast<int>(c));
    asf.rootOrder.push_back(static_cast<Dof>(3 + channelAxis(channel)));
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
    const std::string base = parent.children.size() == 1 ? asfName(parent.name)
                             : joint.endSite             ? asfName(parent.name) + "_End"
                                             : asfName(parent.name) + "_" + asfName(joint.name);
    bone.name = uniqueName(base, used);
    const std::string segment = parent.children.size() == 1 ? parent.name
                                : joint.endSite             ? parent.name + " End Site"
                                                            : parent.name + " -> " + joint.name;
    if (asfName(parent.name) != parent.name ||
        (!joint.endSite && asfName(joint.name) != joint.name))
      asf.documentation += "\nbone " + bone.name + " is BVH '" + segment + "'";
    bone.length = joint.offset.norm();
    bone.direction =
        bone.length > 0.0 ? Eigen::Vector3d(joint.offset / bone.length) : Eigen::Vector3d::UnitZ();
    if (p > 0) {
      // Rotates with the parent joint: C = I, M = the parent's channels in their order.
      bone.axisOrder = appliedOrder[p];
      for (auto axis = rotationAxes[p].rbegin(); axis != rotationAxes[p].rend(); ++axis) {
        bone.dofs.push_back(static_cast<Dof>(3 + *axis));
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
  // A bone copies its parent joint's rotations, last listed first (see the root above).
  int column = static_cast<int>(asf.rootOrder.size());
  for (size_t j = 1; j < joints.size(); ++j) {
    const size_t p = static_cast<size_t>(joints[j].parent);
    if (p == 0) continue;
    for (size_t c = joints[p].channels.size(); c-- > 0;)
      copies.emplace_back(column++, offsets[p] + static_cast<int>(c));
  }
  for (const auto& [to, from] : copies) result.frames.col(to) = bvhFrames.col(from);
  return result;
}

}  // namespace motionlab
