// Limit clamping, ground and Kovar-style foot-skate cleanup (see foot_cleanup.h).
#include "core/physics/foot_cleanup.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/physics/leg_ik.h"

namespace motionlab {
namespace {

// Rounds of pinning the spans the cleaned motion itself shows (cleanupMotion). A span can
// creep a frame or two earlier per round while the blend slows the landing foot: a walk with
// real-walk detail (motion_detail.h) needed 5 rounds, and left a 25 mm drift after 4.
constexpr int kSpanRounds = 10;
// Root moves for a planted ball the legs cannot reach within their limits, and what is close
// enough (metres).
constexpr int kLimitRootRounds = 3;
constexpr double kLimitRootTolerance = 1e-4;

struct SkateOutcome {
  Eigen::MatrixXd frames;
  double maxRootShift = 0.0, maxResidual = 0.0;
  int clampedValues = 0, legValuesOutsideLimits = 0;
};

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

// The skate pass on `current` (the motion after the limit and ground passes) with one target
// per span: the ball's mean position over it.
SkateOutcome skatePass(const PhysicsMotion& current, const std::array<FootChain, 2>& feet,
                       const std::array<std::vector<ContactSpan>, 2>& spans,
                       const CleanupOptions& options) {
  const AsfSkeleton& skeleton = current.skeleton;
  const double unit = current.metresPerUnit;
  const int frames = static_cast<int>(current.frames.rows());
  SkateOutcome out;
  out.frames = current.frames;
  const MotionPositions positions = computePositions(current);
  // Per foot and frame: the ball's wanted displacement (metres) and its weight.
  std::array<Eigen::Matrix3Xd, 2> delta;
  std::array<Eigen::VectorXd, 2> weight;
  for (size_t side = 0; side < 2; ++side) {
    delta[side] = Eigen::Matrix3Xd::Zero(3, frames);
    weight[side] = Eigen::VectorXd::Zero(frames);
    const int ball = feet[side].ballSlot();
    for (const ContactSpan& span : spans[side]) {
      Eigen::Vector3d target = Eigen::Vector3d::Zero();
      for (int f = span.start; f < span.end; ++f)
        target += positions.positions[static_cast<size_t>(f)].col(ball);
      target /= span.length();
      for (int f = std::max(0, span.start - options.blendFrames);
           f < std::min(frames, span.end + options.blendFrames); ++f) {
        const int distance = f < span.start ? span.start - f : f >= span.end ? f - span.end + 1 : 0;
        const double w = blendWeight(distance, options.blendFrames);
        if (w <= weight[side][f]) continue;
        const int anchor = std::clamp(f, span.start, span.end - 1);
        weight[side][f] = w;
        // Skating is horizontal: the ball keeps its own height (the ground pass has
        // already lifted it where it was below the floor).
        Eigen::Vector3d step = target - positions.positions[static_cast<size_t>(anchor)].col(ball);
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
    Eigen::VectorXd frame = out.frames.row(f).transpose();
    const auto& before = positions.positions[static_cast<size_t>(f)];
    const auto& rotations = positions.rotations[static_cast<size_t>(f)];
    std::array<Eigen::Vector3d, 2> ballTarget;
    for (size_t side = 0; side < 2; ++side)
      ballTarget[side] = (before.col(feet[side].ballSlot()) + delta[side].col(f)) / unit;
    // Within the limits when they are enforced: a leg solved past one (a hip extended past
    // 20 deg at toe-off) would be clamped afterwards and its foot moved off the target again.
    auto solveLeg = [&](const FootChain& leg, const Eigen::Vector3d& ankleTarget) {
      if (options.limits)
        solveLegIkWithinLimits(skeleton, leg, frame, ankleTarget);
      else
        solveLegIk(skeleton, leg, frame, ankleTarget);
    };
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
    if (shift.norm() > 0.0)
      for (size_t side = 0; side < 2; ++side)
        if (weight[side][f] <= 0.0) solveLeg(feet[side], ankleBefore[side]);
    auto solveFeet = [&] {
      for (int pass = 0; pass < options.ikIterations; ++pass) {
        for (size_t side = 0; side < 2; ++side) {
          if (weight[side][f] <= 0.0) continue;
          const FootChain& leg = feet[side];
          Pose pose = forwardKinematics(skeleton, frame);
          // Where the ankle must go for the ball to reach its target with the foot as it is now.
          const Eigen::Vector3d ankleTarget = pose.positions[static_cast<size_t>(leg.tibia) + 1] +
                                              ballTarget[side] -
                                              pose.positions[static_cast<size_t>(leg.ballSlot())];
          solveLeg(leg, ankleTarget);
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
    };
    solveFeet();
    // A planted ball the legs cannot reach within their limits: the root moves (horizontally)
    // by what is missing, the other leg is solved again, as for a target out of reach.
    for (int round = 0; options.limits && round < kLimitRootRounds; ++round) {
      const Pose pose = forwardKinematics(skeleton, frame);
      Eigen::Vector3d missing = Eigen::Vector3d::Zero();
      for (size_t side = 0; side < 2; ++side) {
        if (weight[side][f] < 1.0) continue;
        Eigen::Vector3d miss =
            ballTarget[side] - pose.positions[static_cast<size_t>(feet[side].ballSlot())];
        miss[1] = 0.0;
        if (miss.norm() > missing.norm()) missing = miss;
      }
      if (missing.norm() * unit < kLimitRootTolerance) break;
      for (int axis : {0, 2}) {
        const int channel = rootChannel(skeleton, static_cast<Dof>(axis));
        if (channel >= 0) frame[channel] += missing[axis];
      }
      shift += missing;
      for (size_t side = 0; side < 2; ++side)
        if (weight[side][f] <= 0.0) solveLeg(feet[side], ankleBefore[side]);
      solveFeet();
    }
    out.maxRootShift = std::max(out.maxRootShift, shift.norm() * unit);
    const Pose solved = forwardKinematics(skeleton, frame);
    for (size_t side = 0; side < 2; ++side)
      if (weight[side][f] >= 1.0)
        out.maxResidual = std::max(
            out.maxResidual,
            (solved.positions[static_cast<size_t>(feet[side].ballSlot())] - ballTarget[side])
                    .norm() *
                unit);
    out.frames.row(f) = frame.transpose();
  }
  // The IK may carry a femur or tibia past its limit: those are left as solved (a clamp
  // would move the planted foot again) and counted; everything else is clamped again.
  if (options.limits) {
    Eigen::MatrixXd clamped = out.frames;
    out.clampedValues += clampToLimits(skeleton, clamped);
    for (int f = 0; f < frames; ++f)
      for (size_t side = 0; side < 2; ++side) {
        if (weight[side][f] <= 0.0) continue;
        for (int bone : {feet[side].femur, feet[side].tibia}) {
          const int first = skeleton.firstChannelOfBone(bone);
          for (size_t d = 0; d < skeleton.bones[static_cast<size_t>(bone)].dofs.size(); ++d) {
            const int c = first + static_cast<int>(d);
            if (clamped(f, c) != out.frames(f, c)) {
              clamped(f, c) = out.frames(f, c);
              ++out.legValuesOutsideLimits;
            }
          }
        }
      }
    out.frames = clamped;
  }
  return out;
}

// Spans of `a` and `b` (each sorted and disjoint) joined where they overlap or touch.
std::vector<ContactSpan> unionOfSpans(const std::vector<ContactSpan>& a,
                                      const std::vector<ContactSpan>& b) {
  std::vector<ContactSpan> all(a);
  all.insert(all.end(), b.begin(), b.end());
  std::sort(all.begin(), all.end(),
            [](const ContactSpan& x, const ContactSpan& y) { return x.start < y.start; });
  std::vector<ContactSpan> joined;
  for (const ContactSpan& span : all) {
    if (!joined.empty() && span.start <= joined.back().end)
      joined.back().end = std::max(joined.back().end, span.end);
    else
      joined.push_back(span);
  }
  return joined;
}

bool sameSpans(const std::vector<ContactSpan>& a, const std::vector<ContactSpan>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const ContactSpan& x, const ContactSpan& y) {
                      return x.start == y.start && x.end == y.end;
                    });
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

std::vector<double> smoothCover(const std::vector<double>& need, int halfWidth) {
  const int n = static_cast<int>(need.size());
  std::vector<double> dilated(need.size(), 0.0), cover(need.size(), 0.0);
  for (int i = 0; i < n; ++i)
    for (int s = std::max(0, i - halfWidth); s <= std::min(n - 1, i + halfWidth); ++s)
      dilated[static_cast<size_t>(i)] =
          std::max(dilated[static_cast<size_t>(i)], need[static_cast<size_t>(s)]);
  for (int i = 0; i < n; ++i) {
    double sum = 0.0, weights = 0.0;
    for (int s = std::max(0, i - halfWidth); s <= std::min(n - 1, i + halfWidth); ++s) {
      const double w = blendWeight(std::abs(i - s), halfWidth);
      sum += w * dilated[static_cast<size_t>(s)];
      weights += w;
    }
    cover[static_cast<size_t>(i)] = weights > 0.0 ? sum / weights : 0.0;
  }
  return cover;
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
    // The raise: what each frame needs, dilated over +-h frames (a frame within h of one
    // that needs r gets at least r), then averaged with smoothstep weights over the same
    // +-h, h = half the blend. Every frame still gets at least its need (the average at f
    // sees only dilated values >= need_f), and the raise has no corner where the frame that
    // sets it changes. The maximum of shifted blend curves used before had such corners:
    // on three generated walks the cleanup raised jerk by 10.7-12.2%, 9% of it from this
    // pass. Measured (docs/BENCHMARKS.md): h = 1, 2, 3, 4 gave +8.5-9.7%, +3.6-4.7%,
    // +1.9-3.2%, +0.6-2.1%, and a mean float of 9-11, 13-16, 17-20, 21-25 mm (10 mm
    // before, seed 1); h = 2 keeps the jerk well inside 10% for 3 mm more float.
    const std::vector<double> raises = smoothCover(need, (options.blendFrames + 1) / 2);
    for (int f = 0; f < frames; ++f) {
      const double raise = raises[static_cast<size_t>(f)];
      if (raise > 0.0) {
        result.frames(f, ty) += raise / unit;
        ++result.framesRaised;
      }
    }
  }

  // The spans the skate pass pins (grown by its rounds); the swing lift works between them.
  std::array<std::vector<ContactSpan>, 2> spans{tracks[0].spans, tracks[1].spans};
  if (options.skate) {
    const PhysicsMotion current{skeleton, result.frames, motion.frameRate, unit,
                                motion.unitsSource};
    SkateOutcome skated;
    // The blend slows the foot next to a pinned span, so the cleaned motion's own contacts
    // can reach a frame or two past it, where the foot still moves: pin those frames too
    // (the measurement on the result is what a planted foot must satisfy), until no span grows.
    bool grown = true;
    for (int round = 0; round < kSpanRounds && grown; ++round) {
      skated = skatePass(current, feet, spans, options);
      PhysicsMotion cleaned = current;
      cleaned.frames = skated.frames;
      const std::array<FootTrack, 2> again =
          detectContacts(cleaned, computePositions(cleaned), feet, result.ground, options.contact);
      grown = false;
      for (size_t side = 0; side < 2; ++side) {
        std::vector<ContactSpan> joined = unionOfSpans(spans[side], again[side].spans);
        if (!sameSpans(joined, spans[side])) {
          spans[side] = std::move(joined);
          grown = true;
        }
      }
    }
    // Out of rounds while still growing: pin the spans the last round found.
    if (grown) skated = skatePass(current, feet, spans, options);
    result.frames = skated.frames;
    result.maxRootShift = skated.maxRootShift;
    result.maxResidual = skated.maxResidual;
    result.clampedValues += skated.clampedValues;
    result.legValuesOutsideLimits = skated.legValuesOutsideLimits;
  }
  if (options.swingClearance) {
    const SwingLift lifted =
        liftSwings(motion, result.frames, feet, result.ground, spans, *options.swingClearance);
    result.framesLifted = lifted.framesLifted;
    result.maxLift = lifted.maxLift;
    // The lifted legs are clamped into their limits again: a swinging foot has no target to
    // keep, so a clamp only takes back a little of the lift.
    if (options.limits)
      for (int f = 0; f < frames; ++f) {
        Eigen::VectorXd frame = result.frames.row(f).transpose();
        for (size_t side = 0; side < 2; ++side) {
          if (!lifted.lifted[side][static_cast<size_t>(f)]) continue;
          for (int bone : {feet[side].femur, feet[side].tibia, feet[side].foot})
            result.clampedValues += clampBone(skeleton, bone, frame);
        }
        result.frames.row(f) = frame.transpose();
      }
  }
  for (int f = 0; f < frames; ++f)
    if ((result.frames.row(f) - motion.frames.row(f)).cwiseAbs().maxCoeff() > 0.0)
      ++result.framesChanged;
  return result;
}

}  // namespace motionlab
