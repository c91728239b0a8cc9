// The 3-D skeleton view: bones, joints, ground grid, planted feet (see skeleton_view.h).
#include "widgets/skeleton_view.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <QMouseEvent>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/motion/skeleton.h"

namespace motionlab {

BoneSegments skeletonSegments(const AsfSkeleton& skeleton,
                              const Eigen::Ref<const Eigen::VectorXd>& frame) {
  const Pose pose = forwardKinematics(skeleton, frame);
  BoneSegments segments;
  segments.reserve(skeleton.bones.size());
  // Entry 0 is the root, entry 1 + b the end of bone b.
  for (std::size_t b = 0; b < skeleton.bones.size(); ++b) {
    const int parent = skeleton.bones[b].parent;
    const Eigen::Vector3d& start = parent < 0 ? pose.positions[0] : pose.positions[parent + 1];
    segments.emplace_back(start, pose.positions[b + 1]);
  }
  return segments;
}

BoneSegments skeletonSegments(const BvhSkeleton& skeleton,
                              const Eigen::Ref<const Eigen::VectorXd>& frame) {
  const Pose pose = forwardKinematics(skeleton, frame);
  BoneSegments segments;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0) segments.emplace_back(pose.positions[parent], pose.positions[j]);
  }
  return segments;
}

namespace {

// 1, 2 or 5 times a power of ten, close to `value`: grid spacings a reader can count.
double niceStep(double value) {
  const double power = std::pow(10.0, std::floor(std::log10(value)));
  const double mantissa = value / power;
  if (mantissa < 1.5) return power;
  if (mantissa < 3.5) return 2.0 * power;
  if (mantissa < 7.5) return 5.0 * power;
  return 10.0 * power;
}

}  // namespace

// One poly data holds every joint (points) and bones (lines) of a skeleton: a tube filter turns
// the lines into bones and a glyph mapper puts a sphere on every point, so a pose costs two
// actors however many bones it has.
namespace {

struct SkeletonActors {
  vtkSmartPointer<vtkPolyData> skeleton = vtkSmartPointer<vtkPolyData>::New();
  vtkSmartPointer<vtkTubeFilter> tubes = vtkSmartPointer<vtkTubeFilter>::New();
  vtkSmartPointer<vtkSphereSource> sphere = vtkSmartPointer<vtkSphereSource>::New();
  vtkSmartPointer<vtkActor> bones = vtkSmartPointer<vtkActor>::New();
  vtkSmartPointer<vtkActor> joints = vtkSmartPointer<vtkActor>::New();

  SkeletonActors(const std::array<double, 3>& boneColour, const std::array<double, 3>& jointColour,
                 double opacity) {
    skeleton->SetPoints(vtkSmartPointer<vtkPoints>::New());
    skeleton->SetLines(vtkSmartPointer<vtkCellArray>::New());
    tubes->SetInputData(skeleton);
    tubes->SetNumberOfSides(12);
    tubes->CappingOn();
    auto boneMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    boneMapper->SetInputConnection(tubes->GetOutputPort());
    bones->SetMapper(boneMapper);
    bones->GetProperty()->SetColor(boneColour[0], boneColour[1], boneColour[2]);
    bones->GetProperty()->SetSpecular(0.3);
    bones->GetProperty()->SetSpecularPower(20.0);
    bones->GetProperty()->SetOpacity(opacity);
    sphere->SetThetaResolution(12);
    sphere->SetPhiResolution(8);
    auto jointMapper = vtkSmartPointer<vtkGlyph3DMapper>::New();
    jointMapper->SetInputData(skeleton);
    jointMapper->SetSourceConnection(sphere->GetOutputPort());
    jointMapper->ScalingOff();
    joints->SetMapper(jointMapper);
    joints->GetProperty()->SetColor(jointColour[0], jointColour[1], jointColour[2]);
    joints->GetProperty()->SetOpacity(opacity);
  }

