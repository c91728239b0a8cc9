// The physics report: skating, ground, joint limits, jerk and balance, and its text forms.
#include "core/physics/physics_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace motionlab {
namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Degrees: values a rounding error past a limit (CMU files hold 5e-14 for a 0 limit) are in.
constexpr double kLimitTolerance = 1e-6;

void addExcess(LimitSummary& summary, double excess, const std::string& channel) {
  ++summary.checked;
  if (excess <= kLimitTolerance) return;
  ++summary.outside;
  summary.meanExcess += excess;
  if (excess > summary.maxExcess) {
    summary.maxExcess = excess;
    summary.worstChannel = channel;
  }
}

void finish(LimitSummary& summary) {
  summary.available = summary.checked > 0;
  if (summary.outside) summary.meanExcess /= static_cast<double>(summary.outside);
}

// A segment between two pose entries (start, end).
struct Segment {
  int start = -1, end = -1;
  double massFraction = 0.0, centre = 0.5;
};

int slotOf(int bone) { return bone < 0 ? -1 : bone + 1; }
int startSlotOf(const AsfSkeleton& skeleton, int bone) {
  const int parent = skeleton.bones[static_cast<size_t>(bone)].parent;
  return parent < 0 ? 0 : parent + 1;
}

// First bone of `side` (0 left, 1 right, -1 any) whose name satisfies `match`.
template <typename Match>
int findBone(const AsfSkeleton& skeleton, int side, Match match) {
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const std::string name = lower(skeleton.bones[b].name);
    if (!match(name)) continue;
    if (side >= 0) {
      const bool left = name.find("left") != std::string::npos || name[0] == 'l';
      const bool right = name.find("right") != std::string::npos || name[0] == 'r';
      if ((side == 0 && !left) || (side == 1 && !right)) continue;
    }
    return static_cast<int>(b);
  }
  return -1;
}

bool has(const std::string& name, const char* part) { return name.find(part) != std::string::npos; }

std::vector<Segment> bodySegments(const AsfSkeleton& skeleton, int* found) {
  const auto& table =
      deLevaSegments();  // head, trunk, upper arm, forearm, hand, thigh, shank, foot
  const auto feet = findFeet(skeleton);
  std::vector<Segment> segments;
  auto add = [&](int start, int end, const AnthropometricSegment& row) {
    if (start < 0 || end < 0) return;
    segments.push_back({start, end, row.massFraction, row.centreFromProximal});
  };
  const int neck = findBone(skeleton, -1, [](const std::string& n) { return has(n, "neck"); });
  const int head = findBone(skeleton, -1, [](const std::string& n) { return has(n, "head"); });
  if (neck >= 0 && head >= 0) add(startSlotOf(skeleton, neck), slotOf(head), table[0]);
  if (neck >= 0) add(0, startSlotOf(skeleton, neck), table[1]);
  for (int side = 0; side < 2; ++side) {
    const int upper = findBone(skeleton, side, [](const std::string& n) {
      return has(n, "humerus") || (has(n, "arm") && !has(n, "fore"));
    });
    const int fore = findBone(
        skeleton, side, [](const std::string& n) { return has(n, "radius") || has(n, "forearm"); });
    const int hand = findBone(skeleton, side, [](const std::string& n) { return has(n, "hand"); });
    if (upper >= 0) add(startSlotOf(skeleton, upper), slotOf(upper), table[2]);
    if (fore >= 0) add(startSlotOf(skeleton, fore), slotOf(fore), table[3]);
    if (hand >= 0) add(startSlotOf(skeleton, hand), slotOf(hand), table[4]);
    const FootChain& leg = feet[static_cast<size_t>(side)];
    add(startSlotOf(skeleton, leg.femur), slotOf(leg.femur), table[5]);
    add(startSlotOf(skeleton, leg.tibia), slotOf(leg.tibia), table[6]);
    add(startSlotOf(skeleton, leg.foot), slotOf(leg.foot), table[7]);
  }
  if (found) *found = static_cast<int>(segments.size());
  return segments;
}

