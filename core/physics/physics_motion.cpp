// Feet, units, joint positions in metres, the floor and the foot contacts of a motion.
#include "core/physics/physics_motion.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motionlab {
namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// 0 left, 1 right, -1 neither.
int sideOf(const std::string& name) {
  const std::string text = lower(name);
  if (text.find("left") != std::string::npos) return 0;
  if (text.find("right") != std::string::npos) return 1;
  if (text[0] == 'l') return 0;
  if (text[0] == 'r') return 1;
  return -1;
}

bool isFootName(const std::string& name) {
  const std::string text = lower(name);
  return text.find("foot") != std::string::npos || text.find("ankle") != std::string::npos;
}

}  // namespace

void PhysicsMotion::validate() const {
  if (frames.cols() != skeleton.channelCount())
    throw std::invalid_argument("motion has " + std::to_string(frames.cols()) +
                                " channels, the skeleton " +
                                std::to_string(skeleton.channelCount()));
  if (frames.rows() < 2) throw std::invalid_argument("motion has fewer than 2 frames");
  if (!frames.allFinite()) throw std::invalid_argument("motion holds NaN or infinite values");
  if (!(frameRate > 0.0) || !std::isfinite(frameRate))
    throw std::invalid_argument("frame rate must be positive, got " + std::to_string(frameRate));
  if (!(metresPerUnit > 0.0) || !std::isfinite(metresPerUnit))
    throw std::invalid_argument("metres per unit must be positive, got " +
                                std::to_string(metresPerUnit));
}

double legLengthUnits(const AsfSkeleton& skeleton) {
  const auto feet = findFeet(skeleton);
  double sum = 0.0;
  for (const FootChain& foot : feet)
    sum += skeleton.bones[static_cast<size_t>(foot.femur)].length +
           skeleton.bones[static_cast<size_t>(foot.tibia)].length;
  return sum / 2.0;
}

double inferMetresPerUnit(const AsfSkeleton& skeleton, std::string* name) {
  const double leg = legLengthUnits(skeleton);
  if (!(leg > 0.0)) throw std::invalid_argument("the legs have zero length");
  struct Unit {
    const char* name;
    double metres;
  };
  const Unit units[] = {{"metre", 1.0},
                        {"centimetre", 0.01},
                        {"millimetre", 0.001},
                        {"inch", 0.0254},
                        {"CMU unit (0.0254/0.45 m)", 0.0254 / 0.45}};
  double best = std::numeric_limits<double>::infinity();
  const Unit* chosen = &units[0];
  for (const Unit& unit : units) {
    const double misfit = std::abs(std::log(leg * unit.metres / 0.85));
    if (misfit < best) {
      best = misfit;
      chosen = &unit;
    }
  }
  if (name) *name = chosen->name;
  return chosen->metres;
}

std::vector<int> FootChain::pointSlots() const {
  std::vector<int> slots{tibia + 1, foot + 1};
  if (toes >= 0) slots.push_back(toes + 1);
  return slots;
}

std::array<FootChain, 2> findFeet(const AsfSkeleton& skeleton) {
  std::array<FootChain, 2> feet;
  feet[0].side = "left";
  feet[1].side = "right";
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const AsfBone& bone = skeleton.bones[b];
    const int side = sideOf(bone.name);
    if (side < 0 || !isFootName(bone.name) || feet[static_cast<size_t>(side)].foot >= 0) continue;
    FootChain& chain = feet[static_cast<size_t>(side)];
    chain.foot = static_cast<int>(b);
    chain.tibia = bone.parent;
    chain.femur = bone.parent >= 0 ? skeleton.bones[static_cast<size_t>(bone.parent)].parent : -1;
    for (int child : bone.children)
      if (chain.toes < 0) chain.toes = child;
  }
  for (const FootChain& chain : feet)
    if (chain.foot < 0 || chain.tibia < 0 || chain.femur < 0) {
      std::string names;
      for (const AsfBone& bone : skeleton.bones) names += (names.empty() ? "" : " ") + bone.name;
      throw std::invalid_argument(
          "the skeleton has no " + chain.side +
          (chain.foot < 0 ? " foot (a bone named *foot* or *ankle*, left/l... or right/r...)"
                          : " leg (a foot bone with a parent and a grandparent)") +
          "; its bones: " + names);
    }
  return feet;
}

MotionPositions computePositions(const PhysicsMotion& motion) {
  motion.validate();
  MotionPositions result;
  const Eigen::Index frames = motion.frames.rows();
  result.positions.resize(static_cast<size_t>(frames));
  result.rotations.resize(static_cast<size_t>(frames));
  for (Eigen::Index f = 0; f < frames; ++f) {
    const Pose pose = forwardKinematics(motion.skeleton, motion.frames.row(f).transpose());
    Eigen::Matrix3Xd& out = result.positions[static_cast<size_t>(f)];
    out.resize(3, static_cast<Eigen::Index>(pose.positions.size()));
    for (size_t j = 0; j < pose.positions.size(); ++j)
      out.col(static_cast<Eigen::Index>(j)) = pose.positions[j] * motion.metresPerUnit;
    result.rotations[static_cast<size_t>(f)] = pose.rotations;
  }
  return result;
}

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double position = std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double weight = position - static_cast<double>(below);
  return values[below] * (1.0 - weight) + values[above] * weight;
}

