#pragma once
// The base of the main window's menu handlers (after ParaView's pqReaction): one object per
// action that owns what the action does (onTriggered) and, where it changes, when the action is
// enabled. A reaction is a child of its action, so it lives exactly as long as the action does;
// the window only creates the actions, attaches reactions and places them in menus.
#include <QObject>

class QAction;

namespace motionlab {

class Reaction : public QObject {
  Q_OBJECT

 public:
  explicit Reaction(QAction* parent);
  QAction* action() const;

 protected:
  virtual void onTriggered() = 0;
};

}  // namespace motionlab