// Convex hull (monotone chain) of 2-D points, counter-clockwise.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

bool insideConvex(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  if (hull.size() < 3) return false;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    if ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() < 0) return false;
  }
  return true;
}

constexpr double kFootHalfWidth = 0.045;   // metres, beside the heel-to-toe line
constexpr double kHeelBehindAnkle = 0.06;  // metres, the heel behind the ankle joint

}  // namespace

std::vector<DofRange> empiricalRanges(const std::vector<std::string>& channelNames,
                                      const Eigen::MatrixXd& frames, double lowQuantile,
                                      double highQuantile) {
  if (static_cast<Eigen::Index>(channelNames.size()) != frames.cols())
    throw std::invalid_argument("empiricalRanges: " + std::to_string(channelNames.size()) +
                                " names for " + std::to_string(frames.cols()) + " columns");
  if (!(lowQuantile >= 0.0 && lowQuantile < highQuantile && highQuantile <= 1.0))
    throw std::invalid_argument("empiricalRanges: quantiles must satisfy 0 <= low < high <= 1");
  std::vector<DofRange> ranges;
  for (Eigen::Index c = 0; c < frames.cols(); ++c) {
    const std::string& name = channelNames[static_cast<size_t>(c)];
    if (name.rfind("root.", 0) == 0) continue;
    const std::string dof = name.substr(name.find('.') + 1);
    if (dof != "rx" && dof != "ry" && dof != "rz") continue;
    std::vector<double> values(frames.col(c).data(), frames.col(c).data() + frames.rows());
    ranges.push_back({name, quantile(values, lowQuantile), quantile(values, highQuantile)});
  }
  return ranges;
}

LimitSummary asfLimitSummary(const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames) {
  LimitSummary summary;
  const std::vector<std::string> names = skeleton.channelNames();
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const AsfBone& bone = skeleton.bones[b];
    const int first = skeleton.firstChannelOfBone(static_cast<int>(b));
    for (size_t d = 0; d < bone.dofs.size() && d < bone.limits.size(); ++d) {
      const auto [low, high] = bone.limits[d];
      if (!isRotation(bone.dofs[d]) || !std::isfinite(low) || !std::isfinite(high)) continue;
      const Eigen::Index column = first + static_cast<int>(d);
      for (Eigen::Index f = 0; f < frames.rows(); ++f) {
        const double v = frames(f, column);
        addExcess(summary, std::max({0.0, v - high, low - v}), names[static_cast<size_t>(column)]);
      }
    }
  }
  finish(summary);
  return summary;
}

LimitSummary rangeLimitSummary(const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames,
                               const std::vector<DofRange>& ranges) {
  LimitSummary summary;
  const std::vector<std::string> names = skeleton.channelNames();
  for (const DofRange& range : ranges) {
    const auto it = std::find(names.begin(), names.end(), range.channel);
    if (it == names.end()) continue;
    const Eigen::Index column = it - names.begin();
    for (Eigen::Index f = 0; f < frames.rows(); ++f) {
      const double v = frames(f, column);
      addExcess(summary, std::max({0.0, v - range.high, range.low - v}), range.channel);
    }
  }
  finish(summary);
  return summary;
}

const std::vector<AnthropometricSegment>& deLevaSegments() {
  // de Leva P. (1996) J. Biomech. 29(9):1223-1230, Table 4, males.
  static const std::vector<AnthropometricSegment> table = {
      {"head+neck", 0.0694, 0.5002}, {"trunk", 0.4346, 0.5514}, {"upper arm", 0.0271, 0.5772},
      {"forearm", 0.0162, 0.4574},   {"hand", 0.0061, 0.7900},  {"thigh", 0.1416, 0.4095},
      {"shank", 0.0433, 0.4459},     {"foot", 0.0137, 0.4415}};
  return table;
}

