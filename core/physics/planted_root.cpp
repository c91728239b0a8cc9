// The planted-foot root step of generated CMU-35 frames (planted_root.h).
#include "core/physics/planted_root.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace motionlab {

namespace {
constexpr size_t kBall = 1;  // FootChain::pointSlots(): ankle, ball[, toe]
}  // namespace

void PlantedRootOptions::validate() const {
  if (!std::isfinite(heightThreshold) || heightThreshold < 0.0)
    throw std::invalid_argument("planted root: the height threshold must be >= 0 metres, got " +
                                std::to_string(heightThreshold));
  if (!std::isfinite(fadeHeight) || fadeHeight < heightThreshold)
    throw std::invalid_argument(
        "planted root: the fade height must be finite and at least the height threshold (" +
        std::to_string(heightThreshold) + " m), got " + std::to_string(fadeHeight));
}

PlantedRoot::PlantedRoot(const AsfSkeleton& skeleton, double metresPerUnit,
                         const Eigen::VectorXd& constantChannelValues,
                         const Cmu35RootState& initial, const Eigen::MatrixXd& trialRows,
                         int precedingRows, const PlantedRootOptions& options)
    : skeleton_(skeleton),
      metresPerUnit_(metresPerUnit),
      constants_(constantChannelValues),
      options_(options),
      feet_(findFeet(skeleton)),
      root_(initial),
      raw_(kCmu35RawChannels) {
  options_.validate();
  if (!(metresPerUnit > 0.0) || !std::isfinite(metresPerUnit))
    throw std::invalid_argument("planted root: metres per unit must be positive, got " +
                                std::to_string(metresPerUnit));
  if (skeleton.channelCount() != kCmu35RawChannels)
    throw std::invalid_argument("planted root: the skeleton has " +
                                std::to_string(skeleton.channelCount()) +
                                " channels, the CMU-35 representation 62");
  if (precedingRows < 0 || precedingRows > trialRows.rows())
    throw std::invalid_argument("planted root: " + std::to_string(precedingRows) +
                                " preceding rows of a trial of " +
                                std::to_string(trialRows.rows()));
  const Eigen::MatrixXd raw = fromGplvm59(trialRows, constantChannelValues, initial);
  ground_ =
      fitGround(computePositions(PhysicsMotion{skeleton, raw, 30.0, metresPerUnit, ""}), feet_);
  for (int t = 0; t < precedingRows; ++t) fromGplvm59Row(trialRows.row(t), constants_, root_, raw_);
  if (precedingRows > 0) {
    previous_ = feetOf(raw_);
    hasPrevious_ = true;
  }
}

std::array<PlantedRoot::FootState, 2> PlantedRoot::feetOf(const Eigen::RowVectorXd& raw) const {
  const Pose pose = forwardKinematics(skeleton_, raw.transpose());
  std::array<FootState, 2> state;
  for (size_t side = 0; side < 2; ++side) {
    const std::vector<int> slots = feet_[side].pointSlots();
    FootState& foot = state[side];
    foot.height = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < slots.size(); ++k) {
      const Eigen::Vector3d& p = pose.positions[static_cast<size_t>(slots[k])];
      foot.points.emplace_back(p.x() * metresPerUnit_, p.z() * metresPerUnit_);
      const double height =
          p.y() * metresPerUnit_ - ground_.soleOffsets[side][k] - ground_.floorHeight;
      foot.height = std::min(foot.height, height);
    }
  }
  return state;
}

