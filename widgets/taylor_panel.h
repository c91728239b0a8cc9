#pragma once
// The Taylor reconstruction panel: reconstruct frames 63..124 of CMU-35 trial 35_29 with the
// right leg or the upper body missing, with a model the window holds (GP model or CRBM) or a
// row of the survey's Table 1, on the thread pool (progress, cancel; the event loop never
// waits), then show Taylor's SC and RA (the figures the CLI prints for the same model or row)
// and the frames on a skeleton: the truth in the usual colours, the reconstruction over it as
// the overlay skeleton (magenta bones). The work is taylor_reconstruction.h's.
#include <QString>
#include <QWidget>
#include <memory>

#include "widgets/taylor_reconstruction.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;
template <typename T>
class QFutureWatcher;

namespace motionlab {

class PlaybackControls;
class SkeletonView;

class TaylorPanel : public QWidget {
  Q_OBJECT

 public:
  explicit TaylorPanel(QWidget* parent = nullptr);
  // Cancels a run under way and waits for it (the pool thread must not outlive the panel).
  ~TaylorPanel() override;

  // The models the window holds (either may be null; a model that does not fit the task is
  // offered with the reason it cannot run). A model new to the panel becomes the source;
  // otherwise the source picked stays when it is still there.
  void setModels(std::shared_ptr<const GpLatentModel> gp, const QString& gpName,
                 std::shared_ptr<const Crbm> crbm, const QString& crbmName);
  // Sources by key: "gp", "crbm" or "table:<method>" (a key of cmu35Methods()).
  bool selectSource(const QString& key);
  QString sourceKey() const;
  // The source's model cannot run the task: why (empty when it can).
  QString sourceProblem() const;
  void setBlock(const QString& block);  // "leg" or "body"
  void setTestIterations(int iterations);
  void setQuick(bool quick);
  // What start() would run.
  TaylorRequest request() const;

  bool isRunning() const { return running_; }
  bool hasOutcome() const { return hasOutcome_; }
  const TaylorOutcome& outcome() const { return outcome_; }
  // The figures shown: "SC 9.8123  RA 3.5012°" and what they compare with.
  QString resultText() const;
  QString statusText() const;
  SkeletonView* view() const { return view_; }
  PlaybackControls* playback() const { return playback_; }

 public slots:
  // Starts the selected run in the background; false (and the status says why) when one is
  // under way or the source cannot run.
  bool start();
  void cancel();

 signals:
  // A run has ended: succeeded with an outcome, or cancelled / failed (the status says).
  void finished(bool succeeded);

 private:
  struct Job;
  void updateControls();
  void pollProgress();
  void onJobFinished();
  void showFrame(int frame);

  QComboBox* source_ = nullptr;
  QComboBox* block_ = nullptr;
  QSpinBox* testIterations_ = nullptr;
  QCheckBox* quick_ = nullptr;
  QPushButton* run_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* result_ = nullptr;
  SkeletonView* view_ = nullptr;
  PlaybackControls* playback_ = nullptr;
  QTimer* poll_ = nullptr;

  std::shared_ptr<const GpLatentModel> gp_;
  std::shared_ptr<const Crbm> crbm_;
  std::shared_ptr<const TaylorTask> task_;  // loaded by the first run, then kept
  std::shared_ptr<Job> job_;                // the run under way
  QFutureWatcher<void>* watcher_ = nullptr;
  bool running_ = false;
  bool hasOutcome_ = false;
  TaylorOutcome outcome_;
  TaylorRequest ran_;  // what outcome_ came from
  bool reframe_ = true;
};

}  // namespace motionlab
