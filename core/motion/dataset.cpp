// Data sets of motion: named sequences sharing one channel layout (see dataset.h).
#include "core/motion/dataset.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motionlab {

bool Sequence::hasLabel(const std::string& label) const {
  return std::find(labels.begin(), labels.end(), label) != labels.end();
}

int Dataset::totalFrames() const {
  int total = 0;
  for (const Sequence& sequence : sequences) total += static_cast<int>(sequence.frames.rows());
  return total;
}

Eigen::MatrixXd Dataset::stackedFrames() const {
  Eigen::MatrixXd stacked(totalFrames(), dimension());
  Eigen::Index row = 0;
  for (const Sequence& sequence : sequences) {
    stacked.middleRows(row, sequence.frames.rows()) = sequence.frames;
    row += sequence.frames.rows();
  }
  return stacked;
}

void Dataset::validate() const {
  for (const Sequence& sequence : sequences) {
    if (sequence.frames.cols() != dimension())
      throw std::invalid_argument("sequence '" + sequence.name + "' has " +
                                  std::to_string(sequence.frames.cols()) +
                                  " channels, the data set has " + std::to_string(dimension()));
    for (Eigen::Index r = 0; r < sequence.frames.rows(); ++r)
      for (Eigen::Index c = 0; c < sequence.frames.cols(); ++c)
        if (!std::isfinite(sequence.frames(r, c)))
          throw std::invalid_argument(
              "sequence '" + sequence.name + "' frame " + std::to_string(r + 1) + " channel '" +
              channelNames[static_cast<size_t>(c)] + "' is not a finite number");
  }
}

std::string Dataset::skeletonSummary() const {
  if (!skeleton) return "none";
  if (const auto* asf = std::get_if<AsfSkeleton>(skeleton.get()))
    return "ASF '" + asf->name + "', " + std::to_string(asf->bones.size()) + " bones, " +
           std::to_string(asf->channelCount()) + " channels";
  if (const auto* bvh = std::get_if<BvhSkeleton>(skeleton.get()))
    return "BVH, " + std::to_string(bvh->joints.size()) + " joints (End Sites included), " +
           std::to_string(bvh->channelCount()) + " channels";
  return "none";
}

}  // namespace motionlab
