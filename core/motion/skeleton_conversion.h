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
// (BVH listing order; default "ZYX", i.e. Zrotation Yrotation Xrotation: Blender imports it
// within 1.4e-5 units on every CMU-35 trial, where ZXY shows single-precision spikes of up to
// 1.1e-2 near gimbal lock; docs/BENCHMARKS.md, "BVH channel order in Blender").
// The joint named after ASF bone b sits where bone b starts; positions and global
// rotations reproduce the ASF forward kinematics.
BvhConversion asfToBvh(const AsfSkeleton& skeleton, const Eigen::MatrixXd& amcFrames,
                       const std::string& order = "ZYX");

// Scales every length of a BVH motion (OFFSETs and position channels) by `factor`, e.g.
// asfLengthToMetres(skeleton) to turn a CMU character into one 1.7 units tall.
void scaleBvhLengths(BvhSkeleton& skeleton, Eigen::MatrixXd& frames, double factor);
// Metres per ASF length unit under the Acclaim / CMU convention: lengths are inches times
// the ":units length" factor (0.45 in CMU's files), so one unit is 0.0254 / factor metres.
double asfLengthToMetres(const AsfSkeleton& skeleton);

struct AsfConversion {
  AsfSkeleton skeleton;
  Eigen::MatrixXd frames;  // AMC channels per frame
};

// One ASF bone per BVH parent-child segment; the segment rotates with its parent joint's
// rotation. The rotation dofs are listed in the order they apply (the specification's
// reading of `order` and `dof`, the reverse of the BVH CHANNELS line), with zero axis angles.
// Joint names an ASF cannot hold (white space, a leading '#' or ':') are mapped ('_') and the
// mapping is listed in the ASF's documentation. Position channels below the root that are
// constant over the clip are folded into the OFFSET; ones that move throw
// std::invalid_argument (ASF/AMC can only translate the root).
AsfConversion bvhToAsf(const BvhSkeleton& skeleton, const Eigen::MatrixXd& bvhFrames);

}  // namespace motionlab
