#pragma once
// The latent space of a GP model: the latent means of the training frames as spheres (radius
// from the posterior variance) joined by one polyline per sequence, in three selectable
// latent dimensions, coloured by sequence or by label (walk / jog). Clicking a point emits
// (sequence, frame). LatentPanel adds the dimension and colour controls.
#include <Eigen/Core>
#include <QWidget>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/cmu35_representation.h"  // RowRange
#include "widgets/vtk_view_widget.h"

class QCheckBox;
class QComboBox;
class QLabel;

namespace motionlab {

struct GpSnapshot;

class LatentView : public VtkViewWidget {
  Q_OBJECT

 public:
  enum class Colouring { BySequence, ByLabel };

  explicit LatentView(QWidget* parent = nullptr);
  ~LatentView() override;

  // means and variances: N x Q (variances may be empty: no variance, smallest spheres);
  // ranges: the rows of each sequence; labels: one per sequence ("walk", "jog" or "").
  // Keeps the camera unless this is the first data or the dimension count changed.
  void setLatent(const Eigen::MatrixXd& means, const Eigen::MatrixXd& variances,
                 std::vector<RowRange> ranges, std::vector<std::string> labels);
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
  QColor pointColour(int sequence) const;

  // Marks one frame (a larger dark sphere); sequence < 0 removes the mark.
  void setSelected(int sequence, int frame);
  // Frames all points, looking down the third axis.
  void resetCamera();
  // Where a frame's point appears, in widget coordinates (for tests and tool tips).
  QPointF displayPosition(int sequence, int frame) const;

 signals:
  void pointPicked(int sequence, int frame);

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  void rebuild();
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
  // Shows a GP snapshot (latent means, variances, ARD weights, its data's sequences).
  void showSnapshot(const GpSnapshot& snapshot);

 private:
  void updateDimensionBoxes(int latentDimensions, const Eigen::VectorXd& weights);
  void applyDimensions();

  LatentView* view_ = nullptr;
  std::array<QComboBox*, 3> axes_{};
  QCheckBox* followArd_ = nullptr;
  QComboBox* colouring_ = nullptr;
  QLabel* info_ = nullptr;
  Eigen::VectorXd weights_;
  bool updating_ = false;
};

}  // namespace motionlab