Eigen::Matrix3Xd centreOfMass(const AsfSkeleton& skeleton, const MotionPositions& positions,
                              int* found) {
  const std::vector<Segment> segments = bodySegments(skeleton, found);
  double total = 0.0;
  for (const Segment& s : segments) total += s.massFraction;
  Eigen::Matrix3Xd com =
      Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(positions.positions.size()));
  for (size_t f = 0; f < positions.positions.size(); ++f) {
    const auto& p = positions.positions[f];
    for (const Segment& s : segments)
      com.col(static_cast<Eigen::Index>(f)) +=
          s.massFraction * (p.col(s.start) + s.centre * (p.col(s.end) - p.col(s.start)));
    if (total > 0.0) com.col(static_cast<Eigen::Index>(f)) /= total;
  }
  return com;
}

namespace {

// Per pose entry, the mean over frames of |third difference| x rate^3 (m/s^3); zeros for
// fewer than 4 frames.
std::vector<double> jointJerk(const MotionPositions& positions, double frameRate) {
  const size_t frames = positions.positions.size();
  if (frames == 0) return {};
  std::vector<double> perJoint(static_cast<size_t>(positions.positions.front().cols()), 0.0);
  if (frames < 4) return perJoint;
  const double scale = frameRate * frameRate * frameRate / static_cast<double>(frames - 3);
  for (size_t f = 0; f + 3 < frames; ++f) {
    const Eigen::Matrix3Xd jerk = positions.positions[f + 3] - 3.0 * positions.positions[f + 2] +
                                  3.0 * positions.positions[f + 1] - positions.positions[f];
    for (size_t j = 0; j < perJoint.size(); ++j)
      perJoint[j] += jerk.col(static_cast<Eigen::Index>(j)).norm() * scale;
  }
  return perJoint;
}

double meanOfJoints(const std::vector<double>& perJoint) {
  if (perJoint.empty()) return 0.0;
  double sum = 0.0;
  for (double jerk : perJoint) sum += jerk;
  return sum / static_cast<double>(perJoint.size());
}

}  // namespace

double meanJerk(const MotionPositions& positions, double frameRate) {
  return meanOfJoints(jointJerk(positions, frameRate));
}

JerkByPart jerkByPart(const AsfSkeleton& skeleton, const std::array<FootChain, 2>& feet,
                      const MotionPositions& positions, double frameRate) {
  JerkByPart parts;
  const size_t entries = skeleton.bones.size() + 1;
  parts.names.push_back("root");
  for (const AsfBone& bone : skeleton.bones) parts.names.push_back(bone.name);
  for (const Eigen::Matrix3Xd& frame : positions.positions)
    if (static_cast<size_t>(frame.cols()) != entries)
      throw std::invalid_argument("jerkByPart: " + std::to_string(frame.cols()) +
                                  " joint positions for a skeleton of " + std::to_string(entries) +
                                  " pose entries");
  parts.perJoint = jointJerk(positions, frameRate);
  if (parts.perJoint.empty()) parts.perJoint.assign(entries, 0.0);  // no frames
  enum class Part { Root, Feet, OtherEnd, Rest };
  std::vector<Part> part(entries, Part::Rest);
  part[0] = Part::Root;
  for (size_t b = 0; b < skeleton.bones.size(); ++b)
    if (skeleton.bones[b].children.empty()) part[b + 1] = Part::OtherEnd;
  for (const FootChain& foot : feet)
    for (int slot : foot.pointSlots()) part[static_cast<size_t>(slot)] = Part::Feet;
  auto meanOf = [&](Part wanted) {
    double sum = 0.0;
    int count = 0;
    for (size_t j = 0; j < entries; ++j)
      if (part[j] == wanted) {
        sum += parts.perJoint[j];
        ++count;
      }
    return count ? sum / count : 0.0;
  };
  parts.root = meanOf(Part::Root);
  parts.feet = meanOf(Part::Feet);
  parts.otherEnds = meanOf(Part::OtherEnd);
  parts.rest = meanOf(Part::Rest);
  return parts;
}

