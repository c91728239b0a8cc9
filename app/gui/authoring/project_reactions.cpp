// Save Project, Open Project and the autosave to a recovery file (project_reactions.h).
#include "app/gui/authoring/project_reactions.h"

#include <QAction>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QStandardPaths>
#include <QTimer>

#include <exception>

#include "app/gui/authoring/authoring_controller.h"
#include "app/gui/authoring/authoring_panel.h"
#include "io/project_file.h"

namespace motionlab {

namespace {
const char* const kProjectFilter = "MotionLab project (*.mlproject);;All files (*)";
}

SaveProjectReaction::SaveProjectReaction(QAction* parent, AuthoringController& authoring)
    : Reaction(parent), authoring_(authoring) {}

void SaveProjectReaction::onTriggered() {
  const QString suggestion = lastPath_.isEmpty()
                                 ? QDir::home().filePath(QStringLiteral("authoring.mlproject"))
                                 : lastPath_;
  const QString path = QFileDialog::getSaveFileName(
      authoring_.panel()->window(), tr("Save project"), suggestion, tr(kProjectFilter));
  if (path.isEmpty()) return;
  if (authoring_.saveProject(path)) lastPath_ = path;
}

OpenProjectReaction::OpenProjectReaction(QAction* parent, AuthoringController& authoring)
    : Reaction(parent), authoring_(authoring) {}

void OpenProjectReaction::onTriggered() {
  const QString path = QFileDialog::getOpenFileName(
      authoring_.panel()->window(), tr("Open project"), QDir::homePath(), tr(kProjectFilter));
  if (!path.isEmpty()) authoring_.openProject(path);
}

ProjectAutosave::ProjectAutosave(AuthoringPanel& panel, QObject* parent)
    : QObject(parent), panel_(panel) {
  timer_ = new QTimer(this);
  timer_->setInterval(kIntervalMs);
  connect(timer_, &QTimer::timeout, this, [this] { autosaveNow(); });
  timer_->start();
}

ProjectAutosave::~ProjectAutosave() { discardRecovery(); }

QString ProjectAutosave::recoveryPath() {
  const QString folder = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  return QDir(folder).filePath(QStringLiteral("recovery.mlproject"));
}

bool ProjectAutosave::autosaveNow() {
  if (!panel_.hasModel() || !panel_.hasWork() || panel_.revision() == savedRevision_) return false;
  if (panel_.modelPath().isEmpty()) {
    lastError_ = tr("the model is not saved in a file yet");
    return false;
  }
  try {
    const QString path = recoveryPath();
    QDir().mkpath(QFileInfo(path).absolutePath());
    writeProjectFile(path.toStdString(), panel_.project());
    savedRevision_ = panel_.revision();
    lastError_.clear();
    return true;
  } catch (const std::exception& error) {
    lastError_ = QString::fromUtf8(error.what());
    return false;
  }
}

void ProjectAutosave::discardRecovery() {
  QFile::remove(recoveryPath());
  savedRevision_ = -1;
}

}  // namespace motionlab
