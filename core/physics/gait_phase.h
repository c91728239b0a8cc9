#pragma once
// The gait phase of each frame of a walk, from the foot contacts (physics_motion.h): the
// fraction of the left stride (0 at a left foot strike, rising to 1 at the next one) and
// which feet support the body (left, right, both, neither). For colouring a latent space by
// where in the gait cycle each frame falls.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/physics/physics_motion.h"

namespace motionlab {

// Which feet are planted in a frame.
enum class Support { Flight = 0, Left = 1, Right = 2, Double = 3 };
std::string supportName(Support support);  // "flight", "left stance", ...

struct GaitPhase {
  // Per frame, in [0, 1): the place between the left foot strikes around it. Frames before
  // the first strike (after the last) continue the first (last) stride's period backwards
  // (forwards) for at most one stride; NaN elsewhere, and everywhere with fewer than two
  // strikes.
  Eigen::VectorXd phase;
  std::vector<Support> support;  // per frame
  // Frames where each foot lands (left, right): contact starts after the first frame.
  std::array<std::vector<int>, 2> strikes;
};

// The phase from the frames where the reference foot lands (increasing; others are refused
// with std::invalid_argument naming the frame), over `frames` frames.
Eigen::VectorXd phaseBetweenStrikes(const std::vector<int>& strikes, int frames);

// The support state per frame from the two feet's planted flags (of equal length).
std::vector<Support> supportStates(const std::vector<bool>& leftPlanted,
                                   const std::vector<bool>& rightPlanted);

// The whole computation on a motion: feet, floor, contacts (options), strikes, phase and
// support. Throws std::invalid_argument when the skeleton has no feet or an option is bad.
GaitPhase gaitPhase(const PhysicsMotion& motion, const ContactOptions& options = {});

}  // namespace motionlab
