#pragma once
// A 3-D view of one skeleton pose: bones as tubes, joints as spheres, on a ground grid.
#include <Eigen/Core>
#include <QPointF>
#include <memory>
#include <optional>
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
  // The physics display drawn with a pose (issue 16): the bones of the planted feet, drawn over
  // it in the planted colour and a little thicker, and the floor's height (Y, skeleton units)
  // where the grid goes instead of under the pose's lowest point. A pose shown without marks
  // has neither, so no mark outlives the pose it belongs to.
  struct PhysicsMarks {
    BoneSegments planted;
    std::optional<double> floorHeight;
  };
  void setPose(const BoneSegments& segments, const BoneSegments& overlay, bool followCamera,
               const PhysicsMarks& marks = {});
  const BoneSegments& overlaySegments() const { return overlay_; }
  // Looks at the skeleton from the front-right, slightly above, Y up.
  void resetCamera();
  // Joint dragging (authoring's pins on the skeleton): the ends of these segments can be
  // grabbed. A left press within kGrabPixels of one starts a drag instead of turning the
  // camera; the joint follows the mouse on the plane through it that faces the camera, and
  // the release emits jointReleased with where it was left. setPose clears the list (it
  // belongs to the pose it was set for).
  void setDraggableJoints(std::vector<int> segments);
  const std::vector<int>& draggableJoints() const { return draggable_; }
  static constexpr double kGrabPixels = 12.0;
  // Where a world point is drawn, in widget coordinates; and the world point under a widget
  // position on the plane facing the camera through `onPlaneOf` (for dragging and tests).
  QPointF displayPosition(const Eigen::Vector3d& world) const;
  Eigen::Vector3d worldPosition(const QPointF& at, const Eigen::Vector3d& onPlaneOf) const;

  // The planted colour (Okabe-Ito bluish green), for legends and tests.
  static constexpr double kPlantedColour[3] = {0.0, 158.0 / 255.0, 115.0 / 255.0};
  // The planted bones drawn with the last pose and the floor it stood on.
  const BoneSegments& plantedFeet() const { return planted_; }
  std::optional<double> floorHeight() const { return floorHeight_; }

 signals:
  void jointReleased(int segment, const Eigen::Vector3d& world);

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  struct Scene;
  std::unique_ptr<Scene> scene_;
  BoneSegments segments_;
  BoneSegments overlay_;
  BoneSegments planted_;
  std::optional<double> floorHeight_;
  std::vector<int> draggable_;
  int dragging_ = -1;      // the segment whose end is being dragged, -1 when none
  double poseSize_ = 1.0;  // the shown pose's extent (bone and joint radii follow it)
};

}  // namespace motionlab