  // Bones share end points exactly (FK hands the parent's end to every child): merge them
  // so that each joint gets one sphere. `size` sets the tube and sphere radii.
  void show(const BoneSegments& segments, double size, double thickness = 1.0) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    std::map<std::array<double, 3>, vtkIdType> ids;
    auto pointId = [&](const Eigen::Vector3d& p) {
      const std::array<double, 3> key{p.x(), p.y(), p.z()};
      auto found = ids.find(key);
      if (found != ids.end()) return found->second;
      const vtkIdType id = points->InsertNextPoint(key.data());
      ids.emplace(key, id);
      return id;
    };
    for (const BoneSegment& segment : segments) {
      const vtkIdType a = pointId(segment.first);
      const vtkIdType b = pointId(segment.second);
      // Zero-length bones (CMU has a few) would only make the tube filter complain.
      if ((segment.second - segment.first).norm() > 1e-9 * size) {
        const vtkIdType line[2] = {a, b};
        lines->InsertNextCell(2, line);
      }
    }
    skeleton->SetPoints(points);
    skeleton->SetLines(lines);
    skeleton->Modified();
    // Sizes relative to the skeleton, whatever its length unit.
    tubes->SetRadius(0.009 * size * thickness);
    sphere->SetRadius(0.016 * size * thickness);
    bones->SetVisibility(!segments.empty());
    joints->SetVisibility(!segments.empty());
  }
};

}  // namespace

struct SkeletonView::Scene {
  SkeletonActors primary{{0.20, 0.42, 0.72}, {0.93, 0.52, 0.16}, 1.0};
  SkeletonActors overlay{{0.80, 0.15, 0.45}, {0.45, 0.75, 0.20}, 0.75};
  SkeletonActors planted{{kPlantedColour[0], kPlantedColour[1], kPlantedColour[2]},
                         {kPlantedColour[0], kPlantedColour[1], kPlantedColour[2]},
                         1.0};
  vtkSmartPointer<vtkPolyData> grid = vtkSmartPointer<vtkPolyData>::New();
  vtkSmartPointer<vtkActor> gridActor = vtkSmartPointer<vtkActor>::New();
  std::array<double, 6> bounds{};
  bool hasBounds = false;
};

SkeletonView::SkeletonView(QWidget* parent)
    : VtkViewWidget(parent), scene_(std::make_unique<Scene>()) {
  Scene& s = *scene_;
  auto gridMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  gridMapper->SetInputData(s.grid);
  s.gridActor->SetMapper(gridMapper);
  s.gridActor->GetProperty()->SetColor(0.55, 0.57, 0.62);
  s.gridActor->GetProperty()->LightingOff();
  s.gridActor->PickableOff();

  vtkRenderer* view = renderer();
  view->AddActor(s.gridActor);
  view->AddActor(s.primary.bones);
  view->AddActor(s.primary.joints);
  view->AddActor(s.overlay.bones);
  view->AddActor(s.overlay.joints);
  view->AddActor(s.planted.bones);
  view->AddActor(s.planted.joints);
  // A light gradient: dark bones read well on it and a failed render (black) stands out.
  view->GradientBackgroundOn();
  view->SetBackground(0.80, 0.83, 0.87);   // bottom
  view->SetBackground2(0.98, 0.98, 0.99);  // top

  setSegments({});
  s.planted.show({}, 1.0);
}

SkeletonView::~SkeletonView() = default;

void SkeletonView::setSegments(const BoneSegments& segments) { setPose(segments, {}, false); }