PhysicsReport physicsReport(const PhysicsMotion& motion, const PhysicsReportOptions& options) {
  return physicsReport(motion, options, nullptr);
}

PhysicsReport physicsReport(const PhysicsMotion& motion, const PhysicsReportOptions& options,
                            std::array<FootTrack, 2>* tracksOut) {
  options.contact.validate();
  const std::array<FootChain, 2> feet = findFeet(motion.skeleton);
  const MotionPositions positions = computePositions(motion);
  PhysicsReport report;
  report.contact = options.contact;
  report.frames = static_cast<int>(motion.frames.rows());
  report.frameRate = motion.frameRate;
  report.metresPerUnit = motion.metresPerUnit;
  report.unitsSource = motion.unitsSource;
  report.ground =
      options.ground ? *options.ground : fitGround(positions, feet, options.floorHeight);
  const std::array<FootTrack, 2> tracks =
      detectContacts(motion, positions, feet, report.ground, options.contact);
  const int frames = report.frames;

  std::vector<bool> skating(static_cast<size_t>(frames), false);
  for (size_t side = 0; side < 2; ++side) {
    const FootTrack& track = tracks[side];
    FootSummary& summary = report.feet[side];
    summary.spans = static_cast<int>(track.spans.size());
    int planted = 0;
    double speedSum = 0.0;
    for (int f = 0; f < frames; ++f)
      if (track.planted[static_cast<size_t>(f)]) {
        ++planted;
        speedSum += track.speed[f];
      }
    summary.plantedShare = static_cast<double>(planted) / frames;
    summary.plantedSpeed = planted ? speedSum / planted : 0.0;
    for (const ContactSpan& span : track.spans) {
      double drift = 0.0;
      for (int f = span.start; f < span.end; ++f) {
        Eigen::Vector3d d = track.ball.col(f) - track.ball.col(span.start);
        d[1] = 0.0;
        drift = std::max(drift, d.norm() * 1000.0);
      }
      summary.spanDrift.push_back(drift);
      summary.maxDrift = std::max(summary.maxDrift, drift);
      summary.meanDrift += drift / static_cast<double>(track.spans.size());
    }
    // guided-motion-diffusion's calculate_skating_ratio on one foot joint (the ball, above its
    // sole): below h_c in this frame and the next, faster than v_c, and faster than v_c on
    // average over the speed window.
    const double ballSole = report.ground.floorHeight + report.ground.soleOffsets[side][1];
    for (int f = 0; f + 1 < frames; ++f)
      if (track.ball(1, f) - ballSole < options.contact.heightThreshold &&
          track.ball(1, f + 1) - ballSole < options.contact.heightThreshold &&
          track.speed[f] > options.contact.speedThreshold &&
          track.averagedSpeed[f] > options.contact.speedThreshold)
        skating[static_cast<size_t>(f)] = true;
  }
  report.skatingRatio =
      static_cast<double>(std::count(skating.begin(), skating.end(), true)) / frames;

  // Ground: the lowest sole point of both feet against the floor.
  int below = 0;
  for (int f = 0; f < frames; ++f) {
    const double lowest = std::min(tracks[0].height[f], tracks[1].height[f]);
    const double penetration = std::max(0.0, -lowest - report.groundTolerance) * 1000.0;
    const double floating = std::max(0.0, lowest - report.groundTolerance) * 1000.0;
    if (penetration > 0.0) ++below;
    report.penetrationMean += penetration / frames;
    report.floatMean += floating / frames;
    report.penetrationMax = std::max(report.penetrationMax, penetration);
    report.floatMax = std::max(report.floatMax, floating);
  }
  report.penetrationShare = static_cast<double>(below) / frames;

  report.asfLimits = asfLimitSummary(motion.skeleton, motion.frames);
  if (options.empirical)
    report.empiricalLimits = rangeLimitSummary(motion.skeleton, motion.frames, *options.empirical);
  report.jerkParts = jerkByPart(motion.skeleton, feet, positions, motion.frameRate);
  report.meanJerk = meanOfJoints(report.jerkParts.perJoint);  // = meanJerk, computed once

  // Balance: slow frames (centre-of-mass horizontal speed below 0.1 m/s) with the centre of
  // mass over the convex hull of the planted feet (heel-to-toe line widened by a half foot).
  const Eigen::Matrix3Xd com =
      centreOfMass(motion.skeleton, positions, &report.balance.segmentsFound);
  for (int f = 0; f < frames; ++f) {
    const int a = std::max(0, f - 1), b = std::min(frames - 1, f + 1);
    Eigen::Vector3d velocity = (com.col(b) - com.col(a)) * motion.frameRate / (b - a);
    velocity[1] = 0.0;
    if (velocity.norm() >= report.balance.slowSpeed) continue;
    ++report.balance.slowFrames;
    std::vector<Eigen::Vector2d> support;
    for (size_t side = 0; side < 2; ++side) {
      if (!tracks[side].planted[static_cast<size_t>(f)]) continue;
      const auto& p = positions.positions[static_cast<size_t>(f)];
      const std::vector<int> slots = feet[side].pointSlots();
      const Eigen::Vector2d ankle(p(0, slots.front()), p(2, slots.front()));
      const Eigen::Vector2d toe(p(0, slots.back()), p(2, slots.back()));
      const Eigen::Vector2d along = toe - ankle;
      const Eigen::Vector2d unitAlong =
          along.norm() > 1e-9 ? Eigen::Vector2d(along.normalized()) : Eigen::Vector2d(0.0, 1.0);
      const Eigen::Vector2d across =
          Eigen::Vector2d(-unitAlong.y(), unitAlong.x()) * kFootHalfWidth;
      const Eigen::Vector2d heel = ankle - unitAlong * kHeelBehindAnkle;
      for (const Eigen::Vector2d& end : {heel, toe}) {
        support.push_back(end + across);
        support.push_back(end - across);
      }
    }
    if (insideConvex(convexHull(support), Eigen::Vector2d(com(0, f), com(2, f))))
      ++report.balance.supported;
  }
  if (tracksOut) *tracksOut = tracks;
  return report;
}

