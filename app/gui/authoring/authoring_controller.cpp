// The main window's authoring (authoring_controller.h).
#include "app/gui/authoring/authoring_controller.h"

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeySequence>
#include <QMenu>
#include <QMessageBox>
#include <QStatusBar>
#include <QUndoStack>

#include <exception>

#include "app/gui/authoring/authoring_panel.h"
#include "app/gui/authoring/project_reactions.h"
#include "app/gui/main_window.h"
#include "io/project_file.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"

namespace motionlab {

AuthoringController::AuthoringController(MainWindow& window) : QObject(&window), window_(window) {
  panel_ = new AuthoringPanel;
  panel_->setObjectName("authoringPanel");
  dock_ = new QDockWidget(tr("Authoring"), &window);
  dock_->setObjectName("authoringDock");
  dock_->setWidget(panel_);
  window.addDockWidget(Qt::BottomDockWidgetArea, dock_);
  window.tabifyDockWidget(window.latentDock_, dock_);
  window.latentDock_->raise();  // the latent space stays in front until Authoring is picked
  autosave_ = new ProjectAutosave(*panel_, this);

  // The edited pose replaces the shown frame (playback pauses: it would draw over it).
  connect(panel_, &AuthoringPanel::posePreview, this, [this](const BoneSegments& segments) {
    if (segments.empty()) return;
    window_.playback_->pause();
    window_.view_->setPose(segments, {}, true);
    // Its feet and hands can be dragged: released, the joint is pinned there (latent IK).
    const std::shared_ptr<const AuthoringModel> model = panel_->model();
    if (model && model->canPin() && model->asfSkeleton()) {
      std::vector<int> joints;
      for (const AuthoringModel::Effector& effector : model->effectors())
        joints.push_back(model->asfSkeleton()->findBone(effector.bone));
      window_.view_->setDraggableJoints(std::move(joints));
    }
  });
  connect(window_.view_, &SkeletonView::jointReleased, this,
          [this](int segment, const Eigen::Vector3d& world) {
            const std::shared_ptr<const AuthoringModel> model = panel_->model();
            const AsfSkeleton* skeleton = model ? model->asfSkeleton() : nullptr;
            if (!skeleton || segment < 0 || segment >= static_cast<int>(skeleton->bones.size()))
              return;
            // The authored pose is drawn in the body frame, the pins' frame: the point under
            // the mouse is the target as it is.
            panel_->pin(skeleton->bones[static_cast<std::size_t>(segment)].name, world);
          });
  connect(panel_, &AuthoringPanel::authoredMotionReady, this,
          &AuthoringController::addAuthoredMotion);
  connect(panel_, &AuthoringPanel::message, this,
          [this](const QString& text) { window_.statusBar()->showMessage(text, 8000); });
  connect(panel_, &AuthoringPanel::modelReady, this, &AuthoringController::finishPendingProject);
  connect(&window_, &MainWindow::modelLoadFinished, this, [this](bool ok) {
    if (!pendingProject_) return;
    const QString wanted = QString::fromStdString(pendingProject_->modelPath);
    if (!ok) {
      failProject(pendingPath_, tr("its model %1 could not be opened").arg(wanted));
    } else if (QFileInfo(panel_->modelPath()) != QFileInfo(wanted)) {
      failProject(pendingPath_, tr("its model %1 is not a GP model").arg(wanted));
    }
    // Otherwise the panel is binding the model: finishPendingProject applies the project.
  });
}

AuthoringController::~AuthoringController() = default;

void AuthoringController::addProjectActions(QMenu* file) {
  QAction* open = file->addAction(tr("Open &Project…"));
  open->setObjectName("openProjectAction");
  open->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
  new OpenProjectReaction(open, *this);
  QAction* save = file->addAction(tr("Save Pro&ject…"));
  save->setObjectName("saveProjectAction");
  save->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_S));
  new SaveProjectReaction(save, *this);
}

void AuthoringController::fillEditMenu(QMenu* edit) {
  // Their text follows the stack: "Undo Move Control Point", "Redo Add Control Point".
  QAction* undo = panel_->undoStack()->createUndoAction(edit, tr("&Undo"));
  undo->setObjectName("undoAction");
  undo->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Z));
  QAction* redo = panel_->undoStack()->createRedoAction(edit, tr("&Redo"));
  redo->setObjectName("redoAction");
  redo->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
  edit->addAction(undo);
  edit->addAction(redo);
}

void AuthoringController::bind(const QString& modelPath, bool fromDashboard) {
  const GpSnapshot& gp = window_.gp_;
  if (!gp.model) return;
  const int index = window_.gpDataset_;
  std::shared_ptr<const Dataset> dataset;
  if (index >= 0 && index < static_cast<int>(window_.datasets_.size()))
    dataset = window_.datasets_[static_cast<std::size_t>(index)];
  boundToDashboard_ = fromDashboard;
  panel_->setModel(gp, dataset, modelPath);
}

void AuthoringController::onGpSnapshot(const GpSnapshot& snapshot) {
  if (snapshot.final) bind(window_.modelPath(), true);  // live snapshots: too often to bind
}

void AuthoringController::onModelOpened(const QString& path) {
  bind(QFileInfo(path).absoluteFilePath(), false);
}

void AuthoringController::onModelSaved(const QString& path) {
  if (boundToDashboard_) panel_->setModelPath(QFileInfo(path).absoluteFilePath());
}

