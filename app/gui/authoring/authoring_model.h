#pragma once
// What the authoring panel edits and what it computes with, off the widgets:
//  - AuthoringState: the edited latent point, the path's control points (times and latent
//    points), its interpolation and the joint pins; a value type compared exactly, so the
//    undo stack can hold one before and one after per edit.
//  - AuthoringModel: one GP model bound to the data set it was trained on (the skeleton, the
//    channels, the frame rate): the core's LatentDecoder and LatentIkSolver, a latent point to
//    the bones shown on the skeleton view, a path to an authored motion (a Dataset of one
//    sequence, optionally cleaned up by core/physics), and the confidence background as an
//    image. Immutable once built: its const calls run on the thread pool while the GUI goes on.
#include <Eigen/Core>
#include <QImage>
#include <QString>
#include <memory>
#include <string>
#include <vector>

#include "core/authoring/latent_decoder.h"
#include "core/authoring/latent_ik.h"
#include "core/authoring/latent_path.h"
#include "core/motion/dataset.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_types.h"

namespace motionlab {

struct Project;

struct AuthoringPin {
  std::string bone;                                  // an ASF bone's end point, e.g. "lfoot"
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // body frame, skeleton length units
};

struct AuthoringState {
  Eigen::RowVectorXd point;                  // the edited latent point (1 x Q)
  std::vector<LatentControlPoint> controls;  // the path, times strictly increasing
  PathInterpolation interpolation = PathInterpolation::CatmullRom;
  std::vector<AuthoringPin> pins;
  // Exact (bitwise for the numbers): undo must give back exactly what was there.
  bool operator==(const AuthoringState& other) const;
  bool operator!=(const AuthoringState& other) const { return !(*this == other); }
  // Throws std::invalid_argument naming the control point whose time is not after the one
  // before it, or a width other than q.
  void validate(int q) const;
};

// Two stretches of training sequences blended into one path (core blendPaths): stretch A
// (`framesA` rows of sequence `sequenceA` from row `firstA`) fades into stretch B over the
// normalised time from `from` to `to` (0 <= from < to <= 1).
struct PathBlend {
  int sequenceA = 0, firstA = 0, framesA = 0;
  int sequenceB = 0, firstB = 0, framesB = 0;
  double from = 0.0, to = 1.0;
};

// An authored motion: raw frames of the data set's channels, ready for the browser.
struct AuthoredMotion {
  std::shared_ptr<const Dataset> dataset;  // one sequence
  Eigen::VectorXd variance;                // predictive variance per frame
  int cleanedFrames = 0;                   // frames the physics cleanup changed
};

class AuthoringModel {
 public:
  // `dataset`: what the model was trained on (null: no skeleton; decoding still works).
  // Throws std::invalid_argument when the snapshot holds no model or its data do not match.
  AuthoringModel(const GpSnapshot& snapshot, std::shared_ptr<const Dataset> dataset);

  const LatentDecoder& decoder() const { return decoder_; }
  int latentDim() const { return decoder_.latentDim(); }
  const TrainingData& data() const { return *snapshot_.data; }
  const GpLatentModel& model() const { return *snapshot_.model; }
  bool hasSkeleton() const { return dataset_ && dataset_->skeleton; }
  const AsfSkeleton* asfSkeleton() const;

  // One decoded latent point as the channels of one raw frame (CMU-35: in the body frame,
  // root on the ground origin facing 0; other data: the model's output as it is).
  Eigen::VectorXd frameAt(const Eigen::RowVectorXd& point, double* variance = nullptr) const;
  // Its bones, for the skeleton view (empty without a skeleton).
  BoneSegments segmentsOf(const Eigen::VectorXd& frame) const;

  // Latent IK: the joints that can be pinned (label, bone), those of an ASF skeleton.
  struct Effector {
    QString label;
    std::string bone;
  };
  std::vector<Effector> effectors() const;
  bool canPin() const { return solver_ != nullptr; }
  double centimetresPerUnit() const;
  Eigen::Vector3d jointPosition(const std::string& bone, const Eigen::RowVectorXd& point) const;
  // Throws std::invalid_argument for no pins, an unknown bone or no ASF skeleton.
  // stayConfident: keep the answer's variance under the training frames' 95th percentile
  // (confidentLatentIkOptions), meeting the targets less closely where they ask for more.
  LatentIkResult solvePins(const std::vector<AuthoringPin>& pins, const Eigen::RowVectorXd& start,
                           bool stayConfident = false) const;

  // The path's latent points at the data's frame rate (frames x Q); empty with no control
  // points; one control point: one frame.
  Eigen::MatrixXd pathLatents(const AuthoringState& state) const;
  double frameRate() const;
  // A transition from row `fromRow` of training sequence `fromSequence` to row `toRow` of
  // `toSequence` through the confident region (core/authoring/transitions.h), as the path's
  // control points: the route's latent path sampled every `spacing` seconds and at its last
  // frame, timed at the data's frame rate, so that it can be edited like any drawn path.
  // Throws std::invalid_argument for a sequence or row out of range.
  std::vector<LatentControlPoint> transitionControls(int fromSequence, int fromRow, int toSequence,
                                                     int toRow, double spacing = 0.25) const;
  // A blend of two training stretches (PathBlend) as the path's control points, one per frame:
  // the stretches' latent points move from frame to frame (a non-dynamical model's do not
  // even move smoothly), and a path through sparser points would smooth away what the blend
  // keeps of each motion. Throws std::invalid_argument for a sequence or stretch out of range
  // or a blend window outside 0 <= from < to <= 1.
  std::vector<LatentControlPoint> blendControls(const PathBlend& blend) const;
  // A stretch of training sequence `sequence` (`frames` rows from row `first`) as its own
  // latent path: control points on its latent points every `every` frames and at its last,
  // timed at the data's frame rate from 0. Throws std::invalid_argument for a sequence or
  // stretch out of range or every < 1.
  std::vector<LatentControlPoint> sequenceControls(int sequence, int first, int frames,
                                                   int every) const;
  // Decodes the path into a motion (cleanup: core/physics foot skate, ground and limits, for
  // ASF skeletons). Throws std::invalid_argument on an empty path or a cleanup that cannot run.
  AuthoredMotion author(const AuthoringState& state, bool cleanup, const std::string& name) const;

  // The confidence field on the slice (dimX, dimY) through `heldAt` as a grey image (light:
  // confident), row 0 the top of `y`. `xAxis` and `yAxis` receive the slice's extent.
  QImage confidenceImage(int dimX, int dimY, const Eigen::RowVectorXd& heldAt, int grid,
                         GridAxis* xAxis, GridAxis* yAxis) const;

 private:
  // The model's row of row `row` of training sequence `sequence` (throws when out of range).
  int trainingRow(int sequence, int row) const;
  // The training latents of a stretch of a training sequence (throws when out of range).
  Eigen::MatrixXd stretchLatents(int sequence, int first, int frames) const;
  // A sampled latent path (frames x Q at the data's rate) as control points every `spacing` s
  // (at least every frame) and at its last frame.
  std::vector<LatentControlPoint> controlsAlong(const Eigen::MatrixXd& path, double spacing) const;

  GpSnapshot snapshot_;
  std::shared_ptr<const Dataset> dataset_;
  LatentDecoder decoder_;
  std::unique_ptr<LatentIkSolver> solver_;
  Eigen::VectorXd firstFrameBefore_;  // the raw frame before the first training row
};

}  // namespace motionlab
