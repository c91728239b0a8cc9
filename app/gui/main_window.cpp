// The main window (main_window.h): builds the docks, wires their signals, opens files and
// models off the GUI thread and keeps the views on one frame. Menu actions are reactions
// (app/gui/reactions/).
#include "app/gui/main_window.h"

#include <QCloseEvent>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QSettings>
#include <QUrl>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHeaderView>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>
#include <QSplitter>
#include <QStatusBar>
#include <QStringList>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <exception>
#include <fstream>
#include <limits>
#include <type_traits>
#include <utility>
#include <variant>

#include "app/gui/reactions/file_reactions.h"
#include "app/gui/reactions/help_reactions.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "core/rbm/crbm.h"
#include "io/crbm_file.h"
#include "io/datasets.h"
#include "io/gp_model_file.h"
#include "widgets/background_priority.h"
#include "widgets/channel_plot.h"
#include "widgets/latent_view.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/training_data.h"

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

// A model's version of the shown sequence, decoded to raw frames on the thread pool.
struct OverlayResult {
  Eigen::MatrixXd frames;  // raw channels
  int start = 0;           // raw frame of row 0
  QString error;
};

// What a background model load hands back: a GP snapshot or a CRBM update (with the data of
// the open data set it was trained on, when one matches), or the reason there is none.
struct ModelLoadResult {
  bool gp = false;
  GpSnapshot snapshot;
  CrbmEpochUpdate crbm;
  int datasetIndex = -1;
  QString description;
  QString error;
};

bool sameRanges(const std::vector<RowRange>& a, const std::vector<RowRange>& b) {
  return std::equal(
      a.begin(), a.end(), b.begin(), b.end(),
      [](const RowRange& x, const RowRange& y) { return x.start == y.start && x.end == y.end; });
}

// Data set indices to try for a loaded model: the preferred one (if any) first, then the rest.
std::vector<int> searchOrder(int preferred, int count) {
  std::vector<int> order;
  if (preferred >= 0) order.push_back(preferred);
  for (int d = 0; d < count; ++d)
    if (d != preferred) order.push_back(d);
  return order;
}

// The open data set (dashboard's first) whose training rows are exactly the model's: the
// first N training sequences of it, N the model's sequence count. -1 when none is.
int matchGpData(const GpLatentModel& model,
                const std::vector<std::shared_ptr<const Dataset>>& datasets, int preferred,
                TrainingData& matched) {
  const Eigen::MatrixXd rows = model.trainingData();
  for (int d : searchOrder(preferred, static_cast<int>(datasets.size()))) {
    try {
      TrainingData data = prepareTrainingData(*datasets[static_cast<std::size_t>(d)],
                                              static_cast<int>(model.sequences().size()));
      if (data.rows.rows() != rows.rows() || data.rows.cols() != rows.cols() ||
          !sameRanges(data.ranges, model.sequences()))
        continue;
      const double scale = 1.0 + rows.cwiseAbs().maxCoeff();
      if ((data.rows - rows).cwiseAbs().maxCoeff() > 1e-9 * scale) continue;
      matched = std::move(data);
      return d;
    } catch (const std::exception&) {
      continue;  // nothing to train on in that data set
    }
  }
  return -1;
}

// The open data set (dashboard's first) in the CRBM's input representation.
int matchCrbmData(const Crbm& crbm, const std::vector<std::shared_ptr<const Dataset>>& datasets,
                  int preferred, TrainingData& matched) {
  for (int d : searchOrder(preferred, static_cast<int>(datasets.size()))) {
    try {
      TrainingData data = prepareTrainingData(*datasets[static_cast<std::size_t>(d)]);
      if (data.rows.cols() != crbm.inputDimension()) continue;
      matched = std::move(data);
      return d;
    } catch (const std::exception&) {
      continue;
    }
  }
  return -1;
}

