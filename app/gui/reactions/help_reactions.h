#pragma once
// The Help menu's reactions: User guide (F1: the guide shipped in the application's
// resources, resources/guide/user_guide.html, in a window beside the main one) and About
// MotionLab (versions of MotionLab, Qt and VTK).
#include <QString>

#include "app/gui/reactions/reaction.h"

class QWidget;

namespace motionlab {

class UserGuideReaction : public Reaction {
  Q_OBJECT

 public:
  UserGuideReaction(QAction* parent, QWidget& window);
  // The guide's resource path.
  static QString guideUrl();

 protected:
  void onTriggered() override;

 private:
  QWidget& window_;
};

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
