// The main window (main_window.h): builds the docks, wires their signals and keeps the views
// on one frame; what opens and exports files is in main_window_files.cpp, the latent views'
// picks and marks in main_window_latent.cpp. Menu actions are reactions (app/gui/reactions/).
#include "app/gui/main_window.h"

#include <QCloseEvent>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QSettings>
#include <QShowEvent>
#include <QUrl>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHeaderView>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>
#include <QSplitter>
#include <QStatusBar>
#include <QStringList>
#include <QTimer>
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

#include "app/gui/authoring/authoring_controller.h"
#include "app/gui/foot_contacts.h"
#include "app/gui/overlay_job.h"
#include "app/gui/reactions/analysis_reactions.h"
#include "app/gui/reactions/demo_tour.h"
#include "app/gui/reactions/file_reactions.h"
#include "app/gui/reactions/help_reactions.h"
#include "app/gui/reactions/view_reactions.h"
#include "app/gui/video_controller.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "core/motion/skeleton_conversion.h"
#include "core/rbm/crbm.h"
#include "io/asf_amc.h"
#include "io/bvh.h"
#include "io/crbm_file.h"
#include "io/csv.h"
#include "io/datasets.h"
#include "io/gp_model_file.h"
#include "widgets/background_pool.h"
#include "widgets/background_priority.h"
#include "widgets/channel_plot.h"
#include "widgets/latent_models.h"
#include "widgets/latent_view.h"
#include "widgets/physics_panel.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/training_data.h"

namespace motionlab {

namespace {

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
  connect(playback_, &PlaybackControls::playingChanged, this, &MainWindow::showPlaybackStatus);
  connect(playback_, &PlaybackControls::resetViewRequested, this, &MainWindow::resetViews);

  tree_ = new QTreeWidget;
  tree_->setColumnCount(3);
  tree_->setHeaderLabels({tr("Name"), tr("Frames"), tr("Labels")});
  tree_->setRootIsDecorated(true);
  tree_->setUniformRowHeights(true);
  // Fixed starting widths, not "resize to contents": a long label would widen the dock and
  // the window. Narrow columns elide; each item's tool tip holds its full text.
  tree_->header()->setSectionResizeMode(QHeaderView::Interactive);
  tree_->header()->setStretchLastSection(true);
  tree_->setColumnWidth(
      0, tree_->fontMetrics().horizontalAdvance(QStringLiteral("cmu35 (35_01)")) + 30);
  tree_->setColumnWidth(1, tree_->fontMetrics().horizontalAdvance(QStringLiteral("Frames0")) + 8);
  tree_->setTextElideMode(Qt::ElideRight);
  connect(tree_, &QTreeWidget::currentItemChanged, this,
          [this](QTreeWidgetItem* current, QTreeWidgetItem*) { onCurrentItemChanged(current); });
  tree_->setContextMenuPolicy(Qt::CustomContextMenu);  // Close Data Set on a right click
  connect(tree_, &QWidget::customContextMenuRequested, this, &MainWindow::showDatasetMenu);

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
  connect(dashboard_, &TrainingDashboard::trainingStarted, this, [this](ModelFamily family) {
    trainedDataset_ = dashboardDataset_;
    // For a while only: the dock shows the run's state (paused, step, cancelled) from here on.
    statusBar()->showMessage(
        tr("Training %1: its progress is in the Training dock").arg(modelFamilyName(family)), 5000);
    modelPath_.clear();  // the next model is a new one
    modelUnsaved_ = false;
    updateTitle();
  });
  connect(dashboard_, &TrainingDashboard::gpSnapshot, this, &MainWindow::onGpSnapshot);
  connect(dashboard_, &TrainingDashboard::modelSaved, this,
          [this](const QString& path, const QString& error) {
            if (error.isEmpty()) {
              statusBar()->showMessage(tr("Saved the model to %1").arg(path));
              modelPath_ = path;
              modelUnsaved_ = false;
              authoring_->onModelSaved(path);
              recent_->remember(path, {});
            } else {
              pendingClose_ = PendingClose::None;  // the window stays open with the work
              reportError(tr("Could not save the model"), error);
            }
            updateTitle();
            emit modelSaveFinished(error.isEmpty());
            if (error.isEmpty()) finishPendingClose();
          });
  connect(dashboard_, &TrainingDashboard::crbmEpoch, this, &MainWindow::onCrbmEpoch);
  // The checkpoint the run kept replaces the last epoch's model (generation, export).
  connect(dashboard_, &TrainingDashboard::crbmCheckpointChosen, this,
          [this](const CrbmEpochUpdate& update) { adoptCrbm(update, true); });
  connect(
      dashboard_, &TrainingDashboard::trainingFinished, this,
      [this](bool cancelled, const QString& error) {
        latentPanel_->flushPendingSnapshot();  // the run's last model, without waiting
        const QString what =
            isGpFamily(dashboard_->savableFamily()) ? tr("iterations") : tr("epochs");
        statusBar()->showMessage(
            !error.isEmpty() ? tr("Training failed: %1").arg(error)
            : cancelled
                ? tr("Training cancelled after %1 %2").arg(dashboard_->lastIteration()).arg(what)
                : tr("Training finished after %1 %2").arg(dashboard_->lastIteration()).arg(what));
        modelUnsaved_ = dashboard_->hasSavableModel();
        updateTitle();
        finishPendingClose();
      });

