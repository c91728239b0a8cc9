#pragma once
// Moving BVH motion to and from the Acclaim form the physics code works on: the exact inverse
// of asfToBvh for a BVH written from a known ASF (its joint limits then apply), and, for any
// other BVH, writing channels edited through bvhToAsf back into the BVH's own channels.
#include <Eigen/Core>

#include "core/motion/skeleton.h"

namespace motionlab {

// True when `bvh` has the joints, offsets and channels that asfToBvh(asf, ..., order) writes,
// for some rotation order; `order` receives it ("ZXY", ...).
bool bvhMatchesAsf(const BvhSkeleton& bvh, const AsfSkeleton& asf, std::string* order = nullptr);

// AMC channels of `asf` reproducing `bvhFrames` (which must come from a BVH matching `asf`):
// per bone, the angles of C^T L C in its axis order, unwrapped frame to frame. Throws
// std::invalid_argument when the skeletons do not match, or when a frame rotates a bone about
// an axis it has no dof for by more than 0.5 degree.
Eigen::MatrixXd asfFramesFromBvh(const AsfSkeleton& asf, const BvhSkeleton& bvh,
                                 const Eigen::MatrixXd& bvhFrames);

// bvhToAsf copies each BVH rotation channel into one or more AMC channels. Returns BVH frames
// holding `asfFrames`' values: each BVH channel takes the copy that differs most from
// `originalBvh` (so an edit of any copy wins). `asfFrames` must have bvhToAsf's layout.
Eigen::MatrixXd bvhFramesFromBvhToAsf(const BvhSkeleton& bvh, const Eigen::MatrixXd& originalBvh,
                                      const Eigen::MatrixXd& asfFrames);

}  // namespace motionlab
