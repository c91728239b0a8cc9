// Speeds of a motion per frame (central differences) and the root translation channels.
#include "core/motion/motion_speed.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace motionlab {

Eigen::VectorXd frameSpeed(const Eigen::MatrixXd& frames, double frameRate) {
  if (!(frameRate > 0.0) || !std::isfinite(frameRate))
    throw std::invalid_argument("frame speed: frame rate must be positive, got " +
                                std::to_string(frameRate));
  if (!frames.allFinite()) throw std::invalid_argument("frame speed: NaN or infinite values");
  const Eigen::Index n = frames.rows();
  Eigen::VectorXd speed = Eigen::VectorXd::Zero(n);
  if (n < 2) return speed;
  for (Eigen::Index f = 0; f < n; ++f) {
    const Eigen::Index before = std::max<Eigen::Index>(0, f - 1);
    const Eigen::Index after = std::min<Eigen::Index>(n - 1, f + 1);
    speed(f) = (frames.row(after) - frames.row(before)).norm() * frameRate /
               static_cast<double>(after - before);
  }
  return speed;
}

namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

}  // namespace

std::array<int, 3> rootTranslationChannels(const std::vector<std::string>& channelNames) {
  std::array<int, 3> asf{-1, -1, -1}, bvh{-1, -1, -1};
  std::string bvhJoint;
  const char* const axes[3] = {"x", "y", "z"};
  for (std::size_t c = 0; c < channelNames.size(); ++c) {
    const std::string name = lower(channelNames[c]);
    const std::size_t dot = name.rfind('.');
    if (dot == std::string::npos) continue;
    const std::string joint = name.substr(0, dot), channel = name.substr(dot + 1);
    for (int a = 0; a < 3; ++a) {
      if (joint == "root" && channel == std::string("t") + axes[a]) asf[a] = static_cast<int>(c);
      if (channel == std::string(axes[a]) + "position" && (bvhJoint.empty() || joint == bvhJoint)) {
        bvhJoint = joint;
        if (bvh[a] < 0) bvh[a] = static_cast<int>(c);
      }
    }
  }
  const auto complete = [](const std::array<int, 3>& c) {
    return c[0] >= 0 && c[1] >= 0 && c[2] >= 0;
  };
  if (complete(asf)) return asf;
  if (complete(bvh)) return bvh;
  return {-1, -1, -1};
}

Eigen::VectorXd rootHorizontalSpeed(const Eigen::MatrixXd& frames,
                                    const std::array<int, 3>& rootChannels, double frameRate,
                                    double metresPerUnit) {
  for (int c : rootChannels)
    if (c < 0 || c >= frames.cols())
      throw std::invalid_argument("root speed: channel " + std::to_string(c) + " outside the " +
                                  std::to_string(frames.cols()) + " channels");
  if (!(metresPerUnit > 0.0) || !std::isfinite(metresPerUnit))
    throw std::invalid_argument("root speed: metres per unit must be positive, got " +
                                std::to_string(metresPerUnit));
  Eigen::MatrixXd horizontal(frames.rows(), 2);
  horizontal.col(0) = frames.col(rootChannels[0]) * metresPerUnit;
  horizontal.col(1) = frames.col(rootChannels[2]) * metresPerUnit;
  return frameSpeed(horizontal, frameRate);
}

}  // namespace motionlab
