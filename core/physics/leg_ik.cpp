// Analytic two-bone leg IK on ASF bones (see leg_ik.h).
#include "core/physics/leg_ik.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace motionlab {
namespace {

Eigen::Matrix3d axisMatrix(const AsfBone& bone) {
  return eulerToMatrix(bone.axisDegrees * (kPi / 180.0), bone.axisOrder);
}

// A rotation dof with finite ASF limits: its channel in the frame, and the limits (degrees).
struct BoundedDof {
  int channel;
  double low, high;
};

// The rotation dofs of `bone` with finite limits, in the bone's dof order.
std::vector<BoundedDof> boundedRotations(const AsfSkeleton& skeleton, int bone) {
  const AsfBone& b = skeleton.bones[static_cast<size_t>(bone)];
  const int first = skeleton.firstChannelOfBone(bone);
  std::vector<BoundedDof> dofs;
  for (size_t d = 0; d < b.dofs.size() && d < b.limits.size(); ++d) {
    const auto [low, high] = b.limits[d];
    if (isRotation(b.dofs[d]) && std::isfinite(low) && std::isfinite(high) && low <= high)
      dofs.push_back({first + static_cast<int>(d), low, high});
  }
  return dofs;
}

int rotationCount(const AsfBone& bone) {
  return static_cast<int>(std::count_if(bone.dofs.begin(), bone.dofs.end(), isRotation));
}

// The knee's hinge in the femur's frame, and whether the tibia can only turn about it.
Eigen::Vector3d hingeAxis(const AsfBone& tibia, const Eigen::Vector3d& femurVector,
                          const Eigen::Vector3d& tibiaVector) {
  if (rotationCount(tibia) == 1) {
    const Dof dof = *std::find_if(tibia.dofs.begin(), tibia.dofs.end(), isRotation);
    return axisMatrix(tibia) * Eigen::Vector3d::Unit(dofAxis(dof));
  }
  const Eigen::Vector3d normal = femurVector.cross(tibiaVector);
  if (normal.norm() > 1e-6 * femurVector.norm() * tibiaVector.norm()) return normal.normalized();
  return axisMatrix(tibia) * Eigen::Vector3d::UnitX();
}

struct LegGeometry {
  Eigen::Vector3d femurVector, tibiaVector, hinge;  // femur frame
  Eigen::Vector3d along, perpendicular;             // c' = f + v_par, and v_perp
};

LegGeometry geometry(const AsfSkeleton& skeleton, const FootChain& leg,
                     const Eigen::VectorXd& frame) {
  const AsfBone& femur = skeleton.bones[static_cast<size_t>(leg.femur)];
  const AsfBone& tibia = skeleton.bones[static_cast<size_t>(leg.tibia)];
  LegGeometry g;
  g.femurVector = femur.direction * femur.length;
  g.tibiaVector = boneLocalRotation(skeleton, leg.tibia, frame) * (tibia.direction * tibia.length);
  g.hinge = hingeAxis(tibia, g.femurVector, g.tibiaVector);
  const Eigen::Vector3d parallel = g.tibiaVector.dot(g.hinge) * g.hinge;
  g.perpendicular = g.tibiaVector - parallel;
  g.along = g.femurVector + parallel;
  return g;
}

}  // namespace

Eigen::Matrix3d boneLocalRotation(const AsfSkeleton& skeleton, int bone,
                                  const Eigen::VectorXd& frame) {
  const AsfBone& b = skeleton.bones[static_cast<size_t>(bone)];
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
  const int first = skeleton.firstChannelOfBone(bone);
  for (size_t d = 0; d < b.dofs.size(); ++d)
    if (isRotation(b.dofs[d])) rotation[dofAxis(b.dofs[d])] += frame[first + static_cast<int>(d)];
  return asfBoneLocalRotation(b, rotation);
}

void setBoneRotation(const AsfSkeleton& skeleton, int bone, Eigen::VectorXd& frame,
                     const Eigen::Matrix3d& local) {
  const AsfBone& b = skeleton.bones[static_cast<size_t>(bone)];
  const Eigen::Matrix3d c = axisMatrix(b);
  const Eigen::Vector3d angles = matrixToEuler(c.transpose() * local * c, b.axisOrder);
  const int first = skeleton.firstChannelOfBone(bone);
  for (size_t d = 0; d < b.dofs.size(); ++d) {
    if (!isRotation(b.dofs[d])) continue;
    double& value = frame[first + static_cast<int>(d)];
    const double wanted = radToDeg(angles[dofAxis(b.dofs[d])]);
    value = wanted + 360.0 * std::round((value - wanted) / 360.0);
  }
}

