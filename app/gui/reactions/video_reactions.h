#pragma once
// The File menu's video reactions: Open Video Frames Folder (a folder of PNG / JPEG frames;
// video files open through File > Open), Export Video Panels (the Video dock's five panels as
// one PNG) and Export Video Reconstruction (the clip with the model's reconstruction of the
// test frames as MP4, AVI or numbered PNG frames). The exports are enabled while the dock has
// something to write.
#include "app/gui/reactions/reaction.h"

namespace motionlab {

class MainWindow;
class VideoController;

class OpenVideoFolderReaction : public Reaction {
  Q_OBJECT

 public:
  OpenVideoFolderReaction(QAction* parent, MainWindow& window);

 protected:
  void onTriggered() override;

 private:
  MainWindow& window_;
};

class ExportVideoPanelsReaction : public Reaction {
  Q_OBJECT

 public:
  ExportVideoPanelsReaction(QAction* parent, VideoController& video);

 protected:
  void onTriggered() override;

 private:
  VideoController& video_;
};

class ExportVideoReconstructionReaction : public Reaction {
  Q_OBJECT

 public:
  ExportVideoReconstructionReaction(QAction* parent, VideoController& video);

 protected:
  void onTriggered() override;

 private:
  void updateEnabled();
  VideoController& video_;
};

}  // namespace motionlab