void PlantedRoot::correct(Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) {
  if (row.size() != kCmu35Gplvm59Columns)
    throw std::invalid_argument("planted root: a row of " + std::to_string(row.size()) +
                                " values, expected 59");
  fromGplvm59Row(row, constants_, root_, raw_);
  std::array<FootState, 2> now = feetOf(raw_);
  // The foot the model meant to keep down: low in both frames, and the one whose ball slides
  // least.
  bool follow = false;
  double slowest = std::numeric_limits<double>::infinity(), weight = 0.0;
  Eigen::Vector2d slip(0.0, 0.0);
  for (size_t side = 0; side < 2 && hasPrevious_; ++side) {
    const double height = std::max(now[side].height, previous_[side].height);
    if (height >= options_.fadeHeight) continue;
    // The ball, as the contact measurements and the cleanup use it: anchoring the lowest
    // point instead (heel, then ball, then toe as the foot rolls) switches anchors within a
    // step and raised the mean jerk of generated walks by 10-20% (docs/BENCHMARKS.md).
    const Eigen::Vector2d moved = now[side].points[kBall] - previous_[side].points[kBall];
    if (moved.norm() < slowest) {
      slowest = moved.norm();
      follow = true;
      slip = moved;
      weight = options_.fadeHeight > options_.heightThreshold
                   ? std::clamp((options_.fadeHeight - height) /
                                    (options_.fadeHeight - options_.heightThreshold),
                                0.0, 1.0)
                   : 1.0;
    }
  }
  ++framesSeen_;
  if (follow && weight > 0.0) {
    const Eigen::Vector2d shift = -weight * slip;  // metres
    // dX = previous X - current X: moving the current root by +shift lowers the step by it.
    row(kCmu35Gplvm59DxColumn) -= shift.x() / metresPerUnit_;
    row(kCmu35Gplvm59DzColumn) -= shift.y() / metresPerUnit_;
    root_.x += shift.x() / metresPerUnit_;
    root_.z += shift.y() / metresPerUnit_;
    for (FootState& foot : now)
      for (Eigen::Vector2d& point : foot.points) point += shift;
    ++framesFollowing_;
    shiftSum_ += shift.norm();
  }
  previous_ = now;
  hasPrevious_ = true;
}

void smoothRootSteps(Eigen::MatrixXd& rows, double sigmaFrames) {
  if (rows.cols() != kCmu35Gplvm59Columns)
    throw std::invalid_argument("smoothRootSteps: rows of " + std::to_string(rows.cols()) +
                                " columns, expected 59");
  if (!(sigmaFrames > 0.0) || !std::isfinite(sigmaFrames))
    throw std::invalid_argument("smoothRootSteps: sigma must be positive, got " +
                                std::to_string(sigmaFrames));
  const int reach = static_cast<int>(std::ceil(3.0 * sigmaFrames));
  const Eigen::Index n = rows.rows();
  const Eigen::MatrixXd steps = rows.middleCols(kCmu35Gplvm59DxColumn, 2);
  for (Eigen::Index t = 0; t < n; ++t) {
    Eigen::RowVector2d sum(0.0, 0.0);
    double weights = 0.0;
    for (Eigen::Index k = std::max<Eigen::Index>(0, t - reach);
         k <= std::min<Eigen::Index>(n - 1, t + reach); ++k) {
      const double d = static_cast<double>(k - t) / sigmaFrames;
      const double w = std::exp(-0.5 * d * d);
      sum += w * steps.row(k);
      weights += w;
    }
    rows.block(t, kCmu35Gplvm59DxColumn, 1, 2) = sum / weights;
  }
}

void applyPlantedRoot(PlantedRoot& root, Eigen::MatrixXd& rows, double smoothingFrames) {
  if (!(smoothingFrames >= 0.0) || !std::isfinite(smoothingFrames))
    throw std::invalid_argument("planted root: smoothing must be >= 0 frames, got " +
                                std::to_string(smoothingFrames));
  const Eigen::MatrixXd model = rows;
  for (Eigen::Index t = 0; t < rows.rows(); ++t) root.correct(rows.row(t));
  if (smoothingFrames == 0.0 || rows.rows() == 0) return;
  Eigen::MatrixXd change = rows - model;
  smoothRootSteps(change, smoothingFrames);
  rows.middleCols(kCmu35Gplvm59DxColumn, 2) =
      model.middleCols(kCmu35Gplvm59DxColumn, 2) + change.middleCols(kCmu35Gplvm59DxColumn, 2);
}

double PlantedRoot::meanShiftMetres() const {
  return framesSeen_ == 0 ? 0.0 : shiftSum_ / framesSeen_;
}

}  // namespace motionlab
