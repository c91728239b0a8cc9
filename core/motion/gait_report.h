#pragma once
// The gait report of a walk: root speed, cadence, step length, and the knee and hip flexion
// ranges (5-95%), per window of the clip, over its last seconds, and against reference walks.
// Foot strikes come from the caller (the physics contacts: core/physics/physics_motion.h).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/motion/skeleton.h"

namespace motionlab {

struct GaitLeg {
  int femur = -1, tibia = -1;    // bone indices
  std::vector<int> footStrikes;  // frames where the foot lands (a contact starts)
};

struct GaitMeasures {
  double start = 0.0, end = 0.0;  // seconds
  double rootSpeed = 0.0;         // m/s, horizontal root path sampled every 0.25 s
  double cadence = 0.0;           // steps per minute (NaN with fewer than 2 strikes)
  double stepLength = 0.0;        // m, root speed x 60 / cadence
  double kneeRange = 0.0;         // degrees, 95th minus 5th percentile of knee flexion, leg mean
  double hipRange = 0.0;          // degrees, the same for hip flexion in the sagittal plane
};

struct GaitReport {
  std::vector<GaitMeasures> windows;
  GaitMeasures whole;
  GaitMeasures tail;  // the last tailSeconds (the whole clip when shorter)
  double windowSeconds = 2.0, tailSeconds = 10.0;
};

struct GaitOptions {
  double frameRate = 0.0;
  double metresPerUnit = 0.0;
  double windowSeconds = 2.0;
  double tailSeconds = 10.0;
  void validate() const;  // throws std::invalid_argument naming the bad value
};

// Throws std::invalid_argument on bad options, bone indices or frames.
GaitReport gaitReport(const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames,
                      const std::array<GaitLeg, 2>& legs, const GaitOptions& options);

// One measure's reference band: the range over reference walks and its mean.
struct GaitBand {
  double low = 0.0, high = 0.0, mean = 0.0;
};
struct GaitReference {
  GaitBand rootSpeed, cadence, stepLength, kneeRange;
  int walks = 0;
};
// Bands of the `tail` measures of reference walks (NaN entries skipped).
GaitReference gaitReference(const std::vector<GaitMeasures>& walks);
// Relative difference to the reference mean of each measure, and whether all four are within
// `tolerance` (0.25: within 25%).
struct GaitVerdict {
  std::array<double, 4> relative{};  // root speed, cadence, step length, knee range
  bool within = false;
};
GaitVerdict compareGait(const GaitMeasures& measures, const GaitReference& reference,
                        double tolerance = 0.25);

// Text: the windows, the tail and, when `reference` has walks, the comparison.
std::string formatGaitReport(const GaitReport& report, const GaitReference* reference = nullptr);

}  // namespace motionlab
