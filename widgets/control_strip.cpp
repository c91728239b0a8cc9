// ControlStrip (control_strip.h): a horizontally scrolling strip of controls whose height
// follows its content and whether the scroll bar is needed.
#include "widgets/control_strip.h"

#include <QEvent>
#include <QResizeEvent>
#include <QScrollBar>
#include <algorithm>

namespace motionlab {

ControlStrip::ControlStrip(QWidget* content, QWidget* parent) : QScrollArea(parent) {
  setWidget(content);
  setWidgetResizable(true);
  setFrameShape(QFrame::NoFrame);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
  // The content's own size changes (a row shown or hidden) change the strip's height.
  content->installEventFilter(this);
}

bool ControlStrip::needsScrollBar(int width) const {
  return widget() != nullptr && width < widget()->minimumSizeHint().width();
}

QSize ControlStrip::sizeHint() const {
  if (!widget()) return QScrollArea::sizeHint();
  const QSize content = widget()->sizeHint();
  const int bar = needsScrollBar(width()) ? horizontalScrollBar()->sizeHint().height() : 0;
  return {content.width(), widget()->minimumSizeHint().height() + bar};
}

QSize ControlStrip::minimumSizeHint() const {
  const QSize hint = sizeHint();
  return {std::min(kMinimumWidth, hint.width()), hint.height()};
}

void ControlStrip::resizeEvent(QResizeEvent* event) {
  QScrollArea::resizeEvent(event);
  const bool shown = needsScrollBar(event->size().width());
  if (shown != scrollBarShown_) {
    scrollBarShown_ = shown;
    updateGeometry();  // room for the scroll bar, or none
  }
}

bool ControlStrip::eventFilter(QObject* watched, QEvent* event) {
  if (watched == widget() && event->type() == QEvent::LayoutRequest) updateGeometry();
  return QScrollArea::eventFilter(watched, event);
}

}  // namespace motionlab
