#pragma once
// Conversions between Acclaim and BVH skeletons that preserve every joint position.
#include <Eigen/Core>

#include "core/motion/skeleton.h"

namespace motionlab {

struct BvhConversion {
  BvhSkeleton skeleton;
  Eigen::MatrixXd frames;  // BVH channels per frame
};

// One BVH joint per ASF bone (at the bone's start), End Sites at the ends of leaf bones;
// the root gets Xposition Yposition Zposition, every joint three rotations in `order`
// (BVH listing order; default "ZXY", i.e. Zrotation Xrotation Yrotation).
// The joint named after ASF bone b sits where bone b starts; positions and global
// rotations reproduce the ASF forward kinematics.
BvhConversion asfToBvh(const AsfSkeleton& skeleton, const Eigen::MatrixXd& amcFrames,
                       const std::string& order = "ZXY");

struct AsfConversion {
  AsfSkeleton skeleton;
  Eigen::MatrixXd frames;  // AMC channels per frame
};

// One ASF bone per BVH parent-child segment; the segment rotates with its parent joint's
// rotation. Throws std::invalid_argument if a non-root joint has position channels (ASF/AMC
// cannot express them).
AsfConversion bvhToAsf(const BvhSkeleton& skeleton, const Eigen::MatrixXd& bvhFrames);

}  // namespace motionlab
