#pragma once
// What the skeleton view shows of a motion's physics (issue 16's display): the data set's
// motion on an Acclaim skeleton (a BVH converted with bvhToAsf, joint positions unchanged),
// and for one sequence the core's foot contacts (core/physics/physics_motion.h, the same
// detection `physics report` uses) and its fitted floor, so that the view can colour the
// planted feet frame by frame and draw the floor where the feet stand rather than under the
// lowest point of each pose. The computation lives in core; this keeps its result per
// sequence and turns a frame into the bones to highlight.
#include <QString>
#include <array>
#include <vector>

#include "core/motion/skeleton.h"
#include "core/physics/physics_motion.h"
#include "widgets/skeleton_view.h"

namespace motionlab {

struct Dataset;
struct Sequence;

// The data set's motion on an Acclaim skeleton and the length of its unit in metres.
struct AcclaimMotion {
  AsfSkeleton skeleton;
  double metresPerUnit = 0.0;
  bool fromBvh = false;
};
// False, with the reason in `problem`, when the data set has no skeleton (or a BVH no frame).
bool acclaimMotion(const Dataset& dataset, AcclaimMotion& motion, QString& problem);
// The sequence's frames on that skeleton (a BVH's converted, an ASF's as they are).
Eigen::MatrixXd acclaimFrames(const Dataset& dataset, const Sequence& sequence, bool fromBvh);
// Frames on that skeleton as a motion for core/physics, at the data set's frame rate.
PhysicsMotion acclaimPhysicsMotion(const Dataset& dataset, const AcclaimMotion& acclaim,
                                   Eigen::MatrixXd frames);

// One sequence's contacts, ready to draw.
struct FootContactDisplay {
  AsfSkeleton skeleton;
  Eigen::MatrixXd frames;  // the sequence on `skeleton`
  std::array<FootChain, 2> feet;
  std::array<std::vector<bool>, 2> planted;  // per foot (left, right), per frame
  double floorUnits = 0.0;                   // the fitted floor's height, skeleton units
  int frameCount() const { return static_cast<int>(frames.rows()); }
  // The bones of the feet planted in `frame` (foot and toes of each), posed as that frame:
  // drawn over the skeleton, they coincide with its own foot bones. Empty outside the frames.
  BoneSegments plantedSegments(int frame) const;
  bool anyPlanted(int frame) const;
};

// The Physics dock's content: the report (core/physics/physics_report.h, as `motionlab-cli
// physics report` prints it) of the sequence shown and, when a model's overlay (a
// reconstruction or generation of it) is shown, of the overlay beside it; with `detail`, the
// overlay given the high band of the data set's walks (core/motion/motion_detail.h, as
// `generate --detail`; the sequence shown is not among them) and its report; with `cleanup`,
// the overlay (detailed or not) cleaned up (foot skate, ground, joint limits:
// core/physics/foot_cleanup.h) and its report on the uncleaned overlay's floor, so that the
// gain shows.
struct OverlayPhysics {
  Eigen::MatrixXd frames;  // the overlay as the last step left it, raw channels; empty: as given
  QString table;           // the reports side by side (fixed-width text)
  QString problem;         // why a part is missing (no skeleton, a BVH overlay's cleanup)
};
struct OverlaySteps {
  bool detail = false;
  bool cleanup = false;
};
// `overlay` holds raw channels of the data set (empty: none), named `overlayName`.
OverlayPhysics overlayPhysics(const Dataset& dataset, const Sequence& sequence,
                              const Eigen::MatrixXd& overlay, const QString& overlayName,
                              const OverlaySteps& steps);

// The contacts of `sequence` of `dataset` with the given thresholds. Throws
// std::invalid_argument naming what is missing: no skeleton, no feet on it, no frame rate.
FootContactDisplay footContactDisplay(const Dataset& dataset, const Sequence& sequence,
                                      const ContactOptions& options = {});

}  // namespace motionlab
