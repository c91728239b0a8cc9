// Euler-angle conventions shared by the ASF and BVH skeletons (see rotation.h).
#include "core/motion/rotation.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace motionlab {

RotationOrder parseRotationOrder(const std::string& text) {
  if (text.size() != 3)
    throw std::invalid_argument("rotation order '" + text + "' is not a permutation of XYZ");
  RotationOrder order{};
  bool seen[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
    if (c < 'X' || c > 'Z' || seen[c - 'X'])
      throw std::invalid_argument("rotation order '" + text + "' is not a permutation of XYZ");
    seen[c - 'X'] = true;
    order[i] = c - 'X';
  }
  return order;
}

std::string rotationOrderName(const RotationOrder& order) {
  std::string name;
  for (int axis : order) name += static_cast<char>('X' + axis);
  return name;
}

Eigen::Matrix3d axisRotation(int axis, double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

Eigen::Matrix3d eulerToMatrix(const Eigen::Vector3d& anglesRadians, const RotationOrder& order) {
  return axisRotation(order[2], anglesRadians[order[2]]) *
         axisRotation(order[1], anglesRadians[order[1]]) *
         axisRotation(order[0], anglesRadians[order[0]]);
}

Eigen::Vector3d matrixToEuler(const Eigen::Matrix3d& rotation, const RotationOrder& order) {
  // R = R_k(c) R_j(b) R_i(a) with (i, j, k) = order. Take c and b from the column of the
  // first-applied axis, then remove R_k(c) and read a from what is left: that residual
  // depends on a alone, so the recomposition is exact even at or near gimbal lock.
  const int i = order[0], j = order[1], k = order[2];
  // Even permutations (i, j, k) (XYZ, YZX, ZXY) and odd ones differ only in signs.
  const bool even = ((j - i + 3) % 3) == 1;
  const double sign = even ? 1.0 : -1.0;
  const Eigen::Matrix3d& m = rotation;
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();
  const double c = std::atan2(sign * m(j, i), m(i, i));
  const double b = std::atan2(-sign * m(k, i), std::hypot(m(i, i), m(j, i)));
  const Eigen::Matrix3d rest = axisRotation(k, -c) * m;  // = R_j(b) R_i(a)
  const double a = std::atan2(-sign * rest(j, k), rest(j, j));
  angles[i] = a;
  angles[j] = b;
  angles[k] = c;
  return angles;
}

}  // namespace motionlab
