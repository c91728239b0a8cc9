// The File menu's video reactions (video_reactions.h).
#include "app/gui/reactions/video_reactions.h"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QMessageBox>

#include "app/gui/main_window.h"
#include "app/gui/video_controller.h"
#include "widgets/video_dock.h"

namespace motionlab {

OpenVideoFolderReaction::OpenVideoFolderReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {
  parent->setToolTip(tr("Open a folder of PNG / JPEG frames (in name order) as a video"));
}

void OpenVideoFolderReaction::onTriggered() {
  const QString folder =
      QFileDialog::getExistingDirectory(&window_, tr("Open a folder of video frames"));
  if (!folder.isEmpty()) window_.openFileInBackground(folder);
}

ExportVideoPanelsReaction::ExportVideoPanelsReaction(QAction* parent, VideoController& video)
    : Reaction(parent), video_(video) {
  parent->setToolTip(tr("Write the Video dock's five panels as one PNG"));
  parent->setEnabled(false);
  connect(video.dock(), &VideoDock::clipChanged, this,
          [this] { action()->setEnabled(video_.dock()->clip() != nullptr); });
}

void ExportVideoPanelsReaction::onTriggered() {
  QWidget* parent = video_.dock()->window();
  const QString path =
      QFileDialog::getSaveFileName(parent, tr("Export video panels"),
                                   QStringLiteral("video_panels.png"), tr("PNG image (*.png)"));
  if (path.isEmpty()) return;
  QString error;
  if (!video_.dock()->exportPanelsPng(path, &error))
    QMessageBox::critical(parent, tr("Could not export the panels"), error);
}

ExportVideoReconstructionReaction::ExportVideoReconstructionReaction(QAction* parent,
                                                                     VideoController& video)
    : Reaction(parent), video_(video) {
  parent->setToolTip(
      tr("Write the clip with the model's reconstruction of the test frames' missing pixels"));
  connect(video.dock(), &VideoDock::clipChanged, this, [this] { updateEnabled(); });
  connect(video.dock(), &VideoDock::modelOutputChanged, this, [this] { updateEnabled(); });
  updateEnabled();
}

void ExportVideoReconstructionReaction::updateEnabled() {
  action()->setEnabled(video_.dock()->hasReconstruction());
}

void ExportVideoReconstructionReaction::onTriggered() {
  QWidget* parent = video_.dock()->window();
  const QString path = QFileDialog::getSaveFileName(
      parent, tr("Export the reconstruction"), QStringLiteral("reconstruction.mp4"),
      tr("MP4 video (*.mp4);;AVI, Motion JPEG (*.avi);;PNG frames, a pattern such as "
         "frames_%04d.png (*.png)"));
  if (!path.isEmpty()) video_.exportReconstruction(path);
}

}  // namespace motionlab
