#pragma once
// A motion as the physics measurements see it (an Acclaim skeleton, its channels, the frame
// rate and the length of one skeleton unit in metres), the feet found on the skeleton, the
// joint positions in metres, the floor, and the foot contacts (height and speed thresholds
// with hysteresis and a minimum length).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/motion/skeleton.h"

namespace motionlab {

// BVH motions are measured through bvhToAsf (or, when they were written from an ASF, through
// asfFramesFromBvh in bvh_channels.h), so one skeleton type carries every motion.
struct PhysicsMotion {
  AsfSkeleton skeleton;
  Eigen::MatrixXd frames;      // frames x skeleton.channelCount(), degrees
  double frameRate = 0.0;      // frames per second
  double metresPerUnit = 0.0;  // length of one skeleton unit
  std::string unitsSource;     // how metresPerUnit was chosen, for the report
  void validate() const;       // throws std::invalid_argument naming what is wrong
};

// Sum of both legs' femur + tibia lengths over 2, in skeleton units.
double legLengthUnits(const AsfSkeleton& skeleton);
// The common length unit (metre, centimetre, millimetre, inch, CMU unit) that makes the leg
// (femur + tibia) closest to 0.85 m; `name` receives its name.
double inferMetresPerUnit(const AsfSkeleton& skeleton, std::string* name);

// One leg: bone indices into skeleton.bones (toes -1 when the foot has no toe bone).
// Points on the foot: the ankle (end of tibia), the ball (end of foot) and the toe tip (end of
// toes), as pose entries 1 + bone.
struct FootChain {
  std::string side;  // "left" / "right"
  int femur = -1, tibia = -1, foot = -1, toes = -1;
  std::vector<int> pointSlots() const;  // pose entries of ankle, ball[, toe]
  int ballSlot() const { return foot + 1; }
  int ankleSlot() const { return tibia + 1; }
};
// Finds the two feet: a bone whose name holds "foot" or "ankle" (left: "left" or a leading
// 'l'; right likewise), its parent (tibia) and grandparent (femur). Throws
// std::invalid_argument naming the skeleton's bones when a foot or its leg is missing.
std::array<FootChain, 2> findFeet(const AsfSkeleton& skeleton);

// Joint positions in metres: positions[f] is 3 x (bones + 1), pose entry order.
struct MotionPositions {
  std::vector<Eigen::Matrix3Xd> positions;
  std::vector<std::vector<Eigen::Matrix3d>> rotations;
};
MotionPositions computePositions(const PhysicsMotion& motion);

// The floor: a horizontal plane (Y up, as in ASF and BVH) and, per foot point, how far the
// sole lies below the joint. Heights "above the floor" subtract both.
struct GroundModel {
  double floorHeight = 0.0;                        // metres
  std::array<std::vector<double>, 2> soleOffsets;  // per foot, per point of pointSlots()
  bool given = false;                              // floor given rather than fitted
};
// Sole offsets: each foot point's 5th-percentile height minus the lowest such over all foot
// points. Floor: the median over frames of the lowest sole point (a walk has a foot down in
// every frame), unless `floorHeight` is given (metres).
GroundModel fitGround(const MotionPositions& positions, const std::array<FootChain, 2>& feet,
                      const double* floorHeight = nullptr);

struct ContactOptions {
  double heightThreshold = 0.05;  // h_c, metres above the floor
  double speedThreshold = 0.5;    // v_c, m/s (horizontal)
  int speedWindow = 5;            // frames the speed is averaged over (centred)
  double exitFactor = 1.5;        // a planted foot leaves above exitFactor x h_c or v_c
  double minimumSeconds = 0.1;    // shorter contacts are dropped
  // Throws std::invalid_argument naming the option and value when one is out of range.
  void validate() const;
  int minimumFrames(double frameRate) const;  // at least 2
};

struct ContactSpan {
  int start = 0, end = 0;  // frames [start, end)
  int length() const { return end - start; }
};

// Per-frame measurements of one foot, metres and m/s.
struct FootTrack {
  Eigen::VectorXd height;         // lowest sole point above the floor
  Eigen::VectorXd speed;          // horizontal speed of the ball, instantaneous
  Eigen::VectorXd averagedSpeed;  // the same averaged over ContactOptions::speedWindow
  Eigen::Matrix3Xd ball;          // ball position per frame
  std::vector<bool> planted;
  std::vector<ContactSpan> spans;
};
std::array<FootTrack, 2> detectContacts(const PhysicsMotion& motion,
                                        const MotionPositions& positions,
                                        const std::array<FootChain, 2>& feet,
                                        const GroundModel& ground, const ContactOptions& options);

// The p-quantile (0..1) of `values` by linear interpolation; NaN when empty.
double quantile(std::vector<double> values, double p);

}  // namespace motionlab
