#pragma once
// A one-line label that never widens its layout: text longer than its width ends in "…" and
// the full text is its tool tip.
#include <QLabel>

namespace motionlab {

class ElidedLabel : public QLabel {
  Q_OBJECT

 public:
  explicit ElidedLabel(QWidget* parent = nullptr);
  void setFullText(const QString& text);
  QString fullText() const { return fullText_; }
  QSize minimumSizeHint() const override;
  QSize sizeHint() const override;

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void updateShownText();
  QString fullText_;
};

}  // namespace motionlab
