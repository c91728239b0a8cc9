// Latent IK (style-based IK): the latent point whose decoded pose meets joint targets while the
// model's own likelihood keeps the pose plausible; and the CMU-35 pose function it works on.
#include "core/authoring/latent_ik.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/motion/cmu35_representation.h"
#include "core/numerics/optimizer.h"

namespace motionlab {

namespace {

constexpr int kRootTx = 0, kRootTz = 2, kRootRy = 4;  // raw channels of the CMU-35 root

}  // namespace

Eigen::VectorXd cmu35BodyFrameChannels(const Eigen::RowVectorXd& row59,
                                       const Eigen::VectorXd& constantChannelValues) {
  Eigen::VectorXd channels = fromGplvm59(row59, constantChannelValues).row(0).transpose();
  channels(kRootTx) = 0.0;
  channels(kRootTz) = 0.0;
  channels(kRootRy) = 0.0;
  return channels;
}

PoseFunction cmu35PoseFunction(const AsfSkeleton& skeleton,
                               const Eigen::VectorXd& constantChannelValues) {
  if (skeleton.channelCount() != kCmu35RawChannels)
    throw std::invalid_argument("the skeleton has " + std::to_string(skeleton.channelCount()) +
                                " channels, the CMU-35 representation needs " +
                                std::to_string(kCmu35RawChannels));
  return [skeleton, constantChannelValues](const Eigen::RowVectorXd& row) {
    return forwardKinematics(skeleton, cmu35BodyFrameChannels(row, constantChannelValues));
  };
}

double cmu35CentimetresPerUnit(const AsfSkeleton& skeleton) { return 2.54 / skeleton.lengthUnit; }

int asfEffectorIndex(const AsfSkeleton& skeleton, const std::string& boneName) {
  const int bone = skeleton.findBone(boneName);
  if (bone < 0) {
    std::string names;
    for (const AsfBone& b : skeleton.bones) names += (names.empty() ? "" : " ") + b.name;
    throw std::invalid_argument("the skeleton has no bone '" + boneName + "' (bones: " + names +
                                ")");
  }
  return 1 + bone;
}

LatentIkSolver::LatentIkSolver(const LatentDecoder& decoder, PoseFunction pose)
    : decoder_(decoder), pose_(std::move(pose)) {
  const Eigen::MatrixXd& latents = decoder_.trainingLatents();
  priorMean_ = latents.colwise().mean();
  priorVariance_ =
      ((latents.rowwise() - priorMean_).array().square().colwise().mean()).max(1e-12).matrix();
  latentSd_ = priorVariance_.array().sqrt().matrix();
}

Pose LatentIkSolver::poseAt(const Eigen::RowVectorXd& point) const {
  return pose_(decoder_.decodePoint(point));
}

double LatentIkSolver::objective(const std::vector<EffectorTarget>& targets,
                                 const Eigen::RowVectorXd& point,
                                 const LatentIkOptions& options) const {
  double variance = 0.0;
  const Pose pose = pose_(decoder_.decodePoint(point, &variance));
  double fit = 0.0;
  for (const EffectorTarget& target : targets)
    fit += target.weight *
           (pose.positions[static_cast<size_t>(target.joint)] - target.position).squaredNorm();
  fit /= 2.0 * options.targetSd * options.targetSd;
  const double plausibility =
      0.5 * decoder_.outputDim() * std::log(variance) +
      0.5 * ((point - priorMean_).array().square() / priorVariance_.array()).sum();
  double wall = 0.0;
  if (options.varianceCeiling > 0.0 && variance > options.varianceCeiling) {
    const double excess = std::log(variance / options.varianceCeiling);
    wall = options.ceilingWeight * 0.5 * decoder_.outputDim() * excess * excess;
  }
  return fit + options.plausibilityWeight * plausibility + wall;
}

LatentIkOptions confidentLatentIkOptions(const LatentDecoder& decoder) {
  LatentIkOptions options;
  // 0.9, not 1: the wall is soft, and answers pressed against it sit a little above it.
  options.varianceCeiling = 0.9 * decoder.trainingVarianceQuantile(0.95);
  return options;
}

LatentIkResult LatentIkSolver::solve(const std::vector<EffectorTarget>& targets,
                                     const Eigen::RowVectorXd& start,
                                     const LatentIkOptions& options) const {
  const int q = decoder_.latentDim();
  if (targets.empty()) throw std::invalid_argument("latent IK needs at least one target");
  if (start.size() != q || !start.allFinite())
    throw std::invalid_argument("latent IK: the start needs " + std::to_string(q) +
                                " finite coordinates");
  if (!(options.targetSd > 0.0) || !(options.plausibilityWeight >= 0.0) ||
      !(options.relativeStep > 0.0) || options.maxIterations < 1 ||
      !(options.relativeTolerance >= 0.0) || !(options.varianceCeiling >= 0.0) ||
      !(options.ceilingWeight >= 0.0))
    throw std::invalid_argument(
        "latent IK: targetSd and relativeStep must be positive, plausibilityWeight, "
        "varianceCeiling and ceilingWeight non-negative and maxIterations at least 1");
  const Pose probe = poseAt(start);
  for (const EffectorTarget& target : targets)
    if (target.joint < 0 || target.joint >= static_cast<int>(probe.positions.size()) ||
        !target.position.allFinite() || !(target.weight >= 0.0))
      throw std::invalid_argument("latent IK: target joint " + std::to_string(target.joint) +
                                  " is not one of the pose's " +
                                  std::to_string(probe.positions.size()) +
                                  " joints, or its position or weight is not usable");
  const std::vector<int> dims =
      options.dimensions.empty() ? decoder_.relevantDimensions(1e-3) : options.dimensions;
  for (int d : dims)
    if (d < 0 || d >= q)
      throw std::invalid_argument("latent IK: dimension " + std::to_string(d) +
                                  " is not one of 0.." + std::to_string(q - 1));

  auto pointFor = [&](const Eigen::VectorXd& free) {
    Eigen::RowVectorXd point = start;
    for (size_t k = 0; k < dims.size(); ++k) point(dims[k]) = free(static_cast<Eigen::Index>(k));
    return point;
  };
  const Objective f = [&](const Eigen::VectorXd& free, Eigen::VectorXd& gradient) {
    const Eigen::RowVectorXd point = pointFor(free);
    gradient.resize(free.size());
    for (size_t k = 0; k < dims.size(); ++k) {
      const double h = options.relativeStep * latentSd_(dims[k]);
      Eigen::RowVectorXd plus = point, minus = point;
      plus(dims[k]) += h;
      minus(dims[k]) -= h;
      gradient(static_cast<Eigen::Index>(k)) =
          (objective(targets, plus, options) - objective(targets, minus, options)) / (2.0 * h);
    }
    return objective(targets, point, options);
  };
  Eigen::VectorXd free(static_cast<Eigen::Index>(dims.size()));
  for (size_t k = 0; k < dims.size(); ++k) free(static_cast<Eigen::Index>(k)) = start(dims[k]);
  OptimiserOptions optimiser;
  optimiser.maxIterations = options.maxIterations;
  optimiser.relativeTolerance = options.relativeTolerance;
  optimiser.method = options.method;
  const OptimiserResult run = minimise(f, free, optimiser, {}, nullptr);

  LatentIkResult result;
  result.point = pointFor(free);
  result.output = decoder_.decodePoint(result.point, &result.variance);
  const Pose pose = pose_(result.output);
  for (const EffectorTarget& target : targets) {
    const double error =
        (pose.positions[static_cast<size_t>(target.joint)] - target.position).norm();
    result.errors.push_back(error);
    result.maxError = std::max(result.maxError, error);
  }
  result.objective = run.value;
  result.iterations = run.iterations;
  result.evaluations = run.evaluations;
  result.stopReason = run.stopReason;
  return result;
}

}  // namespace motionlab
