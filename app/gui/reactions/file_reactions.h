#pragma once
// The File menu's reactions: Open (a data set or a saved model, asking for the skeleton of an
// AMC), Open CMU-35 benchmark, Open recent (the list lives in QSettings; entries are added by
// the window when a file opened successfully), Save Model / Save Model As (the training
// dashboard's latest model), Export Motion (the shown sequence or its overlay as BVH, AMC or
// CSV), Close Data Set, Export Figure (the plots as SVG, PDF or PNG at 1x-3x; the 3-D views
// as PNG at a chosen width) and Quit.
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

// Closes the data set picked in the browser (MainWindow::closeDataset); enabled while one is
// open.
class CloseDatasetReaction : public Reaction {
  Q_OBJECT

 public:
  CloseDatasetReaction(QAction* parent, MainWindow& window);

 protected:
  void onTriggered() override;

 private:
  void updateEnabled();
  MainWindow& window_;
};

// The window's figures. Plots: by the file's extension, .svg (vectors, text as text), .pdf or
// .png at `scale` (1-4) times the screen's pixels. Views: a .png `width` device pixels wide
// (the view's aspect), rendered again at that size. Throws std::runtime_error with the reason.
enum class WindowFigure { TrainingPlots, ChannelPlot, SkeletonView, LatentView };
void exportWindowFigure(MainWindow& window, WindowFigure figure, const QString& path,
                        double scale = 2.0, int width = 0);

// File > Export Figure > one of the figures: asks for the file (and a view's width).
class ExportFigureReaction : public Reaction {
  Q_OBJECT

 public:
  ExportFigureReaction(QAction* parent, MainWindow& window, WindowFigure figure);

 protected:
  void onTriggered() override;

 private:
  MainWindow& window_;
  WindowFigure figure_;
};
// Fills the Export Figure menu with one ExportFigureReaction per figure.
void addExportFigureActions(QMenu* menu, MainWindow& window);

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
