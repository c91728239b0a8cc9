#include "app/gui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHeaderView>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>
#include <QStringList>
#include <QTreeWidget>
#include <QtConcurrent/QtConcurrentRun>

#include <vtkVersion.h>

#include <exception>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/dataset.h"
#include "io/datasets.h"
#include "widgets/skeleton_view.h"

namespace motionlab {

namespace {

// Tree items remember which data set and sequence they show (sequence -1: the data set).
constexpr int kDatasetRole = Qt::UserRole;
constexpr int kSequenceRole = Qt::UserRole + 1;

// What a background load hands back to the GUI thread: a data set or the reason there is none.
struct LoadResult {
  std::shared_ptr<const Dataset> dataset;
  QString error;
};

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("MotionLab"));

  view_ = new SkeletonView(this);
  setCentralWidget(view_);

  tree_ = new QTreeWidget;
  tree_->setColumnCount(3);
  tree_->setHeaderLabels({tr("Name"), tr("Frames"), tr("Labels")});
  tree_->setRootIsDecorated(true);
  tree_->setUniformRowHeights(true);
  tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  connect(tree_, &QTreeWidget::currentItemChanged, this,
          [this](QTreeWidgetItem* current, QTreeWidgetItem*) { onCurrentItemChanged(current); });

  datasetsDock_ = new QDockWidget(tr("Data sets"), this);
  datasetsDock_->setObjectName("datasetsDock");
  datasetsDock_->setWidget(tree_);
  addDockWidget(Qt::LeftDockWidgetArea, datasetsDock_);

  trainingDock_ = new QDockWidget(tr("Training"), this);
  trainingDock_->setObjectName("trainingDock");
  trainingDock_->setWidget(new QWidget);
  addDockWidget(Qt::RightDockWidgetArea, trainingDock_);
  resizeDocks({datasetsDock_, trainingDock_}, {300, 260}, Qt::Horizontal);

  createMenus();
  statusBar()->showMessage(tr("Ready"));
}

MainWindow::~MainWindow() = default;

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open…"), this, &MainWindow::openFile);
  open->setShortcut(QKeySequence::Open);
  file->addAction(tr("Open CMU-35 &benchmark"), this, &MainWindow::openBenchmark);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
  viewMenu->addAction(datasetsDock_->toggleViewAction());
  viewMenu->addAction(trainingDock_->toggleViewAction());

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About MotionLab"), this, &MainWindow::showAbout);
}

void MainWindow::openDatasetInBackground(const QString& nameOrPath, const QString& skeletonPath) {
  statusBar()->showMessage(tr("Opening %1…").arg(nameOrPath));
  const std::string source = nameOrPath.toStdString();
  const std::string skeleton = skeletonPath.toStdString();
  // Parsing 33 motion files takes long enough to freeze the window: do it on the pool.
  auto* watcher = new QFutureWatcher<LoadResult>(this);
  connect(watcher, &QFutureWatcher<LoadResult>::finished, this, [this, watcher, nameOrPath] {
    const LoadResult result = watcher->result();
    watcher->deleteLater();
    if (result.dataset) {
      addDataset(result.dataset);
      emit datasetLoadFinished(true);
    } else {
      statusBar()->showMessage(tr("Could not open %1").arg(nameOrPath));
      reportError(tr("Could not open %1").arg(nameOrPath), result.error);
      emit datasetLoadFinished(false);
    }
  });
  watcher->setFuture(QtConcurrent::run([source, skeleton]() -> LoadResult {
    try {
      return {std::make_shared<const Dataset>(openDataset(source, skeleton)), {}};
    } catch (const std::exception& error) {
      return {nullptr, QString::fromUtf8(error.what())};
    } catch (...) {
      return {nullptr, QStringLiteral("unknown error")};
    }
  }));
}

void MainWindow::openFile() {
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Open motion data"), lastDirectory_,
                                   tr("Motion data (*.amc *.asf *.bvh *.csv);;All files (*)"));
  if (path.isEmpty()) return;
  const QFileInfo info(path);
  lastDirectory_ = info.absolutePath();
  QString skeletonPath;
  if (info.suffix().compare("amc", Qt::CaseInsensitive) == 0) {
    // AMC holds only joint angles: the bones come from an ASF file.
    // CMU names them 35_01.amc and 35.asf: offer the subject's skeleton when it is there.
    const QString subject = info.completeBaseName().section(QLatin1Char('_'), 0, 0);
    const QString guess = info.dir().filePath(subject + QStringLiteral(".asf"));
    skeletonPath = QFileDialog::getOpenFileName(this, tr("Skeleton for %1").arg(info.fileName()),
                                                QFileInfo::exists(guess) ? guess : lastDirectory_,
                                                tr("Acclaim skeleton (*.asf)"));
    if (skeletonPath.isEmpty()) return;
  }
  openDatasetInBackground(path, skeletonPath);
}

