// The File menu's reactions (file_reactions.h).
#include "app/gui/reactions/file_reactions.h"

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QSettings>

#include "app/gui/main_window.h"

namespace motionlab {

OpenFileReaction::OpenFileReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {}

void OpenFileReaction::onTriggered() {
  const QString path = QFileDialog::getOpenFileName(
      &window_, tr("Open motion data or a model"), lastDirectory_,
      tr("Motion data and models (*.amc *.asf *.bvh *.csv *.model *.txt);;All files (*)"));
  if (path.isEmpty()) return;
  const QFileInfo info(path);
  lastDirectory_ = info.absolutePath();
  if (MainWindow::isModelFile(path)) {
    window_.openModelInBackground(path);
    return;
  }
  QString skeletonPath;
  if (info.suffix().compare("amc", Qt::CaseInsensitive) == 0) {
    // AMC holds only joint angles: the bones come from an ASF file.
    // CMU names them 35_01.amc and 35.asf: offer the subject's skeleton when it is there.
    const QString subject = info.completeBaseName().section(QLatin1Char('_'), 0, 0);
    const QString guess = info.dir().filePath(subject + QStringLiteral(".asf"));
    skeletonPath = QFileDialog::getOpenFileName(
        &window_, tr("Skeleton for %1").arg(info.fileName()),
        QFileInfo::exists(guess) ? guess : lastDirectory_, tr("Acclaim skeleton (*.asf)"));
    if (skeletonPath.isEmpty()) return;
  }
  window_.openDatasetInBackground(path, skeletonPath);
}

OpenBenchmarkReaction::OpenBenchmarkReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {}

void OpenBenchmarkReaction::onTriggered() {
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

QuitReaction::QuitReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {}

void QuitReaction::onTriggered() { window_.close(); }

}  // namespace motionlab