  latentPanel_ = new LatentPanel;
  // View > Split latent view: beside it, in the same dock (docks tabbed with it then widen
  // the window less), a second panel with its own model and axes.
  latentModels_ = new LatentModelList(this);
  secondLatentPanel_ = new LatentPanel;
  secondLatentPanel_->setModelList(latentModels_);
  secondLatentPanel_->hide();
  latentSplit_ = new QSplitter(Qt::Horizontal);
  latentSplit_->setObjectName("latentSplitter");
  latentSplit_->addWidget(latentPanel_);
  latentSplit_->addWidget(secondLatentPanel_);
  latentDock_ = new QDockWidget(tr("Latent space"), this);
  latentDock_->setObjectName("latentDock");
  latentDock_->setWidget(latentSplit_);
  addDockWidget(Qt::BottomDockWidgetArea, latentDock_);
  connect(latentPanel_->view(), &LatentView::pointPicked, this, &MainWindow::onLatentPicked);
  connect(secondLatentPanel_->view(), &LatentView::pointPicked, this,
          &MainWindow::onSecondLatentPicked);
  for (LatentPanel* panel : {latentPanel_, secondLatentPanel_})  // channels, speed, gait phase
    panel->setDatasetLookup([this](const TrainingData& data) -> std::shared_ptr<const Dataset> {
      const int index = datasetIndexNamed(QString::fromStdString(data.datasetName));
      return index >= 0 ? datasets_[static_cast<std::size_t>(index)] : nullptr;
    });
  // The side docks run the full height; the latent space sits under the pose.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  resizeDocks({datasetsDock_, trainingDock_}, {280, 430}, Qt::Horizontal);
  resizeDocks({latentDock_}, {360}, Qt::Vertical);

