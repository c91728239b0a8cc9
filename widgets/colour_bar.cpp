// The latent view's colour bar: title, low value, viridis ramp, high value, in one row.
#include "widgets/colour_bar.h"

#include <QFontMetrics>
#include <QLinearGradient>
#include <QPainter>

#include <algorithm>
#include <cmath>

#include "widgets/latent_view.h"

namespace motionlab {

namespace {

constexpr int kGap = 6;
constexpr int kMinimumRamp = 60;
constexpr int kRampSteps = 16;  // gradient stops: the ramp is piecewise linear in RGB anyway

}  // namespace

ColourBar::ColourBar(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  setToolTip(tr("The colour of each latent point: its value on this ramp"));
}

void ColourBar::setQuantity(const QString& name, const QString& unit, double low, double high) {
  name_ = name;
  unit_ = unit;
  low_ = low;
  high_ = high;
  setToolTip(tr("Points are coloured by %1, from %2 (dark purple) to %3 (yellow); grey: no value")
                 .arg(title(), formatValue(low), formatValue(high)));
  update();
}

QString ColourBar::title() const {
  return unit_.isEmpty() ? name_ : tr("%1 (%2)").arg(name_, unit_);
}

QString ColourBar::formatValue(double value) {
  return std::isfinite(value) ? QString::number(value, 'g', 4) : QStringLiteral("–");
}

QColor ColourBar::colourAt(double value) const {
  const double span = high_ - low_;
  return LatentView::timeColour(span > 0.0 ? (value - low_) / span : 0.5);
}

QRect ColourBar::rampRect() const {
  const QFontMetrics metrics(font());
  const int lowWidth = metrics.horizontalAdvance(formatValue(low_));
  const int highWidth = metrics.horizontalAdvance(formatValue(high_));
  const int titleWidth = metrics.horizontalAdvance(title());
  // The ramp takes what the labels leave, at least kMinimumRamp; the title gives way first.
  const int labels = lowWidth + highWidth + 4 * kGap;
  const int titleRoom = std::clamp(width() - labels - kMinimumRamp, 0, titleWidth);
  const int left = titleRoom + (titleRoom > 0 ? kGap : 0) + lowWidth + kGap;
  const int right = width() - highWidth - kGap;
  const int barHeight = std::max(8, metrics.height() - 4);
  return QRect(left, (height() - barHeight) / 2, std::max(1, right - left), barHeight);
}

QSize ColourBar::sizeHint() const {
  const QFontMetrics metrics(font());
  return {metrics.horizontalAdvance(title()) + 4 * kGap + 240, metrics.height() + 6};
}

QSize ColourBar::minimumSizeHint() const {
  const QFontMetrics metrics(font());
  return {kMinimumRamp + 2 * metrics.horizontalAdvance(QStringLiteral("-0.0000")),
          metrics.height() + 6};
}

void ColourBar::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  const QFontMetrics metrics(font());
  const QRect ramp = rampRect();
  const int lowWidth = metrics.horizontalAdvance(formatValue(low_));
  const int titleRoom = ramp.left() - lowWidth - 2 * kGap;
  if (titleRoom > 0)
    painter.drawText(QRect(0, 0, titleRoom, height()), Qt::AlignVCenter | Qt::AlignLeft,
                     metrics.elidedText(title(), Qt::ElideRight, titleRoom));
  painter.drawText(QRect(ramp.left() - kGap - lowWidth, 0, lowWidth, height()),
                   Qt::AlignVCenter | Qt::AlignRight, formatValue(low_));
  QLinearGradient gradient(ramp.topLeft(), ramp.topRight());
  for (int i = 0; i <= kRampSteps; ++i) {
    const double t = static_cast<double>(i) / kRampSteps;
    gradient.setColorAt(t, LatentView::timeColour(t));
  }
  painter.fillRect(ramp, gradient);
  painter.setPen(palette().color(QPalette::Mid));
  painter.drawRect(ramp.adjusted(0, 0, -1, -1));
  painter.setPen(palette().color(QPalette::WindowText));
  painter.drawText(QRect(ramp.right() + kGap, 0, width() - ramp.right() - kGap, height()),
                   Qt::AlignVCenter | Qt::AlignLeft, formatValue(high_));
}

}  // namespace motionlab