GroundModel fitGround(const MotionPositions& positions, const std::array<FootChain, 2>& feet,
                      const double* floorHeight) {
  GroundModel ground;
  double lowestPercentile = std::numeric_limits<double>::infinity();
  for (size_t side = 0; side < 2; ++side) {
    for (int slot : feet[side].pointSlots()) {
      std::vector<double> heights;
      heights.reserve(positions.positions.size());
      for (const auto& frame : positions.positions) heights.push_back(frame(1, slot));
      const double low = quantile(heights, 0.05);
      ground.soleOffsets[side].push_back(low);
      lowestPercentile = std::min(lowestPercentile, low);
    }
  }
  for (auto& offsets : ground.soleOffsets)
    for (double& offset : offsets) offset -= lowestPercentile;
  if (floorHeight) {
    ground.floorHeight = *floorHeight;
    ground.given = true;
    return ground;
  }
  std::vector<double> lowest;
  lowest.reserve(positions.positions.size());
  for (const auto& frame : positions.positions) {
    double low = std::numeric_limits<double>::infinity();
    for (size_t side = 0; side < 2; ++side) {
      const std::vector<int> slots = feet[side].pointSlots();
      for (size_t k = 0; k < slots.size(); ++k)
        low = std::min(low, frame(1, slots[k]) - ground.soleOffsets[side][k]);
    }
    lowest.push_back(low);
  }
  ground.floorHeight = quantile(lowest, 0.5);
  return ground;
}

void ContactOptions::validate() const {
  auto positive = [](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string(name) + " must be positive, got " +
                                  std::to_string(value));
  };
  positive("contact height threshold", heightThreshold);
  positive("contact speed threshold", speedThreshold);
  if (speedWindow < 1 || speedWindow > 1000)
    throw std::invalid_argument("contact speed window must be 1..1000 frames, got " +
                                std::to_string(speedWindow));
  if (!(exitFactor >= 1.0) || !std::isfinite(exitFactor))
    throw std::invalid_argument("contact exit factor must be at least 1, got " +
                                std::to_string(exitFactor));
  if (!(minimumSeconds >= 0.0) || !std::isfinite(minimumSeconds))
    throw std::invalid_argument("minimum contact length must be >= 0 s, got " +
                                std::to_string(minimumSeconds));
}

int ContactOptions::minimumFrames(double frameRate) const {
  return std::max(2, static_cast<int>(std::lround(minimumSeconds * frameRate)));
}

std::array<FootTrack, 2> detectContacts(const PhysicsMotion& motion,
                                        const MotionPositions& positions,
                                        const std::array<FootChain, 2>& feet,
                                        const GroundModel& ground, const ContactOptions& options) {
  options.validate();
  const Eigen::Index frames = static_cast<Eigen::Index>(positions.positions.size());
  std::array<FootTrack, 2> tracks;
  for (size_t side = 0; side < 2; ++side) {
    FootTrack& track = tracks[side];
    const std::vector<int> slots = feet[side].pointSlots();
    track.height.resize(frames);
    track.speed.setZero(frames);
    track.ball.resize(3, frames);
    for (Eigen::Index f = 0; f < frames; ++f) {
      const auto& frame = positions.positions[static_cast<size_t>(f)];
      double low = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < slots.size(); ++k)
        low = std::min(low, frame(1, slots[k]) - ground.soleOffsets[side][k]);
      track.height[f] = low - ground.floorHeight;
      track.ball.col(f) = frame.col(feet[side].ballSlot());
    }
    // Horizontal speed by central differences (one-sided at the ends).
    for (Eigen::Index f = 0; f < frames; ++f) {
      const Eigen::Index a = std::max<Eigen::Index>(0, f - 1);
      const Eigen::Index b = std::min<Eigen::Index>(frames - 1, f + 1);
      Eigen::Vector3d step = track.ball.col(b) - track.ball.col(a);
      step[1] = 0.0;
      track.speed[f] = step.norm() * motion.frameRate / static_cast<double>(b - a);
    }
    track.averagedSpeed.resize(frames);
    const int half = options.speedWindow / 2;
    for (Eigen::Index f = 0; f < frames; ++f) {
      const Eigen::Index a = std::max<Eigen::Index>(0, f - half);
      const Eigen::Index b =
          std::min<Eigen::Index>(frames - 1, f + (options.speedWindow - 1 - half));
      track.averagedSpeed[f] = track.speed.segment(a, b - a + 1).mean();
    }
    // Hysteresis: enter below the thresholds, leave above exitFactor times them.
    track.planted.assign(static_cast<size_t>(frames), false);
    bool planted = false;
    for (Eigen::Index f = 0; f < frames; ++f) {
      const double h = track.height[f], v = track.averagedSpeed[f];
      if (planted)
        planted = h <= options.exitFactor * options.heightThreshold &&
                  v <= options.exitFactor * options.speedThreshold;
      else
        planted = h < options.heightThreshold && v < options.speedThreshold;
      track.planted[static_cast<size_t>(f)] = planted;
    }
    const int minimum = options.minimumFrames(motion.frameRate);
    for (Eigen::Index f = 0; f < frames;) {
      if (!track.planted[static_cast<size_t>(f)]) {
        ++f;
        continue;
      }
      Eigen::Index end = f;
      while (end < frames && track.planted[static_cast<size_t>(end)]) ++end;
      if (end - f >= minimum)
        track.spans.push_back({static_cast<int>(f), static_cast<int>(end)});
      else
        for (Eigen::Index g = f; g < end; ++g) track.planted[static_cast<size_t>(g)] = false;
      f = end;
    }
  }
  return tracks;
}

}  // namespace motionlab
