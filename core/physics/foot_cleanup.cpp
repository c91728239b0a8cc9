// Limit clamping, ground and Kovar-style foot-skate cleanup (see foot_cleanup.h).
#include "core/physics/foot_cleanup.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/physics/leg_ik.h"

namespace motionlab {
namespace {

// 1 at distance 0, falling smoothly to 0 at blend + 1 frames.
double blendWeight(int distance, int blend) {
  if (distance <= 0) return 1.0;
  if (distance > blend) return 0.0;
  const double x = 1.0 - static_cast<double>(distance) / (blend + 1);
  return x * x * (3.0 - 2.0 * x);
}

int rootChannel(const AsfSkeleton& skeleton, Dof dof) {
  for (size_t c = 0; c < skeleton.rootOrder.size(); ++c)
    if (skeleton.rootOrder[c] == dof) return static_cast<int>(c);
  return -1;
}

// Clamps the rotation dofs of one bone into its finite ASF limits; returns the values moved.
int clampBone(const AsfSkeleton& skeleton, int bone, Eigen::VectorXd& frame) {
  const AsfBone& b = skeleton.bones[static_cast<size_t>(bone)];
  const int first = skeleton.firstChannelOfBone(bone);
  int moved = 0;
  for (size_t d = 0; d < b.dofs.size() && d < b.limits.size(); ++d) {
    const auto [low, high] = b.limits[d];
    double& v = frame[first + static_cast<int>(d)];
    if (!isRotation(b.dofs[d]) || !std::isfinite(low) || !std::isfinite(high)) continue;
    if (v < low || v > high) {
      v = std::clamp(v, low, high);
      ++moved;
    }
  }
  return moved;
}

}  // namespace

void CleanupOptions::validate() const {
  contact.validate();
  if (blendFrames < 0 || blendFrames > 100)
    throw std::invalid_argument("blend frames must be 0..100, got " + std::to_string(blendFrames));
  if (ikIterations < 1 || ikIterations > 100)
    throw std::invalid_argument("IK iterations must be 1..100, got " +
                                std::to_string(ikIterations));
}

int clampToLimits(const AsfSkeleton& skeleton, Eigen::MatrixXd& frames) {
  int moved = 0;
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const AsfBone& bone = skeleton.bones[b];
    const int first = skeleton.firstChannelOfBone(static_cast<int>(b));
    for (size_t d = 0; d < bone.dofs.size() && d < bone.limits.size(); ++d) {
      const auto [low, high] = bone.limits[d];
      if (!isRotation(bone.dofs[d]) || !std::isfinite(low) || !std::isfinite(high)) continue;
      for (Eigen::Index f = 0; f < frames.rows(); ++f) {
        double& v = frames(f, first + static_cast<int>(d));
        if (v < low || v > high) {
          v = std::clamp(v, low, high);
          ++moved;
        }
      }
    }
  }
  return moved;
}