  contacts_ = new FootContacts(this);
  video_ = new VideoController(*this);          // its dock, and its entries in the menus
  authoring_ = new AuthoringController(*this);  // the Authoring dock, projects, undo
  // The Physics dock: the report of the motion shown, tabbed with the latent space.
  physicsPanel_ = new PhysicsPanel;
  physicsDock_ = new QDockWidget(tr("Physics"), this);
  physicsDock_->setObjectName("physicsDock");
  physicsDock_->setWidget(physicsPanel_);
  addDockWidget(Qt::BottomDockWidgetArea, physicsDock_);
  tabifyDockWidget(authoring_->dockWidget(), physicsDock_);
  latentDock_->raise();
  connect(physicsPanel_, &PhysicsPanel::cleanupToggled, this, [this] { recomputeOverlay(); });
  connect(physicsPanel_, &PhysicsPanel::detailToggled, this, [this] { recomputeOverlay(); });
  connect(physicsDock_, &QDockWidget::visibilityChanged, this, [this](bool visible) {
    if (visible) recomputeOverlay();  // raised: its report of what is shown now
  });
  createMenus();
  setAcceptDrops(true);
  QSettings settings;
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  layoutRestored_ = restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  statusBar()->showMessage(tr("Ready"));
  updateTitle();
}

MainWindow::UnsavedAnswer MainWindow::askAboutUnsaved(const QString& question) {
  if (unsavedPrompt_) return unsavedPrompt_(question);
  if (!interactive_) return UnsavedAnswer::Discard;
  const auto button = QMessageBox::question(
      this, tr("Unsaved model"), question,
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  return button == QMessageBox::Save      ? UnsavedAnswer::Save
         : button == QMessageBox::Discard ? UnsavedAnswer::Discard
                                          : UnsavedAnswer::Cancel;
}

bool MainWindow::hasUnsavedModel() const { return modelUnsaved_ && dashboard_->hasSavableModel(); }

void MainWindow::updateTitle() {
  QString what;
  if (dashboardDataset_ >= 0)
    what = QString::fromStdString(datasets_[static_cast<std::size_t>(dashboardDataset_)]->name);
  QString model;
  if (!modelPath_.isEmpty())
    model = QFileInfo(modelPath_).fileName();
  else if (dashboard_->hasSavableModel() || dashboard_->isRunning())
    model = tr("unsaved %1").arg(modelFamilyName(dashboard_->savableFamily()));
  else if (!openedModel_.isEmpty())
    model = QFileInfo(openedModel_).fileName();
  if (!model.isEmpty()) what = what.isEmpty() ? model : model + QStringLiteral(" – ") + what;
  // [*] is where Qt shows the unsaved mark.
  setWindowTitle(what.isEmpty() ? tr("MotionLab[*]") : what + tr("[*] – MotionLab"));
  setWindowModified(hasUnsavedModel() || dashboard_->isRunning());
}

QString MainWindow::askModelSavePath() {
  const QString suggestion =
      !modelPath_.isEmpty()
          ? modelPath_
          : (isGpFamily(dashboard_->savableFamily())
                 ? modelFamilyName(dashboard_->savableFamily()).toLower().remove(QLatin1Char(' '))
                 : QStringLiteral("crbm")) +
                QStringLiteral(".model");
  if (savePathPrompt_) return savePathPrompt_(suggestion);
  return QFileDialog::getSaveFileName(this, tr("Save model"), suggestion,
                                      tr("MotionLab model (*.model);;All files (*)"));
}

bool MainWindow::saveModelTo(const QString& path) {
  if (path.isEmpty() || !dashboard_->saveModel(path)) return false;
  statusBar()->showMessage(tr("Saving the model to %1…").arg(path));
  return true;
}

void MainWindow::resetViews() {
  view_->resetCamera();
  view_->requestRender();
  latentPanel_->view()->resetCamera();
  latentPanel_->view()->requestRender();
  secondLatentPanel_->view()->resetCamera();
  statusBar()->showMessage(tr("Views reset"), 2000);
}

void MainWindow::finishPendingClose() {
  if (pendingClose_ == PendingClose::None) return;
  if (pendingClose_ == PendingClose::AfterTraining) {
    if (dashboard_->isRunning()) return;
    if (!pendingSavePath_.isEmpty()) {  // Save was chosen: the model so far, then close
      const QString path = pendingSavePath_;
      pendingSavePath_.clear();
      pendingClose_ = PendingClose::AfterSave;
      if (!saveModelTo(path)) pendingClose_ = PendingClose::None;
      return;
    }
  }
  pendingClose_ = PendingClose::None;
  closeConfirmed_ = true;
  QTimer::singleShot(0, this, &QWidget::close);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  // Authored work first: saving a project is synchronous, the model's save may have to wait
  // for training to stop.
  if (!closeConfirmed_ && pendingClose_ == PendingClose::None && authoring_->hasUnsavedWork()) {
    const UnsavedAnswer answer = askAboutUnsaved(
        tr("The authored motion (its path, pins and edited point) is not saved in a project. "
           "Save the project before closing?"));
    if (answer == UnsavedAnswer::Cancel) {
      event->ignore();
      return;
    }
    if (answer == UnsavedAnswer::Save) {
      const QString path = authoring_->askProjectSavePath();
      if (path.isEmpty() || !authoring_->saveProject(path)) {  // cancelled or failed: stay open
        event->ignore();
        return;
      }
    }
  }
  const bool running = dashboard_->isRunning();
  if (!closeConfirmed_ && (running || hasUnsavedModel())) {
    event->ignore();
    if (pendingClose_ != PendingClose::None) return;  // already on its way out
    const QString question =
        running ? tr("A model is training. Stop it and save the model so far before closing?")
                : tr("The trained %1 model is not saved. Save it before closing?")
                      .arg(modelFamilyName(dashboard_->savableFamily()));
    const UnsavedAnswer answer = askAboutUnsaved(question);
    if (answer == UnsavedAnswer::Cancel) return;
    QString path;
    if (answer == UnsavedAnswer::Save) {
      path = askModelSavePath();
      if (path.isEmpty()) return;  // the dialog was cancelled: stay open
    }
    if (running) {
      pendingClose_ = PendingClose::AfterTraining;
      pendingSavePath_ = path;
      statusBar()->showMessage(tr("Stopping the training before closing…"));
      dashboard_->cancel();  // finishPendingClose() goes on when it has ended
      return;
    }
    if (!path.isEmpty()) {
      pendingClose_ = PendingClose::AfterSave;
      if (!saveModelTo(path)) pendingClose_ = PendingClose::None;
      return;
    }
  }
  closeConfirmed_ = false;  // a window shown again asks again
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  QMainWindow::closeEvent(event);
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (shownOnce_ || layoutRestored_) return;
  shownOnce_ = true;
  // 360 pixels of latent dock under the skeleton where there is room; on a short screen (768
  // rows at 150%: 512 logical) at most 45% of the height, so that the skeleton view keeps
  // about as much.
  const int latent = std::min(360, static_cast<int>(0.45 * height()));
  resizeDocks({latentDock_}, {latent}, Qt::Vertical);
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
  video_->addOpenActions(file);
  QAction* closeData = file->addAction(tr("&Close Data Set"));
  closeData->setObjectName("closeDatasetAction");
  closeData->setShortcut(QKeySequence::Close);
  new CloseDatasetReaction(closeData, *this);
  file->addSeparator();
  QAction* exportMotion = file->addAction(tr("&Export Motion…"));
  exportMotion->setObjectName("exportMotionAction");
  exportMotion->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  new ExportMotionReaction(exportMotion, *this);
  video_->addExportActions(file);
  addExportFigureActions(file->addMenu(tr("Export &Figure")), *this);
  QAction* save = file->addAction(tr("&Save Model"));
  save->setObjectName("saveModelAction");
  save->setShortcut(QKeySequence::Save);
  new SaveModelReaction(save, *this, SaveModelReaction::Mode::Save);
  QAction* saveAs = file->addAction(tr("Save Model &As…"));
  saveAs->setObjectName("saveModelAsAction");
  saveAs->setShortcut(QKeySequence::SaveAs);
  new SaveModelReaction(saveAs, *this, SaveModelReaction::Mode::SaveAs);
  authoring_->addProjectActions(file);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"));
  quit->setShortcut(QKeySequence::Quit);
  new QuitReaction(quit, *this);

  authoring_->fillEditMenu(menuBar()->addMenu(tr("&Edit")));
  QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
  viewMenu->addAction(datasetsDock_->toggleViewAction());
  viewMenu->addAction(trainingDock_->toggleViewAction());
  viewMenu->addAction(latentDock_->toggleViewAction());
  viewMenu->addAction(authoring_->dockWidget()->toggleViewAction());
  viewMenu->addAction(video_->dockWidget()->toggleViewAction());
  viewMenu->addAction(physicsDock_->toggleViewAction());
  viewMenu->addAction(contacts_->action());
  QAction* split = viewMenu->addAction(tr("&Split latent view"));
  split->setObjectName("splitLatentViewAction");
  split->setCheckable(true);
  connect(split, &QAction::toggled, secondLatentPanel_, &QWidget::setVisible);
  viewMenu->addSeparator();
  QAction* reset = viewMenu->addAction(tr("&Reset view"));
  reset->setObjectName("resetViewAction");
  reset->setShortcut(Qt::Key_R);
  new ResetViewReaction(reset, *this);

  // Window-wide keys: they work wherever the focus is, except in text fields (a line edit
  // or a spin box takes Space, the arrows, Home and End for itself).
  QMenu* playback = menuBar()->addMenu(tr("&Playback"));
  const struct {
    PlaybackReaction::Kind kind;
    const char* text;
    Qt::Key key;
    const char* name;
  } keys[] = {
      {PlaybackReaction::Kind::PlayPause, "&Play / pause", Qt::Key_Space, "playAction"},
      {PlaybackReaction::Kind::Back, "Step &back", Qt::Key_Left, "stepBackAction"},
      {PlaybackReaction::Kind::Forward, "Step &forward", Qt::Key_Right, "stepForwardAction"},
      {PlaybackReaction::Kind::First, "F&irst frame", Qt::Key_Home, "firstFrameAction"},
      {PlaybackReaction::Kind::Last, "&Last frame", Qt::Key_End, "lastFrameAction"}};
  for (const auto& key : keys) {
    QAction* action = playback->addAction(tr(key.text));
    action->setObjectName(key.name);
    action->setShortcut(key.key);
    new PlaybackReaction(action, *playback_, key.kind);
  }

  QMenu* analysis = menuBar()->addMenu(tr("&Analysis"));
  QAction* taylor = analysis->addAction(tr("&Taylor reconstruction of 35_29…"));
  taylor->setObjectName("taylorReconstructionAction");
  new TaylorReconstructionReaction(taylor, *this);
  video_->addAnalysisActions(analysis);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  QAction* guide = help->addAction(tr("&User guide"));
  guide->setObjectName("userGuideAction");
  guide->setShortcut(QKeySequence::HelpContents);
  new UserGuideReaction(guide, *this);
  QAction* tour = help->addAction(tr("&Demo tour"));
  tour->setObjectName("demoTourAction");
  new DemoTourReaction(tour, *this);
  new AboutReaction(help->addAction(tr("&About MotionLab")), *this);
}

void MainWindow::addDataset(std::shared_ptr<const Dataset> dataset) {
  const int datasetIndex = static_cast<int>(datasets_.size());
  datasets_.push_back(std::move(dataset));
  const Dataset& data = *datasets_.back();

  auto* top = new QTreeWidgetItem(tree_);
  top->setText(0, QString::fromStdString(data.name));
  top->setText(1, QString::number(data.totalFrames()));
  top->setText(2, QString::fromStdString(data.skeletonSummary()));
  top->setToolTip(0, QString::fromStdString(data.name + (data.description.empty() ? "" : "\n") +
                                            data.description));
  top->setToolTip(2, QString::fromStdString(data.skeletonSummary()));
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
    item->setToolTip(0, item->text(0));  // the full text where a narrow column elides it
    item->setToolTip(2, item->text(2));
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
  updateTitle();
  tree_->setCurrentItem(top->childCount() > 0 ? top->child(0) : top);
  if (top->childCount() == 0) showRestPose(data);  // an .asf alone: its skeleton, unposed
}

int MainWindow::datasetIndexNamed(const QString& name) const {
  for (std::size_t d = 0; d < datasets_.size(); ++d)
    if (QString::fromStdString(datasets_[d]->name) == name) return static_cast<int>(d);
  return -1;
}

void MainWindow::showDataset(int datasetIndex) {
  QTreeWidgetItem* top = tree_->topLevelItem(datasetIndex);
  if (!top) return;
  tree_->setCurrentItem(top->childCount() > 0 ? top->child(0) : top);
  tree_->scrollToItem(top);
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
  // The data set picked in the browser is the one the next run trains on.
  const int dataset = current->data(0, kDatasetRole).toInt();
  if (dataset != dashboardDataset_ && dataset >= 0 &&
      dataset < static_cast<int>(datasets_.size()) && !dashboard_->isRunning()) {
    dashboardDataset_ = dataset;
    dashboard_->setDataset(datasets_[static_cast<std::size_t>(dataset)]);
    updateTitle();
  }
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
  if (!video_->plotChannels(datasetIndex, sequence)) {  // a video plots its mean grey level
    QStringList channels;
    for (const std::string& channel : data.channelNames)
      channels << QString::fromStdString(channel);
    channelPlot_->setSequence(QString::fromStdString(sequence.name), sequence.frames, channels,
                              data.frameRate);
  }
  playback_->setSequence(static_cast<int>(sequence.frames.rows()), data.frameRate);
  contacts_->setSequence(datasets_[static_cast<std::size_t>(datasetIndex)], sequenceIndex,
                         [this] { showFrame(playback_->currentFrame()); });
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
  if (video_->showFrame(frame)) return;  // a video's frame: the Video dock shows it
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
    view_->setPose(segments, overlay, !reframe_, contacts_->marksFor(frame));
    reframe_ = false;
    if (!playback_->isPlaying()) {
      const QString feet = contacts_->describe(frame);
      statusBar()->showMessage(tr("%1: frame %2 of %3 (%4 s)")
                                   .arg(name)
                                   .arg(frame + 1)
                                   .arg(frames)
                                   .arg(frame / std::max(1e-9, data.frameRate), 0, 'f', 2) +
                               (feet.isEmpty() ? QString() : QStringLiteral(", ") + feet));
    }
  } catch (const std::exception& error) {
    view_->setSegments({});
    reportError(tr("Cannot show %1").arg(name), QString::fromUtf8(error.what()));
  }
  markFrameInLatentViews(currentDataset_, currentSequence_, frame);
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
  latentModels_->offer(snapshot);         // the second view's choices
  authoring_->onGpSnapshot(snapshot);
  updateOverlayChoices();
  if (playback_->overlayBox()->currentText() == tr("GP reconstruction")) recomputeOverlay();
}

void MainWindow::onCrbmEpoch(const CrbmEpochUpdate& update) {
  // Generating a sequence costs more than an epoch of a small model: refresh now and then.
  adoptCrbm(update, update.epoch % 10 == 0 || update.epoch == update.totalEpochs);
}

void MainWindow::adoptCrbm(const CrbmEpochUpdate& update, bool regenerate) {
  crbm_ = update;
  crbmDataset_ = trainedDataset_;
  updateOverlayChoices();
  if (regenerate && playback_->overlayBox()->currentText() == tr("CRBM generation"))
    recomputeOverlay();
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
  if (currentDataset_ < 0 || currentSequence_ < 0) return;
  const QString choice = playback_->overlayBox()->currentText();
  const bool gp = choice == tr("GP reconstruction") && gp_.model;
  const bool crbm = choice == tr("CRBM generation") && crbm_.model;
  OverlayRequest request;
  request.dataset = datasets_[static_cast<std::size_t>(currentDataset_)];
  request.sequence = currentSequence_;
  request.data = gp ? gp_.data : crbm ? crbm_.data : nullptr;
  const int t = trainingSequenceOf(request.data.get(), gp ? gpDataset_ : crbmDataset_,
                                   currentDataset_, currentSequence_);
  if (t >= 0) {
    request.range = request.data->ranges[static_cast<std::size_t>(t)];
    if (gp) request.gp = gp_;
    if (crbm) request.crbm = crbm_.model;
    request.overlayName = choice;
  } else {
    request.data.reset();  // no overlay for this sequence
  }
  // The Physics dock's reports only while it can be seen (they cost a cleanup).
  request.physics = !physicsDock_->visibleRegion().isEmpty() && physicsDock_->isVisible();
  request.cleanup = request.physics && physicsPanel_->cleanupOverlay();
  request.detail = request.physics && physicsPanel_->detailOverlay();
  if (!request.data && !request.physics) {
    if (overlayFrames_.size() > 0) {
      overlayFrames_.resize(0, 0);
      showFrame(playback_->currentFrame());
    }
    return;
  }
  if (request.physics)
    physicsPanel_->showComputing(
        QString::fromStdString(request.dataset->sequences[currentSequence_].name));
  overlayBusy_ = true;
  auto* watcher = new QFutureWatcher<OverlayResult>(this);
  connect(watcher, &QFutureWatcher<OverlayResult>::finished, this, [this, watcher, request] {
    const OverlayResult result = watcher->result();
    watcher->deleteLater();
    overlayBusy_ = false;
    if (overlayDirty_) {  // the model or the sequence changed meanwhile
      recomputeOverlay();
      return;
    }
    if (!result.error.isEmpty()) statusBar()->showMessage(result.error);
    if (request.physics) physicsPanel_->showReport(result.physicsTable, result.physicsProblem);
    overlayFrames_ = result.frames;
    overlayStart_ = result.start;
    showFrame(playback_->currentFrame());
  });
  watcher->setFuture(
      QtConcurrent::run(backgroundPool(), [request] { return computeOverlay(request); }));
}

// The status bar while playing says so (the frame number would go stale at once).
void MainWindow::showPlaybackStatus() {
  if (currentDataset_ < 0) return;
  if (!playback_->isPlaying()) {
    showFrame(playback_->currentFrame());
    return;
  }
  const Dataset& data = *datasets_.at(static_cast<std::size_t>(currentDataset_));
  const Sequence& sequence = data.sequences.at(static_cast<std::size_t>(currentSequence_));
  statusBar()->showMessage(tr("Playing %1 at %2 fps × %3 (frames are dropped to keep time)")
                               .arg(QString::fromStdString(sequence.name))
                               .arg(data.frameRate, 0, 'g', 4)
                               .arg(playback_->speed(), 0, 'g', 3));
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
