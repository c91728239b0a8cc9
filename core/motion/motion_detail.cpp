// Detail transfer (motion_detail.h): the low / high band split, the path through the source
// frames (a dynamic programme over "run on" and "jump"), and the crossfaded high band.
#include "core/motion/motion_detail.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motionlab {
namespace {

// One candidate source frame: which sequence and which of its frames.
struct Candidate {
  int sequence = 0;
  int frame = 0;
};

// The frames a match is made on: the low band of the matched channels and its velocity, each
// divided by its spread over the source candidates (channels that do not move are left out).
struct Features {
  Eigen::MatrixXd of(const Eigen::MatrixXd& low) const {
    const Eigen::Index frames = low.rows();
    Eigen::MatrixXd out(frames, 2 * static_cast<Eigen::Index>(columns.size()));
    for (size_t i = 0; i < columns.size(); ++i) {
      const auto c = static_cast<Eigen::Index>(columns[i]);
      const auto k = static_cast<Eigen::Index>(i);
      for (Eigen::Index f = 0; f < frames; ++f) {
        const Eigen::Index a = std::max<Eigen::Index>(0, f - 1);
        const Eigen::Index b = std::min<Eigen::Index>(frames - 1, f + 1);
        const double velocity = b > a ? (low(b, c) - low(a, c)) / static_cast<double>(b - a) : 0.0;
        out(f, k) = low(f, c) * valueWeight[i];
        out(f, static_cast<Eigen::Index>(columns.size()) + k) = velocity * velocityWeight[i];
      }
    }
    return out;
  }
  std::vector<int> columns;
  std::vector<double> valueWeight, velocityWeight;
};

double spread(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

// Squared distances of motion features rows [first, first + count) to every candidate,
// divided by the feature count: count x candidates.
Eigen::MatrixXd distanceBlock(const Eigen::MatrixXd& motion, Eigen::Index first, Eigen::Index count,
                              const Eigen::MatrixXd& candidates,
                              const Eigen::VectorXd& candidateNorms) {
  const Eigen::MatrixXd block = motion.middleRows(first, count);
  Eigen::MatrixXd d = -2.0 * block * candidates.transpose();
  d.colwise() += block.rowwise().squaredNorm();
  d.rowwise() += candidateNorms.transpose();
  return d.cwiseMax(0.0) / static_cast<double>(std::max<Eigen::Index>(1, motion.cols()));
}

}  // namespace

void DetailOptions::validate() const {
  if (smoothingPasses < 1 || smoothingPasses > 16)
    throw std::invalid_argument("detail: smoothing passes must be 1..16, got " +
                                std::to_string(smoothingPasses));
  if (!(jumpCost >= 0.0) || !std::isfinite(jumpCost))
    throw std::invalid_argument("detail: the jump cost must be a finite number >= 0, got " +
                                std::to_string(jumpCost));
  if (!(maxPathBits >= 1.0) || !std::isfinite(maxPathBits))
    throw std::invalid_argument("detail: the path bound must be a finite number >= 1");
  if (crossfadeFrames < 0 || crossfadeFrames > 60)
    throw std::invalid_argument("detail: crossfade frames must be 0..60, got " +
                                std::to_string(crossfadeFrames));
}

DetailChannels detailChannels(const AsfSkeleton& skeleton) {
  DetailChannels channels;
  int column = 0;
  for (Dof dof : skeleton.rootOrder) {
    if (dof == Dof::Tx) channels.rootX = column;
    if (dof == Dof::Tz) channels.rootZ = column;
    if (dof == Dof::Ry) channels.heading = column;
    // The root's tilt is not matched: its Euler angles mix pitch and roll with the heading.
    if (isRotation(dof)) channels.rotations.push_back(column);
    ++column;
  }
  for (const AsfBone& bone : skeleton.bones)
    for (Dof dof : bone.dofs) {
      if (isRotation(dof)) {
        channels.rotations.push_back(column);
        channels.matched.push_back(column);
      }
      ++column;
    }
  return channels;
}

Eigen::MatrixXd lowBand(const Eigen::MatrixXd& frames, int passes) {
  Eigen::MatrixXd low = frames;
  const Eigen::Index n = frames.rows();
  if (n < 2) return low;
  Eigen::MatrixXd next(n, frames.cols());
  for (int pass = 0; pass < passes; ++pass) {
    for (Eigen::Index f = 0; f < n; ++f) {
      const Eigen::Index a = std::max<Eigen::Index>(0, f - 1);
      const Eigen::Index b = std::min<Eigen::Index>(n - 1, f + 1);
      next.row(f) = 0.25 * (low.row(a) + 2.0 * low.row(f) + low.row(b));
    }
    low.swap(next);
  }
  return low;
}

Eigen::MatrixXd unwrapDegrees(const Eigen::MatrixXd& frames, const std::vector<int>& columns) {
  Eigen::MatrixXd out = frames;
  for (int column : columns) {
    const auto c = static_cast<Eigen::Index>(column);
    for (Eigen::Index f = 1; f < out.rows(); ++f)
      out(f, c) = frames(f, c) - 360.0 * std::round((frames(f, c) - out(f - 1, c)) / 360.0);
  }
  return out;
}

DetailResult transferDetail(const Eigen::MatrixXd& frames,
                            const std::vector<Eigen::MatrixXd>& sources,
                            const DetailChannels& channels, const DetailOptions& options) {
  options.validate();
  const Eigen::Index columns = frames.cols();
  auto checkColumn = [&](int column, const char* what) {
    if (column < -1 || column >= columns)
      throw std::invalid_argument(std::string("detail: the ") + what + " channel " +
                                  std::to_string(column) + " is outside the motion's " +
                                  std::to_string(columns) + " channels");
  };
  checkColumn(channels.rootX, "root X");
  checkColumn(channels.rootZ, "root Z");
  checkColumn(channels.heading, "heading");
  for (int c : channels.rotations) checkColumn(c, "rotation");
  for (int c : channels.matched) checkColumn(c, "matched");
  if ((channels.rootX < 0) != (channels.rootZ < 0))
    throw std::invalid_argument("detail: the root needs both horizontal channels or neither");
  if (!frames.allFinite())
    throw std::invalid_argument("detail: the motion holds a value that is not finite");
  DetailResult result;
  result.frames = frames;
  const Eigen::Index n = frames.rows();
  if (n == 0) return result;

  // The high and low bands of the motion and of each usable source.
  const int margin = options.smoothingPasses;  // the filter's reach: edge frames are not used
  const Eigen::MatrixXd unwrapped = unwrapDegrees(frames, channels.rotations);
  const Eigen::MatrixXd low = lowBand(unwrapped, options.smoothingPasses);
  const Eigen::MatrixXd high = unwrapped - low;
  std::vector<Eigen::MatrixXd> sourceLow(sources.size()), sourceHigh(sources.size());
  std::vector<Candidate> candidates;
  for (size_t s = 0; s < sources.size(); ++s) {
    if (sources[s].cols() != columns)
      throw std::invalid_argument("detail: source sequence " + std::to_string(s) + " has " +
                                  std::to_string(sources[s].cols()) + " channels, the motion " +
                                  std::to_string(columns));
    if (sources[s].rows() < 8 || !sources[s].allFinite()) continue;
    const Eigen::MatrixXd u = unwrapDegrees(sources[s], channels.rotations);
    sourceLow[s] = lowBand(u, options.smoothingPasses);
    sourceHigh[s] = u - sourceLow[s];
    for (Eigen::Index f = margin; f + margin < u.rows(); ++f)
      candidates.push_back({static_cast<int>(s), static_cast<int>(f)});
  }
  if (candidates.empty())
    throw std::invalid_argument("detail: no source sequence of at least 8 finite frames");
  const Eigen::Index count = static_cast<Eigen::Index>(candidates.size());
  // The path keeps one bit per frame and candidate: a motion too long for the bound is
  // refused before the work, not allocated.
  if (static_cast<double>(n) * static_cast<double>(count) > options.maxPathBits)
    throw std::invalid_argument(
        "detail: " + std::to_string(n) + " frames against " + std::to_string(count) +
        " source frames is too long for one path (at most " +
        std::to_string(static_cast<long long>(options.maxPathBits / static_cast<double>(count))) +
        " frames with these sources): detail the motion in parts");

  // Features, each channel scaled by its spread over the candidates.
  Features features;
  for (int c : channels.matched) {
    std::vector<double> values, velocities;
    for (const Candidate& k : candidates) {
      const Eigen::MatrixXd& l = sourceLow[static_cast<size_t>(k.sequence)];
      values.push_back(l(k.frame, c));
      velocities.push_back(0.5 * (l(k.frame + 1, c) - l(k.frame - 1, c)));
    }
    const double valueSpread = spread(values), velocitySpread = spread(velocities);
    if (valueSpread < 1e-9 && velocitySpread < 1e-9) continue;  // a channel that never moves
    features.columns.push_back(c);
    features.valueWeight.push_back(valueSpread > 1e-9 ? 1.0 / valueSpread : 0.0);
    features.velocityWeight.push_back(velocitySpread > 1e-9 ? 1.0 / velocitySpread : 0.0);
  }
  const Eigen::MatrixXd motionFeatures = features.of(low);
  Eigen::MatrixXd candidateFeatures(count, motionFeatures.cols());
  {
    // Each candidate's features from its own sequence (velocity across its neighbours).
    for (size_t s = 0; s < sources.size(); ++s) {
      if (sourceLow[s].size() == 0) continue;
      const Eigen::MatrixXd all = features.of(sourceLow[s]);
      for (Eigen::Index k = 0; k < count; ++k)
        if (candidates[static_cast<size_t>(k)].sequence == static_cast<int>(s))
          candidateFeatures.row(k) = all.row(candidates[static_cast<size_t>(k)].frame);
    }
  }
  const Eigen::VectorXd candidateNorms = candidateFeatures.rowwise().squaredNorm();
  auto continues = [&](Eigen::Index k) {
    return k > 0 && candidates[static_cast<size_t>(k)].sequence ==
                        candidates[static_cast<size_t>(k - 1)].sequence;
  };

  // The jump cost in units of the mean best match, so it does not depend on the channels.
  constexpr Eigen::Index kBlock = 256;
  double meanBest = 0.0;
  for (Eigen::Index first = 0; first < n; first += kBlock) {
    const Eigen::Index rows = std::min(kBlock, n - first);
    meanBest += distanceBlock(motionFeatures, first, rows, candidateFeatures, candidateNorms)
                    .rowwise()
                    .minCoeff()
                    .sum();
  }
  meanBest /= static_cast<double>(n);
  const double jump = options.jumpCost * std::max(meanBest, 1e-12);

  // Viterbi over the candidates: run on from the previous source frame, or jump from the best.
  std::vector<bool> ranOn(static_cast<size_t>(n * count), false);
  std::vector<Eigen::Index> jumpedFrom(static_cast<size_t>(n), 0);
  Eigen::VectorXd cost, next(count);
  for (Eigen::Index first = 0; first < n; first += kBlock) {
    const Eigen::Index rows = std::min(kBlock, n - first);
    const Eigen::MatrixXd d =
        distanceBlock(motionFeatures, first, rows, candidateFeatures, candidateNorms);
    for (Eigen::Index r = 0; r < rows; ++r) {
      const Eigen::Index t = first + r;
      if (t == 0) {
        cost = d.row(0).transpose();
        continue;
      }
      Eigen::Index best = 0;
      const double bestCost = cost.minCoeff(&best);
      jumpedFrom[static_cast<size_t>(t)] = best;
      for (Eigen::Index k = 0; k < count; ++k) {
        double previous = bestCost + jump;
        if (continues(k) && cost(k - 1) <= previous) {
          previous = cost(k - 1);
          ranOn[static_cast<size_t>(t * count + k)] = true;
        }
        next(k) = d(r, k) + previous;
      }
      cost.swap(next);
    }
  }
  std::vector<Eigen::Index> path(static_cast<size_t>(n));
  cost.minCoeff(&path[static_cast<size_t>(n - 1)]);
  for (Eigen::Index t = n - 1; t > 0; --t) {
    const Eigen::Index k = path[static_cast<size_t>(t)];
    path[static_cast<size_t>(t - 1)] =
        ranOn[static_cast<size_t>(t * count + k)] ? k - 1 : jumpedFrom[static_cast<size_t>(t)];
  }

  // Segments of the path (runs of consecutive source frames), each carried a few frames past
  // its ends with a cosine taper; overlapping segments are summed with weights normalised to
  // unit power, so the detail keeps its strength through a crossfade.
  struct Segment {
    Eigen::Index start = 0, end = 0;  // motion frames [start, end)
    int sequence = 0;
    Eigen::Index sourceStart = 0;  // source frame at motion frame `start`
  };
  std::vector<Segment> segments;
  double distanceSum = 0.0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const Eigen::Index k = path[static_cast<size_t>(t)];
    const Candidate& c = candidates[static_cast<size_t>(k)];
    result.sourceSequence.push_back(c.sequence);
    result.sourceFrame.push_back(c.frame);
    const Eigen::RowVectorXd gap = motionFeatures.row(t) - candidateFeatures.row(k);
    distanceSum += gap.squaredNorm() / static_cast<double>(std::max<Eigen::Index>(1, gap.size()));
    if (t > 0 && path[static_cast<size_t>(t - 1)] + 1 == k && continues(k)) {
      segments.back().end = t + 1;
    } else {
      segments.push_back({t, t + 1, c.sequence, c.frame});
    }
  }
  result.segments = static_cast<int>(segments.size());
  result.meanMatchDistance = std::sqrt(distanceSum / static_cast<double>(n));

