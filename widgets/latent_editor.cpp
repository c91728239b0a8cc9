// The latent-space editor (latent_editor.h): drawing and mouse handling only.
#include "widgets/latent_editor.h"

#include <QFontMetricsF>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <array>
#include <cmath>

namespace motionlab {

namespace {

// Okabe-Ito (as the latent view), black left out: the edited point is near-black.
const std::array<QColor, 7> kSequenceColours = {
    QColor(0, 114, 178),   QColor(230, 159, 0),  QColor(0, 158, 115), QColor(213, 94, 0),
    QColor(204, 121, 167), QColor(86, 180, 233), QColor(240, 228, 66)};
const QColor kPathColour(200, 30, 60);

}  // namespace

LatentEditor::LatentEditor(QWidget* parent) : QWidget(parent) {
  setMouseTracking(false);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setCursor(Qt::CrossCursor);
}

void LatentEditor::setExtent(double xLow, double xHigh, double yLow, double yHigh) {
  xHigh = xHigh > xLow ? xHigh : xLow + 1.0;
  yHigh = yHigh > yLow ? yHigh : yLow + 1.0;
  if (xLow == xLow_ && xHigh == xHigh_ && yLow == yLow_ && yHigh == yHigh_) return;
  xLow_ = xLow;
  xHigh_ = xHigh;
  yLow_ = yLow;
  yHigh_ = yHigh;
  layerValid_ = false;
  update();
}

void LatentEditor::setAxisNames(const QString& x, const QString& y) {
  if (x == xName_ && y == yName_) return;
  xName_ = x;
  yName_ = y;
  layerValid_ = false;
  update();
}

void LatentEditor::setBackground(const QImage& image) {
  background_ = image;
  layerValid_ = false;
  update();
}

void LatentEditor::setTrainingPoints(std::vector<QPointF> points, std::vector<int> sequences) {
  sequences.resize(points.size(), 0);
  // The panel hands them over again with every refresh: the layer is redrawn only when they
  // change (2,600 dots on every step of a drag cost more than the drag).
  if (points == training_ && sequences == trainingSequence_) return;
  training_ = std::move(points);
  trainingSequence_ = std::move(sequences);
  layerValid_ = false;
  update();
}

// A drag moves one point (and the stretch of curve around it): only the widget area that
// changed is repainted, so the window composes a few hundred pixels of the editor per step
// instead of all of it.

QFont LatentEditor::labelFont() const {
  QFont small = font();
  small.setPointSizeF(std::max(6.0, font().pointSizeF() * 0.8));
  return small;
}

QRectF LatentEditor::controlPointRect(const QPointF& latent, std::size_t index) const {
  const QFontMetricsF metrics(labelFont());
  const QPointF p = toWidget(latent);
  const QRectF label(
      p + QPointF(7, -7 - metrics.ascent()),
      QSizeF(metrics.horizontalAdvance(QString::number(index + 1)) + 2, metrics.height() + 2));
  return QRectF(p - QPointF(8, 8), QSizeF(16, 16)).united(label);
}

QRectF LatentEditor::editedPointRect(const QPointF& latent) const {
  const QPointF p = toWidget(latent);
  return QRectF(p - QPointF(13, 13), QSizeF(26, 26));
}

void LatentEditor::setControlPoints(std::vector<QPointF> points) {
  if (points.size() == controls_.size()) {
    QRectF changed;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i] != controls_[i])
        changed |= controlPointRect(controls_[i], i) | controlPointRect(points[i], i);
    controls_ = std::move(points);
    if (!changed.isNull()) update(changed.toAlignedRect());
    return;
  }
  controls_ = std::move(points);
  if (selected_ >= static_cast<int>(controls_.size())) selected_ = -1;
  update();
}

