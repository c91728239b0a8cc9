// ResetViewReaction and PlaybackReaction (view_reactions.h).
#include "app/gui/reactions/view_reactions.h"

#include <QAction>

#include "app/gui/main_window.h"
#include "widgets/playback_controls.h"

namespace motionlab {

ResetViewReaction::ResetViewReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {
  parent->setToolTip(tr("Frame the skeleton and the latent space again"));
}

void ResetViewReaction::onTriggered() { window_.resetViews(); }

PlaybackReaction::PlaybackReaction(QAction* parent, PlaybackControls& playback, Kind kind)
    : Reaction(parent), playback_(playback), kind_(kind) {}

void PlaybackReaction::onTriggered() {
  switch (kind_) {
    case Kind::PlayPause:
      playback_.togglePlay();
      break;
    case Kind::Back:
      playback_.stepFrames(-1);
      break;
    case Kind::Forward:
      playback_.stepFrames(1);
      break;
    case Kind::First:
      playback_.firstFrame();
      break;
    case Kind::Last:
      playback_.lastFrame();
      break;
  }
}

}  // namespace motionlab