void SkeletonView::setPose(const BoneSegments& segments, const BoneSegments& overlay,
                           bool followCamera, const PhysicsMarks& marks) {
  segments_ = segments;
  overlay_ = overlay;
  draggable_.clear();
  if (dragging_ >= static_cast<int>(segments.size())) dragging_ = -1;
  planted_ = marks.planted;
  floorHeight_ = marks.floorHeight;
  Scene& s = *scene_;

  Eigen::Vector3d lower = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d upper = Eigen::Vector3d::Constant(-1e300);
  for (const BoneSegments* list : {&segments, &overlay})
    for (const BoneSegment& segment : *list) {
      lower = lower.cwiseMin(segment.first).cwiseMin(segment.second);
      upper = upper.cwiseMax(segment.first).cwiseMax(segment.second);
    }
  const bool empty = segments.empty() && overlay.empty();
  double size = empty ? 1.0 : std::max((upper - lower).norm(), 1e-6);
  // The bones' and joints' radii follow the pose's size, which changes a little with every
  // pose: kept within 10%, the joint sphere is not rebuilt (and every glyph re-uploaded) on
  // every frame of a drag or of playback.
  if (!empty && poseSize_ > 0.0 && std::abs(size - poseSize_) < 0.1 * poseSize_) size = poseSize_;
  poseSize_ = size;
  s.primary.show(segments, size);
  s.overlay.show(overlay, size);
  // A little thicker than the bones they cover, so that they show on every side.
  s.planted.show(planted_, size, 1.35);

  // The ground: a square grid centred below the skeleton, at the floor when one is known,
  // else under the lowest point.
  auto gridPoints = vtkSmartPointer<vtkPoints>::New();
  auto gridLines = vtkSmartPointer<vtkCellArray>::New();
  if (!empty) {
    const double step = niceStep(size / 8.0);
    const int half = 8;
    const double cx = std::round(0.5 * (lower.x() + upper.x()) / step) * step;
    const double cz = std::round(0.5 * (lower.z() + upper.z()) / step) * step;
    const double y = floorHeight_ ? *floorHeight_ : lower.y();
    for (int i = -half; i <= half; ++i) {
      const double offset = i * step;
      const vtkIdType alongX[2] = {gridPoints->InsertNextPoint(cx - half * step, y, cz + offset),
                                   gridPoints->InsertNextPoint(cx + half * step, y, cz + offset)};
      gridLines->InsertNextCell(2, alongX);
      const vtkIdType alongZ[2] = {gridPoints->InsertNextPoint(cx + offset, y, cz - half * step),
                                   gridPoints->InsertNextPoint(cx + offset, y, cz + half * step)};
      gridLines->InsertNextCell(2, alongZ);
    }
  }
  s.grid->SetPoints(gridPoints);
  s.grid->SetLines(gridLines);
  s.grid->Modified();
  s.gridActor->SetVisibility(!empty);

  if (!empty) {
    const std::array<double, 6> before = s.bounds;
    s.bounds = {lower.x(), upper.x(), lower.y(), upper.y(), lower.z(), upper.z()};
    if (followCamera && s.hasBounds) {
      // Keep the user's angle and zoom; move with the skeleton's centre.
      const Eigen::Vector3d shift(0.5 * (s.bounds[0] + s.bounds[1] - before[0] - before[1]),
                                  0.5 * (s.bounds[2] + s.bounds[3] - before[2] - before[3]),
                                  0.5 * (s.bounds[4] + s.bounds[5] - before[4] - before[5]));
      vtkCamera* camera = renderer()->GetActiveCamera();
      Eigen::Vector3d focal, position;
      camera->GetFocalPoint(focal.data());
      camera->GetPosition(position.data());
      camera->SetFocalPoint((focal + shift).eval().data());
      camera->SetPosition((position + shift).eval().data());
      renderer()->ResetCameraClippingRange();
    } else {
      resetCamera();
    }
    s.hasBounds = true;
  }
  requestRender();
}

void SkeletonView::setDraggableJoints(std::vector<int> segments) {
  draggable_ = std::move(segments);
}

QPointF SkeletonView::displayPosition(const Eigen::Vector3d& world) const {
  vtkRenderer* view = renderer();
  view->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
  view->WorldToDisplay();
  double display[3];
  view->GetDisplayPoint(display);
  const qreal ratio = devicePixelRatioF();
  // VTK's display origin is the bottom-left corner, in device pixels.
  return {display[0] / ratio, height() - display[1] / ratio};
}

