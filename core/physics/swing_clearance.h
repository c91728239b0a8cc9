#pragma once
// The swing foot's clearance: how high the ball of a foot rises over the phase of its swing
// (the frames between two planted spans), measured on real walks, and the correction that
// lifts a swinging foot to at least that height where it stays lower (a foot that shuffles
// along the floor, the "skating" frames of the skating ratio: low and fast). The lift goes
// through the analytic leg IK with the foot's global orientation kept, so the ball rises by
// the same amount; it tapers to nothing at the swing's ends, so the planted spans and the
// frames next to them keep their height.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "core/physics/physics_motion.h"

namespace motionlab {

struct SwingProfile {
  // Metres above the ball's resting sole height, at the centres of height.size() equal bins
  // of the swing's phase u in [0, 1] (lift-off to touch-down).
  std::vector<double> height;
  int swings = 0;                 // swings measured
  double quantile = 0.25;         // the quantile of the real swings' heights per bin
  double longestSeconds = 1.0;    // swings longer than this are not corrected (nor measured)
  double at(double phase) const;  // linear between bin centres, flat beyond the end ones
};

// The profile of `walks` (their own floors and contacts, found with `contact`): per phase bin
// the `quantile` of the ball heights of every swing between two planted spans of the same
// foot at most longestSeconds long. std::invalid_argument when no swing is found.
SwingProfile swingProfile(const std::vector<PhysicsMotion>& walks, const ContactOptions& contact,
                          int bins = 20, double quantile = 0.25, double longestSeconds = 1.0);

// As swingProfile with the defaults, or nothing when `walks` is empty or has no swing between
// two planted spans (a data set without walks: the cleanup then lifts nothing).
std::optional<SwingProfile> swingProfileIfAny(const std::vector<PhysicsMotion>& walks,
                                              const ContactOptions& contact);

struct SwingLift {
  std::array<std::vector<bool>, 2> lifted;  // per foot and frame
  int framesLifted = 0;
  double maxLift = 0.0;  // metres
};

// Lifts each swing of `frames` (the motion's channels, changed in place) between two spans of
// `spans` (per foot) to at least profile.at(phase) above the ball's sole rest height
// (ground.floorHeight + ground.soleOffsets[side][1]), the lift tapered by a smoothstep over
// the first and last taperSeconds of the swing (5 frames at 30 fps) and smoothed with
// smoothstep weights over +- half that within the swing (no corners). Femur, tibia and foot
// change; the foot keeps its global orientation as far as its dofs allow. The taper was
// measured (docs/BENCHMARKS.md): 3 / 5 / 7 frames at 30 fps raised the jerk of generated walks
// by 6.7-14% / 4.9-8.7% / 4.0-6.9% over the uncleaned motion, with skating ratios of
// 0.19-0.29 / 0.21-0.31 / 0.23-0.30.
SwingLift liftSwings(const PhysicsMotion& motion, Eigen::MatrixXd& frames,
                     const std::array<FootChain, 2>& feet, const GroundModel& ground,
                     const std::array<std::vector<ContactSpan>, 2>& spans,
                     const SwingProfile& profile, double taperSeconds = 1.0 / 6.0);

}  // namespace motionlab
