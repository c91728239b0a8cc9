#pragma once
// A row (or a few rows) of controls that scrolls sideways instead of widening its layout:
// wide enough for its content it looks like the content alone; narrower, a horizontal scroll
// bar appears under the controls and the strip grows by its height. Used where two panels sit
// side by side on a small screen (the split latent view at 1366x768 and 150%).
#include <QScrollArea>

namespace motionlab {

class ControlStrip : public QScrollArea {
  Q_OBJECT

 public:
  // Takes ownership of `content`.
  explicit ControlStrip(QWidget* content, QWidget* parent = nullptr);
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;
  static constexpr int kMinimumWidth = 120;

 protected:
  void resizeEvent(QResizeEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  bool needsScrollBar(int width) const;
  bool scrollBarShown_ = false;
};

}  // namespace motionlab
