#pragma once
// The main window: data-set browser (sequences and a channel plot) on the left, the pose in the
// middle, training on the right, the latent space below.
#include <Eigen/Core>
#include <QMainWindow>
#include <functional>
#include <memory>
#include <vector>

#include "widgets/training_types.h"

class QDockWidget;
class QMenu;
class QSplitter;
class QTreeWidget;
class QTreeWidgetItem;

namespace motionlab {

struct Dataset;
class AuthoringController;
class ChannelPlot;
class LatentModelList;
class LatentPanel;
class PlaybackControls;
class RecentFilesReaction;
class SkeletonView;
class TrainingDashboard;
class FootContacts;
class PhysicsPanel;
class VideoController;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens a data set ("cmu35" or a file) off the GUI thread; it appears in the browser
  // with its first sequence selected. datasetLoadFinished tells when it is done.
  void openDatasetInBackground(const QString& nameOrPath, const QString& skeletonPath = {});
  // Opens a saved model (a GP model file or a CRBM file, as the dashboard and motionlab-cli
  // write them) off the GUI thread: a GP model's latent means appear in the latent view and
  // its reconstruction is offered as an overlay, a CRBM's generation too (linked to the open
  // data set it was trained on, when there is one). modelLoadFinished tells when it is done.
  void openModelInBackground(const QString& path);
  // What File > Open, drag and drop and the recent files do: a model when the file starts
  // with a model file's header, else a data set.
  void openFileInBackground(const QString& path, const QString& skeletonPath = {});
  static bool isModelFile(const QString& path);
  // What the application opens when it starts: CMU-35 (path empty), a data file instead of
  // it, or CMU-35 and then the model file (so that the model finds the data it was trained
  // on). datasetLoadFinished tells when the data set is there, modelLoadFinished the model.
  void openStartupFile(const QString& path);
  // Why a file named *.model is not one MotionLab can open (empty when it is a model file).
  static QString notAModelReason(const QString& path);
  // Off for scripted runs: errors go to stderr instead of modal message boxes.
  void setInteractive(bool interactive) { interactive_ = interactive; }
  // The latest error shown (or, when not interactive, printed): "title: message".
  QString lastError() const { return lastError_; }
  SkeletonView* skeletonView() const { return view_; }
  TrainingDashboard* dashboard() const { return dashboard_; }
  LatentPanel* latentPanel() const { return latentPanel_; }
  // View > Split latent view: a second latent panel (its own model, axes and colouring) and
  // the models it can choose from.
  LatentPanel* secondLatentPanel() const { return secondLatentPanel_; }
  LatentModelList* latentModels() const { return latentModels_; }
  PlaybackControls* playback() const { return playback_; }
  ChannelPlot* channelPlot() const { return channelPlot_; }
  // The Video dock and what feeds it (video_controller.h).
  VideoController* video() const { return video_; }
  // The Authoring dock, its undo stack and projects (app/gui/authoring/).
  AuthoringController* authoring() const { return authoring_; }
  // View > Foot Contacts: the planted feet and the floor of the sequence shown (foot_contacts.h).
  FootContacts* footContacts() const { return contacts_; }
  // The Physics dock's panel (the report of the motion shown, the overlay cleanup switch).
  PhysicsPanel* physicsPanel() const { return physicsPanel_; }
  // Selects a frame everywhere: the browser's sequence, the playback position, the latent mark.
  void selectFrame(int datasetIndex, int sequenceIndex, int frame);
  int currentDatasetIndex() const { return currentDataset_; }
  int currentSequenceIndex() const { return currentSequence_; }
  // Files opened successfully, newest first (kept in QSettings, at most kMaxRecentFiles).
  QStringList recentFiles() const;
  static constexpr int kMaxRecentFiles = 8;