void LatentEditor::setPathCurve(std::vector<QPointF> curve) {
  if (curve.size() == curve_.size() && !curve.empty()) {
    std::size_t first = curve.size(), last = 0;
    for (std::size_t i = 0; i < curve.size(); ++i)
      if (curve[i] != curve_[i]) {
        first = std::min(first, i);
        last = i;
      }
    if (first == curve.size()) return;  // the same curve
    // The segments on either side of a moved sample change with it.
    const std::size_t from = first > 0 ? first - 1 : 0;
    const std::size_t to = std::min(curve.size() - 1, last + 1);
    QRectF changed;
    for (std::size_t i = from; i <= to; ++i) {
      const QPointF a = toWidget(curve_[i]), b = toWidget(curve[i]);
      changed |= QRectF(a - QPointF(3, 3), QSizeF(6, 6)) | QRectF(b - QPointF(3, 3), QSizeF(6, 6));
    }
    curve_ = std::move(curve);
    update(changed.toAlignedRect());
    return;
  }
  curve_ = std::move(curve);
  update();
}

void LatentEditor::setEditedPoint(const QPointF& point, bool visible) {
  if (visible == editedVisible_ && point == edited_) return;
  if (visible && editedVisible_) {
    update((editedPointRect(edited_) | editedPointRect(point)).toAlignedRect());
  } else {
    update();
  }
  edited_ = point;
  editedVisible_ = visible;
}

void LatentEditor::setSelectedControlPoint(int index) {
  if (index == selected_) return;
  selected_ = index;
  update();
}

void LatentEditor::setMode(Mode mode) {
  mode_ = mode;
  update();
}

void LatentEditor::clear() {
  background_ = QImage();
  training_.clear();
  trainingSequence_.clear();
  controls_.clear();
  curve_.clear();
  editedVisible_ = false;
  selected_ = -1;
  layerValid_ = false;
  update();
}

QRectF LatentEditor::plotRect() const {
  // Room on the left and at the bottom for the axis names.
  const int text = fontMetrics().height();
  return QRectF(text + 6, 4, std::max(10, width() - text - 10), std::max(10, height() - text - 12));
}

QPointF LatentEditor::toWidget(const QPointF& latent) const {
  const QRectF r = plotRect();
  return {r.left() + (latent.x() - xLow_) / (xHigh_ - xLow_) * r.width(),
          r.bottom() - (latent.y() - yLow_) / (yHigh_ - yLow_) * r.height()};
}

QPointF LatentEditor::toLatent(const QPointF& widget) const {
  const QRectF r = plotRect();
  return {xLow_ + (widget.x() - r.left()) / r.width() * (xHigh_ - xLow_),
          yLow_ + (r.bottom() - widget.y()) / r.height() * (yHigh_ - yLow_)};
}

int LatentEditor::controlPointAt(const QPointF& widget) const {
  int best = -1;
  double bestDistance = kPickRadius;
  for (std::size_t i = 0; i < controls_.size(); ++i) {
    const QPointF d = toWidget(controls_[i]) - widget;
    const double distance = std::hypot(d.x(), d.y());
    if (distance <= bestDistance) {
      bestDistance = distance;
      best = static_cast<int>(i);
    }
  }
  return best;
}

void LatentEditor::paintLayer() {
  const qreal ratio = devicePixelRatioF();
  layer_ = QPixmap(size() * ratio);
  layer_.setDevicePixelRatio(ratio);
  QPainter painter(&layer_);
  painter.fillRect(rect(), palette().window());
  const QRectF r = plotRect();
  if (!background_.isNull())
    painter.drawImage(r, background_);
  else
    painter.fillRect(r, QColor(235, 237, 240));
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setPen(Qt::NoPen);
  for (std::size_t i = 0; i < training_.size(); ++i) {
    painter.setBrush(kSequenceColours[static_cast<std::size_t>(std::max(0, trainingSequence_[i])) %
                                      kSequenceColours.size()]);
    painter.drawEllipse(toWidget(training_[i]), 2.2, 2.2);
  }
  layerValid_ = true;
}

