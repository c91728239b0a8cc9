#pragma once
// The Help menu's reactions: About MotionLab (versions of MotionLab, Qt and VTK).
#include "app/gui/reactions/reaction.h"

class QWidget;

namespace motionlab {

class AboutReaction : public Reaction {
  Q_OBJECT

 public:
  AboutReaction(QAction* parent, QWidget& window);

 protected:
  void onTriggered() override;

 private:
  QWidget& window_;
};

}  // namespace motionlab
