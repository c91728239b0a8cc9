#pragma once
// A data set of motion (or any multivariate time series): named sequences of frames sharing
// one channel layout. Nothing here knows about files.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "core/motion/skeleton.h"

namespace motionlab {

struct Sequence {
  std::string name;                 // e.g. "35_01"
  Eigen::MatrixXd frames;           // one row per frame, one column per channel
  std::vector<std::string> labels;  // e.g. {"walk"}
  bool hasLabel(const std::string& label) const;
};

using SkeletonVariant = std::variant<std::monostate, AsfSkeleton, BvhSkeleton>;

struct Dataset {
  std::string name;
  std::vector<std::string> channelNames;
  double frameRate = 0.0;  // frames per second; 0 if unknown
  std::vector<Sequence> sequences;
  std::shared_ptr<const SkeletonVariant> skeleton;  // null when the data have no skeleton
  std::string description;

  int dimension() const { return static_cast<int>(channelNames.size()); }
  int totalFrames() const;
  // All sequences stacked (rows in sequence order).
  Eigen::MatrixXd stackedFrames() const;
  // Throws std::invalid_argument naming the sequence if a sequence's width differs from the
  // channel count or a value is NaN or infinite.
  void validate() const;
  std::string skeletonSummary() const;  // "ASF, 30 bones", "BVH, 24 joints", "none"
};

}  // namespace motionlab
