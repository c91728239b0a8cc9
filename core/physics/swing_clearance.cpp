// The swing foot's clearance profile of real walks and the lift of low swings
// (see swing_clearance.h).
#include "core/physics/swing_clearance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/physics/foot_cleanup.h"
#include "core/physics/leg_ik.h"

namespace motionlab {
namespace {

constexpr int kPasses = 4;  // leg IK + foot orientation per lifted frame

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

struct Swing {
  int start = 0, end = 0;  // frames [start, end) between two planted spans
  int length() const { return end - start; }
  double phase(int frame) const { return (frame - start + 0.5) / length(); }
};

// Swings between consecutive spans, 2 frames to `longest` frames long.
std::vector<Swing> swingsBetween(const std::vector<ContactSpan>& spans, int longest) {
  std::vector<Swing> swings;
  for (size_t i = 0; i + 1 < spans.size(); ++i) {
    const Swing swing{spans[i].end, spans[i + 1].start};
    if (swing.length() >= 2 && swing.length() <= longest) swings.push_back(swing);
  }
  return swings;
}

int longestFrames(double seconds, double frameRate) {
  return std::max(2, static_cast<int>(std::lround(seconds * frameRate)));
}

}  // namespace

double SwingProfile::at(double phase) const {
  if (height.empty()) return 0.0;
  const double position = std::clamp(phase, 0.0, 1.0) * static_cast<double>(height.size()) - 0.5;
  if (position <= 0.0) return height.front();
  if (position >= static_cast<double>(height.size() - 1)) return height.back();
  const size_t low = static_cast<size_t>(position);
  const double t = position - static_cast<double>(low);
  return (1.0 - t) * height[low] + t * height[low + 1];
}

SwingProfile swingProfile(const std::vector<PhysicsMotion>& walks, const ContactOptions& contact,
                          int bins, double quantileLevel, double longestSeconds) {
  if (bins < 2 || bins > 1000) throw std::invalid_argument("swing profile: 2..1000 phase bins");
  if (!(quantileLevel >= 0.0 && quantileLevel <= 1.0))
    throw std::invalid_argument("swing profile: the quantile must be in [0, 1]");
  if (!(longestSeconds > 0.0) || !std::isfinite(longestSeconds))
    throw std::invalid_argument("swing profile: the longest swing must be a positive time");
  std::vector<std::vector<double>> heights(static_cast<size_t>(bins));
  SwingProfile profile;
  profile.quantile = quantileLevel;
  profile.longestSeconds = longestSeconds;
  for (const PhysicsMotion& walk : walks) {
    walk.validate();
    const std::array<FootChain, 2> feet = findFeet(walk.skeleton);
    const MotionPositions positions = computePositions(walk);
    const GroundModel ground = fitGround(positions, feet);
    const std::array<FootTrack, 2> tracks = detectContacts(walk, positions, feet, ground, contact);
    for (size_t side = 0; side < 2; ++side) {
      const double rest = ground.floorHeight + ground.soleOffsets[side][1];
      for (const Swing& swing :
           swingsBetween(tracks[side].spans, longestFrames(longestSeconds, walk.frameRate))) {
        ++profile.swings;
        for (int f = swing.start; f < swing.end; ++f) {
          const int bin = std::min(bins - 1, static_cast<int>(swing.phase(f) * bins));
          heights[static_cast<size_t>(bin)].push_back(tracks[side].ball(1, f) - rest);
        }
      }
    }
  }
  if (profile.swings == 0) throw std::invalid_argument("swing profile: no swing in the walks");
  for (std::vector<double>& bin : heights)
    profile.height.push_back(bin.empty() ? 0.0 : std::max(0.0, quantile(bin, quantileLevel)));
  return profile;
}

std::optional<SwingProfile> swingProfileIfAny(const std::vector<PhysicsMotion>& walks,
                                              const ContactOptions& contact) {
  if (walks.empty()) return std::nullopt;
  try {
    return swingProfile(walks, contact);
  } catch (const std::invalid_argument&) {  // no swing between two planted spans
    return std::nullopt;
  }
}

SwingLift liftSwings(const PhysicsMotion& motion, Eigen::MatrixXd& frames,
                     const std::array<FootChain, 2>& feet, const GroundModel& ground,
                     const std::array<std::vector<ContactSpan>, 2>& spans,
                     const SwingProfile& profile, double taperSeconds) {
  if (!(taperSeconds >= 0.0) || !std::isfinite(taperSeconds))
    throw std::invalid_argument("swing lift: the taper must be a time >= 0");
  const int taperFrames = static_cast<int>(std::lround(taperSeconds * motion.frameRate));
  SwingLift result;
  for (std::vector<bool>& side : result.lifted)
    side.assign(static_cast<size_t>(frames.rows()), false);
  const AsfSkeleton& skeleton = motion.skeleton;
  const double unit = motion.metresPerUnit;
  const int count = static_cast<int>(frames.rows());
  const PhysicsMotion current{skeleton, frames, motion.frameRate, unit, motion.unitsSource};
  const MotionPositions positions = computePositions(current);
  const int longest = longestFrames(profile.longestSeconds, motion.frameRate);
  const int halfWidth = std::max(1, taperFrames / 2);
  std::array<Eigen::VectorXd, 2> lift{Eigen::VectorXd::Zero(count), Eigen::VectorXd::Zero(count)};
  for (size_t side = 0; side < 2; ++side) {
    const double rest = ground.floorHeight + ground.soleOffsets[side][1];
    const int ball = feet[side].ballSlot();
    for (const Swing& swing : swingsBetween(spans[side], longest)) {
      const int n = swing.length();
      std::vector<double> need(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) {
        const int f = swing.start + i;
        const double height = positions.positions[static_cast<size_t>(f)](1, ball) - rest;
        need[static_cast<size_t>(i)] = std::max(0.0, profile.at(swing.phase(f)) - height);
      }
      // Covered as the ground raise is (each frame at least its need, no corner), then
      // tapered at the swing's ends.
      const std::vector<double> cover = smoothCover(need, halfWidth);
      for (int i = 0; i < n; ++i) {
        const int fromEdge = std::min(i, n - 1 - i);
        const double taper = smoothstep(static_cast<double>(fromEdge + 1) / (taperFrames + 1));
        lift[side][swing.start + i] = taper * cover[static_cast<size_t>(i)];
      }
    }
  }
  for (int f = 0; f < count; ++f) {
    if (lift[0][f] <= 1e-9 && lift[1][f] <= 1e-9) continue;
    Eigen::VectorXd frame = frames.row(f).transpose();
    const auto& rotations = positions.rotations[static_cast<size_t>(f)];
    for (size_t side = 0; side < 2; ++side) {
      if (lift[side][f] <= 1e-9) continue;
      const FootChain& leg = feet[side];
      // The ball goes straight up by the lift. The foot is then turned back to its global
      // orientation, as far as its dofs allow (CMU's foot has two), which moves the ball a
      // little: a few passes re-aim the ankle at what is left (as the skate pass does).
      Eigen::Vector3d ballTarget = positions.positions[static_cast<size_t>(f)].col(leg.ballSlot());
      ballTarget.y() += lift[side][f];
      ballTarget /= unit;
      for (int pass = 0; pass < kPasses; ++pass) {
        Pose pose = forwardKinematics(skeleton, frame);
        const Eigen::Vector3d ankleTarget = pose.positions[static_cast<size_t>(leg.tibia) + 1] +
                                            ballTarget -
                                            pose.positions[static_cast<size_t>(leg.ballSlot())];
        solveLegIk(skeleton, leg, frame, ankleTarget);
        pose = forwardKinematics(skeleton, frame);
        const Eigen::Matrix3d tibiaGlobal = pose.rotations[static_cast<size_t>(leg.tibia) + 1];
        setBoneRotation(skeleton, leg.foot, frame,
                        tibiaGlobal.transpose() * rotations[static_cast<size_t>(leg.foot) + 1]);
      }
      result.maxLift = std::max(result.maxLift, lift[side][f]);
      result.lifted[side][static_cast<size_t>(f)] = true;
    }
    frames.row(f) = frame.transpose();
    ++result.framesLifted;
  }
  return result;
}

}  // namespace motionlab
