#pragma once
// The File menu's reactions: Open (a data set or a saved model, asking for the skeleton of an
// AMC), Open CMU-35 benchmark, Open recent (the list lives in QSettings; entries are added by
// the window when a file opened successfully), Save Model / Save Model As (the training
// dashboard's latest model), Export Motion (the shown sequence or its overlay as BVH, AMC or
// CSV) and Quit.
#include <QString>
#include <QStringList>

#include "app/gui/reactions/reaction.h"

class QMenu;

namespace motionlab {

class MainWindow;

class OpenFileReaction : public Reaction {
  Q_OBJECT

 public:
  OpenFileReaction(QAction* parent, MainWindow& window);

 protected:
  void onTriggered() override;

 private:
  MainWindow& window_;
  QString lastDirectory_;  // where the dialog opens next
};

class OpenBenchmarkReaction : public Reaction {
  Q_OBJECT

 public:
  OpenBenchmarkReaction(QAction* parent, MainWindow& window);

 protected:
  void onTriggered() override;

 private:
  MainWindow& window_;
};

// Fills its menu with the recent files (newest first) and keeps it disabled while empty.
class RecentFilesReaction : public QObject {
  Q_OBJECT

 public:
  static constexpr int kMaxEntries = 8;
  RecentFilesReaction(QMenu* menu, MainWindow& window);
  // The stored entries: a path, or "path\nskeleton" for an AMC opened with a chosen ASF.
  static QStringList entries();
  // Puts the file first in the list (dropping a duplicate and the oldest beyond kMaxEntries).
  void remember(const QString& path, const QString& skeletonPath);

 private:
  void rebuildMenu();
  QMenu* menu_;
  MainWindow& window_;
};

// Save Model (Ctrl+S: where it was saved before, else as Save As does) and Save Model As
// (Ctrl+Shift+S: asks for a file). Enabled while the dashboard has a model to save and no run
// or save is under way.
class SaveModelReaction : public Reaction {
  Q_OBJECT

 public:
  enum class Mode { Save, SaveAs };
  SaveModelReaction(QAction* parent, MainWindow& window, Mode mode);

 protected:
  void onTriggered() override;

 private:
  void updateEnabled();
  MainWindow& window_;
  Mode mode_;
};

class ExportMotionReaction : public Reaction {
  Q_OBJECT

 public:
  ExportMotionReaction(QAction* parent, MainWindow& window);

 protected:
  void onTriggered() override;

 private:
  MainWindow& window_;
};

class QuitReaction : public Reaction {
  Q_OBJECT

 public:
  QuitReaction(QAction* parent, MainWindow& window);

 protected:
  void onTriggered() override;

 private:
  MainWindow& window_;
};

}  // namespace motionlab
