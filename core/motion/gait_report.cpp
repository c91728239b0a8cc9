// The gait report: speed, cadence, step length and flexion ranges per window (gait_report.h).
#include "core/motion/gait_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace motionlab {
namespace {

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double position = p * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / 3.14159265358979323846;
}

struct Track {
  Eigen::Matrix3Xd root;
  std::array<Eigen::VectorXd, 2> knee, hip;  // degrees per frame
};

Track track(const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames,
            const std::array<GaitLeg, 2>& legs, double unit) {
  const Eigen::Index n = frames.rows();
  Track t;
  t.root.resize(3, n);
  for (auto& v : t.knee) v.resize(n);
  for (auto& v : t.hip) v.resize(n);
  for (Eigen::Index f = 0; f < n; ++f) {
    const Pose pose = forwardKinematics(skeleton, frames.row(f).transpose());
    t.root.col(f) = pose.positions[0] * unit;
    std::array<Eigen::Vector3d, 2> hipPoint;
    for (size_t side = 0; side < 2; ++side) {
      const AsfBone& femur = skeleton.bones[static_cast<size_t>(legs[side].femur)];
      hipPoint[side] = pose.positions[femur.parent < 0 ? 0 : static_cast<size_t>(femur.parent) + 1];
    }
    Eigen::Vector3d lateral = hipPoint[0] - hipPoint[1];
    lateral[1] = 0.0;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d forward = lateral.norm() > 1e-12
                                        ? Eigen::Vector3d(lateral.normalized().cross(up))
                                        : Eigen::Vector3d::UnitZ();
    for (size_t side = 0; side < 2; ++side) {
      const Eigen::Vector3d knee = pose.positions[static_cast<size_t>(legs[side].femur) + 1];
      const Eigen::Vector3d ankle = pose.positions[static_cast<size_t>(legs[side].tibia) + 1];
      const Eigen::Vector3d thigh = knee - hipPoint[side];
      t.knee[side][f] = angleBetween(thigh, ankle - knee);
      t.hip[side][f] =
          std::atan2(thigh.dot(forward), -thigh.dot(up)) * 180.0 / 3.14159265358979323846;
    }
  }
  return t;
}

GaitMeasures measure(const Track& t, const std::array<GaitLeg, 2>& legs, int first, int last,
                     double rate) {
  GaitMeasures m;
  m.start = first / rate;
  m.end = (last + 1) / rate;
  const int stride = std::max(1, static_cast<int>(std::lround(0.25 * rate)));
  double path = 0.0;
  int previous = first;
  for (int f = first + stride; f <= last; f += stride) {
    Eigen::Vector3d step = t.root.col(f) - t.root.col(previous);
    step[1] = 0.0;
    path += step.norm();
    previous = f;
  }
  m.rootSpeed = previous > first ? path * rate / (previous - first) : 0.0;
  std::vector<int> strikes;
  for (const GaitLeg& leg : legs)
    for (int s : leg.footStrikes)
      if (s >= first && s <= last) strikes.push_back(s);
  std::sort(strikes.begin(), strikes.end());
  if (strikes.size() >= 2) {
    const double interval = (strikes.back() - strikes.front()) / rate / (strikes.size() - 1);
    m.cadence = 60.0 / interval;
    m.stepLength = m.rootSpeed * interval;
  } else {
    m.cadence = std::nan("");
    m.stepLength = std::nan("");
  }
  double knee = 0.0, hip = 0.0;
  for (size_t side = 0; side < 2; ++side) {
    std::vector<double> k(t.knee[side].data() + first, t.knee[side].data() + last + 1);
    std::vector<double> h(t.hip[side].data() + first, t.hip[side].data() + last + 1);
    knee += (percentile(k, 0.95) - percentile(k, 0.05)) / 2.0;
    hip += (percentile(h, 0.95) - percentile(h, 0.05)) / 2.0;
  }
  m.kneeRange = knee;
  m.hipRange = hip;
  return m;
}

std::string cell(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

}  // namespace

void GaitOptions::validate() const {
  auto positive = [](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string("gait report: ") + name + " must be positive, got " +
                                  std::to_string(value));
  };
  positive("frame rate", frameRate);
  positive("metres per unit", metresPerUnit);
  positive("window seconds", windowSeconds);
  positive("tail seconds", tailSeconds);
}

