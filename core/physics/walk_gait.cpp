// Gait report of a motion from its detected contacts (walk_gait.h).
#include "core/physics/walk_gait.h"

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

}  // namespace motionlab
