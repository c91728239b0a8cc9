#pragma once
// Acclaim skeleton (.asf) and motion (.amc) files.
#include <Eigen/Core>
#include <ostream>
#include <string>

#include "core/motion/skeleton.h"

namespace motionlab {

// Reads :version, :name, :units (mass, length, angle deg|rad), :documentation, :root
// (order, axis, position, orientation), :bonedata (id, name, direction, length, axis with
// order, dof, limits) and :hierarchy. Angles are converted to degrees. Throws ParseError
// naming file and line.
AsfSkeleton readAsf(const std::string& path);
void writeAsf(std::ostream& out, const AsfSkeleton& skeleton);
void writeAsfFile(const std::string& path, const AsfSkeleton& skeleton);  // atomic

// One row per frame, skeleton.channelCount() columns in AsfSkeleton::channelNames() order,
// rotations in degrees. Frames must be numbered 1, 2, 3, ... (any starting number, each
// one more than the last). Within a frame bones may come in any order; a bone that is
// absent from a frame takes its rest value 0 for that frame. Unknown bones, wrong value
// counts, repeated bones and non-finite numbers are errors.
struct AmcMotion {
  Eigen::MatrixXd frames;
  int firstFrameNumber = 1;
};
AmcMotion readAmc(const std::string& path, const AsfSkeleton& skeleton);
void writeAmc(std::ostream& out, const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames);
// Atomic; refuses (std::invalid_argument, before any file is touched) what readAmc would
// refuse: no frames, no channels, non-finite values.
void writeAmcFile(const std::string& path, const AsfSkeleton& skeleton,
                  const Eigen::MatrixXd& frames);
// A skeleton and its motion together: both files are replaced, or neither (atomic_file.h).
void writeAsfAmcFiles(const std::string& asfPath, const std::string& amcPath,
                      const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames);

}  // namespace motionlab