void AuthoringController::addAuthoredMotion(const AuthoredMotion& motion) {
  // The browser shows it (and plays it); the dashboard keeps the data set it trains on.
  const int trainOn = window_.dashboardDataset_;
  window_.addDataset(motion.dataset);
  if (trainOn >= 0 && trainOn < static_cast<int>(window_.datasets_.size()) &&
      !window_.dashboard_->isRunning()) {
    window_.dashboardDataset_ = trainOn;
    window_.dashboard_->setDataset(window_.datasets_[static_cast<std::size_t>(trainOn)]);
    window_.updateTitle();
  }
  emit authoredMotionAdded(QString::fromStdString(motion.dataset->name));
}

bool AuthoringController::hasUnsavedWork() const {
  return panel_->hasModel() && panel_->hasWork() && panel_->isModified();
}

QString AuthoringController::askProjectSavePath() {
  const QString suggestion = lastProjectPath_.isEmpty()
                                 ? QDir::home().filePath(QStringLiteral("authoring.mlproject"))
                                 : lastProjectPath_;
  if (projectPathPrompt_) return projectPathPrompt_(suggestion);
  return QFileDialog::getSaveFileName(&window_, tr("Save project"), suggestion,
                                      tr("MotionLab project (*.mlproject);;All files (*)"));
}

bool AuthoringController::saveProject(const QString& path) {
  const QString title = tr("Could not save the project %1").arg(path);
  if (!panel_->hasModel()) {
    window_.reportError(title, tr("No GP model is open for authoring: open or train one first."));
    return false;
  }
  if (panel_->modelPath().isEmpty()) {
    window_.reportError(title, tr("The model is not saved in a file yet: save it first (File > "
                                  "Save Model); the project refers to the model's file."));
    return false;
  }
  try {
    Project project = panel_->project();
    project.modelPath = QFileInfo(panel_->modelPath()).absoluteFilePath().toStdString();
    writeProjectFile(path.toStdString(), project);
  } catch (const std::exception& error) {
    window_.reportError(title, QString::fromUtf8(error.what()));
    return false;
  }
  panel_->markSaved();
  lastProjectPath_ = path;
  window_.statusBar()->showMessage(tr("Saved the project to %1").arg(path));
  return true;
}

bool AuthoringController::openProject(const QString& path) {
  Project project;
  try {
    project = readProjectFile(path.toStdString());
  } catch (const std::exception& error) {
    failProject(path, QString::fromUtf8(error.what()));  // nothing has changed
    return false;
  }
  // A relative model path is relative to the project's folder.
  const QFileInfo model(QFileInfo(path).dir(), QString::fromStdString(project.modelPath));
  project.modelPath = model.absoluteFilePath().toStdString();
  if (panel_->hasModel() && QFileInfo(panel_->modelPath()) == model)
    return applyProject(project, path);
  pendingProject_ = std::make_shared<Project>(std::move(project));
  pendingPath_ = path;
  window_.statusBar()->showMessage(tr("Opening the project's model %1…").arg(model.filePath()));
  window_.openModelInBackground(model.absoluteFilePath());
  return true;
}

void AuthoringController::finishPendingProject(bool modelReady, const QString& error) {
  if (!pendingProject_) return;
  if (QFileInfo(panel_->modelPath()) !=
      QFileInfo(QString::fromStdString(pendingProject_->modelPath)))
    return;  // another model was bound meanwhile; the project's own comes later
  const std::shared_ptr<Project> project = std::move(pendingProject_);
  pendingProject_.reset();
  if (!modelReady) {
    failProject(pendingPath_, tr("its model cannot be used for authoring: %1").arg(error));
    return;
  }
  applyProject(*project, pendingPath_);
}

bool AuthoringController::applyProject(const Project& project, const QString& path) {
  try {
    panel_->applyProject(project);
  } catch (const std::exception& error) {
    failProject(path, QString::fromUtf8(error.what()));
    return false;
  }
  dock_->show();
  dock_->raise();
  window_.statusBar()->showMessage(tr("Opened the project %1").arg(path));
  emit projectOpened(true);
  return true;
}

void AuthoringController::failProject(const QString& path, const QString& reason) {
  pendingProject_.reset();
  window_.statusBar()->showMessage(tr("Could not open the project %1").arg(path));
  window_.reportError(tr("Could not open the project %1").arg(path), reason);
  emit projectOpened(false);
}

bool AuthoringController::offerRecovery(RecoveryPrompt prompt) {
  const QString path = ProjectAutosave::recoveryPath();
  if (!QFileInfo::exists(path)) return false;
  QString model;
  try {
    model = QString::fromStdString(readProjectFile(path.toStdString()).modelPath);
  } catch (const std::exception& error) {
    window_.reportError(tr("Recovery file removed"),
                        tr("The authoring work autosaved before MotionLab last ended cannot be "
                           "read: %1")
                            .arg(QString::fromUtf8(error.what())));
    autosave_->discardRecovery();
    return false;
  }
  const QString question =
      tr("MotionLab did not close cleanly last time. Restore the authoring work autosaved at %1 "
         "(on the model %2)?")
          .arg(QFileInfo(path).lastModified().toString(QStringLiteral("yyyy-MM-dd hh:mm")),
               QFileInfo(model).fileName());
  const bool restore = prompt ? prompt(question)
                              : QMessageBox::question(&window_, tr("Recover authoring work"),
                                                      question, QMessageBox::Yes | QMessageBox::No,
                                                      QMessageBox::Yes) == QMessageBox::Yes;
  if (!restore) {
    autosave_->discardRecovery();
    return false;
  }
  if (window_.datasets_.empty()) {
    // The model links to its data set: open the project once the start-up data are there.
    auto once = std::make_shared<QMetaObject::Connection>();
    *once = connect(&window_, &MainWindow::datasetLoadFinished, this, [this, once, path] {
      disconnect(*once);
      openProject(path);
    });
    return true;
  }
  return openProject(path);
}

}  // namespace motionlab
