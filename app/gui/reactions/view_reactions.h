#pragma once
// The View and Playback menus' reactions: Reset view (R; frames the skeleton and the latent
// space again) and the playback keys (Space play / pause, Left / Right a frame, Home / End the
// first / last frame), which act on the window's playback controls.
#include "app/gui/reactions/reaction.h"

namespace motionlab {

class MainWindow;
class PlaybackControls;

class ResetViewReaction : public Reaction {
  Q_OBJECT

 public:
  ResetViewReaction(QAction* parent, MainWindow& window);

 protected:
  void onTriggered() override;

 private:
  MainWindow& window_;
};

// One of the playback keys (nothing happens while no sequence is shown).
class PlaybackReaction : public Reaction {
  Q_OBJECT

 public:
  enum class Kind { PlayPause, Back, Forward, First, Last };
  PlaybackReaction(QAction* parent, PlaybackControls& playback, Kind kind);

 protected:
  void onTriggered() override;

 private:
  PlaybackControls& playback_;
  Kind kind_;
};

}  // namespace motionlab