double legReach(const AsfSkeleton& skeleton, const FootChain& leg, const Eigen::VectorXd& frame) {
  const LegGeometry g = geometry(skeleton, leg, frame);
  const Eigen::Vector3d alongPerp = g.along - g.along.dot(g.hinge) * g.hinge;
  return std::sqrt(g.along.squaredNorm() + g.perpendicular.squaredNorm() +
                   2.0 * alongPerp.norm() * g.perpendicular.norm());
}

double solveLegIk(const AsfSkeleton& skeleton, const FootChain& leg, Eigen::VectorXd& frame,
                  const Eigen::Vector3d& ankleTarget) {
  const AsfBone& femur = skeleton.bones[static_cast<size_t>(leg.femur)];
  const Pose pose = forwardKinematics(skeleton, frame);
  const size_t parentSlot = femur.parent < 0 ? 0 : static_cast<size_t>(femur.parent) + 1;
  const Eigen::Vector3d hip = pose.positions[parentSlot];
  const Eigen::Matrix3d parentGlobal = pose.rotations[parentSlot];
  const Eigen::Matrix3d femurGlobal = pose.rotations[static_cast<size_t>(leg.femur) + 1];
  const Eigen::Vector3d toTarget = ankleTarget - hip;
  const double distance = toTarget.norm();
  if (distance < 1e-12)
    return (pose.positions[static_cast<size_t>(leg.tibia) + 1] - ankleTarget).norm();

  // Knee: distance^2 = |c'|^2 + |v_perp|^2 + 2 |c_perp| |v_perp| cos(alpha + phi).
  const LegGeometry g = geometry(skeleton, leg, frame);
  const Eigen::Vector3d alongPerp = g.along - g.along.dot(g.hinge) * g.hinge;
  const double a = alongPerp.norm(), b = g.perpendicular.norm();
  double phi = 0.0;
  if (a > 1e-12 && b > 1e-12) {
    const double alpha =
        std::atan2(g.hinge.dot(alongPerp.cross(g.perpendicular)), alongPerp.dot(g.perpendicular));
    const double base = g.along.squaredNorm() + g.perpendicular.squaredNorm();
    const double q = std::clamp((distance * distance - base) / (2.0 * a * b), -1.0, 1.0);
    const double angle = std::acos(q);
    phi = (alpha >= 0.0 ? angle : -angle) - alpha;
    // A one-dof knee bends one way only: at or past straight, alpha's sign is noise (or the
    // wrong way), so take the bend the tibia's limits allow.
    const std::vector<BoundedDof> knee = boundedRotations(skeleton, leg.tibia);
    if (rotationCount(skeleton.bones[static_cast<size_t>(leg.tibia)]) == 1 && knee.size() == 1) {
      const BoundedDof& hinge = knee.front();
      const double value = frame[hinge.channel];
      auto excess = [&](double bend) {
        const double v = value + radToDeg(bend);
        return std::max({0.0, hinge.low - v, v - hinge.high});
      };
      const double other = (alpha >= 0.0 ? -angle : angle) - alpha;
      if (excess(other) < excess(phi)) phi = other;
    }
  }
  const Eigen::Matrix3d bend(Eigen::AngleAxisd(phi, g.hinge));
  const Eigen::Matrix3d tibiaLocal = bend * boneLocalRotation(skeleton, leg.tibia, frame);
  const Eigen::Vector3d ankleInFemur = g.femurVector + bend * g.tibiaVector;

  // Swing the ankle onto the hip-target line, then twist about it back to the original knee.
  const Eigen::Matrix3d swing(
      Eigen::Quaterniond::FromTwoVectors(femurGlobal * ankleInFemur, toTarget));
  Eigen::Matrix3d global = swing * femurGlobal;
  const Eigen::Vector3d u = toTarget / distance;
  auto across = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - v.dot(u) * u); };
  // The pole is the knee's hinge, not the knee's offset from the line: the hinge is defined
  // for a straight leg too, where the offset is noise (or points backwards past straight) and
  // once turned a thigh half round.
  const Eigen::Vector3d hingeNow = across(global * g.hinge);
  const Eigen::Vector3d hingeWas = across(femurGlobal * g.hinge);
  if (hingeNow.norm() > 1e-6 && hingeWas.norm() > 1e-6) {
    const double twist = std::atan2(u.dot(hingeNow.cross(hingeWas)), hingeNow.dot(hingeWas));
    global = Eigen::Matrix3d(Eigen::AngleAxisd(twist, u)) * global;
  }
  setBoneRotation(skeleton, leg.femur, frame, parentGlobal.transpose() * global);
  setBoneRotation(skeleton, leg.tibia, frame, tibiaLocal);
  const Pose solved = forwardKinematics(skeleton, frame);
  return (solved.positions[static_cast<size_t>(leg.tibia) + 1] - ankleTarget).norm();
}

