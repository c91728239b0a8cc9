#pragma once
// Speeds of a motion per frame: how fast a set of channels changes (central differences), the
// root's horizontal speed, and where a data set's root translation channels are.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace motionlab {

// Per frame, the Euclidean norm of the rate of change of the row (columns: the channels
// taken together) in units per second: central differences inside, one-sided at the two
// ends; zeros for a single frame. Throws std::invalid_argument on a frame rate that is not
// positive and finite, or a non-finite value.
Eigen::VectorXd frameSpeed(const Eigen::MatrixXd& frames, double frameRate);

// The root translation channels of a channel layout, x, y, z (Y up), or {-1, -1, -1} when
// there are none: ASF/AMC "root.TX" ... (any case), or BVH "<root>.Xposition" ... (the first
// joint with position channels). Matching is on the channel names only.
std::array<int, 3> rootTranslationChannels(const std::vector<std::string>& channelNames);

// The root's horizontal (x, z) speed per frame in metres per second: frameSpeed of the two
// columns times metresPerUnit. Throws std::invalid_argument when a channel index is outside
// the frames or metresPerUnit is not positive.
Eigen::VectorXd rootHorizontalSpeed(const Eigen::MatrixXd& frames,
                                    const std::array<int, 3>& rootChannels, double frameRate,
                                    double metresPerUnit);

}  // namespace motionlab