CleanupResult cleanupMotion(const PhysicsMotion& motion, const CleanupOptions& options) {
  options.validate();
  motion.validate();
  const AsfSkeleton& skeleton = motion.skeleton;
  const std::array<FootChain, 2> feet = findFeet(skeleton);
  const double unit = motion.metresPerUnit;
  const int frames = static_cast<int>(motion.frames.rows());
  CleanupResult result;
  result.frames = motion.frames;

  // Contacts and the floor come from the motion as given: the corrections must not move them.
  const MotionPositions original = computePositions(motion);
  result.ground = fitGround(original, feet, options.floorHeight);
  const std::array<FootTrack, 2> tracks =
      detectContacts(motion, original, feet, result.ground, options.contact);

  if (options.limits) result.clampedValues += clampToLimits(skeleton, result.frames);

  if (options.ground) {
    const int ty = rootChannel(skeleton, Dof::Ty);
    if (ty < 0)
      throw std::invalid_argument("the ground correction needs a root Y translation channel");
    PhysicsMotion current{skeleton, result.frames, motion.frameRate, unit, motion.unitsSource};
    const MotionPositions positions = computePositions(current);
    std::vector<double> need(static_cast<size_t>(frames), 0.0);
    for (int f = 0; f < frames; ++f) {
      double lowest = std::numeric_limits<double>::infinity();
      for (size_t side = 0; side < 2; ++side) {
        const std::vector<int> slots = feet[side].pointSlots();
        for (size_t k = 0; k < slots.size(); ++k)
          lowest = std::min(lowest, positions.positions[static_cast<size_t>(f)](1, slots[k]) -
                                        result.ground.soleOffsets[side][k]);
      }
      need[static_cast<size_t>(f)] = std::max(0.0, result.ground.floorHeight - lowest);
    }
    for (int f = 0; f < frames; ++f) {
      double raise = 0.0;
      for (int s = std::max(0, f - options.blendFrames);
           s <= std::min(frames - 1, f + options.blendFrames); ++s)
        raise = std::max(raise, need[static_cast<size_t>(s)] *
                                    blendWeight(std::abs(f - s), options.blendFrames));
      if (raise > 0.0) {
        result.frames(f, ty) += raise / unit;
        ++result.framesRaised;
      }
    }
  }

  if (options.skate) {
    PhysicsMotion current{skeleton, result.frames, motion.frameRate, unit, motion.unitsSource};
    const MotionPositions positions = computePositions(current);
    // Per foot and frame: the ball's wanted displacement (metres) and its weight.
    std::array<Eigen::Matrix3Xd, 2> delta;
    std::array<Eigen::VectorXd, 2> weight;
    for (size_t side = 0; side < 2; ++side) {
      delta[side] = Eigen::Matrix3Xd::Zero(3, frames);
      weight[side] = Eigen::VectorXd::Zero(frames);
      const int ball = feet[side].ballSlot();
      for (const ContactSpan& span : tracks[side].spans) {
        Eigen::Vector3d target = Eigen::Vector3d::Zero();
        for (int f = span.start; f < span.end; ++f)
          target += positions.positions[static_cast<size_t>(f)].col(ball);
        target /= span.length();
        for (int f = std::max(0, span.start - options.blendFrames);
             f < std::min(frames, span.end + options.blendFrames); ++f) {
          const int distance = f < span.start  ? span.start - f
                               : f >= span.end ? f - span.end + 1
                                               : 0;
          const double w = blendWeight(distance, options.blendFrames);
          if (w <= weight[side][f]) continue;
          const int anchor = std::clamp(f, span.start, span.end - 1);
          weight[side][f] = w;
          // Skating is horizontal: the ball keeps its own height (the ground pass has
          // already lifted it where it was below the floor).
          Eigen::Vector3d step =
              target - positions.positions[static_cast<size_t>(anchor)].col(ball);
          step[1] = 0.0;
          delta[side].col(f) = w * step;
        }
      }
    }
    for (int f = 0; f < frames; ++f) {
      bool active = false;
      for (size_t side = 0; side < 2; ++side)
        active = active || (weight[side][f] > 0.0 && delta[side].col(f).norm() > 1e-12);
      if (!active) continue;
      Eigen::VectorXd frame = result.frames.row(f).transpose();
      const auto& before = positions.positions[static_cast<size_t>(f)];
      const auto& rotations = positions.rotations[static_cast<size_t>(f)];
      std::array<Eigen::Vector3d, 2> ballTarget;
      for (size_t side = 0; side < 2; ++side)
        ballTarget[side] = (before.col(feet[side].ballSlot()) + delta[side].col(f)) / unit;
      // The root moves only as far as an out-of-reach target needs; a leg without a target
      // then keeps its ankle where it was.
      std::array<Eigen::Vector3d, 2> ankleBefore;
      for (size_t side = 0; side < 2; ++side)
        ankleBefore[side] = before.col(feet[side].ankleSlot()) / unit;
      Eigen::Vector3d shift = Eigen::Vector3d::Zero();
      for (size_t side = 0; side < 2; ++side) {
        if (weight[side][f] <= 0.0) continue;
        const Pose pose = forwardKinematics(skeleton, frame);
        const FootChain& leg = feet[side];
        const AsfBone& femur = skeleton.bones[static_cast<size_t>(leg.femur)];
        const Eigen::Vector3d hip =
            pose.positions[femur.parent < 0 ? 0 : static_cast<size_t>(femur.parent) + 1];
        const Eigen::Vector3d ankleTarget =
            ballTarget[side] - (before.col(leg.ballSlot()) - before.col(leg.ankleSlot())) / unit;
        const double reach = 0.999 * legReach(skeleton, leg, frame);
        const Eigen::Vector3d toTarget = ankleTarget - hip;
        if (toTarget.norm() > reach) {
          const Eigen::Vector3d move = (toTarget.norm() - reach) * toTarget.normalized();
          for (int axis = 0; axis < 3; ++axis) {
            const int channel = rootChannel(skeleton, static_cast<Dof>(axis));
            if (channel >= 0) frame[channel] += move[axis];
          }
          shift += move;
        }
      }
      result.maxRootShift = std::max(result.maxRootShift, shift.norm() * unit);
      if (shift.norm() > 0.0)
        for (size_t side = 0; side < 2; ++side)
          if (weight[side][f] <= 0.0) solveLegIk(skeleton, feet[side], frame, ankleBefore[side]);
      for (int pass = 0; pass < options.ikIterations; ++pass) {
        for (size_t side = 0; side < 2; ++side) {
          if (weight[side][f] <= 0.0) continue;
          const FootChain& leg = feet[side];
          Pose pose = forwardKinematics(skeleton, frame);
          // Where the ankle must go for the ball to reach its target with the foot as it is now.
          const Eigen::Vector3d ankleTarget = pose.positions[static_cast<size_t>(leg.tibia) + 1] +
                                              ballTarget[side] -
                                              pose.positions[static_cast<size_t>(leg.ballSlot())];
          solveLegIk(skeleton, leg, frame, ankleTarget);
          // Keep the foot's global orientation (blended with its own by the weight).
          pose = forwardKinematics(skeleton, frame);
          const Eigen::Matrix3d tibiaGlobal = pose.rotations[static_cast<size_t>(leg.tibia) + 1];
          const Eigen::Matrix3d wanted =
              tibiaGlobal.transpose() * rotations[static_cast<size_t>(leg.foot) + 1];
          const Eigen::Matrix3d own = boneLocalRotation(skeleton, leg.foot, frame);
          const Eigen::Quaterniond blended =
              Eigen::Quaterniond(own).slerp(weight[side][f], Eigen::Quaterniond(wanted));
          setBoneRotation(skeleton, leg.foot, frame, blended.toRotationMatrix());
          // A clamp of the foot moves the ball; the next pass re-solves the leg for it.
          if (options.limits) clampBone(skeleton, leg.foot, frame);
        }
      }
      const Pose solved = forwardKinematics(skeleton, frame);
      for (size_t side = 0; side < 2; ++side)
        if (weight[side][f] >= 1.0)
          result.maxResidual = std::max(
              result.maxResidual,
              (solved.positions[static_cast<size_t>(feet[side].ballSlot())] - ballTarget[side])
                      .norm() *
                  unit);
      result.frames.row(f) = frame.transpose();
    }
    // The IK may carry a femur or tibia past its limit: those are left as solved (a clamp
    // would move the planted foot again) and counted; everything else is clamped again.
    if (options.limits) {
      Eigen::MatrixXd clamped = result.frames;
      result.clampedValues += clampToLimits(skeleton, clamped);
      for (int f = 0; f < frames; ++f)
        for (size_t side = 0; side < 2; ++side) {
          if (weight[side][f] <= 0.0) continue;
          for (int bone : {feet[side].femur, feet[side].tibia}) {
            const int first = skeleton.firstChannelOfBone(bone);
            for (size_t d = 0; d < skeleton.bones[static_cast<size_t>(bone)].dofs.size(); ++d) {
              const int c = first + static_cast<int>(d);
              if (clamped(f, c) != result.frames(f, c)) {
                clamped(f, c) = result.frames(f, c);
                ++result.legValuesOutsideLimits;
              }
            }
          }
        }
      result.frames = clamped;
    }
  }
  for (int f = 0; f < frames; ++f)
    if ((result.frames.row(f) - motion.frames.row(f)).cwiseAbs().maxCoeff() > 0.0)
      ++result.framesChanged;
  return result;
}

}  // namespace motionlab