Eigen::Vector3d SkeletonView::worldPosition(const QPointF& at,
                                            const Eigen::Vector3d& onPlaneOf) const {
  vtkRenderer* view = renderer();
  view->SetWorldPoint(onPlaneOf.x(), onPlaneOf.y(), onPlaneOf.z(), 1.0);
  view->WorldToDisplay();
  double display[3];
  view->GetDisplayPoint(display);  // its depth is the plane's
  const qreal ratio = devicePixelRatioF();
  view->SetDisplayPoint(at.x() * ratio, (height() - at.y()) * ratio, display[2]);
  view->DisplayToWorld();
  double world[4];
  view->GetWorldPoint(world);
  const double w = std::abs(world[3]) > 1e-300 ? world[3] : 1.0;
  return {world[0] / w, world[1] / w, world[2] / w};
}

void SkeletonView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && !draggable_.empty()) {
    double nearest = kGrabPixels;
    for (int segment : draggable_) {
      if (segment < 0 || segment >= static_cast<int>(segments_.size())) continue;
      const QPointF shown = displayPosition(segments_[static_cast<std::size_t>(segment)].second);
      const double distance =
          std::hypot(shown.x() - event->position().x(), shown.y() - event->position().y());
      if (distance <= nearest) {
        nearest = distance;
        dragging_ = segment;
      }
    }
    if (dragging_ >= 0) {
      event->accept();
      return;  // a joint, not the camera
    }
  }
  VtkViewWidget::mousePressEvent(event);
}

void SkeletonView::mouseMoveEvent(QMouseEvent* event) {
  if (dragging_ < 0) {
    VtkViewWidget::mouseMoveEvent(event);
    return;
  }
  // The joint drawn where the mouse is: its bone's end moves, the rest waits for the pin.
  BoneSegment& bone = segments_[static_cast<std::size_t>(dragging_)];
  bone.second = worldPosition(event->position(), bone.second);
  scene_->primary.show(segments_, poseSize_);
  requestRender();
  event->accept();
}

void SkeletonView::mouseReleaseEvent(QMouseEvent* event) {
  if (dragging_ < 0 || event->button() != Qt::LeftButton) {
    VtkViewWidget::mouseReleaseEvent(event);
    return;
  }
  const int segment = dragging_;
  dragging_ = -1;
  const Eigen::Vector3d world =
      worldPosition(event->position(), segments_[static_cast<std::size_t>(segment)].second);
  event->accept();
  emit jointReleased(segment, world);
}

void SkeletonView::resetCamera() {
  vtkRenderer* view = renderer();
  vtkCamera* camera = view->GetActiveCamera();
  const std::array<double, 6>& b = scene_->bounds;
  const Eigen::Vector3d centre(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
  const Eigen::Vector3d direction = Eigen::Vector3d(0.55, 0.3, 1.0).normalized();
  // Fit the skeleton (not the larger grid) into 80% of the view. VTK's ResetCamera fits a
  // bounding sphere, which leaves a standing figure either small or, zoomed, cut off.
  const double halfHeight = 0.5 * (b[3] - b[2]);
  const double halfWidth = 0.5 * std::hypot(b[1] - b[0], b[5] - b[4]);
  const double aspect = height() > 0 ? std::max(0.2, double(width()) / height()) : 1.0;
  const double halfAngle = 0.5 * camera->GetViewAngle() * 3.14159265358979323846 / 180.0;
  const double fit = std::max({halfHeight, halfWidth / aspect, 1e-6}) / (0.8 * std::tan(halfAngle));
  camera->SetFocalPoint(centre.data());
  camera->SetPosition((centre + (fit + halfWidth) * direction).eval().data());
  camera->SetViewUp(0.0, 1.0, 0.0);
  view->ResetCameraClippingRange();
  requestRender();
}

}  // namespace motionlab