void MainWindow::openBenchmark() { openDatasetInBackground(QStringLiteral("cmu35")); }

void MainWindow::showAbout() {
  QMessageBox::about(this, tr("About MotionLab"),
                     tr("<h3>MotionLab %1</h3>"
                        "<p>Models of human motion learnt from motion capture data.</p>"
                        "<p>Qt %2, VTK %3</p>")
                         .arg(QApplication::applicationVersion(), QString::fromLatin1(qVersion()),
                              QString::fromLatin1(vtkVersion::GetVTKVersion())));
}

void MainWindow::addDataset(std::shared_ptr<const Dataset> dataset) {
  const int datasetIndex = static_cast<int>(datasets_.size());
  datasets_.push_back(std::move(dataset));
  const Dataset& data = *datasets_.back();

  auto* top = new QTreeWidgetItem(tree_);
  top->setText(0, QString::fromStdString(data.name));
  top->setText(1, QString::number(data.totalFrames()));
  top->setText(2, QString::fromStdString(data.skeletonSummary()));
  top->setToolTip(0, QString::fromStdString(data.description));
  top->setData(0, kDatasetRole, datasetIndex);
  top->setData(0, kSequenceRole, -1);
  for (std::size_t s = 0; s < data.sequences.size(); ++s) {
    const Sequence& sequence = data.sequences[s];
    QStringList labels;
    for (const std::string& label : sequence.labels) labels << QString::fromStdString(label);
    auto* item = new QTreeWidgetItem(top);
    item->setText(0, QString::fromStdString(sequence.name));
    item->setText(1, QString::number(sequence.frames.rows()));
    item->setTextAlignment(1, Qt::AlignRight | Qt::AlignVCenter);
    item->setText(2, labels.join(QStringLiteral(", ")));
    item->setData(0, kDatasetRole, datasetIndex);
    item->setData(0, kSequenceRole, static_cast<int>(s));
  }
  top->setExpanded(true);
  statusBar()->showMessage(tr("Opened %1: %2 sequences, %3 frames, skeleton: %4")
                               .arg(QString::fromStdString(data.name))
                               .arg(data.sequences.size())
                               .arg(data.totalFrames())
                               .arg(QString::fromStdString(data.skeletonSummary())));
  tree_->setCurrentItem(top->childCount() > 0 ? top->child(0) : top);
  if (top->childCount() == 0) showRestPose(data);  // an .asf alone: its skeleton, unposed
}

void MainWindow::showRestPose(const Dataset& data) {
  if (!data.skeleton) return;
  std::visit(
      [this](const auto& skeleton) {
        using T = std::decay_t<decltype(skeleton)>;
        if constexpr (!std::is_same_v<T, std::monostate>) {
          view_->setSegments(
              skeletonSegments(skeleton, Eigen::VectorXd::Zero(skeleton.channelCount())));
        }
      },
      *data.skeleton);
}

void MainWindow::onCurrentItemChanged(QTreeWidgetItem* current) {
  if (!current) return;
  const int sequence = current->data(0, kSequenceRole).toInt();
  if (sequence < 0) return;  // a data set row: keep showing what is shown
  showFirstFrame(current->data(0, kDatasetRole).toInt(), sequence);
}

void MainWindow::showFirstFrame(int datasetIndex, int sequenceIndex) {
  const Dataset& data = *datasets_.at(static_cast<std::size_t>(datasetIndex));
  const Sequence& sequence = data.sequences.at(static_cast<std::size_t>(sequenceIndex));
  const QString name = QString::fromStdString(sequence.name);
  if (sequence.frames.rows() == 0) {
    view_->setSegments({});
    statusBar()->showMessage(tr("%1 has no frames").arg(name));
    return;
  }
  if (!data.skeleton) {
    view_->setSegments({});
    statusBar()->showMessage(
        tr("%1: %2 frames, no skeleton to show").arg(name).arg(sequence.frames.rows()));
    return;
  }
  try {
    const Eigen::VectorXd frame = sequence.frames.row(0).transpose();
    BoneSegments segments = std::visit(
        [&frame](const auto& skeleton) -> BoneSegments {
          using T = std::decay_t<decltype(skeleton)>;
          if constexpr (std::is_same_v<T, std::monostate>) {
            return {};
          } else {
            return skeletonSegments(skeleton, frame);
          }
        },
        *data.skeleton);
    view_->setSegments(segments);
    statusBar()->showMessage(tr("%1: frame 1 of %2").arg(name).arg(sequence.frames.rows()));
  } catch (const std::exception& error) {
    view_->setSegments({});
    reportError(tr("Cannot show %1").arg(name), QString::fromUtf8(error.what()));
  }
}

void MainWindow::reportError(const QString& title, const QString& message) {
  if (interactive_) {
    QMessageBox::critical(this, title, message);
  } else {
    qCritical("%s: %s", qUtf8Printable(title), qUtf8Printable(message));
  }
}

}  // namespace motionlab