namespace {

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// A JSON string literal: bone and channel names come from the motion file (a BVH joint name
// may hold a quote or a backslash).
std::string jsonString(const std::string& text) {
  std::ostringstream out;
  out << '"';
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\')
      out << '\\' << c;
    else if (byte < 0x20)
      out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << static_cast<int>(byte)
          << std::dec << std::setfill(' ');
    else
      out << c;
  }
  out << '"';
  return out.str();
}

std::string limitCell(const LimitSummary& s) {
  if (!s.available) return "none";
  return fixed(100.0 * s.share(), 2) + "% (max " + fixed(s.maxExcess, 1) + ")";
}

}  // namespace

std::string formatPhysicsReports(const std::vector<std::string>& names,
                                 const std::vector<PhysicsReport>& reports) {
  if (names.size() != reports.size() || reports.empty())
    throw std::invalid_argument("formatPhysicsReports: one name per report");
  struct Row {
    std::string label;
    std::function<std::string(const PhysicsReport&)> cell;
  };
  const std::vector<Row> rows = {
      {"frames",
       [](const PhysicsReport& r) {
         return std::to_string(r.frames) + " @ " + fixed(r.frameRate, 0) + " fps";
       }},
      {"floor height (m)", [](const PhysicsReport& r) { return fixed(r.ground.floorHeight, 4); }},
      {"contact spans L / R",
       [](const PhysicsReport& r) {
         return std::to_string(r.feet[0].spans) + " / " + std::to_string(r.feet[1].spans);
       }},
      {"planted share L / R",
       [](const PhysicsReport& r) {
         return fixed(r.feet[0].plantedShare, 2) + " / " + fixed(r.feet[1].plantedShare, 2);
       }},
      {"max drift in a span (mm)",
       [](const PhysicsReport& r) {
         return fixed(std::max(r.feet[0].maxDrift, r.feet[1].maxDrift), 1);
       }},
      {"mean span drift (mm)",
       [](const PhysicsReport& r) {
         return fixed(
             (r.feet[0].meanDrift * r.feet[0].spans + r.feet[1].meanDrift * r.feet[1].spans) /
                 std::max(1, r.feet[0].spans + r.feet[1].spans),
             1);
       }},
      {"planted foot speed (cm/s)",
       [](const PhysicsReport& r) {
         return fixed(50.0 * (r.feet[0].plantedSpeed + r.feet[1].plantedSpeed), 1);
       }},
      {"skating ratio", [](const PhysicsReport& r) { return fixed(r.skatingRatio, 3); }},
      {"penetration mean / max (mm)",
       [](const PhysicsReport& r) {
         return fixed(r.penetrationMean, 2) + " / " + fixed(r.penetrationMax, 1);
       }},
      {"float mean / max (mm)",
       [](const PhysicsReport& r) { return fixed(r.floatMean, 2) + " / " + fixed(r.floatMax, 1); }},
      {"outside ASF limits (deg)", [](const PhysicsReport& r) { return limitCell(r.asfLimits); }},
      {"outside training 0.5-99.5%",
       [](const PhysicsReport& r) { return limitCell(r.empiricalLimits); }},
      {"mean jerk (m/s^3)", [](const PhysicsReport& r) { return fixed(r.meanJerk, 1); }},
      {"jerk root/feet/ends/rest",
       [](const PhysicsReport& r) {
         const JerkByPart& p = r.jerkParts;
         return fixed(p.root, 0) + " / " + fixed(p.feet, 0) + " / " + fixed(p.otherEnds, 0) +
                " / " + fixed(p.rest, 0);
       }},
      {"balanced slow frames",
       [](const PhysicsReport& r) {
         return r.balance.slowFrames ? std::to_string(r.balance.supported) + " / " +
                                           std::to_string(r.balance.slowFrames)
                                     : std::string("no slow frames");
       }},
  };
  size_t width = 12;
  std::vector<std::vector<std::string>> cells;
  for (const Row& row : rows) {
    cells.emplace_back();
    for (const PhysicsReport& r : reports) {
      cells.back().push_back(row.cell(r));
      width = std::max(width, cells.back().back().size() + 2);
    }
  }
  for (const std::string& name : names) width = std::max(width, name.size() + 2);
  std::ostringstream out;
  out << std::left << std::setw(30) << "Physics";
  for (const std::string& name : names) out << std::setw(static_cast<int>(width)) << name;
  out << "\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    out << std::setw(30) << rows[i].label;
    for (const std::string& cell : cells[i]) out << std::setw(static_cast<int>(width)) << cell;
    out << "\n";
  }
  const PhysicsReport& first = reports.front();
  out << "Settings: h_c " << fixed(first.contact.heightThreshold, 3) << " m, v_c "
      << fixed(first.contact.speedThreshold, 2) << " m/s over " << first.contact.speedWindow
      << " frames, leaving at " << fixed(first.contact.exitFactor, 2) << "x, at least "
      << fixed(first.contact.minimumSeconds, 2) << " s; ground tolerance "
      << fixed(first.groundTolerance * 1000.0, 0) << " mm; floor "
      << (first.ground.given ? "given" : "fitted (median lowest sole point)") << "; units "
      << first.unitsSource << " = " << fixed(first.metresPerUnit, 5)
      << " m; centre of mass: de Leva 1996 (" << first.balance.segmentsFound
      << " segments found)\n";
  return out.str();
}