  // Unsaved work. The dashboard's latest model (finished or cancelled) is unsaved until it is
  // written; the window's title then carries the [*] mark. Closing with unsaved work or
  // during training asks first: Save (training is cancelled, the model so far written, then
  // the window closes), Discard (training is cancelled cleanly, then the window closes) or
  // Cancel (nothing happens). Interactive: a message box; scripted: Discard, unless a prompt
  // is set (tests answer it).
  enum class UnsavedAnswer { Save, Discard, Cancel };
  using UnsavedPrompt = std::function<UnsavedAnswer(const QString& question)>;
  void setUnsavedPrompt(UnsavedPrompt prompt) { unsavedPrompt_ = std::move(prompt); }
  // Asks `question` with Save / Discard / Cancel: the set prompt, a message box when
  // interactive, else Discard.
  UnsavedAnswer askAboutUnsaved(const QString& question);
  // The file name Save Model As... (and Save on close) write to; empty: cancelled. The
  // default shows a file dialog.
  using SavePathPrompt = std::function<QString(const QString& suggestion)>;
  void setSavePathPrompt(SavePathPrompt prompt) { savePathPrompt_ = std::move(prompt); }
  bool hasUnsavedModel() const;
  // Where the dashboard's model was last saved (empty: not saved yet).
  QString modelPath() const { return modelPath_; }
  QString askModelSavePath();
  // Writes the dashboard's model (atomically, off the GUI thread); false when there is
  // nothing to save. modelSaveFinished tells when it is done.
  bool saveModelTo(const QString& path);
  // Frames the skeleton and the latent space again (View > Reset view, R, the button).
  void resetViews();
  // File > Export Motion: the overlay shown on the skeleton (a reconstruction or a
  // generation) or else the shown sequence, as BVH, AMC (with its ASF beside it) or CSV by
  // the file's extension. Throws std::exception with the reason when it cannot.
  void exportMotion(const QString& path) const;
  // What Export Motion would write: "the CRBM generation of 35_01", "35_01" ("" for nothing).
  QString exportableMotion() const;
  // The open data set of that name, or -1 (Open CMU-35 benchmark then shows it again).
  int datasetIndexNamed(const QString& name) const;
  // The data set the dashboard trains on next: the one picked in the browser.
  int trainingDatasetIndex() const { return dashboardDataset_; }
  void showDataset(int datasetIndex);
  int datasetCount() const { return static_cast<int>(datasets_.size()); }
  // File > Close Data Set and the browser's context menu: removes the data set, its browser
  // item and every link to it (the models trained on it keep their latent points but no
  // longer show on its skeleton; the dashboard trains on another open data set). When the
  // dashboard's unsaved model was trained on it, asks first as closing the window does
  // (Save, Discard: close anyway, Cancel); refused while a model trains on it. False when
  // nothing was closed.
  bool closeDataset(int datasetIndex);
  // The browser's context menu for a data set's rows (Close Data Set).
  std::unique_ptr<QMenu> datasetContextMenu(int datasetIndex);
  // The latest models (trained in the dashboard or opened), for the analysis tools.
  const GpSnapshot& latestGpModel() const { return gp_; }
  const CrbmEpochUpdate& latestCrbm() const { return crbm_; }

 protected:
  // The dock layout and window geometry are saved here and restored by the constructor.
  void closeEvent(QCloseEvent* event) override;
  // The first show without a saved layout shares the height between the skeleton view and
  // the latent dock by the window's size (a short laptop screen keeps the skeleton visible).
  void showEvent(QShowEvent* event) override;
  // Files dropped on the window open as data sets (an .amc finds its .asf beside it).
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 signals:
  void datasetLoadFinished(bool succeeded);
  void modelLoadFinished(bool succeeded);
  void modelSaveFinished(bool succeeded);
  void datasetClosed(const QString& name);

