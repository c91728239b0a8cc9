#pragma once
// Latent inverse kinematics in the manner of style-based IK (Grochow, Martin, Hertzmann &
// Popovic, SIGGRAPH 2004): given target positions for one or more joints, find the latent
// point whose decoded pose puts those joints there while the model still finds the pose
// plausible. Minimised over the latent point x (warm-started from the current point):
//   E(x) = sum_j w_j |p_j(f(x)) - t_j|^2 / (2 sd^2)
//          + lambda [ D/2 log var(x) + 1/2 sum_q (x_q - c_q)^2 / v_q ]
//          (+ a soft wall where var(x) exceeds an optional ceiling, LatentIkOptions)
// f(x) the decoded mean pose, p_j forward kinematics of joint j, var(x) the predictive
// variance (latent_decoder.h); c, v the mean and variance of the training latent means per
// dimension (a Gaussian latent prior for every model kind). With the pose at the model's mean
// the Grochow likelihood's data term vanishes and what is left is the variance term and the
// latent prior. The gradient is by central finite differences over the optimised latent
// dimensions (Q is small: 2Q pose evaluations per gradient), minimised by scaled conjugate
// gradients.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "core/authoring/latent_decoder.h"
#include "core/motion/skeleton.h"
#include "core/numerics/optimizer.h"

namespace motionlab {

// Turns one decoded output row (the model's units) into global joint positions.
using PoseFunction = std::function<Pose(const Eigen::RowVectorXd& outputRow)>;

// The CMU-35 59-dim representation (cmu35_representation.h) posed on its ASF skeleton in the
// body frame: the row's joint angles, height and root tilt (RX, RZ), with the root's ground
// position at the origin and its heading (RY) at 0 (a single row has no absolute root
// position or heading: the representation stores their frame-to-frame changes). Positions in
// the skeleton's length units (CMU: 2.54 / 0.45 cm each, cmu35CentimetresPerUnit).
Eigen::VectorXd cmu35BodyFrameChannels(const Eigen::RowVectorXd& row59,
                                       const Eigen::VectorXd& constantChannelValues);
PoseFunction cmu35PoseFunction(const AsfSkeleton& skeleton,
                               const Eigen::VectorXd& constantChannelValues);
// Centimetres per skeleton length unit of a CMU ASF skeleton (":units length 0.45": a file
// unit is 1 / 0.45 inch).
double cmu35CentimetresPerUnit(const AsfSkeleton& skeleton);
// The pose index of the end point of bone `boneName` (1 + its bone index, skeleton.h's
// convention). Throws std::invalid_argument naming the bones when it has none of that name.
int asfEffectorIndex(const AsfSkeleton& skeleton, const std::string& boneName);

struct EffectorTarget {
  int joint = 0;  // index into Pose::positions
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double weight = 1.0;
};

struct LatentIkOptions {
  // 0.05 CMU units = 2.8 mm. Much smaller makes the problem so stiff that the optimiser stalls
  // short of the target (bench/authoring_benchmark.cpp: 1.5 cm median at 0.01, 0.76 at 0.05).
  double targetSd = 0.05;           // how closely targets are met, in the pose's length units
  double plausibilityWeight = 1.0;  // lambda; 0 fits the targets alone
  // A ceiling on the answer's predictive variance (0: none). Above it E grows by
  //   ceilingWeight * D/2 * log(var / ceiling)^2,
  // a soft wall that keeps the pose where the model is confident (e.g. the training
  // latents' 95th percentile, LatentDecoder::trainingVarianceQuantile) at the cost of a
  // target met less closely.
  double varianceCeiling = 0.0;
  double ceilingWeight = 200.0;
  int maxIterations = 100;
  double relativeStep = 1e-5;  // finite-difference step, times each dimension's latent sd
  // The latent dimensions optimised (empty: those ARD keeps, relevantDimensions(1e-3): the
  // others barely move the pose and only the latent prior would act on them).
  std::vector<int> dimensions;
  double relativeTolerance = 1e-7;  // stop when E changes less than this, relative
  // SCG by default: its step needs no line search, which the badly scaled first steps of a
  // distant target defeat (LBFGSpp's Armijo search then stops at the start).
  OptimiserMethod method = OptimiserMethod::ScaledConjugateGradient;
};

// The options the authoring window pins joints with when "Stay confident" is on: a variance
// ceiling at 0.9 x the 95th percentile of the variances at the training latents, so that
// answers stay where the model is confident. Measured on the CMU-35 VGPDS
// (bench/authoring_benchmark.cpp, 35_29, four targets): every answer below the 95th percentile (101
// of 124 without the ceiling) for a median effector error of 0.88 cm instead of 0.76. (At 1.0 x the
// soft wall leaves answers just above it: 101 of 124 again.)
LatentIkOptions confidentLatentIkOptions(const LatentDecoder& decoder);

struct LatentIkResult {
  Eigen::RowVectorXd point;    // the answer (1 x Q)
  Eigen::RowVectorXd output;   // its decoded mean (1 x D)
  double variance = 0.0;       // the predictive variance at the answer
  std::vector<double> errors;  // |p_j - t_j| per target, the pose's length units
  double maxError = 0.0;
  double objective = 0.0;
  int iterations = 0;
  int evaluations = 0;  // of E (each gradient costs 2 x dimensions more pose evaluations)
  std::string stopReason;
};

class LatentIkSolver {
 public:
  LatentIkSolver(const LatentDecoder& decoder, PoseFunction pose);
  // Throws std::invalid_argument on no targets, a joint the pose does not have, a start of
  // the wrong width, dimensions out of range or non-positive options.
  LatentIkResult solve(const std::vector<EffectorTarget>& targets, const Eigen::RowVectorXd& start,
                       const LatentIkOptions& options = {}) const;
  // E(x) as above (for tests and for comparing answers).
  double objective(const std::vector<EffectorTarget>& targets, const Eigen::RowVectorXd& point,
                   const LatentIkOptions& options) const;
  // The joint positions of the pose decoded at `point`.
  Pose poseAt(const Eigen::RowVectorXd& point) const;

 private:
  LatentDecoder decoder_;  // a copy (small: M x (Q + D + M)), so the solver stands alone
  PoseFunction pose_;
  Eigen::RowVectorXd priorMean_, priorVariance_, latentSd_;
};

}  // namespace motionlab