ModelLoadResult loadModel(const std::string& path,
                          const std::vector<std::shared_ptr<const Dataset>>& datasets,
                          int preferred) {
  ModelLoadResult result;
  std::ifstream in(path);
  std::string magic;
  in >> magic;
  in.close();
  if (magic == "motionlab-crbm") {
    auto crbm = std::make_shared<const Crbm>(loadCrbmFile(path));
    TrainingData data;
    result.datasetIndex = matchCrbmData(*crbm, datasets, preferred, data);
    if (result.datasetIndex >= 0) result.crbm.data = std::make_shared<const TrainingData>(data);
    result.crbm.epoch = result.crbm.totalEpochs = crbm->trainedEpochs;
    result.crbm.reconstructionError = std::numeric_limits<double>::quiet_NaN();
    result.crbm.trainFreeEnergy = result.crbm.heldOutFreeEnergy = result.crbm.reconstructionError;
    result.crbm.model = crbm;
    return result;
  }
  std::string description;
  auto model = std::make_shared<const GpLatentModel>(loadGpModelFile(path, &description));
  result.gp = true;
  result.description = QString::fromStdString(description);
  TrainingData data;
  result.datasetIndex = matchGpData(*model, datasets, preferred, data);
  if (result.datasetIndex < 0) {
    // Not trained on an open data set: the model's own rows, with no skeleton to show them on.
    data = TrainingData();
    data.rows = model->trainingData();
    data.ranges = model->sequences();
    data.times = model->times();
    for (std::size_t q = 0; q < data.ranges.size(); ++q) {
      data.names.push_back("sequence " + std::to_string(q + 1));
      data.labels.emplace_back();
      data.datasetSequence.push_back(-1);
    }
  }
  GpSnapshot& s = result.snapshot;
  s.iteration = model->trainedIterations();
  s.totalIterations = model->options().iterations;
  s.final = true;
  s.means = model->latentMeans();
  s.variances = model->latentVariances();
  s.ardWeights = model->ardWeights();
  s.noisePrecision = model->noisePrecision();
  s.model = model;
  s.data = std::make_shared<const TrainingData>(std::move(data));
  return result;
}

// The bones of one raw frame, whatever the skeleton kind (none: no bones).
BoneSegments segmentsOf(const Dataset& data, const Eigen::VectorXd& frame) {
  if (!data.skeleton) return {};
  return std::visit(
      [&frame](const auto& skeleton) -> BoneSegments {
        using T = std::decay_t<decltype(skeleton)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return {};
        } else {
          return skeletonSegments(skeleton, frame);
        }
      },
      *data.skeleton);
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("MotionLab"));

  view_ = new SkeletonView;
  playback_ = new PlaybackControls;
  playback_->setEnabled(false);
  auto* centre = new QWidget;
  auto* centreLayout = new QVBoxLayout(centre);
  centreLayout->setContentsMargins(0, 0, 0, 0);
  centreLayout->setSpacing(0);
  centreLayout->addWidget(view_, 1);
  centreLayout->addWidget(playback_);
  setCentralWidget(centre);
  connect(playback_, &PlaybackControls::frameChanged, this, &MainWindow::showFrame);
  connect(playback_, &PlaybackControls::overlayChoiceChanged, this, &MainWindow::recomputeOverlay);

  tree_ = new QTreeWidget;
  tree_->setColumnCount(3);
  tree_->setHeaderLabels({tr("Name"), tr("Frames"), tr("Labels")});
  tree_->setRootIsDecorated(true);
  tree_->setUniformRowHeights(true);
  tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  connect(tree_, &QTreeWidget::currentItemChanged, this,
          [this](QTreeWidgetItem* current, QTreeWidgetItem*) { onCurrentItemChanged(current); });

  // Under the sequences, the selected one's channels with the playback frame marked.
  channelPlot_ = new ChannelPlot;
  auto* browser = new QSplitter(Qt::Vertical);
  browser->setObjectName("browserSplitter");
  browser->addWidget(tree_);
  browser->addWidget(channelPlot_);
  browser->setStretchFactor(0, 3);
  browser->setStretchFactor(1, 2);
  datasetsDock_ = new QDockWidget(tr("Data sets"), this);
  datasetsDock_->setObjectName("datasetsDock");
  datasetsDock_->setWidget(browser);
  addDockWidget(Qt::LeftDockWidgetArea, datasetsDock_);

  dashboard_ = new TrainingDashboard;
  trainingDock_ = new QDockWidget(tr("Training"), this);
  trainingDock_->setObjectName("trainingDock");
  trainingDock_->setWidget(dashboard_);
  addDockWidget(Qt::RightDockWidgetArea, trainingDock_);
  connect(dashboard_, &TrainingDashboard::trainingStarted, this, [this] {
    trainedDataset_ = dashboardDataset_;
    statusBar()->showMessage(tr("Training…"));
  });
  connect(dashboard_, &TrainingDashboard::gpSnapshot, this, &MainWindow::onGpSnapshot);
  connect(dashboard_, &TrainingDashboard::modelSaved, this,
          [this](const QString& path, const QString& error) {
            if (error.isEmpty())
              statusBar()->showMessage(tr("Saved the model to %1").arg(path));
            else
              reportError(tr("Could not save the model"), error);
          });
  connect(dashboard_, &TrainingDashboard::crbmEpoch, this, &MainWindow::onCrbmEpoch);
  connect(dashboard_, &TrainingDashboard::trainingFinished, this,
          [this](bool cancelled, const QString& error) {
            latentPanel_->flushPendingSnapshot();  // the run's last model, without waiting
            statusBar()->showMessage(!error.isEmpty() ? tr("Training failed: %1").arg(error)
                                     : cancelled      ? tr("Training cancelled")
                                                      : tr("Training finished"));
          });

  latentPanel_ = new LatentPanel;
  latentDock_ = new QDockWidget(tr("Latent space"), this);
  latentDock_->setObjectName("latentDock");
  latentDock_->setWidget(latentPanel_);
  addDockWidget(Qt::BottomDockWidgetArea, latentDock_);
  connect(latentPanel_->view(), &LatentView::pointPicked, this, &MainWindow::onLatentPicked);
  // The side docks run the full height; the latent space sits under the pose.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  resizeDocks({datasetsDock_, trainingDock_}, {280, 430}, Qt::Horizontal);
  resizeDocks({latentDock_}, {360}, Qt::Vertical);

  createMenus();
  setAcceptDrops(true);
  QSettings settings;
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  statusBar()->showMessage(tr("Ready"));
}

