#pragma once
// Generation with planted feet: while a foot of a generated CMU-35 frame (the 59-dim
// representation, input units) is on the floor, the frame's root step (dX, dZ) becomes the
// step that keeps that foot's ball where it was in the frame before. The legs then set the
// pace, as in a real walk, instead of a root that drifts on its own while the feet slide.
// Run inside generation (CrbmGenerationOptions::correctFrame), so the model is conditioned on
// the corrected root. Only the horizontal root moves; height, rotation and joints are the
// model's.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/motion/cmu35_representation.h"
#include "core/motion/skeleton.h"
#include "core/physics/physics_motion.h"

namespace motionlab {

struct PlantedRootOptions {
  double heightThreshold = 0.05;  // metres above the floor: below, the step follows the foot
  double fadeHeight = 0.075;      // above, the model's step is kept; linear in between
  // Throws std::invalid_argument naming the option when one is negative, non-finite or the
  // fade height is below the threshold.
  void validate() const;
};

class PlantedRoot {
 public:
  // `trialRows`: the 59-dim rows of the seed trial from its first row (the floor and the
  // soles are fitted on their motion); `precedingRows` of them come before the first
  // generated frame, and the root is integrated through them from `initial` (the raw frame
  // before the trial's first row), as writeCmu35Motion does. With none, the first generated
  // frame is kept as it is and anchors the next. Throws
  // std::invalid_argument on wrong sizes, a skeleton without feet or bad options.
  PlantedRoot(const AsfSkeleton& skeleton, double metresPerUnit,
              const Eigen::VectorXd& constantChannelValues, const Cmu35RootState& initial,
              const Eigen::MatrixXd& trialRows, int precedingRows,
              const PlantedRootOptions& options = {});

  // Corrects one generated row in place and steps the root past it.
  void correct(Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row);

  int framesSeen() const { return framesSeen_; }
  int framesFollowingAFoot() const { return framesFollowing_; }  // weight above 0
  double meanShiftMetres() const;  // mean horizontal change of the root per frame seen

 private:
  struct FootState {
    std::vector<Eigen::Vector2d> points;  // ankle, ball[, toe]: horizontal (X, Z), metres
    double height = 0.0;                  // the lowest sole point above the floor, metres
  };
  std::array<FootState, 2> feetOf(const Eigen::RowVectorXd& raw) const;

  AsfSkeleton skeleton_;
  double metresPerUnit_;
  Eigen::VectorXd constants_;
  PlantedRootOptions options_;
  std::array<FootChain, 2> feet_;
  GroundModel ground_;
  Cmu35RootIntegral root_;
  std::array<FootState, 2> previous_;
  bool hasPrevious_ = false;
  Eigen::RowVectorXd raw_;
  int framesSeen_ = 0, framesFollowing_ = 0;
  double shiftSum_ = 0.0;
};

// Smooths the ground-plane root steps (dX, dZ) of 59-dim rows with a centred Gaussian of
// `sigmaFrames` (truncated at 3 sigma, renormalised at the ends). Throws
// std::invalid_argument on a width other than 59 or a sigma that is not positive.
void smoothRootSteps(Eigen::MatrixXd& rows, double sigmaFrames);

// The pass `generate`, `sample` and `author` make over the rows a model made: each row through
// `root`, then the change to the root's steps smoothed over `smoothingFrames` (0: none). The
// root switches the foot it follows at every step, a jolt of the whole body: unsmoothed, the
// default CRBM's walks came out 28-48% jerkier than real walks; sigma 0.6 frame (a body's
// inertia spreads a push over a frame or two) brings them within 20% (docs/BENCHMARKS.md).
// The planted foot then slides a few millimetres, which the cleanup pins.
constexpr double kPlantedRootSmoothingFrames = 0.6;
void applyPlantedRoot(PlantedRoot& root, Eigen::MatrixXd& rows,
                      double smoothingFrames = kPlantedRootSmoothingFrames);

}  // namespace motionlab
