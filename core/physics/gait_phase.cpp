// The gait phase and support state of each frame, from the foot contacts.
#include "core/physics/gait_phase.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace motionlab {

std::string supportName(Support support) {
  switch (support) {
    case Support::Flight:
      return "flight";
    case Support::Left:
      return "left stance";
    case Support::Right:
      return "right stance";
    case Support::Double:
      return "double support";
  }
  return "unknown";
}

Eigen::VectorXd phaseBetweenStrikes(const std::vector<int>& strikes, int frames) {
  if (frames < 0) throw std::invalid_argument("gait phase: negative frame count");
  for (std::size_t i = 0; i < strikes.size(); ++i) {
    if (strikes[i] < 0 || strikes[i] >= frames)
      throw std::invalid_argument("gait phase: strike frame " + std::to_string(strikes[i]) +
                                  " outside 0.." + std::to_string(frames - 1));
    if (i > 0 && strikes[i] <= strikes[i - 1])
      throw std::invalid_argument("gait phase: strike frames not increasing at frame " +
                                  std::to_string(strikes[i]));
  }
  Eigen::VectorXd phase =
      Eigen::VectorXd::Constant(frames, std::numeric_limits<double>::quiet_NaN());
  if (strikes.size() < 2) return phase;
  for (std::size_t i = 0; i + 1 < strikes.size(); ++i) {
    const double period = strikes[i + 1] - strikes[i];
    for (int f = strikes[i]; f < strikes[i + 1]; ++f) phase(f) = (f - strikes[i]) / period;
  }
  // Before the first strike: the first stride's period, backwards, for one stride at most.
  const int firstPeriod = strikes[1] - strikes[0];
  for (int f = std::max(0, strikes[0] - firstPeriod + 1); f < strikes[0]; ++f)
    phase(f) = 1.0 - static_cast<double>(strikes[0] - f) / firstPeriod;
  // From the last strike on: the last stride's period, forwards.
  const int last = strikes.back();
  const int lastPeriod = last - strikes[strikes.size() - 2];
  for (int f = last; f < std::min(frames, last + lastPeriod); ++f)
    phase(f) = static_cast<double>(f - last) / lastPeriod;
  return phase;
}

std::vector<Support> supportStates(const std::vector<bool>& leftPlanted,
                                   const std::vector<bool>& rightPlanted) {
  if (leftPlanted.size() != rightPlanted.size())
    throw std::invalid_argument("support states: " + std::to_string(leftPlanted.size()) +
                                " left and " + std::to_string(rightPlanted.size()) +
                                " right frames");
  std::vector<Support> support(leftPlanted.size());
  for (std::size_t f = 0; f < support.size(); ++f)
    support[f] = leftPlanted[f] && rightPlanted[f] ? Support::Double
                 : leftPlanted[f]                  ? Support::Left
                 : rightPlanted[f]                 ? Support::Right
                                                   : Support::Flight;
  return support;
}

GaitPhase gaitPhase(const PhysicsMotion& motion, const ContactOptions& options) {
  motion.validate();
  options.validate();
  const std::array<FootChain, 2> feet = findFeet(motion.skeleton);
  const MotionPositions positions = computePositions(motion);
  const GroundModel ground = fitGround(positions, feet);
  const std::array<FootTrack, 2> tracks = detectContacts(motion, positions, feet, ground, options);
  GaitPhase result;
  // A contact under way at the first frame did not start with a strike.
  for (std::size_t side = 0; side < 2; ++side)
    for (const ContactSpan& span : tracks[side].spans)
      if (span.start > 0) result.strikes[side].push_back(span.start);
  const int frames = static_cast<int>(motion.frames.rows());
  result.phase = phaseBetweenStrikes(result.strikes[0], frames);
  result.support = supportStates(tracks[0].planted, tracks[1].planted);
  return result;
}

}  // namespace motionlab