void MainWindow::closeEvent(QCloseEvent* event) {
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  QMainWindow::closeEvent(event);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) {
      event->acceptProposedAction();
      return;
    }
}

void MainWindow::dropEvent(QDropEvent* event) {
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) openFileInBackground(url.toLocalFile());
  event->acceptProposedAction();
}

QStringList MainWindow::recentFiles() const { return RecentFilesReaction::entries(); }
static_assert(MainWindow::kMaxRecentFiles == RecentFilesReaction::kMaxEntries);

MainWindow::~MainWindow() = default;

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open…"));
  open->setShortcut(QKeySequence::Open);
  new OpenFileReaction(open, *this);  // owned by its action, as every reaction
  new OpenBenchmarkReaction(file->addAction(tr("Open CMU-35 &benchmark")), *this);
  recent_ = new RecentFilesReaction(file->addMenu(tr("Open &recent")), *this);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"));
  quit->setShortcut(QKeySequence::Quit);
  new QuitReaction(quit, *this);

  QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
  viewMenu->addAction(datasetsDock_->toggleViewAction());
  viewMenu->addAction(trainingDock_->toggleViewAction());
  viewMenu->addAction(latentDock_->toggleViewAction());

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  new AboutReaction(help->addAction(tr("&About MotionLab")), *this);
}