  const int fade = options.crossfadeFrames;
  Eigen::MatrixXd detail = Eigen::MatrixXd::Zero(n, columns);
  Eigen::VectorXd power = Eigen::VectorXd::Zero(n);
  for (const Segment& g : segments) {
    const Eigen::MatrixXd& sh = sourceHigh[static_cast<size_t>(g.sequence)];
    const Eigen::MatrixXd& sl = sourceLow[static_cast<size_t>(g.sequence)];
    for (Eigen::Index t = std::max<Eigen::Index>(0, g.start - fade);
         t < std::min<Eigen::Index>(n, g.end + fade); ++t) {
      const Eigen::Index f = g.sourceStart + (t - g.start);
      if (f < 0 || f >= sh.rows()) continue;
      const Eigen::Index outside = t < g.start ? g.start - t : (t >= g.end ? t - g.end + 1 : 0);
      const double w = std::cos(0.5 * kPi * static_cast<double>(outside) / (fade + 1));
      Eigen::RowVectorXd h = sh.row(f);
      if (channels.rootX >= 0) {
        // Horizontal detail turned from the source's heading to the motion's.
        const double turn = channels.heading >= 0
                                ? (low(t, channels.heading) - sl(f, channels.heading)) * kPi / 180.0
                                : 0.0;
        const double x = sh(f, channels.rootX), z = sh(f, channels.rootZ);
        h(channels.rootX) = x * std::cos(turn) + z * std::sin(turn);
        h(channels.rootZ) = -x * std::sin(turn) + z * std::cos(turn);
      }
      detail.row(t) += w * h;
      power(t) += w * w;
    }
  }
  for (Eigen::Index t = 0; t < n; ++t)
    result.frames.row(t) += detail.row(t) / std::sqrt(power(t)) - high.row(t);
  return result;
}

}  // namespace motionlab
