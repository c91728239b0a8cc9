#pragma once
// The latent space of a GP model: the latent means of the training frames as sphere-shaded
// splats (vtkPointGaussianMapper; radius from the posterior variance) joined by one polyline
// per sequence, in three selectable latent dimensions, coloured by sequence, by label
// (walk / jog), by time (the frame's place in its sequence through a viridis-like ramp), by a
// value per point (a channel, a speed, the gait phase, the predictive variance: the same ramp
// between a low and a high value) or by a category per point (Okabe-Ito). Clicking a point
// emits (sequence, frame). One VTK pipeline lives as long as the view; new data refill its
// arrays. LatentPanel (latent_panel.cpp) adds the dimension, model and colour controls, the
// caption saying which model and data set it shows, the colour bar or legend, and coalesces
// live snapshots (only the newest pending one is drawn).
#include <Eigen/Core>
#include <QImage>
#include <QStringList>
#include <QWidget>
#include <array>
#include <functional>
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

struct Dataset;
struct GpSnapshot;
struct PointQuantity;
struct TrainingData;
class ColourBar;
class ElidedLabel;
class LatentModelList;

class LatentView : public VtkViewWidget {
  Q_OBJECT

 public:
  // ByTime: frame f of a sequence of n frames gets timeColour(f / (n - 1)); its polyline is
  // neutral grey. ByValue: point r gets timeColour((v_r - low) / (high - low)), grey where v_r
  // is NaN. ByCategory: point r gets categoryColour(c_r), grey where c_r < 0.
  enum class Colouring { BySequence, ByLabel, ByTime, ByValue, ByCategory };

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
  // The colour of category c (the Okabe-Ito hues, lighter / darker beyond the seventh).
  static QColor categoryColour(int category);
  static QColor noValueColour() { return QColor(170, 170, 170); }
  // One value per latent point (the rows of setLatent) and the range the ramp spans; switches
  // to ByValue. Values of another length than the points count as missing (grey).
  void setPointValues(const Eigen::VectorXd& values, double low, double high);
  // One category per latent point (-1: none) and the categories' names; switches to
  // ByCategory.
  void setPointCategories(std::vector<int> categories, std::vector<QString> names);
  const Eigen::VectorXd& pointValues() const { return values_; }
  double valueLow() const { return valueLow_; }
  double valueHigh() const { return valueHigh_; }
  // What the colours mean under the current colouring, as rich text (swatches and names);
  // empty under ByValue (the panel's colour bar says it).
  QString legendHtml() const;

  // The first line of the caption in the view's corner: which model and data set it shows
  // (constant during a run: a new caption is a new texture). The second line names the axes.
  void setTitle(const QString& title);
  QString title() const { return title_; }
  // The caption (both lines), before it is wrapped to the view's width to be drawn.
  QString captionText() const;
  // `text` with each line broken at spaces into lines of at most `maxChars` characters (a
  // word longer than that keeps a line of its own).
  static QString wrapLines(const QString& text, int maxChars);

  // Marks one frame (a larger dark sphere); sequence < 0 removes the mark. Moves only the
  // mark: cheap enough for every frame of playback.
  void setSelected(int sequence, int frame);
  int selectedSequence() const { return selectedSequence_; }
  int selectedFrame() const { return selectedFrame_; }
  // Frames all points, looking down the third axis.
  void resetCamera();
  // The model's confidence (confidence_image.h) on the plane of the first two axes at
  // `height` on the third, over [x0, x1] x [y0, y1]: `image` (row 0 at y1) drawn half
  // translucent among the points. A null image removes it. (Translucency costs VTK's
  // translucent pass on every frame, so the slice is off unless asked for.)
  void setConfidenceSlice(const QImage& image, double x0, double x1, double y0, double y1,
                          double height);
  bool hasConfidenceSlice() const;
  // The slice's corners (x0, x1, y0, y1, height) as last set.
  std::array<double, 5> confidenceSliceExtent() const { return sliceExtent_; }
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
  void resizeGL(int width, int height) override;

 private:
  void updateCaption();    // the caption wrapped to the view's current width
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
  QString title_;
  Eigen::VectorXd values_;
  double valueLow_ = 0.0, valueHigh_ = 1.0;
  std::vector<int> categories_;
  std::vector<QString> categoryNames_;
  int selectedSequence_ = -1, selectedFrame_ = -1;
  std::array<double, 5> sliceExtent_{};
  bool framed_ = false;
  bool warmedUp_ = false;
  QPointF pressPosition_;
  bool pressed_ = false;
};

