#pragma once
// Help > Demo tour: a guided demo for instructors. A non-modal panel beside the main window
// (large type, for a projector) walks through a few steps with Back / Next; entering a step
// does its part (opens CMU-35, plays a walk, trains a small VGPDS, then a small CRBM, shows
// its generation) and the text says what to look at.
#include <QString>
#include <QWidget>
#include <functional>
#include <vector>

#include "app/gui/reactions/reaction.h"

class QLabel;
class QPushButton;

namespace motionlab {

class MainWindow;

class DemoTourPanel : public QWidget {
  Q_OBJECT

 public:
  explicit DemoTourPanel(MainWindow& window);
  int stepCount() const { return static_cast<int>(steps_.size()); }
  int currentStep() const { return current_; }
  QString stepTitle(int step) const { return steps_.at(static_cast<std::size_t>(step)).title; }
  // Shows step `step` and does its part.
  void goTo(int step);

 private:
  struct Step {
    QString title;
    QString text;
    std::function<void()> enter;
  };
  MainWindow& window_;
  std::vector<Step> steps_;
  int current_ = -1;
  QLabel* title_ = nullptr;
  QLabel* text_ = nullptr;
  QLabel* counter_ = nullptr;
  QPushButton* back_ = nullptr;
  QPushButton* next_ = nullptr;
};

class DemoTourReaction : public Reaction {
  Q_OBJECT

 public:
  DemoTourReaction(QAction* parent, MainWindow& window);

 protected:
  void onTriggered() override;

 private:
  MainWindow& window_;
};

}  // namespace motionlab
