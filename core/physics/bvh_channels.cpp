// BVH channels to and from the Acclaim form (see bvh_channels.h).
#include "core/physics/bvh_channels.h"

#include <cmath>
#include <stdexcept>

#include "core/motion/skeleton_conversion.h"

namespace motionlab {
namespace {

Eigen::Matrix3d jointLocal(const BvhJoint& joint, const Eigen::VectorXd& frame, int offset) {
  Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
  for (size_t c = 0; c < joint.channels.size(); ++c)
    if (!isPosition(joint.channels[c]))
      local = local * axisRotation(channelAxis(joint.channels[c]),
                                   degToRad(frame[offset + static_cast<int>(c)]));
  return local;
}

double unwrap(double value, double previous) {
  return value + 360.0 * std::round((previous - value) / 360.0);
}

}  // namespace

bool bvhMatchesAsf(const BvhSkeleton& bvh, const AsfSkeleton& asf, std::string* order) {
  if (bvh.joints.empty()) return false;
  std::string listing;
  for (BvhChannel c : bvh.joints[0].channels)
    if (!isPosition(c)) listing += static_cast<char>('X' + channelAxis(c));
  if (listing.size() != 3) return false;
  BvhConversion expected;
  try {
    expected = asfToBvh(asf, Eigen::MatrixXd::Zero(0, asf.channelCount()), listing);
  } catch (const std::invalid_argument&) {
    return false;
  }
  const auto& a = expected.skeleton.joints;
  const auto& b = bvh.joints;
  if (a.size() != b.size()) return false;
  for (size_t j = 0; j < a.size(); ++j)
    if (a[j].name != b[j].name || a[j].parent != b[j].parent || a[j].channels != b[j].channels ||
        (a[j].offset - b[j].offset).norm() > 1e-4 * (1.0 + a[j].offset.norm()))
      return false;
  if (order) *order = listing;
  return true;
}

Eigen::MatrixXd asfFramesFromBvh(const AsfSkeleton& asf, const BvhSkeleton& bvh,
                                 const Eigen::MatrixXd& bvhFrames) {
  if (!bvhMatchesAsf(bvh, asf))
    throw std::invalid_argument("the BVH skeleton is not the one asfToBvh writes for '" + asf.name +
                                "' (joints, offsets or channels differ)");
  if (bvhFrames.cols() != bvh.channelCount())
    throw std::invalid_argument("BVH frames have " + std::to_string(bvhFrames.cols()) +
                                " columns, the skeleton " + std::to_string(bvh.channelCount()));
  const std::vector<int> offsets = bvh.channelOffsets();
  Eigen::MatrixXd out(bvhFrames.rows(), asf.channelCount());
  for (Eigen::Index f = 0; f < bvhFrames.rows(); ++f) {
    const Eigen::VectorXd frame = bvhFrames.row(f).transpose();
    // Root: position = rootPosition + translation; rotation = Euler(orientation + channels).
    const BvhJoint& root = bvh.joints[0];
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    for (size_t c = 0; c < root.channels.size(); ++c)
      if (isPosition(root.channels[c]))
        position[channelAxis(root.channels[c])] = frame[static_cast<int>(c)];
    const Eigen::Matrix3d rootRotation = jointLocal(root, frame, 0);
    const Eigen::Vector3d rootAngles =
        matrixToEuler(rootRotation, asf.rootAxisOrder) * (180.0 / kPi) - asf.rootOrientationDegrees;
    for (size_t c = 0; c < asf.rootOrder.size(); ++c) {
      const Dof dof = asf.rootOrder[c];
      const double value = isRotation(dof)
                               ? rootAngles[dofAxis(dof)]
                               : position[dofAxis(dof)] - asf.rootPosition[dofAxis(dof)];
      out(f, static_cast<int>(c)) =
          isRotation(dof) && f > 0 ? unwrap(value, out(f - 1, static_cast<int>(c))) : value;
    }
    for (size_t b = 0; b < asf.bones.size(); ++b) {
      const AsfBone& bone = asf.bones[b];
      const int joint = bvh.findJoint(bone.name);
      const Eigen::Matrix3d local = jointLocal(bvh.joints[static_cast<size_t>(joint)], frame,
                                               offsets[static_cast<size_t>(joint)]);
      const Eigen::Matrix3d c = eulerToMatrix(bone.axisDegrees * (kPi / 180.0), bone.axisOrder);
      const Eigen::Vector3d angles =
          matrixToEuler(c.transpose() * local * c, bone.axisOrder) * (180.0 / kPi);
      bool used[3] = {false, false, false};
      const int first = asf.firstChannelOfBone(static_cast<int>(b));
      for (size_t d = 0; d < bone.dofs.size(); ++d) {
        if (!isRotation(bone.dofs[d]))
          throw std::invalid_argument("bone '" + bone.name +
                                      "' translates; its BVH channels cannot be mapped back");
        const int axis = dofAxis(bone.dofs[d]);
        used[axis] = true;
        const int column = first + static_cast<int>(d);
        out(f, column) = f > 0 ? unwrap(angles[axis], out(f - 1, column)) : angles[axis];
      }
      for (int axis = 0; axis < 3; ++axis)
        if (!used[axis] && std::abs(angles[axis]) > 0.5)
          throw std::invalid_argument("frame " + std::to_string(f + 1) + ": joint '" + bone.name +
                                      "' turns " + std::to_string(angles[axis]) +
                                      " degrees about an axis its ASF bone has no dof for");
    }
  }
  return out;
}

Eigen::MatrixXd bvhFramesFromBvhToAsf(const BvhSkeleton& bvh, const Eigen::MatrixXd& originalBvh,
                                      const Eigen::MatrixXd& asfFrames) {
  if (originalBvh.cols() != bvh.channelCount() || originalBvh.rows() < 1 ||
      asfFrames.rows() != originalBvh.rows())
    throw std::invalid_argument("bvhFramesFromBvhToAsf: frames do not match the BVH skeleton");
  // Which BVH column each AMC column copies, found by converting a probe frame whose root and
  // rotation channels hold distinct values (other position channels keep their first value, as
  // bvhToAsf folds constant ones into the OFFSET), rather than by repeating its rules here.
  const std::vector<int> offsets = bvh.channelOffsets();
  Eigen::MatrixXd probe(originalBvh.rows() + 1, originalBvh.cols());
  probe.topRows(originalBvh.rows()) = originalBvh;
  probe.row(originalBvh.rows()) = originalBvh.row(0);
  for (size_t j = 0; j < bvh.joints.size(); ++j)
    for (size_t c = 0; c < bvh.joints[j].channels.size(); ++c)
      if (j == 0 || !isPosition(bvh.joints[j].channels[c])) {
        const int column = offsets[j] + static_cast<int>(c);
        probe(originalBvh.rows(), column) = column + 1.0;
      }
  const Eigen::RowVectorXd sources = bvhToAsf(bvh, probe).frames.bottomRows(1);
  if (sources.size() != asfFrames.cols())
    throw std::invalid_argument("bvhFramesFromBvhToAsf: frames do not have bvhToAsf's layout");
  Eigen::MatrixXd out = originalBvh;
  Eigen::MatrixXd change = Eigen::MatrixXd::Zero(out.rows(), out.cols());
  for (Eigen::Index from = 0; from < sources.size(); ++from) {
    const int to = static_cast<int>(std::lround(sources[from])) - 1;
    if (to < 0 || to >= out.cols() || std::abs(sources[from] - (to + 1.0)) > 1e-9)
      throw std::logic_error("bvhFramesFromBvhToAsf: an AMC column is not a copy of a BVH column");
    for (Eigen::Index f = 0; f < out.rows(); ++f) {
      const double difference = std::abs(asfFrames(f, from) - originalBvh(f, to));
      if (difference >= change(f, to)) {
        change(f, to) = difference;
        out(f, to) = asfFrames(f, from);
      }
    }
  }
  return out;
}

}  // namespace motionlab
