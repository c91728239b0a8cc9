#pragma once
// The gait report of a motion measured the physics way: foot strikes are the starts of the
// planted spans that core/physics detects (contacts on the fitted floor), the rest is
// core/motion/gait_report.h. Shared by `physics report`, `generate` and the gait benchmark.
#include <array>
#include <vector>

#include "core/motion/gait_report.h"
#include "core/physics/physics_motion.h"

namespace motionlab {

// From contact tracks already computed for this motion (physicsReport's).
GaitReport gaitOfMotion(const PhysicsMotion& motion, const std::array<FootTrack, 2>& tracks);
// Detects the contacts itself (fitted floor, `contact` thresholds). Throws
// std::invalid_argument on a motion without feet or bad options.
GaitReport gaitOfMotion(const PhysicsMotion& motion, const ContactOptions& contact = {});

// Where a walk model's periodic time kernel starts its period (issue 16; started at the
// kernel's 1 the period stays near it and VGPDS switches its periodic part off): one stride,
// two steps at `cadence` steps per minute, in the time units of model rows `timeStep` apart
// at `rowsPerSecond` rows per second. Throws std::invalid_argument unless all are positive.
double strideTimePeriod(double cadence, double rowsPerSecond, double timeStep);
// The mean cadence (steps per minute) of the walks' tails (gaitOfMotion), skipping walks
// without one; NaN when none has one.
double meanWalkCadence(const std::vector<PhysicsMotion>& walks, const ContactOptions& contact = {});

}  // namespace motionlab