namespace {

std::vector<BoundedDof> boundedLegDofs(const AsfSkeleton& skeleton, const FootChain& leg) {
  std::vector<BoundedDof> dofs = boundedRotations(skeleton, leg.femur);
  const std::vector<BoundedDof> knee = boundedRotations(skeleton, leg.tibia);
  dofs.insert(dofs.end(), knee.begin(), knee.end());
  return dofs;
}

Eigen::Vector3d ankleOf(const AsfSkeleton& skeleton, const FootChain& leg,
                        const Eigen::VectorXd& frame) {
  return forwardKinematics(skeleton, frame).positions[static_cast<size_t>(leg.tibia) + 1];
}

}  // namespace

double solveLegIkWithinLimits(const AsfSkeleton& skeleton, const FootChain& leg,
                              Eigen::VectorXd& frame, const Eigen::Vector3d& ankleTarget) {
  const double analytic = solveLegIk(skeleton, leg, frame, ankleTarget);
  const std::vector<BoundedDof> dofs = boundedLegDofs(skeleton, leg);
  bool outside = false;
  for (const BoundedDof& d : dofs) {
    double& v = frame[d.channel];
    if (v < d.low || v > d.high) {
      v = std::clamp(v, d.low, d.high);
      outside = true;
    }
  }
  if (!outside) return analytic;
  // Degrees in, skeleton units out: a step of 1e-4 degree moves the ankle ~1e-5 of the leg.
  const int k = static_cast<int>(dofs.size());
  constexpr double kStep = 1e-4;
  Eigen::Vector3d r = ankleOf(skeleton, leg, frame) - ankleTarget;
  double damping = 1e-3;
  for (int iteration = 0; iteration < 50 && r.norm() > 1e-9; ++iteration) {
    Eigen::MatrixXd J(3, k);
    for (int j = 0; j < k; ++j) {
      Eigen::VectorXd moved = frame;
      const BoundedDof& d = dofs[static_cast<size_t>(j)];
      // One-sided at a bound, so the probe stays inside the limits.
      const double h = frame[d.channel] + kStep > d.high ? -kStep : kStep;
      moved[d.channel] += h;
      const Eigen::Vector3d column = (ankleOf(skeleton, leg, moved) - ankleTarget - r) / h;
      // Element by element: GCC 12 warns (-Warray-bounds) on Eigen's AVX-512 copy of a
      // 3-vector into a dynamic column.
      for (int a = 0; a < 3; ++a) J(a, j) = column[a];
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal().array() += damping * (1.0 + JtJ.diagonal().array());
      const Eigen::VectorXd delta = A.ldlt().solve(-g);
      Eigen::VectorXd trial = frame;
      for (int j = 0; j < k; ++j) {
        const BoundedDof& d = dofs[static_cast<size_t>(j)];
        trial[d.channel] = std::clamp(trial[d.channel] + delta[j], d.low, d.high);
      }
      const Eigen::Vector3d rTrial = ankleOf(skeleton, leg, trial) - ankleTarget;
      if (rTrial.norm() < r.norm()) {
        frame = trial;
        r = rTrial;
        damping = std::max(1e-9, damping * 0.3);
        improved = true;
      } else {
        damping *= 10.0;
      }
    }
    if (!improved) break;
  }
  return r.norm();
}

}  // namespace motionlab
