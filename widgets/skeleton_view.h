#pragma once
// A 3-D view of one skeleton pose: bones as tubes, joints as spheres, on a ground grid.
#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "widgets/vtk_view_widget.h"

namespace motionlab {

struct AsfSkeleton;
struct BvhSkeleton;

// A bone drawn from its start (the parent's end) to its end.
using BoneSegment = std::pair<Eigen::Vector3d, Eigen::Vector3d>;
using BoneSegments = std::vector<BoneSegment>;

// The bones of `skeleton` posed by one frame of raw channel values (rotations in degrees),
// through the core's forward kinematics. Throws std::invalid_argument on a wrong length.
BoneSegments skeletonSegments(const AsfSkeleton& skeleton,
                              const Eigen::Ref<const Eigen::VectorXd>& frame);
BoneSegments skeletonSegments(const BvhSkeleton& skeleton,
                              const Eigen::Ref<const Eigen::VectorXd>& frame);

class SkeletonView : public VtkViewWidget {
  Q_OBJECT

 public:
  explicit SkeletonView(QWidget* parent = nullptr);
  ~SkeletonView() override;

  // Shows these bones (Y up, as in CMU ASF) and frames them; an empty list clears the view.
  void setSegments(const BoneSegments& segments);
  const BoneSegments& segments() const { return segments_; }
  // Shows a pose and, unless `overlay` is empty, a second skeleton in another colour (a
  // model's reconstruction or generation). With followCamera the camera keeps its angle and
  // zoom and moves with the skeleton (playback); otherwise it frames the pose.
  void setPose(const BoneSegments& segments, const BoneSegments& overlay, bool followCamera);
  const BoneSegments& overlaySegments() const { return overlay_; }
  // Looks at the skeleton from the front-right, slightly above, Y up.
  void resetCamera();

 private:
  struct Scene;
  std::unique_ptr<Scene> scene_;
  BoneSegments segments_;
  BoneSegments overlay_;
};

}  // namespace motionlab
