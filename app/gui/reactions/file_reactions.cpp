// The File menu's reactions (file_reactions.h).
#include "app/gui/reactions/file_reactions.h"

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QStatusBar>

#include <QSettings>
#include <algorithm>
#include <exception>

#include <qcustomplot.h>
#include <QInputDialog>

#include "app/gui/main_window.h"
#include "widgets/channel_plot.h"
#include "widgets/figure_export.h"
#include "widgets/latent_view.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"

namespace motionlab {

OpenFileReaction::OpenFileReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {}

void OpenFileReaction::onTriggered() {
  const QString path = QFileDialog::getOpenFileName(
      &window_, tr("Open motion data or a model"), lastDirectory_,
      tr("Motion data, models and video (*.amc *.asf *.bvh *.csv *.model *.txt *.avi *.mp4 *.mkv "
         "*.mov *.webm *.gray *.yuv);;Video (*.avi *.mp4 *.mkv *.mov *.webm *.gray *.yuv);;"
         "All files (*)"));
  if (path.isEmpty()) return;
  const QFileInfo info(path);
  lastDirectory_ = info.absolutePath();
  if (info.suffix().compare("amc", Qt::CaseInsensitive) != 0) {
    window_.openFileInBackground(path);  // a model, a data set, or a message saying why not
    return;
  }
  // AMC holds only joint angles: the bones come from an ASF file.
  // CMU names them 35_01.amc and 35.asf: offer the subject's skeleton when it is there.
  const QString subject = info.completeBaseName().section(QLatin1Char('_'), 0, 0);
  const QString guess = info.dir().filePath(subject + QStringLiteral(".asf"));
  const QString skeletonPath = QFileDialog::getOpenFileName(
      &window_, tr("Skeleton for %1").arg(info.fileName()),
      QFileInfo::exists(guess) ? guess : lastDirectory_, tr("Acclaim skeleton (*.asf)"));
  if (skeletonPath.isEmpty()) return;
  window_.openDatasetInBackground(path, skeletonPath);
}

OpenBenchmarkReaction::OpenBenchmarkReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {}

// Opened once: a second time shows the one already open.
void OpenBenchmarkReaction::onTriggered() {
  const int open = window_.datasetIndexNamed(QStringLiteral("cmu35"));
  if (open >= 0)
    window_.showDataset(open);
  else
    window_.openDatasetInBackground(QStringLiteral("cmu35"));
}

RecentFilesReaction::RecentFilesReaction(QMenu* menu, MainWindow& window)
    : QObject(menu), menu_(menu), window_(window) {
  rebuildMenu();
}

QStringList RecentFilesReaction::entries() {
  return QSettings().value(QStringLiteral("recentFiles")).toStringList();
}

void RecentFilesReaction::remember(const QString& path, const QString& skeletonPath) {
  const QString entry = skeletonPath.isEmpty() ? path : path + QLatin1Char('\n') + skeletonPath;
  QStringList files = entries();
  files.removeAll(entry);
  files.prepend(entry);
  while (files.size() > kMaxEntries) files.removeLast();
  QSettings().setValue(QStringLiteral("recentFiles"), files);
  rebuildMenu();
}

void RecentFilesReaction::rebuildMenu() {
  menu_->clear();
  const QStringList files = entries();
  for (const QString& entry : files) {
    const QString path = entry.section(QLatin1Char('\n'), 0, 0);
    const QString skeleton = entry.section(QLatin1Char('\n'), 1, 1);
    menu_
        ->addAction(QFileInfo(path).fileName(), this,
                    [this, path, skeleton] { window_.openFileInBackground(path, skeleton); })
        ->setToolTip(path);
  }
  menu_->setEnabled(!files.isEmpty());
}

SaveModelReaction::SaveModelReaction(QAction* parent, MainWindow& window, Mode mode)
    : Reaction(parent), window_(window), mode_(mode) {
  TrainingDashboard* dashboard = window.dashboard();
  connect(dashboard, &TrainingDashboard::trainingStarted, this, [this] { updateEnabled(); });
  connect(dashboard, &TrainingDashboard::trainingFinished, this, [this] { updateEnabled(); });
  connect(dashboard, &TrainingDashboard::modelSaved, this, [this] { updateEnabled(); });
  connect(&window, &MainWindow::modelSaveFinished, this, [this] { updateEnabled(); });
  updateEnabled();
}

void SaveModelReaction::updateEnabled() {
  const TrainingDashboard* dashboard = window_.dashboard();
  action()->setEnabled(dashboard->hasSavableModel() && !dashboard->isRunning());
}

void SaveModelReaction::onTriggered() {
  QString path = mode_ == Mode::Save ? window_.modelPath() : QString();
  if (path.isEmpty()) path = window_.askModelSavePath();
  if (!path.isEmpty()) window_.saveModelTo(path);
}

ExportMotionReaction::ExportMotionReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {
  parent->setToolTip(
      tr("Write the sequence shown, or the reconstruction or generation over it, "
         "as BVH, AMC or CSV"));
}

void ExportMotionReaction::onTriggered() {
  const QString what = window_.exportableMotion();
  if (what.isEmpty()) {
    QMessageBox::information(&window_, tr("Export Motion"),
                             tr("Pick a sequence in the Data sets dock first."));
    return;
  }
  const QString path = QFileDialog::getSaveFileName(
      &window_, tr("Export %1").arg(what), QStringLiteral("motion.bvh"),
      tr("BVH (*.bvh);;Acclaim AMC, with its ASF beside it (*.amc);;CSV (*.csv)"));
  if (path.isEmpty()) return;
  try {
    window_.exportMotion(path);
    window_.statusBar()->showMessage(tr("Exported %1 to %2").arg(what, path));
  } catch (const std::exception& error) {
    QMessageBox::critical(&window_, tr("Could not export %1").arg(what),
                          QString::fromUtf8(error.what()));
  }
}

CloseDatasetReaction::CloseDatasetReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {
  parent->setToolTip(tr("Close the data set picked in the Data sets dock"));
  connect(&window, &MainWindow::datasetLoadFinished, this, [this] { updateEnabled(); });
  connect(&window, &MainWindow::datasetClosed, this, [this] { updateEnabled(); });
  updateEnabled();
}

void CloseDatasetReaction::updateEnabled() { action()->setEnabled(window_.datasetCount() > 0); }

void CloseDatasetReaction::onTriggered() { window_.closeDataset(window_.trainingDatasetIndex()); }

namespace {

bool isViewFigure(WindowFigure figure) {
  return figure == WindowFigure::SkeletonView || figure == WindowFigure::LatentView;
}

VtkViewWidget& viewOf(MainWindow& window, WindowFigure figure) {
  if (figure == WindowFigure::SkeletonView) return *window.skeletonView();
  return *window.latentPanel()->view();
}

QList<QCustomPlot*> plotsOf(MainWindow& window, WindowFigure figure) {
  if (figure == WindowFigure::ChannelPlot) return {window.channelPlot()->plot()};
  return window.dashboard()->findChildren<QCustomPlot*>();
}

}  // namespace

void exportWindowFigure(MainWindow& window, WindowFigure figure, const QString& path, double scale,
                        int width) {
  if (isViewFigure(figure)) {
    VtkViewWidget& view = viewOf(window, figure);
    writeViewPng(view, path, width > 0 ? width : viewPixelSize(view).width());
  } else {
    writePlotFigure(plotsOf(window, figure), path, scale);
  }
}

ExportFigureReaction::ExportFigureReaction(QAction* parent, MainWindow& window, WindowFigure figure)
    : Reaction(parent), window_(window), figure_(figure) {}

void ExportFigureReaction::onTriggered() {
  const QString what = action()->text().remove(QLatin1Char('&')).remove(QStringLiteral("…"));
  QString path;
  double scale = 1.0;
  int width = 0;
  if (isViewFigure(figure_)) {
    VtkViewWidget& view = viewOf(window_, figure_);
    const QSize shown = viewPixelSize(view);
    bool accepted = false;
    width = QInputDialog::getInt(
        &window_, tr("Export %1").arg(what),
        tr("Width in pixels (the view is %1 x %2; the height keeps its shape):")
            .arg(shown.width())
            .arg(shown.height()),
        std::min(kMaxViewExportWidth, 2 * shown.width()), 16, kMaxViewExportWidth, 1, &accepted);
    if (!accepted) return;
    path = QFileDialog::getSaveFileName(&window_, tr("Export %1").arg(what),
                                        QStringLiteral("view.png"), tr("PNG image (*.png)"));
  } else {
    const QString svg = tr("SVG, vector (*.svg)");
    const QString pdf = tr("PDF, vector (*.pdf)");
    const QString png1 = tr("PNG image, screen size (*.png)");
    const QString png2 = tr("PNG image, 2x (*.png)");
    const QString png3 = tr("PNG image, 3x (*.png)");
    QString filter = svg;
    path = QFileDialog::getSaveFileName(
        &window_, tr("Export %1").arg(what), QStringLiteral("figure.svg"),
        QStringList{svg, pdf, png1, png2, png3}.join(QStringLiteral(";;")), &filter);
    scale = filter == png3 ? 3.0 : filter == png2 ? 2.0 : 1.0;
  }
  if (path.isEmpty()) return;
  try {
    exportWindowFigure(window_, figure_, path, scale, width);
    window_.statusBar()->showMessage(tr("Exported the %1 to %2").arg(what.toLower(), path));
  } catch (const std::exception& error) {
    QMessageBox::critical(&window_, tr("Could not export the %1").arg(what.toLower()),
                          QString::fromUtf8(error.what()));
  }
}

void addExportFigureActions(QMenu* menu, MainWindow& window) {
  menu->setToolTip(QObject::tr("Plots as SVG, PDF or PNG at 1x-3x; the 3-D views as PNG"));
  const struct {
    WindowFigure figure;
    const char* text;
    const char* name;
  } figures[] = {{WindowFigure::TrainingPlots, "&Training plots…", "exportTrainingPlotsAction"},
                 {WindowFigure::ChannelPlot, "&Channel plot…", "exportChannelPlotAction"},
                 {WindowFigure::SkeletonView, "&Skeleton view…", "exportSkeletonViewAction"},
                 {WindowFigure::LatentView, "&Latent view…", "exportLatentViewAction"}};
  for (const auto& entry : figures) {
    QAction* action = menu->addAction(QObject::tr(entry.text));
    action->setObjectName(entry.name);
    new ExportFigureReaction(action, window, entry.figure);
  }
}

QuitReaction::QuitReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {}

void QuitReaction::onTriggered() { window_.close(); }

}  // namespace motionlab
