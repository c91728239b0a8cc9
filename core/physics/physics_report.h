#pragma once
// The physics report of a motion: foot contacts, foot skating, ground penetration and float,
// joint limits (the ASF limits and an empirical training range), mean jerk, and balance (the
// centre of mass over the support polygon), with its text and JSON forms.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/physics/physics_motion.h"

namespace motionlab {

// The empirical range of one channel, degrees (or units for translations).
struct DofRange {
  std::string channel;  // AsfSkeleton::channelNames() form, "lfemur.rx"
  double low = 0.0, high = 0.0;
};
// The [lowQuantile, highQuantile] range of every rotation channel of `frames` (rows are
// frames, columns `channelNames`); root channels are skipped.
std::vector<DofRange> empiricalRanges(const std::vector<std::string>& channelNames,
                                      const Eigen::MatrixXd& frames, double lowQuantile = 0.005,
                                      double highQuantile = 0.995);

struct LimitSummary {
  bool available = false;  // false: no limits of this kind for the skeleton
  long long checked = 0;   // frame-dofs with a finite limit
  long long outside = 0;
  double meanExcess = 0.0;  // degrees, over the frame-dofs outside
  double maxExcess = 0.0;
  std::string worstChannel;
  double share() const { return checked ? static_cast<double>(outside) / checked : 0.0; }
};
// Values outside the ASF `limits` of their bone (infinite limits are not checked).
LimitSummary asfLimitSummary(const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames);
LimitSummary rangeLimitSummary(const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames,
                               const std::vector<DofRange>& ranges);

struct FootSummary {
  int spans = 0;
  double plantedShare = 0.0;      // frames planted / frames
  double maxDrift = 0.0;          // mm, largest horizontal drift from landing within a span
  double meanDrift = 0.0;         // mm, mean over spans of each span's largest drift
  double plantedSpeed = 0.0;      // m/s, mean horizontal ball speed while planted
  std::vector<double> spanDrift;  // mm, per span
};

// Segment masses and centre-of-mass locations of de Leva (1996), adjusted Zatsiorsky-Seluyanov
// parameters, male: fraction of body mass and position along the segment from its proximal end.
struct AnthropometricSegment {
  const char* name;
  double massFraction;
  double centreFromProximal;
};
const std::vector<AnthropometricSegment>& deLevaSegments();

struct BalanceSummary {
  int slowFrames = 0;      // centre-of-mass horizontal speed below slowSpeed
  int supported = 0;       // of those, centre of mass over the support polygon
  int segmentsFound = 0;   // of the 14 de Leva segments found on the skeleton
  double slowSpeed = 0.1;  // m/s
  double share() const { return slowFrames ? static_cast<double>(supported) / slowFrames : -1.0; }
};

// Mean jerk (m/s^3) by part of the body, to show where a motion's jerk lies: a real walk
// carries most of its jerk at the feet (heel strike, toe-off) and hands, a generator's jitter
// can sit at the root and shake the whole body. Each part is the mean over its pose entries.
struct JerkByPart {
  double root = 0.0;
  double feet = 0.0;               // ankle, ball and toe tip of both legs (FootChain::pointSlots)
  double otherEnds = 0.0;          // ends of bones without children outside the feet (head, hands)
  double rest = 0.0;               // every other joint
  std::vector<std::string> names;  // per pose entry: "root", then each bone's name
  std::vector<double> perJoint;    // per pose entry, the mean over frames
};
JerkByPart jerkByPart(const AsfSkeleton& skeleton, const std::array<FootChain, 2>& feet,
                      const MotionPositions& positions, double frameRate);

struct PhysicsReport {
  ContactOptions contact;
  int frames = 0;
  double frameRate = 0.0;
  double metresPerUnit = 0.0;
  std::string unitsSource;
  GroundModel ground;
  std::array<FootSummary, 2> feet;
  double skatingRatio = 0.0;       // frames with a ball below h_c moving faster than v_c / frames
  double groundTolerance = 0.005;  // metres
  double penetrationMean = 0.0;    // mm beyond the tolerance, mean over all frames
  double penetrationMax = 0.0;     // mm
  double penetrationShare = 0.0;   // frames below the floor beyond the tolerance / frames
  double floatMean = 0.0;          // mm beyond the tolerance, mean over all frames
  double floatMax = 0.0;
  LimitSummary asfLimits;
  LimitSummary empiricalLimits;
  double meanJerk = 0.0;  // m/s^3, joint positions
  JerkByPart jerkParts;
  BalanceSummary balance;
};

struct PhysicsReportOptions {
  ContactOptions contact;
  const GroundModel* ground = nullptr;  // reuse a floor (e.g. the uncleaned motion's)
  const double* floorHeight = nullptr;  // metres, when the floor is given
  const std::vector<DofRange>* empirical = nullptr;
};

// Throws std::invalid_argument on a bad option or a skeleton without feet.
PhysicsReport physicsReport(const PhysicsMotion& motion, const PhysicsReportOptions& options = {});
// Also returns the per-frame contact tracks the report was computed from.
PhysicsReport physicsReport(const PhysicsMotion& motion, const PhysicsReportOptions& options,
                            std::array<FootTrack, 2>* tracks);

// Mean over joints and frames of |third difference| x rate^3 of the joint positions (m/s^3).
double meanJerk(const MotionPositions& positions, double frameRate);
// Centre of mass per frame (metres) from the de Leva table; segments not found are left out
// and the rest renormalised. `found` receives how many segments were found.
Eigen::Matrix3Xd centreOfMass(const AsfSkeleton& skeleton, const MotionPositions& positions,
                              int* found = nullptr);

// A table of one or more reports side by side (columns titled `names`).
std::string formatPhysicsReports(const std::vector<std::string>& names,
                                 const std::vector<PhysicsReport>& reports);
std::string physicsReportJson(const PhysicsReport& report);

}  // namespace motionlab