 private:
  friend class VideoController;  // video data sets go through the same browser and views
  VideoController* video_ = nullptr;
  friend class AuthoringController;  // binds models, shows poses, adds authored motions
  AuthoringController* authoring_ = nullptr;
  FootContacts* contacts_ = nullptr;      // View > Foot Contacts on the skeleton view
  PhysicsPanel* physicsPanel_ = nullptr;  // the Physics dock: reports, overlay cleanup
  QDockWidget* physicsDock_ = nullptr;
  // The menus: each action's work is done by its reaction (app/gui/reactions/).
  void createMenus();
  RecentFilesReaction* recent_ = nullptr;
  void onCurrentItemChanged(QTreeWidgetItem* current);
  void showDatasetMenu(const QPoint& position);
  // Tree items remember which data set and sequence they show (sequence -1: the data set).
  static constexpr int kDatasetRole = Qt::UserRole;
  static constexpr int kSequenceRole = Qt::UserRole + 1;
  void addDataset(std::shared_ptr<const Dataset> dataset);
  void showSequence(int datasetIndex, int sequenceIndex);
  void showFrame(int frame);
  void showRestPose(const Dataset& data);
  void onGpSnapshot(const GpSnapshot& snapshot);
  void onCrbmEpoch(const CrbmEpochUpdate& update);
  // The dashboard's latest CRBM (an epoch's or the checkpoint a run kept) becomes the one the
  // window generates with; `regenerate` redraws a shown CRBM overlay with it.
  void adoptCrbm(const CrbmEpochUpdate& update, bool regenerate);
  void onLatentPicked(int trainingSequence, int row);
  // A point picked in the second latent view: its own model's data, not necessarily gp_'s.
  void onSecondLatentPicked(int trainingSequence, int row);
  // Marks frame `frame` of the open data set's sequence in both latent views, where the model
  // each shows was trained on it (else clears the mark).
  void markFrameInLatentViews(int datasetIndex, int sequenceIndex, int frame);
  void updateOverlayChoices();
  void recomputeOverlay();
  // The training sequence of a model's data (trained on data set modelDataset) that shows
  // this data-set sequence, or -1.
  int trainingSequenceOf(const TrainingData* data, int modelDataset, int datasetIndex,
                         int sequenceIndex) const;
  void reportError(const QString& title, const QString& message);
  void updateTitle();
  // A close that waited for training to end or a save to finish goes on.
  void finishPendingClose();
  void showPlaybackStatus();

  SkeletonView* view_ = nullptr;
  PlaybackControls* playback_ = nullptr;
  TrainingDashboard* dashboard_ = nullptr;
  LatentPanel* latentPanel_ = nullptr;
  QDockWidget* latentDock_ = nullptr;
  LatentPanel* secondLatentPanel_ = nullptr;
  QSplitter* latentSplit_ = nullptr;  // the latent dock: the first panel, then the second
  LatentModelList* latentModels_ = nullptr;
  int currentDataset_ = -1;
  int currentSequence_ = -1;
  // The latest models from the dashboard (immutable copies) and the overlay they give.
  GpSnapshot gp_;
  CrbmEpochUpdate crbm_;
  Eigen::MatrixXd overlayFrames_;  // raw frames of the overlay
  int overlayStart_ = 0;           // raw frame of overlayFrames_ row 0
  bool overlayBusy_ = false;       // a decoding is under way on the thread pool
  bool overlayDirty_ = false;      // ... and its result is stale: compute again when it ends
  int dashboardDataset_ = -1;      // what the dashboard trains on next
  int trainedDataset_ = -1;        // what the latest run trained on
  int gpDataset_ = -1;             // what gp_ was trained on (-1: no open data set)
  int crbmDataset_ = -1;           // what crbm_ was trained on
  bool reframe_ = true;            // the next pose frames the camera
  QTreeWidget* tree_ = nullptr;
  ChannelPlot* channelPlot_ = nullptr;
  QDockWidget* datasetsDock_ = nullptr;
  QDockWidget* trainingDock_ = nullptr;
  std::vector<std::shared_ptr<const Dataset>> datasets_;
  bool interactive_ = true;
  QString lastError_;
  UnsavedPrompt unsavedPrompt_;
  SavePathPrompt savePathPrompt_;
  QString modelPath_;    // where the dashboard's model was saved
  QString openedModel_;  // the model file opened last (File > Open)
  bool modelUnsaved_ = false;
  // A close asked for while training ran or a save was under way: what to do when it ends.
  enum class PendingClose { None, AfterTraining, AfterSave };
  PendingClose pendingClose_ = PendingClose::None;
  QString pendingSavePath_;  // Save chosen while training: written once training has ended
  bool closeConfirmed_ = false;
  bool layoutRestored_ = false;  // a saved dock layout was restored: keep it as the user left it
  bool shownOnce_ = false;
};

}  // namespace motionlab
