// Reaction: connects its action's triggered signal to onTriggered (see reaction.h).
#include "app/gui/reactions/reaction.h"

#include <QAction>

namespace motionlab {

Reaction::Reaction(QAction* parent) : QObject(parent) {
  connect(parent, &QAction::triggered, this, [this] { onTriggered(); });
}

QAction* Reaction::action() const { return static_cast<QAction*>(parent()); }

}  // namespace motionlab
