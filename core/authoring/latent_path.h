#pragma once
// Latent paths: the curves through a model's latent space that authored motion follows.
//  - LatentPath: control points with a time each, interpolated by a time-parameterised
//    Catmull-Rom spline (it passes through every control point at its time) or linearly;
//    sampled at a frame rate it gives one latent point per frame, decoded it gives a motion.
//  - VGPDS paths from the model's temporal prior: a new path drawn from the GP over time, and
//    a path conditioned to pass through chosen points (the GP posterior given them).
//  - Blends of two sampled paths.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/gp/gp_latent_model.h"

namespace motionlab {

enum class PathInterpolation { CatmullRom, Linear };
std::string pathInterpolationName(PathInterpolation interpolation);  // "catmull-rom", "linear"
// Throws std::invalid_argument naming the choices on anything else.
PathInterpolation parsePathInterpolation(const std::string& name);

struct LatentControlPoint {
  double time = 0.0;         // seconds
  Eigen::RowVectorXd point;  // 1 x Q
};

class LatentPath {
 public:
  // At least one control point; times finite and strictly increasing; points of one width
  // with finite coordinates. Throws std::invalid_argument naming the offending control point.
  explicit LatentPath(std::vector<LatentControlPoint> controlPoints,
                      PathInterpolation interpolation = PathInterpolation::CatmullRom);

  const std::vector<LatentControlPoint>& controlPoints() const { return points_; }
  PathInterpolation interpolation() const { return interpolation_; }
  int latentDim() const { return static_cast<int>(points_.front().point.size()); }
  double startTime() const { return points_.front().time; }
  double endTime() const { return points_.back().time; }

  // The point at `time` (clamped to [startTime, endTime]). Catmull-Rom: cubic Hermite pieces
  // with tangents (p[i+1] - p[i-1]) / (t[i+1] - t[i-1]) (one-sided at the ends), so the path
  // is C1 and hits each control point at its time.
  Eigen::RowVectorXd at(double time) const;
  // Frame times startTime, startTime + 1/frameRate, ... up to endTime (within a millionth of
  // a frame). Throws std::invalid_argument for a frame rate outside (0, 1000] or more than
  // maxFrames frames.
  Eigen::VectorXd frameTimes(double frameRate, int maxFrames = 1000000) const;
  Eigen::MatrixXd sample(const Eigen::VectorXd& times) const;  // times x Q

 private:
  std::vector<LatentControlPoint> points_;
  PathInterpolation interpolation_;
};

// A VGPDS model's time kernel (the GP over time of every latent dimension), rebuilt from the
// model. Throws std::invalid_argument for a model that is not VGPDS.
std::unique_ptr<Kernel> modelTimeKernel(const GpLatentModel& model);

// A new latent path from the temporal prior: each latent dimension an independent draw of the
// GP over `modelTimes` (the model's own time units), scaled per dimension so that it has the
// spread of the training latent means. Reproducible for a seed.
// At most kMaxPriorPathFrames frames (the draw factorises their full covariance).
constexpr Eigen::Index kMaxPriorPathFrames = 5000;
Eigen::MatrixXd samplePriorPath(const GpLatentModel& model, const Eigen::VectorXd& modelTimes,
                                std::uint64_t seed);

// The temporal GP's posterior given that the path passes through `pins` (their times in model
// units, rows the latent points): mean at `modelTimes` (times x Q), which interpolates the pins,
// and the posterior variance per time (the same for every dimension). Around the pins' mean
// level (the GP is centred on the pins' average). Throws std::invalid_argument for no pins,
// pins at the same time, or widths that disagree.
struct ConditionedPath {
  Eigen::MatrixXd mean;      // times x Q
  Eigen::VectorXd variance;  // times
};
ConditionedPath conditionedPath(const GpLatentModel& model, const Eigen::VectorXd& pinTimes,
                                const Eigen::MatrixXd& pins, const Eigen::VectorXd& modelTimes);

// Blends two sampled paths (rows = frames) after resampling both to `frames` frames over
// normalised time: row f = (1 - w) a + w b, w rising smoothly (smoothstep) from 0 at
// normalised time `from` to 1 at `to` (0 <= from < to <= 1; from = 0, to = 1 blends all along).
Eigen::MatrixXd blendPaths(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int frames,
                           double from = 0.0, double to = 1.0);

// A sampled path resampled to `frames` rows over normalised time (linear between rows).
Eigen::MatrixXd resamplePath(const Eigen::MatrixXd& path, int frames);

}  // namespace motionlab
