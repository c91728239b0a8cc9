// Gait report of a motion from its detected contacts, and the walks' stride that starts a walk
// model's period (walk_gait.h).
#include "core/physics/walk_gait.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace motionlab {

GaitReport gaitOfMotion(const PhysicsMotion& motion, const std::array<FootTrack, 2>& tracks) {
  const std::array<FootChain, 2> feet = findFeet(motion.skeleton);
  std::array<GaitLeg, 2> legs;
  for (size_t side = 0; side < 2; ++side) {
    std::vector<int> strikes;
    for (const ContactSpan& span : tracks[side].spans) strikes.push_back(span.start);
    legs[side] = GaitLeg{feet[side].femur, feet[side].tibia, std::move(strikes)};
  }
  GaitOptions options;
  options.frameRate = motion.frameRate;
  options.metresPerUnit = motion.metresPerUnit;
  return gaitReport(motion.skeleton, motion.frames, legs, options);
}

GaitReport gaitOfMotion(const PhysicsMotion& motion, const ContactOptions& contact) {
  motion.validate();
  contact.validate();
  const std::array<FootChain, 2> feet = findFeet(motion.skeleton);
  const MotionPositions positions = computePositions(motion);
  const GroundModel ground = fitGround(positions, feet);
  return gaitOfMotion(motion, detectContacts(motion, positions, feet, ground, contact));
}

double strideTimePeriod(double cadence, double rowsPerSecond, double timeStep) {
  if (!(cadence > 0) || !(rowsPerSecond > 0) || !(timeStep > 0) || !std::isfinite(cadence) ||
      !std::isfinite(rowsPerSecond) || !std::isfinite(timeStep))
    throw std::invalid_argument("a stride needs a positive cadence (" + std::to_string(cadence) +
                                " /min), row rate and time step");
  return 2.0 * 60.0 / cadence * rowsPerSecond * timeStep;
}

double meanWalkCadence(const std::vector<PhysicsMotion>& walks, const ContactOptions& contact) {
  double sum = 0.0;
  int count = 0;
  for (const PhysicsMotion& walk : walks) {
    const double cadence = gaitOfMotion(walk, contact).tail.cadence;
    if (!std::isfinite(cadence)) continue;
    sum += cadence;
    ++count;
  }
  return count ? sum / count : std::nan("");
}

}  // namespace motionlab