std::string physicsReportJson(const PhysicsReport& r) {
  std::ostringstream out;
  out << std::setprecision(10);
  auto limits = [&](const LimitSummary& s) {
    std::ostringstream o;
    o << std::setprecision(10) << "{\"available\": " << (s.available ? "true" : "false")
      << ", \"checked\": " << s.checked << ", \"outside\": " << s.outside
      << ", \"share\": " << s.share() << ", \"mean_excess_deg\": " << s.meanExcess
      << ", \"max_excess_deg\": " << s.maxExcess
      << ", \"worst_channel\": " << jsonString(s.worstChannel) << "}";
    return o.str();
  };
  out << "{\n  \"frames\": " << r.frames << ",\n  \"frame_rate\": " << r.frameRate
      << ",\n  \"metres_per_unit\": " << r.metresPerUnit
      << ",\n  \"units\": " << jsonString(r.unitsSource)
      << ",\n  \"contact\": {\"height_m\": " << r.contact.heightThreshold
      << ", \"speed_m_s\": " << r.contact.speedThreshold
      << ", \"speed_window\": " << r.contact.speedWindow
      << ", \"exit_factor\": " << r.contact.exitFactor
      << ", \"minimum_s\": " << r.contact.minimumSeconds
      << "},\n  \"floor_height_m\": " << r.ground.floorHeight
      << ",\n  \"floor_given\": " << (r.ground.given ? "true" : "false") << ",\n  \"feet\": [";
  for (size_t side = 0; side < 2; ++side) {
    const FootSummary& f = r.feet[side];
    out << (side ? ", " : "") << "{\"side\": \"" << (side ? "right" : "left")
        << "\", \"spans\": " << f.spans << ", \"planted_share\": " << f.plantedShare
        << ", \"max_drift_mm\": " << f.maxDrift << ", \"mean_drift_mm\": " << f.meanDrift
        << ", \"planted_speed_m_s\": " << f.plantedSpeed << ", \"span_drift_mm\": [";
    for (size_t i = 0; i < f.spanDrift.size(); ++i) out << (i ? ", " : "") << f.spanDrift[i];
    out << "]}";
  }
  out << "],\n  \"skating_ratio\": " << r.skatingRatio
      << ",\n  \"ground_tolerance_m\": " << r.groundTolerance
      << ",\n  \"penetration_mean_mm\": " << r.penetrationMean
      << ",\n  \"penetration_max_mm\": " << r.penetrationMax
      << ",\n  \"penetration_share\": " << r.penetrationShare
      << ",\n  \"float_mean_mm\": " << r.floatMean << ",\n  \"float_max_mm\": " << r.floatMax
      << ",\n  \"asf_limits\": " << limits(r.asfLimits)
      << ",\n  \"empirical_limits\": " << limits(r.empiricalLimits)
      << ",\n  \"mean_jerk_m_s3\": " << r.meanJerk
      << ",\n  \"jerk_by_part_m_s3\": {\"root\": " << r.jerkParts.root
      << ", \"feet\": " << r.jerkParts.feet << ", \"other_ends\": " << r.jerkParts.otherEnds
      << ", \"rest\": " << r.jerkParts.rest << ", \"joints\": {";
  for (size_t j = 0; j < r.jerkParts.perJoint.size(); ++j)
    out << (j ? ", " : "") << jsonString(r.jerkParts.names[j]) << ": " << r.jerkParts.perJoint[j];
  out << "}}"
      << ",\n  \"balance\": {\"slow_frames\": " << r.balance.slowFrames
      << ", \"supported\": " << r.balance.supported
      << ", \"segments_found\": " << r.balance.segmentsFound
      << ", \"anthropometry\": \"de Leva 1996, male\"}\n}\n";
  return out.str();
}

}  // namespace motionlab
