#pragma once
// The latent space of a GP model: the latent means of the training frames as sphere-shaded
// splats (vtkPointGaussianMapper; radius from the posterior variance) joined by one polyline
// per sequence, in three selectable latent dimensions, coloured by sequence, by label
// (walk / jog) or by time (the frame's place in its sequence through a viridis-like ramp). Clicking
// a point emits (sequence, frame). One VTK pipeline lives as long as the view; new data refill its
// arrays. LatentPanel adds the dimension and colour controls and coalesces live snapshots (only the
// newest pending one is drawn).
#include <Eigen/Core>
#include <QWidget>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/motion/cmu35_representation.h"  // RowRange
#include "widgets/vtk_view_widget.h"

#include <QElapsedTimer>

class QCheckBox;
class QComboBox;
class QLabel;
class QTimer;

namespace motionlab {

struct GpSnapshot;

class LatentView : public VtkViewWidget {
  Q_OBJECT

 public:
  // ByTime: frame f of a sequence of n frames gets timeColour(f / (n - 1)); its polyline is
  // neutral grey.
  enum class Colouring { BySequence, ByLabel, ByTime };

  explicit LatentView(QWidget* parent = nullptr);
  ~LatentView() override;

  // means and variances: N x Q (variances may be empty: no variance, smallest spheres);
  // ranges: the rows of each sequence; labels: one per sequence ("walk", "jog" or "").
  // Keeps the camera unless this is the first data, the dimension count changed or
  // `dimensions` (when given: the dimensions to show) differ from the shown ones.
  void setLatent(const Eigen::MatrixXd& means, const Eigen::MatrixXd& variances,
                 std::vector<RowRange> ranges, std::vector<std::string> labels,
                 const std::array<int, 3>* dimensions = nullptr);
  void clear();
  int latentDimensions() const { return static_cast<int>(means_.cols()); }
  int pointCount() const { return static_cast<int>(means_.rows()); }

  // The latent dimensions on the x, y and z axes (0-based, clamped to the model's).
  void setDimensions(const std::array<int, 3>& dimensions);
  const std::array<int, 3>& dimensions() const { return dimensions_; }
  // The three dimensions with the largest weights, largest first (fewer dims repeat the last).
  static std::array<int, 3> largestDimensions(const Eigen::VectorXd& weights);

  void setColouring(Colouring colouring);
  Colouring colouring() const { return colouring_; }
  // A sequence's colour (BySequence / ByLabel; ByTime: the colour of its polyline).
  QColor pointColour(int sequence) const;
  // The colour of one frame's point under the current colouring.
  QColor pointColour(int sequence, int frame) const;
  // The time ramp at t in [0, 1] (clamped): dark purple, blue, teal, green, yellow (viridis).
  static QColor timeColour(double t);
  // What the colours mean under the current colouring, as rich text (swatches and names).
  QString legendHtml() const;

  // Marks one frame (a larger dark sphere); sequence < 0 removes the mark. Moves only the
  // mark: cheap enough for every frame of playback.
  void setSelected(int sequence, int frame);
  // Frames all points, looking down the third axis.
  void resetCamera();
  // Where a frame's point appears, in widget coordinates (for tests and tool tips).
  QPointF displayPosition(int sequence, int frame) const;

 signals:
  void pointPicked(int sequence, int frame);

 protected:
  // The first frame also draws a hidden stand-in scene, so that the GL programs of the points,
  // lines and mark are compiled (llvmpipe: 100-300 ms) before the first model arrives.
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  void rebuildTopology();  // polylines and colours
  void rebuildGeometry();  // positions, radii, caption
  void updateMarker();
  void fillWarmUpScene();
  Eigen::Vector3d position(int row) const;
  int rowOf(int sequence, int frame) const;
  bool pick(const QPointF& widgetPosition);

  struct Scene;
  std::unique_ptr<Scene> scene_;
  Eigen::MatrixXd means_, variances_;
  std::vector<RowRange> ranges_;
  std::vector<std::string> labels_;
  std::array<int, 3> dimensions_{0, 1, 2};
  Colouring colouring_ = Colouring::BySequence;
  int selectedSequence_ = -1, selectedFrame_ = -1;
  bool framed_ = false;
  bool warmedUp_ = false;
  QPointF pressPosition_;
  bool pressed_ = false;
};

// The view with its controls: x / y / z dimension pickers (by default following the three
// largest ARD weights while a model trains) and the colouring.
class LatentPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LatentPanel(QWidget* parent = nullptr);
  LatentView* view() const { return view_; }
  // Shows a GP snapshot (latent means, variances, ARD weights, its data's sequences) now.
  void showSnapshot(const GpSnapshot& snapshot);
  // For live updates: keeps only the newest snapshot and shows it kDelayMs later, at most
  // once per kMinimumIntervalMs, so that a burst of snapshots costs one update of the view
  // and its draw falls in another frame than the dashboard's plots (each frame is a whole
  // window composite: apart, neither stalls the event loop for long).
  void queueSnapshot(const GpSnapshot& snapshot);
  bool hasPendingSnapshot() const { return pending_ != nullptr; }
  // Shows the pending snapshot now, if any.
  void flushPendingSnapshot();
  static constexpr int kMinimumIntervalMs = 100;
  static constexpr int kDelayMs = 50;

 private:
  // The axes to show: the largest ARD weights when following them, else the boxes' choice.
  std::array<int, 3> updateDimensionBoxes(int latentDimensions, const Eigen::VectorXd& weights);
  void applyDimensions();
  void updateLegend();

  LatentView* view_ = nullptr;
  std::array<QComboBox*, 3> axes_{};
  QCheckBox* followArd_ = nullptr;
  QComboBox* colouring_ = nullptr;
  QLabel* info_ = nullptr;
  QLabel* legend_ = nullptr;
  Eigen::VectorXd weights_;
  bool updating_ = false;
  std::shared_ptr<const GpSnapshot> pending_;
  QTimer* pendingTimer_ = nullptr;
  QElapsedTimer sinceShown_;
};

}  // namespace motionlab
