// The skeleton view's physics display (physics_display.h): Acclaim motion of a data set,
// per-sequence foot contacts and floor, planted bones of a frame.
#include "widgets/physics_display.h"

#include <QCoreApplication>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>
#include <variant>

#include "core/motion/dataset.h"
#include "core/motion/motion_detail.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/foot_cleanup.h"
#include "core/physics/physics_report.h"

namespace motionlab {

namespace {
QString tr(const char* text) { return QCoreApplication::translate("PhysicsDisplay", text); }
}  // namespace

bool acclaimMotion(const Dataset& dataset, AcclaimMotion& motion, QString& problem) {
  if (!dataset.skeleton) {
    problem = tr("%1 has no skeleton").arg(QString::fromStdString(dataset.name));
    return false;
  }
  if (const auto* asf = std::get_if<AsfSkeleton>(dataset.skeleton.get())) {
    motion.skeleton = *asf;
    motion.metresPerUnit = asfLengthToMetres(*asf);
    return true;
  }
  if (const auto* bvh = std::get_if<BvhSkeleton>(dataset.skeleton.get())) {
    if (dataset.sequences.empty() || dataset.sequences.front().frames.rows() == 0) {
      problem = tr("no frames");
      return false;
    }
    motion.skeleton = bvhToAsf(*bvh, dataset.sequences.front().frames.topRows(1)).skeleton;
    motion.metresPerUnit = inferMetresPerUnit(motion.skeleton, nullptr);
    motion.fromBvh = true;
    return true;
  }
  problem = tr("%1 has no skeleton").arg(QString::fromStdString(dataset.name));
  return false;
}

Eigen::MatrixXd acclaimFrames(const Dataset& dataset, const Sequence& sequence, bool fromBvh) {
  if (!fromBvh) return sequence.frames;
  return bvhToAsf(std::get<BvhSkeleton>(*dataset.skeleton), sequence.frames).frames;
}

PhysicsMotion acclaimPhysicsMotion(const Dataset& dataset, const AcclaimMotion& acclaim,
                                   Eigen::MatrixXd frames) {
  PhysicsMotion motion;
  motion.skeleton = acclaim.skeleton;
  motion.frames = std::move(frames);
  motion.frameRate = dataset.frameRate;
  motion.metresPerUnit = acclaim.metresPerUnit;
  return motion;
}

FootContactDisplay footContactDisplay(const Dataset& dataset, const Sequence& sequence,
                                      const ContactOptions& options) {
  AcclaimMotion acclaim;
  QString problem;
  if (!acclaimMotion(dataset, acclaim, problem)) throw std::invalid_argument(problem.toStdString());
  if (!(dataset.frameRate > 0.0)) throw std::invalid_argument(dataset.name + " has no frame rate");
  PhysicsMotion motion =
      acclaimPhysicsMotion(dataset, acclaim, acclaimFrames(dataset, sequence, acclaim.fromBvh));
  motion.validate();
  FootContactDisplay display;
  display.feet = findFeet(motion.skeleton);  // throws, naming the bones, without feet
  const MotionPositions positions = computePositions(motion);
  const GroundModel ground = fitGround(positions, display.feet);
  const std::array<FootTrack, 2> tracks =
      detectContacts(motion, positions, display.feet, ground, options);
  for (std::size_t side = 0; side < 2; ++side) display.planted[side] = tracks[side].planted;
  display.floorUnits = ground.floorHeight / motion.metresPerUnit;
  display.skeleton = std::move(motion.skeleton);
  display.frames = std::move(motion.frames);
  return display;
}

OverlayPhysics overlayPhysics(const Dataset& dataset, const Sequence& sequence,
                              const Eigen::MatrixXd& overlay, const QString& overlayName,
                              const OverlaySteps& steps) {
  OverlayPhysics result;
  AcclaimMotion acclaim;
  if (!acclaimMotion(dataset, acclaim, result.problem)) return result;
  if (!(dataset.frameRate > 0.0)) {
    result.problem = tr("%1 has no frame rate").arg(QString::fromStdString(dataset.name));
    return result;
  }
  auto motionOf = [&](const Eigen::MatrixXd& frames) {
    return acclaimPhysicsMotion(dataset, acclaim, frames);
  };
  try {
    std::vector<std::string> names{sequence.name};
    std::vector<PhysicsReport> reports{
        physicsReport(motionOf(acclaimFrames(dataset, sequence, acclaim.fromBvh)))};
    if (overlay.rows() > 0) {
      Sequence shown;
      shown.frames = overlay;
      PhysicsMotion overlayMotion = motionOf(acclaimFrames(dataset, shown, acclaim.fromBvh));
      std::string overlayLabel = overlayName.toStdString();
      names.push_back(overlayLabel);
      reports.push_back(physicsReport(overlayMotion));
      if ((steps.cleanup || steps.detail) && acclaim.fromBvh) {
        result.problem =
            tr("the detail and the cleanup of an overlay on a BVH skeleton are not available in "
               "the window (motionlab-cli physics fix cleans BVH files)");
      } else if (steps.detail) {
        // The data set's walks give the detail; the sequence shown is left out, so that a
        // reconstruction of it does not get its own high band back.
        std::vector<Eigen::MatrixXd> walks;
        for (const Sequence& s : dataset.sequences)
          if (&s != &sequence && s.hasLabel("walk")) walks.push_back(s.frames);
        if (walks.empty()) {
          result.problem = tr("%1 has no other sequence labelled walk to take detail from")
                               .arg(QString::fromStdString(dataset.name));
        } else {
          const DetailResult detailed =
              transferDetail(overlayMotion.frames, walks, detailChannels(acclaim.skeleton));
          overlayMotion.frames = detailed.frames;
          if (detailed.meanMatchDistance > kPoorDetailMatch)
            result.problem = tr("the walks match %1 poorly (%2 deviations; walks match at "
                                "0.6-0.9): its detail is a walk's, not its own kind's")
                                 .arg(overlayName)
                                 .arg(detailed.meanMatchDistance, 0, 'f', 2);
          overlayLabel += " + detail";
          names.push_back(overlayLabel);
          reports.push_back(physicsReport(overlayMotion));
          result.frames = detailed.frames;
        }
      }
      if (steps.cleanup && !acclaim.fromBvh) {
        // As `physics fix` on CMU-35: each swing lifted to the clearance of the data set's
        // own walks (the sequences labelled "walk"), when it has any.
        std::vector<PhysicsMotion> walks;
        for (const Sequence& s : dataset.sequences)
          if (s.hasLabel("walk"))
            walks.push_back(motionOf(acclaimFrames(dataset, s, acclaim.fromBvh)));
        const std::optional<SwingProfile> clearance = swingProfileIfAny(walks, {});
        CleanupOptions options;
        if (clearance) options.swingClearance = &*clearance;
        CleanupResult cleaned = cleanupMotion(overlayMotion, options);
        PhysicsReportOptions same;
        same.ground = &cleaned.ground;  // the same floor as before the cleanup
        PhysicsMotion cleanedMotion = overlayMotion;
        cleanedMotion.frames = cleaned.frames;
        names.push_back(overlayLabel + " cleaned");
        reports.push_back(physicsReport(cleanedMotion, same));
        result.frames = std::move(cleaned.frames);
      }
    }
    result.table = QString::fromStdString(formatPhysicsReports(names, reports));
  } catch (const std::exception& error) {  // no feet, a bad frame: said, not fatal
    result.problem = QString::fromUtf8(error.what());
  }
  return result;
}

bool FootContactDisplay::anyPlanted(int frame) const {
  if (frame < 0 || frame >= frameCount()) return false;
  const auto f = static_cast<std::size_t>(frame);
  return (f < planted[0].size() && planted[0][f]) || (f < planted[1].size() && planted[1][f]);
}

BoneSegments FootContactDisplay::plantedSegments(int frame) const {
  if (!anyPlanted(frame)) return {};
  const BoneSegments bones = skeletonSegments(skeleton, frames.row(frame).transpose());
  BoneSegments out;
  for (std::size_t side = 0; side < 2; ++side) {
    const auto f = static_cast<std::size_t>(frame);
    if (f >= planted[side].size() || !planted[side][f]) continue;
    for (int bone : {feet[side].foot, feet[side].toes})
      if (bone >= 0 && bone < static_cast<int>(bones.size()))
        out.push_back(bones[static_cast<std::size_t>(bone)]);
  }
  return out;
}

}  // namespace motionlab
