#pragma once
// The latent-space editor: one 2-D slice of a GP model's latent space, drawn with QPainter
// (no GL: it also runs on the offscreen platform). Behind everything an image (the model's
// confidence field, lvmVisualise's background), then the training latent means as dots, the
// authored path's curve with its numbered control points, and the point being edited (a
// ring). The mouse edits: in Explore mode a press or drag moves the edited point; in Path mode
// a click on empty ground adds a control point; in both a control point can be dragged and a
// right click removes it. The widget only reports what the mouse did, in latent coordinates;
// whoever owns the state decides what changes (and puts it on the undo stack).
#include <QColor>
#include <QImage>
#include <QPixmap>
#include <QPointF>
#include <QString>
#include <QWidget>
#include <vector>

namespace motionlab {

class LatentEditor : public QWidget {
  Q_OBJECT

 public:
  enum class Mode { Explore, Path };
  explicit LatentEditor(QWidget* parent = nullptr);

  // The latent rectangle shown: x in [xLow, xHigh], y in [yLow, yHigh] (y grows upwards).
  void setExtent(double xLow, double xHigh, double yLow, double yHigh);
  void setAxisNames(const QString& x, const QString& y);
  // Row 0 of the image is the top of the slice (yHigh); it is stretched over the extent.
  void setBackground(const QImage& image);
  const QImage& background() const { return background_; }
  // Training latent means (slice coordinates) and the sequence of each (for its colour).
  void setTrainingPoints(std::vector<QPointF> points, std::vector<int> sequences);
  void setControlPoints(std::vector<QPointF> points);
  void setPathCurve(std::vector<QPointF> curve);
  void setEditedPoint(const QPointF& point, bool visible = true);
  void setSelectedControlPoint(int index);
  void setMode(Mode mode);
  Mode mode() const { return mode_; }
  void clear();

  // Slice coordinates <-> widget coordinates (for tests and tool tips).
  QPointF toWidget(const QPointF& latent) const;
  QPointF toLatent(const QPointF& widget) const;
  // The control point within kPickRadius pixels of a widget position, or -1.
  int controlPointAt(const QPointF& widget) const;
  static constexpr double kPickRadius = 9.0;

  QSize sizeHint() const override { return {360, 300}; }
  QSize minimumSizeHint() const override { return {140, 110}; }

 signals:
  // finished: the mouse was released (the end of a drag: one undoable edit).
  void editedPointMoved(const QPointF& latent, bool finished);
  void controlPointMoved(int index, const QPointF& latent, bool finished);
  void controlPointAdded(const QPointF& latent);
  void controlPointRemoved(int index);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  QRectF plotRect() const;
  // The smaller font of the control points' numbers.
  QFont labelFont() const;
  // The widget area a control point (with its number) or the edited point's ring covers.
  QRectF controlPointRect(const QPointF& latent, std::size_t index) const;
  QRectF editedPointRect(const QPointF& latent) const;
  // The background and the training points, drawn once per change of them or of the size:
  // a drag repaints only the path and the points on top.
  void paintLayer();
  enum class Drag { None, EditedPoint, ControlPoint };
  QPixmap layer_;
  bool layerValid_ = false;

  double xLow_ = -1, xHigh_ = 1, yLow_ = -1, yHigh_ = 1;
  QString xName_, yName_;
  QImage background_;
  std::vector<QPointF> training_;
  std::vector<int> trainingSequence_;
  std::vector<QPointF> controls_;
  std::vector<QPointF> curve_;
  QPointF edited_;
  bool editedVisible_ = false;
  int selected_ = -1;
  Mode mode_ = Mode::Explore;
  Drag drag_ = Drag::None;
  int dragIndex_ = -1;
};

}  // namespace motionlab
