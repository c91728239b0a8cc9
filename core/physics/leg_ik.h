#pragma once
// Analytic two-bone inverse kinematics for a leg of an Acclaim skeleton: the knee bends about
// its hinge (the tibia's one rotation axis, or the axis normal to the leg's plane), the femur
// swings the ankle onto the target and twists about the hip-target line so the knee stays on
// the side its hinge allows (the pole: the hinge kept where it pointed). Bone lengths never
// change.
#include <Eigen/Core>

#include "core/motion/skeleton.h"
#include "core/physics/physics_motion.h"

namespace motionlab {

// Writes the femur and tibia dofs of `frame` (degrees) so that the ankle (end of the tibia)
// lies at `ankleTarget` (world, skeleton units), as far as the leg reaches. Returns the
// distance left between the ankle and the target (0 up to rounding when reachable).
double solveLegIk(const AsfSkeleton& skeleton, const FootChain& leg, Eigen::VectorXd& frame,
                  const Eigen::Vector3d& ankleTarget);

// solveLegIk, then, where that leaves a femur or tibia dof past its finite ASF limit, the
// leg's rotation dofs clamped into their limits and refined by a bounded Levenberg-Marquardt
// towards the same target (the reachable point nearest to it within the limits). Returns the
// distance left (0 up to rounding when the target is reachable within the limits).
double solveLegIkWithinLimits(const AsfSkeleton& skeleton, const FootChain& leg,
                              Eigen::VectorXd& frame, const Eigen::Vector3d& ankleTarget);

// Sets the dofs of `bone` (its rotations only) from a wanted local rotation: the angles of
// C^T L C in the bone's axis order, each unwrapped to the nearest of its old value's turns.
// Exact for a bone with three rotation dofs; dofs it lacks are dropped.
void setBoneRotation(const AsfSkeleton& skeleton, int bone, Eigen::VectorXd& frame,
                     const Eigen::Matrix3d& local);

// The local rotation of `bone` for the dof values in `frame`.
Eigen::Matrix3d boneLocalRotation(const AsfSkeleton& skeleton, int bone,
                                  const Eigen::VectorXd& frame);

// The largest distance the hip-to-ankle span of `leg` can reach (knee straightened about its
// hinge), skeleton units.
double legReach(const AsfSkeleton& skeleton, const FootChain& leg, const Eigen::VectorXd& frame);

}  // namespace motionlab