void MainWindow::openDatasetInBackground(const QString& nameOrPath, const QString& skeletonPath) {
  statusBar()->showMessage(tr("Opening %1…").arg(nameOrPath));
  const std::string source = nameOrPath.toStdString();
  const std::string skeleton = skeletonPath.toStdString();
  // Parsing 33 motion files takes long enough to freeze the window: do it on the pool.
  auto* watcher = new QFutureWatcher<LoadResult>(this);
  const QString skeletonForRecent = skeletonPath;
  connect(watcher, &QFutureWatcher<LoadResult>::finished, this,
          [this, watcher, nameOrPath, skeletonForRecent] {
            const LoadResult result = watcher->result();
            watcher->deleteLater();
            if (result.dataset) {
              if (nameOrPath != QStringLiteral("cmu35"))
                recent_->remember(nameOrPath, skeletonForRecent);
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

bool MainWindow::isModelFile(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return false;
  const QByteArray head = file.read(32);
  return head.startsWith("motionlab-gp-model") || head.startsWith("motionlab-crbm");
}

void MainWindow::openFileInBackground(const QString& path, const QString& skeletonPath) {
  if (skeletonPath.isEmpty() && isModelFile(path))
    openModelInBackground(path);
  else
    openDatasetInBackground(path, skeletonPath);
}

void MainWindow::openModelInBackground(const QString& path) {
  statusBar()->showMessage(tr("Opening the model %1…").arg(path));
  const std::string file = path.toStdString();
  const std::vector<std::shared_ptr<const Dataset>> datasets = datasets_;  // immutable data
  const int preferred = dashboardDataset_;
  auto* watcher = new QFutureWatcher<ModelLoadResult>(this);
  connect(watcher, &QFutureWatcher<ModelLoadResult>::finished, this, [this, watcher, path] {
    const ModelLoadResult result = watcher->result();
    watcher->deleteLater();
    if (!result.error.isEmpty()) {
      statusBar()->showMessage(tr("Could not open %1").arg(path));
      reportError(tr("Could not open %1").arg(path), result.error);
      emit modelLoadFinished(false);
      return;
    }
    recent_->remember(path, {});
    const QString name = QFileInfo(path).fileName();
    if (result.gp) {
      gp_ = result.snapshot;
      gpDataset_ = result.datasetIndex;
      latentPanel_->showSnapshot(gp_);
      statusBar()->showMessage(
          result.datasetIndex >= 0
              ? tr("Opened %1: %2 latent points, trained on %3")
                    .arg(name)
                    .arg(gp_.means.rows())
                    .arg(QString::fromStdString(
                        datasets_[static_cast<std::size_t>(result.datasetIndex)]->name))
              : tr("Opened %1: %2 latent points (its training data are not open: no overlay)")
                    .arg(name)
                    .arg(gp_.means.rows()));
    } else {
      crbm_ = result.crbm;
      crbmDataset_ = result.datasetIndex;
      statusBar()->showMessage(
          result.datasetIndex >= 0
              ? tr("Opened %1: CRBM of order %2, %3 hidden units; generation is offered as an "
                   "overlay")
                    .arg(name)
                    .arg(crbm_.model->order)
                    .arg(crbm_.model->hiddenCount())
              : tr("Opened %1: open a data set of %2 channels to generate from it")
                    .arg(name)
                    .arg(crbm_.model->inputDimension()));
    }
    updateOverlayChoices();
    recomputeOverlay();
    emit modelLoadFinished(true);
  });
  watcher->setFuture(QtConcurrent::run([file, datasets, preferred]() -> ModelLoadResult {
    try {
      return loadModel(file, datasets, preferred);
    } catch (const std::exception& error) {
      ModelLoadResult failed;
      failed.error = QString::fromUtf8(error.what());
      return failed;
    } catch (...) {
      ModelLoadResult failed;
      failed.error = QStringLiteral("unknown error");
      return failed;
    }
  }));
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
  dashboardDataset_ = datasetIndex;
  dashboard_->setDataset(datasets_.back());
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
  showSequence(current->data(0, kDatasetRole).toInt(), sequence);
}

void MainWindow::showSequence(int datasetIndex, int sequenceIndex) {
  const Dataset& data = *datasets_.at(static_cast<std::size_t>(datasetIndex));
  const Sequence& sequence = data.sequences.at(static_cast<std::size_t>(sequenceIndex));
  currentDataset_ = datasetIndex;
  currentSequence_ = sequenceIndex;
  reframe_ = true;
  overlayFrames_.resize(0, 0);
  QStringList channels;
  for (const std::string& channel : data.channelNames) channels << QString::fromStdString(channel);
  channelPlot_->setSequence(QString::fromStdString(sequence.name), sequence.frames, channels);
  playback_->setSequence(static_cast<int>(sequence.frames.rows()), data.frameRate);
  recomputeOverlay();
  showFrame(0);
}

void MainWindow::showFrame(int frame) {
  if (currentDataset_ < 0) return;
  const Dataset& data = *datasets_.at(static_cast<std::size_t>(currentDataset_));
  const Sequence& sequence = data.sequences.at(static_cast<std::size_t>(currentSequence_));
  const QString name = QString::fromStdString(sequence.name);
  const int frames = static_cast<int>(sequence.frames.rows());
  if (frames == 0) {
    view_->setSegments({});
    statusBar()->showMessage(tr("%1 has no frames").arg(name));
    return;
  }
  if (!data.skeleton) {
    view_->setSegments({});
    statusBar()->showMessage(tr("%1: %2 frames, no skeleton to show").arg(name).arg(frames));
    return;
  }
  frame = std::clamp(frame, 0, frames - 1);
  channelPlot_->setCurrentFrame(frame);
  try {
    const BoneSegments segments = segmentsOf(data, sequence.frames.row(frame).transpose());
    BoneSegments overlay;
    const int row = frame - overlayStart_;
    if (row >= 0 && row < overlayFrames_.rows())
      overlay = segmentsOf(data, overlayFrames_.row(row).transpose());
    view_->setPose(segments, overlay, !reframe_);
    reframe_ = false;
    if (!playback_->isPlaying())
      statusBar()->showMessage(tr("%1: frame %2 of %3").arg(name).arg(frame + 1).arg(frames));
  } catch (const std::exception& error) {
    view_->setSegments({});
    reportError(tr("Cannot show %1").arg(name), QString::fromUtf8(error.what()));
  }
  // The same frame in the latent space, when the latest GP model was trained on it.
  const TrainingData* trained = gp_.data.get();
  const int t = trainingSequenceOf(trained, gpDataset_, currentDataset_, currentSequence_);
  if (t >= 0)
    latentPanel_->view()->setSelected(t, frame - trained->rawFrameOffset);
  else
    latentPanel_->view()->setSelected(-1, -1);
}

int MainWindow::trainingSequenceOf(const TrainingData* data, int modelDataset, int datasetIndex,
                                   int sequenceIndex) const {
  if (!data || modelDataset < 0 || datasetIndex != modelDataset) return -1;
  for (std::size_t t = 0; t < data->datasetSequence.size(); ++t)
    if (data->datasetSequence[t] == sequenceIndex) return static_cast<int>(t);
  return -1;
}

void MainWindow::selectFrame(int datasetIndex, int sequenceIndex, int frame) {
  QTreeWidgetItem* top = tree_->topLevelItem(datasetIndex);
  if (!top || sequenceIndex < 0 || sequenceIndex >= top->childCount()) return;
  tree_->setCurrentItem(top->child(sequenceIndex));  // shows the sequence if it is new
  playback_->pause();
  playback_->setCurrentFrame(frame);
  showFrame(playback_->currentFrame());
}

void MainWindow::onGpSnapshot(const GpSnapshot& snapshot) {
  gp_ = snapshot;
  gpDataset_ = trainedDataset_;
  latentPanel_->queueSnapshot(snapshot);  // coalesced: a burst costs one draw
  updateOverlayChoices();
  if (playback_->overlayBox()->currentText() == tr("GP reconstruction")) recomputeOverlay();
}

void MainWindow::onCrbmEpoch(const CrbmEpochUpdate& update) {
  crbm_ = update;
  crbmDataset_ = trainedDataset_;
  updateOverlayChoices();
  // Generating a sequence costs more than an epoch of a small model: refresh now and then.
  if (playback_->overlayBox()->currentText() == tr("CRBM generation") &&
      (update.epoch % 10 == 0 || update.epoch == update.totalEpochs))
    recomputeOverlay();
}

void MainWindow::onLatentPicked(int trainingSequence, int row) {
  const TrainingData* data = gp_.data.get();
  if (!data || trainingSequence < 0 || trainingSequence >= data->sequenceCount()) return;
  // The overlay then shows the pose the picked latent point decodes to.
  const int gpChoice = playback_->overlayBox()->findText(tr("GP reconstruction"));
  if (gpChoice > 0) playback_->overlayBox()->setCurrentIndex(gpChoice);
  const int sequence = data->datasetSequence[static_cast<std::size_t>(trainingSequence)];
  if (gpDataset_ < 0 || sequence < 0) return;  // a model whose data are not open
  selectFrame(gpDataset_, sequence, rawFrameOfRow(*data, row));
}

void MainWindow::updateOverlayChoices() {
  QStringList choices;
  if (gp_.model) choices << tr("GP reconstruction");
  if (crbm_.model) choices << tr("CRBM generation");
  if (playback_->overlayBox()->count() != choices.size() + 1) playback_->setOverlayChoices(choices);
}

// One decoding at a time on the pool: a request while one runs marks it stale, and the newest
// state is decoded when it ends (live snapshots would otherwise queue predictions).
void MainWindow::recomputeOverlay() {
  if (overlayBusy_) {
    overlayDirty_ = true;
    return;
  }
  overlayDirty_ = false;
  const QString choice = playback_->overlayBox()->currentText();
  const bool gp = choice == tr("GP reconstruction") && gp_.model;
  const bool crbm = choice == tr("CRBM generation") && crbm_.model;
  const std::shared_ptr<const TrainingData> data = gp ? gp_.data : crbm ? crbm_.data : nullptr;
  const int t = trainingSequenceOf(data.get(), gp ? gpDataset_ : crbmDataset_, currentDataset_,
                                   currentSequence_);
  if (t < 0) {
    if (overlayFrames_.size() > 0) {
      overlayFrames_.resize(0, 0);
      showFrame(playback_->currentFrame());
    }
    return;
  }
  const Eigen::MatrixXd raw = datasets_[static_cast<std::size_t>(currentDataset_)]
                                  ->sequences[static_cast<std::size_t>(currentSequence_)]
                                  .frames;
  const RowRange range = data->ranges[static_cast<std::size_t>(t)];
  const GpSnapshot gpSnapshot = gp ? gp_ : GpSnapshot{};
  const std::shared_ptr<const Crbm> crbmModel = crbm ? crbm_.model : nullptr;
  overlayBusy_ = true;
  auto* watcher = new QFutureWatcher<OverlayResult>(this);
  connect(watcher, &QFutureWatcher<OverlayResult>::finished, this, [this, watcher] {
    const OverlayResult result = watcher->result();
    watcher->deleteLater();
    overlayBusy_ = false;
    if (overlayDirty_) {  // the model or the sequence changed meanwhile
      recomputeOverlay();
      return;
    }
    if (!result.error.isEmpty()) statusBar()->showMessage(result.error);
    overlayFrames_ = result.frames;
    overlayStart_ = result.start;
    showFrame(playback_->currentFrame());
  });
  watcher->setFuture(
      QtConcurrent::run([data, raw, range, gpSnapshot, crbmModel]() -> OverlayResult {
        const BackgroundPriority priority;
        OverlayResult result;
        try {
          if (gpSnapshot.model) {
            // predict(mu, S) row by row: each latent point decodes to one pose.
            const Eigen::MatrixXd mu = gpSnapshot.means.middleRows(range.start, range.size());
            Eigen::MatrixXd S = Eigen::MatrixXd::Zero(mu.rows(), mu.cols());
            if (gpSnapshot.variances.rows() == gpSnapshot.means.rows())
              S = gpSnapshot.variances.middleRows(range.start, range.size());
            Eigen::MatrixXd mean;
            gpSnapshot.model->predict(mu, S, mean);
            const int previous = std::max(0, data->rawFrameOffset - 1);
            result.frames = decodeToRaw(*data, mean, raw.row(previous).transpose());
            result.start = data->rawFrameOffset;
          } else if (crbmModel) {
            const int order = crbmModel->order;
            const int count = range.size() - order;
            if (count > 0) {
              const Eigen::MatrixXd seed = data->rows.middleRows(range.start, order);
              const Eigen::MatrixXd generated = generateCrbm(*crbmModel, seed, count, {});
              const int previous = std::max(0, order + data->rawFrameOffset - 1);
              result.frames = decodeToRaw(*data, generated, raw.row(previous).transpose());
              result.start = order + data->rawFrameOffset;
            }
          }
        } catch (const std::exception& error) {
          result.frames.resize(0, 0);
          result.error = QString::fromUtf8(error.what());
        }
        return result;
      }));
}

void MainWindow::reportError(const QString& title, const QString& message) {
  lastError_ = title + QStringLiteral(": ") + message;
  if (interactive_) {
    QMessageBox::critical(this, title, message);
  } else {
    qCritical("%s: %s", qUtf8Printable(title), qUtf8Printable(message));
  }
}

}  // namespace motionlab
