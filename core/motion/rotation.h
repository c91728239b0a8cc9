#pragma once
// Euler-angle conventions shared by the ASF and BVH skeletons.
#include <Eigen/Core>
#include <array>
#include <string>

namespace motionlab {

// Axes in the order they are applied to a column vector: {0,1,2} ("XYZ") means
// R = Rz * Ry * Rx, i.e. rotate about X first. This is the Acclaim ASF reading of an
// axis-order string. A BVH channel list "Zrotation Xrotation Yrotation" composes
// R = Rz * Rx * Ry, which is the applied-first order "YXZ" here.
using RotationOrder = std::array<int, 3>;

// Parses "XYZ", "zxy", ... (a permutation of X, Y, Z). Throws std::invalid_argument otherwise.
RotationOrder parseRotationOrder(const std::string& text);
std::string rotationOrderName(const RotationOrder& order);

// Rotation about a single axis (0 = X, 1 = Y, 2 = Z) by an angle in radians.
Eigen::Matrix3d axisRotation(int axis, double radians);

// anglesRadians[k] is the angle about axis k (X, Y, Z), whatever the order.
Eigen::Matrix3d eulerToMatrix(const Eigen::Vector3d& anglesRadians, const RotationOrder& order);

// Inverse of eulerToMatrix: angles about X, Y, Z (radians) such that
// eulerToMatrix(result, order) reproduces `rotation` (to rounding), also at gimbal lock.
// The middle rotation lies in [-pi/2, pi/2], the others in (-pi, pi].
Eigen::Vector3d matrixToEuler(const Eigen::Matrix3d& rotation, const RotationOrder& order);

constexpr double kPi = 3.14159265358979323846;
inline double degToRad(double degrees) { return degrees * (kPi / 180.0); }
inline double radToDeg(double radians) { return radians * (180.0 / kPi); }

}  // namespace motionlab