// The view with its controls: which model it shows (when given a model list), a caption
// naming the model and its data set, x / y / z dimension pickers (by default following the
// three largest ARD weights while a model trains), "Colour by" (sequence, label, time, a
// channel, speed, gait phase, support, predictive variance) with a colour bar for ramps and a
// legend for categories.
class LatentPanel : public QWidget {
  Q_OBJECT

 public:
  // The "Colour by" choices, in the combo box's order.
  enum class ColourBy {
    Sequence,
    Label,
    Time,
    Channel,
    Speed,
    GaitPhase,
    Support,
    PredictiveVariance
  };
  using DatasetLookup = std::function<std::shared_ptr<const Dataset>(const TrainingData&)>;

  explicit LatentPanel(QWidget* parent = nullptr);
  ~LatentPanel() override;
  LatentView* view() const { return view_; }
  // Finds the open data set a model was trained on (for channels, speed and gait phase);
  // without one those colourings say that the data are not open.
  void setDatasetLookup(DatasetLookup lookup);
  // Adds the model picker: the list's latest model (followed live) or one of its kept models.
  void setModelList(LatentModelList* models);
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

  void setColourBy(ColourBy colourBy);
  ColourBy colourBy() const;
  // The choices by name ("gait phase", as the combo box lists them); false for an unknown one.
  bool setColourByName(const QString& name);
  static QStringList colourByNames();
  // The data-set channel shown under ColourBy::Channel.
  void setColourChannel(int channel);
  // The training data of the model shown (null before one is shown): what a picked point's
  // (sequence, row) refer to.
  std::shared_ptr<const TrainingData> shownData() const;
  // "VGPDS Q 9 on cmu35": which model and data set the view shows (its caption's first line).
  QString caption() const;
  // "iteration 40 of 300, noise precision 12.5": the fit's state, under the view.
  QString fitState() const;
  const ColourBar* colourBar() const { return colourBar_; }
  // The quantity the points are coloured by (ColourBy::Channel and after), as last computed.
  const PointQuantity& quantity() const { return *quantity_; }

 private:
  // The axes to show: the largest ARD weights when following them, else the boxes' choice.
  std::array<int, 3> updateDimensionBoxes(int latentDimensions, const Eigen::VectorXd& weights);
  void applyDimensions();
  // The confidence slice of the model shown, on its first two shown dimensions at the
  // latent points' centre; computed on the thread pool when asked for, removed when not.
  void updateConfidenceSlice();
  void applyColouring();
  void updateLegend();
  void updateChannelChoices();
  void updateModelChoices();
  void showChosenModel();
  std::shared_ptr<const Dataset> currentDataset() const;

  LatentView* view_ = nullptr;
  std::array<QComboBox*, 3> axes_{};
  QCheckBox* followArd_ = nullptr;
  QCheckBox* slice_ = nullptr;  // the confidence slice in the view (confidence_image.h)
  int sliceGeneration_ = 0;     // a newer request makes an older one's result stale
  QComboBox* colouring_ = nullptr;
  QComboBox* channel_ = nullptr;
  QComboBox* modelBox_ = nullptr;
  QWidget* modelRow_ = nullptr;
  ColourBar* colourBar_ = nullptr;
  ElidedLabel* info_ = nullptr;
  QLabel* legend_ = nullptr;
  Eigen::VectorXd weights_;
  bool updating_ = false;
  std::shared_ptr<const GpSnapshot> shown_;
  std::shared_ptr<const GpSnapshot> pending_;
  QTimer* pendingTimer_ = nullptr;
  QElapsedTimer sinceShown_;
  DatasetLookup datasetLookup_;
  LatentModelList* models_ = nullptr;
  const Dataset* channelsOf_ = nullptr;  // the data set whose channels the channel box lists
  std::unique_ptr<PointQuantity> quantity_;
  // What quantity_ was computed from: recomputed only when one of these changes.
  struct QuantityKey {
    int colourBy = -1, channel = -1;
    const void *data = nullptr, *dataset = nullptr, *model = nullptr;
    bool operator==(const QuantityKey& o) const {
      return colourBy == o.colourBy && channel == o.channel && data == o.data &&
             dataset == o.dataset && model == o.model;
    }
  };
  QuantityKey quantityKey_;
};

}  // namespace motionlab