void LatentEditor::paintEvent(QPaintEvent*) {
  if (!layerValid_ || layer_.size() != size() * devicePixelRatioF()) paintLayer();
  QPainter painter(this);
  painter.drawPixmap(0, 0, layer_);
  const QRectF r = plotRect();
  painter.setRenderHint(QPainter::Antialiasing);

  if (curve_.size() > 1) {
    QPainterPath line;
    line.moveTo(toWidget(curve_.front()));
    for (std::size_t i = 1; i < curve_.size(); ++i) line.lineTo(toWidget(curve_[i]));
    painter.setBrush(Qt::NoBrush);
    painter.setPen(QPen(kPathColour, 2.0));
    painter.drawPath(line);
  }
  painter.setFont(labelFont());
  for (std::size_t i = 0; i < controls_.size(); ++i) {
    const QPointF p = toWidget(controls_[i]);
    const bool selected = static_cast<int>(i) == selected_;
    painter.setPen(QPen(Qt::white, 1.5));
    painter.setBrush(selected ? QColor(20, 20, 20) : kPathColour);
    painter.drawEllipse(p, 6.0, 6.0);
    painter.setPen(Qt::black);
    painter.drawText(p + QPointF(7, -7), QString::number(i + 1));
  }
  if (editedVisible_) {
    const QPointF p = toWidget(edited_);
    painter.setBrush(Qt::NoBrush);
    painter.setPen(QPen(Qt::white, 4.0));
    painter.drawEllipse(p, 7.0, 7.0);
    painter.setPen(QPen(QColor(20, 20, 20), 2.0));
    painter.drawEllipse(p, 7.0, 7.0);
    painter.drawLine(p - QPointF(11, 0), p - QPointF(4, 0));
    painter.drawLine(p + QPointF(4, 0), p + QPointF(11, 0));
  }

  painter.setFont(font());
  painter.setPen(palette().windowText().color());
  painter.setBrush(Qt::NoBrush);
  painter.drawRect(r);
  painter.drawText(QRectF(r.left(), r.bottom() + 2, r.width(), fontMetrics().height() + 4),
                   Qt::AlignHCenter | Qt::AlignTop, xName_);
  painter.save();
  painter.translate(2, r.center().y());
  painter.rotate(-90);
  painter.drawText(QRectF(-r.height() / 2, 0, r.height(), fontMetrics().height() + 2),
                   Qt::AlignHCenter | Qt::AlignTop, yName_);
  painter.restore();
}

void LatentEditor::mousePressEvent(QMouseEvent* event) {
  const QPointF at = event->position();
  const int hit = controlPointAt(at);
  if (event->button() == Qt::RightButton) {
    if (hit >= 0) emit controlPointRemoved(hit);
    return;
  }
  if (event->button() != Qt::LeftButton) return;
  if (hit >= 0) {
    drag_ = Drag::ControlPoint;
    dragIndex_ = hit;
    setSelectedControlPoint(hit);
  } else if (mode_ == Mode::Explore) {
    drag_ = Drag::EditedPoint;
    emit editedPointMoved(toLatent(at), false);
  } else {
    emit controlPointAdded(toLatent(at));
  }
}

void LatentEditor::mouseMoveEvent(QMouseEvent* event) {
  const QPointF latent = toLatent(event->position());
  if (drag_ == Drag::EditedPoint) emit editedPointMoved(latent, false);
  if (drag_ == Drag::ControlPoint) emit controlPointMoved(dragIndex_, latent, false);
}

void LatentEditor::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  const QPointF latent = toLatent(event->position());
  const Drag drag = drag_;
  drag_ = Drag::None;
  if (drag == Drag::EditedPoint) emit editedPointMoved(latent, true);
  if (drag == Drag::ControlPoint) emit controlPointMoved(dragIndex_, latent, true);
}

}  // namespace motionlab
