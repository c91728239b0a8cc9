// Latent paths: time-parameterised Catmull-Rom / linear interpolation of control points, paths
// from a VGPDS model's temporal prior (new draws, and the posterior through pinned points), and
// blends of two sampled paths.
#include "core/authoring/latent_path.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "core/numerics/linalg.h"

namespace motionlab {

std::string pathInterpolationName(PathInterpolation interpolation) {
  return interpolation == PathInterpolation::CatmullRom ? "catmull-rom" : "linear";
}

PathInterpolation parsePathInterpolation(const std::string& name) {
  if (name == "catmull-rom") return PathInterpolation::CatmullRom;
  if (name == "linear") return PathInterpolation::Linear;
  throw std::invalid_argument("interpolation '" + name + "' is not one of catmull-rom, linear");
}

LatentPath::LatentPath(std::vector<LatentControlPoint> controlPoints,
                       PathInterpolation interpolation)
    : points_(std::move(controlPoints)), interpolation_(interpolation) {
  if (points_.empty())
    throw std::invalid_argument("a latent path needs at least one control point");
  const Eigen::Index width = points_.front().point.size();
  if (width < 1) throw std::invalid_argument("control point 0 has no coordinates");
  for (size_t i = 0; i < points_.size(); ++i) {
    const LatentControlPoint& p = points_[i];
    const std::string which = "control point " + std::to_string(i);
    if (!std::isfinite(p.time)) throw std::invalid_argument(which + ": the time is not finite");
    if (p.point.size() != width)
      throw std::invalid_argument(which + " has " + std::to_string(p.point.size()) +
                                  " coordinates, control point 0 has " + std::to_string(width));
    if (!p.point.allFinite())
      throw std::invalid_argument(which + " has a NaN or infinite coordinate");
    if (i > 0 && !(p.time > points_[i - 1].time))
      throw std::invalid_argument(which + ": time " + std::to_string(p.time) +
                                  " is not after the previous control point's " +
                                  std::to_string(points_[i - 1].time));
  }
}

Eigen::RowVectorXd LatentPath::at(double time) const {
  const size_t n = points_.size();
  if (n == 1 || time <= points_.front().time) return points_.front().point;
  if (time >= points_.back().time) return points_.back().point;
  // The segment [i, i + 1] holding `time`.
  const auto after =
      std::upper_bound(points_.begin(), points_.end(), time,
                       [](double t, const LatentControlPoint& p) { return t < p.time; });
  const size_t i = static_cast<size_t>(after - points_.begin()) - 1;
  const LatentControlPoint& p0 = points_[i];
  const LatentControlPoint& p1 = points_[i + 1];
  const double h = p1.time - p0.time;
  const double s = (time - p0.time) / h;
  if (interpolation_ == PathInterpolation::Linear) return (1.0 - s) * p0.point + s * p1.point;
  auto tangent = [&](size_t k) -> Eigen::RowVectorXd {
    const size_t before = k == 0 ? 0 : k - 1;
    const size_t next = std::min(k + 1, n - 1);
    return (points_[next].point - points_[before].point) /
           (points_[next].time - points_[before].time);
  };
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  return h00 * p0.point + h10 * h * tangent(i) + h01 * p1.point + h11 * h * tangent(i + 1);
}

Eigen::VectorXd LatentPath::frameTimes(double frameRate, int maxFrames) const {
  if (!(frameRate > 0.0 && frameRate <= 1000.0))
    throw std::invalid_argument("frame rate " + std::to_string(frameRate) +
                                " must lie in (0, 1000] frames per second");
  const double frames = std::floor((endTime() - startTime()) * frameRate + 1e-6) + 1.0;
  if (frames > static_cast<double>(maxFrames))
    throw std::invalid_argument("the path lasts " + std::to_string(endTime() - startTime()) +
                                " s: " + std::to_string(frames) + " frames at " +
                                std::to_string(frameRate) + " fps, more than the " +
                                std::to_string(maxFrames) + " allowed");
  const Eigen::Index count = static_cast<Eigen::Index>(frames);
  Eigen::VectorXd times(count);
  for (Eigen::Index f = 0; f < count; ++f)
    times(f) = startTime() + static_cast<double>(f) / frameRate;
  return times;
}

Eigen::MatrixXd LatentPath::sample(const Eigen::VectorXd& times) const {
  Eigen::MatrixXd path(times.size(), latentDim());
  for (Eigen::Index f = 0; f < times.size(); ++f) path.row(f) = at(times(f));
  return path;
}

std::unique_ptr<Kernel> modelTimeKernel(const GpLatentModel& model) {
  if (model.kind() != LatentModelKind::Vgpds)
    throw std::invalid_argument("a path from the temporal prior needs a vgpds model, this is a " +
                                latentModelName(model.kind()) + " model");
  std::unique_ptr<Kernel> kernel = makeKernel(model.options().timeKernel, 1);
  kernel->setValues(model.state().timeKernelValues);
  return kernel;
}

namespace {

Eigen::MatrixXd asColumn(const Eigen::VectorXd& times) {
  return Eigen::Map<const Eigen::MatrixXd>(times.data(), times.size(), 1);
}

// The time kernel's covariance without its white component (a path, not noisy observations
// of one).
Eigen::MatrixXd smoothCovariance(const Kernel& kernel, const Eigen::VectorXd& times) {
  const Eigen::MatrixXd t = asColumn(times);
  return kernel.K(t, t);
}

// Lower Cholesky factor of K with a small relative jitter (more if K needs it).
Eigen::MatrixXd choleskyFactor(const Eigen::MatrixXd& K, const char* what) {
  double jitter = 0.0;
  return jitteredCholesky(K, 1e-8, jitter, what);
}

}  // namespace

Eigen::MatrixXd samplePriorPath(const GpLatentModel& model, const Eigen::VectorXd& modelTimes,
                                std::uint64_t seed) {
  if (modelTimes.size() < 1 || !modelTimes.allFinite())
    throw std::invalid_argument("a prior path needs at least one finite time stamp");
  if (modelTimes.size() > kMaxPriorPathFrames)
    throw std::invalid_argument(
        "a prior path is one joint draw over all its frames: " + std::to_string(modelTimes.size()) +
        " frames, at most " + std::to_string(kMaxPriorPathFrames));
  const std::unique_ptr<Kernel> kernel = modelTimeKernel(model);
  const Eigen::MatrixXd K = smoothCovariance(*kernel, modelTimes);
  const Eigen::MatrixXd L = choleskyFactor(K, "the temporal prior's covariance");
  std::mt19937_64 generator(seed);
  std::normal_distribution<double> normal;
  const int q = model.latentDim();
  Eigen::MatrixXd normals(modelTimes.size(), q);
  for (Eigen::Index i = 0; i < normals.size(); ++i) normals.data()[i] = normal(generator);
  Eigen::MatrixXd path = L * normals;
  // The prior's own spread, moved onto the training latent means' centre and spread.
  const Eigen::MatrixXd latents = model.latentMeans();
  const Eigen::RowVectorXd centre = latents.colwise().mean();
  const double priorSd = std::sqrt(K.diagonal().mean());
  for (int d = 0; d < q; ++d) {
    const double sd = std::sqrt((latents.col(d).array() - centre(d)).square().mean());
    path.col(d) = (path.col(d) * (sd / priorSd)).array() + centre(d);
  }
  return path;
}

ConditionedPath conditionedPath(const GpLatentModel& model, const Eigen::VectorXd& pinTimes,
                                const Eigen::MatrixXd& pins, const Eigen::VectorXd& modelTimes) {
  if (pins.rows() < 1) throw std::invalid_argument("a conditioned path needs at least one pin");
  if (pinTimes.size() != pins.rows()) throw std::invalid_argument("one time per pin is needed");
  if (pins.cols() != model.latentDim())
    throw std::invalid_argument("pins have " + std::to_string(pins.cols()) +
                                " coordinates, the model has " + std::to_string(model.latentDim()) +
                                " latent dimensions");
  if (!pins.allFinite() || !pinTimes.allFinite() || !modelTimes.allFinite())
    throw std::invalid_argument("pins and times must be finite");
  for (Eigen::Index i = 0; i < pinTimes.size(); ++i)
    for (Eigen::Index j = 0; j < i; ++j)
      if (pinTimes(i) == pinTimes(j))
        throw std::invalid_argument("pins " + std::to_string(j) + " and " + std::to_string(i) +
                                    " share the time " + std::to_string(pinTimes(i)));
  const std::unique_ptr<Kernel> kernel = modelTimeKernel(model);
  const Eigen::MatrixXd Kpp = smoothCovariance(*kernel, pinTimes);
  const Eigen::MatrixXd Ktp = kernel->K(asColumn(modelTimes), asColumn(pinTimes));
  const Eigen::MatrixXd L = choleskyFactor(Kpp, "the pins' temporal covariance");
  const auto lower = L.triangularView<Eigen::Lower>();
  const auto solve = [&](const Eigen::MatrixXd& rhs) -> Eigen::MatrixXd {
    return lower.transpose().solve(lower.solve(rhs));
  };
  const Eigen::RowVectorXd level = pins.colwise().mean();
  ConditionedPath result;
  result.mean = (Ktp * solve(pins.rowwise() - level)).rowwise() + level;
  const Eigen::MatrixXd t = asColumn(modelTimes);
  Eigen::VectorXd prior(modelTimes.size());
  for (Eigen::Index f = 0; f < modelTimes.size(); ++f)
    prior(f) = kernel->K(t.row(f), t.row(f))(0, 0);
  const Eigen::MatrixXd solved = solve(Ktp.transpose());  // pins x times
  result.variance = (prior - (Ktp.cwiseProduct(solved.transpose())).rowwise().sum()).cwiseMax(0.0);
  return result;
}

Eigen::MatrixXd resamplePath(const Eigen::MatrixXd& path, int frames) {
  if (path.rows() < 1) throw std::invalid_argument("resampling needs a path of at least one row");
  if (frames < 1) throw std::invalid_argument("resampling needs at least one frame");
  Eigen::MatrixXd out(frames, path.cols());
  const double last = static_cast<double>(path.rows() - 1);
  for (int f = 0; f < frames; ++f) {
    const double position = frames == 1 ? 0.0 : last * f / static_cast<double>(frames - 1);
    const Eigen::Index below = static_cast<Eigen::Index>(std::floor(position));
    const Eigen::Index above = std::min<Eigen::Index>(below + 1, path.rows() - 1);
    const double s = position - static_cast<double>(below);
    out.row(f) = (1.0 - s) * path.row(below) + s * path.row(above);
  }
  return out;
}

Eigen::MatrixXd blendPaths(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int frames,
                           double from, double to) {
  if (a.cols() != b.cols())
    throw std::invalid_argument("blending paths of " + std::to_string(a.cols()) + " and " +
                                std::to_string(b.cols()) + " latent dimensions");
  if (!(from >= 0.0 && from < to && to <= 1.0))
    throw std::invalid_argument("a blend needs 0 <= from < to <= 1");
  const Eigen::MatrixXd ra = resamplePath(a, frames), rb = resamplePath(b, frames);
  Eigen::MatrixXd out(frames, a.cols());
  for (int f = 0; f < frames; ++f) {
    const double u = frames == 1 ? 0.0 : f / static_cast<double>(frames - 1);
    const double s = std::clamp((u - from) / (to - from), 0.0, 1.0);
    const double w = s * s * (3.0 - 2.0 * s);
    out.row(f) = (1.0 - w) * ra.row(f) + w * rb.row(f);
  }
  return out;
}

}  // namespace motionlab