GaitReport gaitReport(const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames,
                      const std::array<GaitLeg, 2>& legs, const GaitOptions& options) {
  options.validate();
  if (frames.rows() < 2 || frames.cols() != skeleton.channelCount())
    throw std::invalid_argument("gait report: needs at least 2 frames of " +
                                std::to_string(skeleton.channelCount()) + " channels");
  for (const GaitLeg& leg : legs) {
    const int bones = static_cast<int>(skeleton.bones.size());
    if (leg.femur < 0 || leg.femur >= bones || leg.tibia < 0 || leg.tibia >= bones)
      throw std::invalid_argument("gait report: leg bone index out of range");
  }
  const Track t = track(skeleton, frames, legs, options.metresPerUnit);
  const int n = static_cast<int>(frames.rows());
  const double rate = options.frameRate;
  GaitReport report;
  report.windowSeconds = options.windowSeconds;
  report.tailSeconds = options.tailSeconds;
  const int window = std::max(2, static_cast<int>(std::lround(options.windowSeconds * rate)));
  for (int start = 0; start + window <= n; start += window)
    report.windows.push_back(measure(t, legs, start, start + window - 1, rate));
  report.whole = measure(t, legs, 0, n - 1, rate);
  const int tail = std::max(2, static_cast<int>(std::lround(options.tailSeconds * rate)));
  report.tail = measure(t, legs, std::max(0, n - tail), n - 1, rate);
  return report;
}

GaitReference gaitReference(const std::vector<GaitMeasures>& walks) {
  GaitReference reference;
  auto band = [&](auto field) {
    GaitBand b{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
               0.0};
    int count = 0;
    for (const GaitMeasures& w : walks) {
      const double v = field(w);
      if (!std::isfinite(v)) continue;
      b.low = std::min(b.low, v);
      b.high = std::max(b.high, v);
      b.mean += v;
      ++count;
    }
    b.mean = count ? b.mean / count : std::nan("");
    return b;
  };
  reference.rootSpeed = band([](const GaitMeasures& w) { return w.rootSpeed; });
  reference.cadence = band([](const GaitMeasures& w) { return w.cadence; });
  reference.stepLength = band([](const GaitMeasures& w) { return w.stepLength; });
  reference.kneeRange = band([](const GaitMeasures& w) { return w.kneeRange; });
  reference.walks = static_cast<int>(walks.size());
  return reference;
}

GaitVerdict compareGait(const GaitMeasures& m, const GaitReference& r, double tolerance) {
  GaitVerdict verdict;
  const double values[4] = {m.rootSpeed, m.cadence, m.stepLength, m.kneeRange};
  const double means[4] = {r.rootSpeed.mean, r.cadence.mean, r.stepLength.mean, r.kneeRange.mean};
  verdict.within = true;
  for (int i = 0; i < 4; ++i) {
    verdict.relative[static_cast<size_t>(i)] = (values[i] - means[i]) / means[i];
    if (!(std::abs(verdict.relative[static_cast<size_t>(i)]) <= tolerance)) verdict.within = false;
  }
  return verdict;
}

std::string formatGaitReport(const GaitReport& report, const GaitReference* reference) {
  std::ostringstream out;
  out << "Gait             window       speed m/s  cadence /min  step m  knee deg  hip deg\n";
  auto row = [&](const std::string& label, const GaitMeasures& m) {
    out << std::left << std::setw(17) << label << std::setw(13)
        << (cell(m.start, 1) + "-" + cell(m.end, 1) + " s") << std::right << std::setw(9)
        << cell(m.rootSpeed, 2) << std::setw(14) << cell(m.cadence, 1) << std::setw(8)
        << cell(m.stepLength, 2) << std::setw(10) << cell(m.kneeRange, 1) << std::setw(9)
        << cell(m.hipRange, 1) << "\n";
  };
  for (const GaitMeasures& w : report.windows) row("  window", w);
  row("  whole clip", report.whole);
  row("  last " + cell(report.tailSeconds, 0) + " s", report.tail);
  if (reference && reference->walks > 0) {
    auto band = [](const GaitBand& b, int digits) {
      return cell(b.low, digits) + "-" + cell(b.high, digits);
    };
    out << std::left << std::setw(17) << "  real walks" << std::setw(13)
        << (std::to_string(reference->walks) + " trials") << std::right << std::setw(9)
        << band(reference->rootSpeed, 2) << std::setw(14) << band(reference->cadence, 0)
        << std::setw(10) << band(reference->stepLength, 2) << std::setw(8)
        << band(reference->kneeRange, 0) << "\n";
    const GaitVerdict verdict = compareGait(report.tail, *reference);
    out << "Gait verdict     last " << cell(report.tailSeconds, 0)
        << " s vs the real walks' mean: speed " << cell(100 * verdict.relative[0], 0)
        << "%, cadence " << cell(100 * verdict.relative[1], 0) << "%, step "
        << cell(100 * verdict.relative[2], 0) << "%, knee " << cell(100 * verdict.relative[3], 0)
        << "% -> " << (verdict.within ? "within 25%" : "NOT within 25%") << "\n";
  }
  return out.str();
}

}  // namespace motionlab
