#pragma once
// Trains one model off the GUI thread. Lives on a QThread: run() is its whole life. Progress
// and results leave as value types through (queued) signals; pause, resume and cancel may be
// called from any thread.
#include <QObject>
#include <QString>
#include <condition_variable>
#include <memory>
#include <mutex>

#include "core/numerics/progress.h"
#include "widgets/training_types.h"

namespace motionlab {

struct Dataset;

class TrainingWorker : public QObject {
  Q_OBJECT

 public:
  TrainingWorker(const TrainingSettings& settings, std::shared_ptr<const Dataset> dataset);
  ~TrainingWorker() override;

  // Thread-safe. Pause takes effect at the next evaluation of the bound (GP: the worker
  // blocks inside the optimiser's observer callback, so the one fit() call and the
  // optimiser's state carry on when resumed) or after the epoch under way (CRBM); the worker then
  // waits until resumed or cancelled. Cancel wakes a paused worker and stops the fit at its next
  // evaluation (the model keeps the best point found).
  void requestPause();
  void requestResume();
  void requestCancel();
  // While paused: lets the run go on for exactly one more iteration (GP: up to the next
  // evaluation that improves on the best point, which ends an iteration, with a live
  // snapshot of it) or one more epoch (CRBM), after which it is held paused again (and
  // emits paused() again). Steps asked for before the worker is held are used when it is.
  void requestStep();

 public slots:
  void run();

 signals:
  void gpSnapshot(const motionlab::GpSnapshot& snapshot);
  void crbmEpoch(const motionlab::CrbmEpochUpdate& update);
  // After the last epoch (or a cancel) of a run that scores checkpoints: the one kept.
  void crbmCheckpointChosen(const motionlab::CrbmEpochUpdate& update);
  void statusMessage(const QString& message);
  void paused();
  void resumed();
  // Emitted last. error is empty unless training threw.
  void finished(bool cancelled, const QString& error);

 private:
  void runGp(const std::shared_ptr<const TrainingData>& data);
  void runCrbm(const std::shared_ptr<const TrainingData>& data);
  // Blocks while paused; false once cancelled. iterationEnded: this call follows a complete
  // iteration or epoch (where a step ends); a step under way runs through the other calls.
  bool waitWhilePaused(bool iterationEnded = true);
  // A step was taken and has not reached the end of its iteration yet.
  bool stepInProgress();
  bool pauseRequested();

  class GpObserver;
  class CrbmObserver;

  TrainingSettings settings_;
  std::shared_ptr<const Dataset> dataset_;
  CancellableObserver cancel_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool pauseRequested_ = false;
  int stepsRequested_ = 0;  // steps asked for and not begun
  bool stepping_ = false;   // a step has begun and its iteration has not ended
};

}  // namespace motionlab
