#pragma once
// The Physics dock (issue 16): the physics report of the motion on the skeleton view (the
// recorded sequence, the model's overlay beside it, and the overlay cleaned up when asked),
// as `motionlab-cli physics report` prints it, and the "physics cleanup" and "real-walk
// detail" switches that put the cleaned or detailed overlay on the skeleton. The window computes
// the reports (widgets/physics_display.h) on the thread pool and hands them here.
#include <QWidget>

class QCheckBox;
class QLabel;
class QPlainTextEdit;

namespace motionlab {

class PhysicsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PhysicsPanel(QWidget* parent = nullptr);
  // Whether the overlay is shown cleaned up (foot skate, ground, joint limits).
  bool cleanupOverlay() const;
  void setCleanupOverlay(bool on);
  // Whether the overlay is shown with the high band of the data set's walks (before the
  // cleanup when both are on).
  bool detailOverlay() const;
  void setDetailOverlay(bool on);
  // A computation has started (the report of the previous motion stays until it ends).
  void showComputing(const QString& what);
  // Its result: the reports side by side, and what could not be had (may be empty).
  void showReport(const QString& table, const QString& problem);
  QString reportText() const;
  QString statusText() const;

 signals:
  void cleanupToggled(bool on);
  void detailToggled(bool on);

 private:
  QCheckBox* cleanup_ = nullptr;
  QCheckBox* detail_ = nullptr;
  QPlainTextEdit* report_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace motionlab
