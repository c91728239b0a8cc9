#pragma once
// Projects in the File menu: Save Project (asks for a *.mlproject file) and Open Project
// (restores the authoring work, opening the model it names first), and the autosave: every
// minute the authoring work, when it changed, is written to a recovery file in the
// application's data folder (QStandardPaths::AppDataLocation); a clean exit removes it, so a
// recovery file found at start-up means the last session ended without one and is offered.
#include <QObject>
#include <QString>

#include "app/gui/reactions/reaction.h"

class QTimer;

namespace motionlab {

class AuthoringController;
class AuthoringPanel;

class SaveProjectReaction : public Reaction {
  Q_OBJECT

 public:
  SaveProjectReaction(QAction* parent, AuthoringController& authoring);

 protected:
  void onTriggered() override;

 private:
  AuthoringController& authoring_;
  QString lastPath_;
};

class OpenProjectReaction : public Reaction {
  Q_OBJECT

 public:
  OpenProjectReaction(QAction* parent, AuthoringController& authoring);

 protected:
  void onTriggered() override;

 private:
  AuthoringController& authoring_;
};

class ProjectAutosave : public QObject {
  Q_OBJECT

 public:
  static constexpr int kIntervalMs = 60 * 1000;
  ProjectAutosave(AuthoringPanel& panel, QObject* parent);
  // Removes the recovery file: this session ends cleanly.
  ~ProjectAutosave() override;
  // <AppDataLocation>/recovery.mlproject
  static QString recoveryPath();
  // Writes the recovery file when there is work that changed since the last autosave (and the
  // model has a file to name); returns whether it wrote. The timer calls it every minute.
  bool autosaveNow();
  void discardRecovery();
  QString lastError() const { return lastError_; }

 private:
  AuthoringPanel& panel_;
  QTimer* timer_ = nullptr;
  int savedRevision_ = -1;
  QString lastError_;
};

}  // namespace motionlab
