#pragma once
// Biovision hierarchy (.bvh) files.
#include <Eigen/Core>
#include <ostream>
#include <string>

#include "core/motion/skeleton.h"

namespace motionlab {

struct BvhMotion {
  BvhSkeleton skeleton;
  Eigen::MatrixXd frames;         // one row per frame, skeleton.channelCount() columns
  double frameTime = 1.0 / 30.0;  // seconds
};

// HIERARCHY (ROOT / JOINT / End Site, OFFSET, CHANNELS in any order on any joint) and
// MOTION (Frames, Frame Time); tabs or spaces; CRLF or LF. Throws ParseError naming file
// and line.
BvhMotion readBvh(const std::string& path);
// Standard layout (tab indentation, one joint per block, channels as given).
void writeBvh(std::ostream& out, const BvhMotion& motion);
void writeBvhFile(const std::string& path, const BvhMotion& motion);  // atomic

}  // namespace motionlab
