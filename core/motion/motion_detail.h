#pragma once
// High-frequency detail from real motion, in the manner of Pullen & Bregler 2002 ("Motion
// capture assisted animation: texturing and synthesis"): a motion's channels are split into a
// low band (a binomial low-pass) and a high band, and the high band is replaced by the high
// band of real motion, read along a path through the real frames whose low band best matches
// the motion's (a dynamic programme that prefers running on through a real sequence to
// jumping), joined at the jumps by power-preserving crossfades. The models' walks are smoother
// than captured ones (no heel strike, no hand shake): this gives them the detail of the data
// and keeps their own low band, hence their gait.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/motion/skeleton.h"

namespace motionlab {

struct DetailOptions {
  int smoothingPasses = 2;  // the low band: a 1-2-1 filter applied this often (2: 1-4-6-4-1)
  double jumpCost = 10.0;   // a jump costs this many mean best-match distances
  int crossfadeFrames = 3;  // each side of a jump
  // The path's memory, one bit per motion frame and source frame (256 MiB): a longer motion
  // is refused (about a million frames against the 22 CMU-35 walks).
  double maxPathBits = 2147483648.0;
  void validate() const;  // throws std::invalid_argument naming the bad option
};

// Which of a skeleton's channels are which: the root's horizontal translation (carried over
// rotated by the heading difference), the heading, and the channels the match is made on
// (every bone rotation).
struct DetailChannels {
  int rootX = -1, rootZ = -1;  // horizontal translation (Y up), -1 when absent
  int heading = -1;            // root rotation about Y, degrees
  std::vector<int> rotations;  // every rotation channel (root and bones): unwrapped, degrees
  std::vector<int> matched;    // low band compared between motion and source
};
DetailChannels detailChannels(const AsfSkeleton& skeleton);

// A mean match distance above this says the sources are not this kind of motion: real walks
// given other walks' detail match at 0.7-0.84, generated walks at 0.6-0.9, CMU-35's jogs
// against its walks at 3.6-3.9 (docs/BENCHMARKS.md).
constexpr double kPoorDetailMatch = 2.0;

struct DetailResult {
  Eigen::MatrixXd frames;           // the motion with the source's high band
  int segments = 0;                 // runs of consecutive source frames along the path
  double meanMatchDistance = 0.0;   // per frame, per matched channel, in source deviations
  std::vector<int> sourceSequence;  // per frame: the source frame its detail came from
  std::vector<int> sourceFrame;
};

// `frames` and every source sequence: rows are frames at the same rate, columns the
// skeleton's channels (degrees, skeleton units). Source sequences shorter than 8 frames are
// not used. Throws std::invalid_argument on a column mismatch or no usable source.
DetailResult transferDetail(const Eigen::MatrixXd& frames,
                            const std::vector<Eigen::MatrixXd>& sources,
                            const DetailChannels& channels, const DetailOptions& options = {});

// The low band of each column: `passes` 1-2-1 filters, the end frames repeated outward.
Eigen::MatrixXd lowBand(const Eigen::MatrixXd& frames, int passes);
// The columns in `columns` made continuous (a jump of more than 180 degrees between frames
// taken as a wrap).
Eigen::MatrixXd unwrapDegrees(const Eigen::MatrixXd& frames, const std::vector<int>& columns);

}  // namespace motionlab
