#pragma once
// The gait report of a motion measured the physics way: foot strikes are the starts of the
// planted spans that core/physics detects (contacts on the fitted floor), the rest is
// core/motion/gait_report.h. Shared by `physics report`, `generate` and the gait benchmark.
#include <array>

#include "core/motion/gait_report.h"
#include "core/physics/physics_motion.h"

namespace motionlab {

// From contact tracks already computed for this motion (physicsReport's).
GaitReport gaitOfMotion(const PhysicsMotion& motion, const std::array<FootTrack, 2>& tracks);
// Detects the contacts itself (fitted floor, `contact` thresholds). Throws
// std::invalid_argument on a motion without feet or bad options.
GaitReport gaitOfMotion(const PhysicsMotion& motion, const ContactOptions& contact = {});

}  // namespace motionlab
