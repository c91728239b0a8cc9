#pragma once
// What the main window does for authoring (issue 17), in one place: the Authoring dock
// (tabbed with the latent space), its Edit > Undo / Redo, File > Save Project / Open
// Project, the autosave and the recovery offer at start-up; it binds the latest GP model
// (trained or opened) to the panel, shows the edited pose on the skeleton view and adds each
// decoded motion to the data-set browser, where it plays and exports like any sequence.
#include <QObject>
#include <QString>
#include <functional>
#include <memory>

#include "app/gui/authoring/authoring_model.h"

class QDockWidget;
class QMenu;

namespace motionlab {

class AuthoringPanel;
class MainWindow;
class ProjectAutosave;
struct Project;

class AuthoringController : public QObject {
  Q_OBJECT

 public:
  explicit AuthoringController(MainWindow& window);
  ~AuthoringController() override;

  AuthoringPanel* panel() const { return panel_; }
  QDockWidget* dockWidget() const { return dock_; }
  ProjectAutosave* autosave() const { return autosave_; }
  // File menu entries (Open Project, Save Project) and the Edit menu's Undo / Redo.
  void addProjectActions(QMenu* file);
  void fillEditMenu(QMenu* edit);

  // Hooks the window calls: a GP snapshot from the dashboard (the final one is bound), a
  // model file opened (bound with its path), the dashboard's model saved to a file.
  void onGpSnapshot(const GpSnapshot& snapshot);
  void onModelOpened(const QString& path);
  void onModelSaved(const QString& path);

  // Writes the project (atomically); false, with the reason reported, when it cannot.
  bool saveProject(const QString& path);
  // Authored work (a path, pins, a moved point) edited since the project was last saved or
  // opened: closing the window asks about it first.
  bool hasUnsavedWork() const;
  // The file a project is saved to when the window closes with unsaved work (empty:
  // cancelled). The default shows a file dialog; tests set a prompt.
  using PathPrompt = std::function<QString(const QString& suggestion)>;
  void setProjectPathPrompt(PathPrompt prompt) { projectPathPrompt_ = std::move(prompt); }
  QString askProjectSavePath();
  // Reads the project; a damaged file is reported and changes nothing. Opens the model it
  // names when that is not the bound one, then restores the work; projectOpened tells the end.
  bool openProject(const QString& path);
  // A recovery file left by a session that did not end cleanly: asks (the prompt; default a
  // message box) whether to restore it, then opens it or removes it. False when there is none.
  using RecoveryPrompt = std::function<bool(const QString& question)>;
  bool offerRecovery(RecoveryPrompt prompt = {});

 signals:
  void projectOpened(bool succeeded);
  void authoredMotionAdded(const QString& name);

 private:
  void bind(const QString& modelPath, bool fromDashboard);
  void finishPendingProject(bool modelReady, const QString& error);
  bool applyProject(const Project& project, const QString& path);
  void failProject(const QString& path, const QString& reason);
  void addAuthoredMotion(const AuthoredMotion& motion);

  MainWindow& window_;
  AuthoringPanel* panel_ = nullptr;
  QDockWidget* dock_ = nullptr;
  ProjectAutosave* autosave_ = nullptr;
  bool boundToDashboard_ = false;  // the bound model is the dashboard's (its path comes later)
  std::shared_ptr<Project> pendingProject_;  // waits for its model to be opened and bound
  QString pendingPath_;
  PathPrompt projectPathPrompt_;
  QString lastProjectPath_;  // where the project was last saved or opened from
};

}  // namespace motionlab
