// The five video panels and the heat map's scale bar (video_panels.h).
#include "widgets/video_panels.h"

#include <QGridLayout>
#include <QLabel>
#include <QPainter>
#include <QPalette>
#include <algorithm>
#include <cmath>

#include "widgets/elided_label.h"
#include "widgets/video_image.h"

namespace motionlab {

VideoFramePanel::VideoFramePanel(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void VideoFramePanel::setImage(const QImage& image, const QString& placeholder) {
  image_ = image;
  placeholder_ = placeholder;
  setToolTip(image.isNull() ? placeholder : QString());
  update();
}

QSize VideoFramePanel::sizeHint() const { return {160, 160}; }
QSize VideoFramePanel::minimumSizeHint() const { return {48, 48}; }

QRect VideoFramePanel::imageRect() const {
  if (image_.isNull()) return {};
  // The largest whole multiple of the frame that fits (pixels stay square and sharp), or a
  // fraction of it for frames larger than the panel.
  const double fit = std::min(static_cast<double>(width()) / image_.width(),
                              static_cast<double>(height()) / image_.height());
  const double zoom = fit >= 1.0 ? std::floor(fit) : fit;
  const int w = std::max(1, static_cast<int>(image_.width() * zoom));
  const int h = std::max(1, static_cast<int>(image_.height() * zoom));
  return {(width() - w) / 2, (height() - h) / 2, w, h};
}

void VideoFramePanel::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().color(QPalette::Mid));
  if (image_.isNull()) {
    painter.setPen(palette().color(QPalette::Text));
    painter.drawText(rect().adjusted(4, 4, -4, -4), Qt::AlignCenter | Qt::TextWordWrap,
                     placeholder_);
    return;
  }
  painter.setRenderHint(QPainter::SmoothPixmapTransform, false);  // nearest neighbour
  painter.drawImage(imageRect(), image_);
}

ErrorScaleBar::ErrorScaleBar(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Fixed, QSizePolicy::Expanding);
  setToolTip(tr("Absolute error in grey levels (0-255)"));
}

void ErrorScaleBar::setScale(double scale) {
  scale_ = scale > 0 ? scale : 1.0;
  update();
}

QSize ErrorScaleBar::sizeHint() const {
  return {fontMetrics().horizontalAdvance(QStringLiteral("000")) + 22, 160};
}
QSize ErrorScaleBar::minimumSizeHint() const { return {sizeHint().width(), 48}; }

void ErrorScaleBar::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  const int text = fontMetrics().height();
  const QRect ramp(2, text / 2, 10, std::max(2, height() - text));
  for (int y = 0; y < ramp.height(); ++y) {
    const double value = scale_ * (1.0 - static_cast<double>(y) / std::max(1, ramp.height() - 1));
    painter.fillRect(ramp.left(), ramp.top() + y, ramp.width(), 1,
                     errorHeatMapColour(value, scale_));
  }
  painter.setPen(palette().color(QPalette::WindowText));
  const int x = ramp.right() + 4;
  painter.drawText(QRect(x, 0, width() - x, text), Qt::AlignLeft | Qt::AlignVCenter,
                   QString::number(scale_, 'g', 3));
  painter.drawText(QRect(x, height() - text, width() - x, text), Qt::AlignLeft | Qt::AlignVCenter,
                   QStringLiteral("0"));
}

VideoPanels::VideoPanels(QWidget* parent) : QWidget(parent) {
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(0, 0, 0, 0);
  grid->setHorizontalSpacing(4);
  grid->setVerticalSpacing(2);
  const char* names[PanelCount] = {"Original", "Observed", "VGPDS", "Nearest neighbour",
                                   "Absolute error"};
  for (int p = 0; p < PanelCount; ++p) {
    auto* title = new ElidedLabel;  // a long title ends in "…" rather than widen the dock
    title->setFullText(tr(names[p]));
    title->setAlignment(Qt::AlignCenter);
    titles_[static_cast<std::size_t>(p)] = title;
    panels_[static_cast<std::size_t>(p)] = new VideoFramePanel;
    grid->addWidget(titles_[static_cast<std::size_t>(p)], 0, p);
    grid->addWidget(panels_[static_cast<std::size_t>(p)], 1, p);
    grid->setColumnStretch(p, 1);
  }
  scaleBar_ = new ErrorScaleBar;
  grid->addWidget(scaleBar_, 1, PanelCount);
  grid->setRowStretch(1, 1);
}

void VideoPanels::setTitle(Panel which, const QString& title) {
  titles_[which]->setFullText(title);
}

QString VideoPanels::title(Panel which) const { return titles_[which]->fullText(); }

}  // namespace motionlab
