#pragma once
// Corrections of a motion, each an option: joint-limit clamping, ground (root raised where a
// foot point is below the floor, blended), and foot-skate cleanup in the manner of Kovar,
// Schreiner & Gleicher 2002 (one target per planted span, the root moved only as far as the
// targets need, analytic two-bone leg IK, the change blended over a few frames either side,
// the foot's global orientation kept while the correction applies), and optionally the swing
// foot lifted to a real walk's clearance. The result is the same skeleton with new channels.
#include <Eigen/Core>
#include <vector>

#include "core/physics/physics_motion.h"
#include "core/physics/swing_clearance.h"

namespace motionlab {

struct CleanupOptions {
  bool skate = true;
  bool ground = true;
  bool limits = true;
  int blendFrames = 4;     // frames either side of a span over which the correction fades
  int ikIterations = 4;    // passes of leg IK + foot orientation per frame
  ContactOptions contact;  // how contacts are found (on the motion as given)
  const double* floorHeight = nullptr;  // metres; fitted when null
  // The swing clearance of real walks (swing_clearance.h): when given, every swing between
  // two planted spans is lifted to at least its height (after the other passes).
  const SwingProfile* swingClearance = nullptr;
  void validate() const;  // throws std::invalid_argument naming the bad option
};

struct CleanupResult {
  Eigen::MatrixXd frames;  // same layout as the input
  GroundModel ground;      // the floor and sole offsets used (report the result with it)
  int framesChanged = 0;
  int clampedValues = 0;           // frame-dofs moved onto their ASF limit (both passes)
  int framesRaised = 0;            // frames whose root the ground pass raised
  int legValuesOutsideLimits = 0;  // femur / tibia values the skate IK left past a limit
  double maxRootShift = 0.0;       // metres, moved by the skate pass so a target is reachable
  double maxResidual = 0.0;        // metres, largest ball-to-target distance left while planted
  int framesLifted = 0;            // frames with a swing foot lifted (swingClearance)
  double maxLift = 0.0;            // metres
};

// Throws std::invalid_argument on bad options, a skeleton without feet, or (ground) a root
// without a Y translation channel.
CleanupResult cleanupMotion(const PhysicsMotion& motion, const CleanupOptions& options = {});

// Each entry of `need` dilated over +-halfWidth (an entry within halfWidth of one that needs r
// gets at least r), then averaged with smoothstep weights over the same +-halfWidth: every
// entry still gets at least its need, and the result has no corner where the entry setting
// it changes. The ground raise and the swing lift.
std::vector<double> smoothCover(const std::vector<double>& need, int halfWidth);

// Clamps every rotation dof with finite ASF limits into them; returns the values moved.
int clampToLimits(const AsfSkeleton& skeleton, Eigen::MatrixXd& frames);

}  // namespace motionlab
