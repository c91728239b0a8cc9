// Trains one model off the GUI thread (see training_worker.h).
#include "widgets/training_worker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <utility>
#include <vector>

#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "core/physics/walk_gait.h"
#include "core/rbm/crbm.h"
#include "core/rbm/crbm_selection.h"
#include "widgets/background_priority.h"
#include "widgets/training_data.h"

namespace motionlab {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

LatentModelKind latentKind(ModelFamily family) {
  switch (family) {
    case ModelFamily::BayesianGplvm:
      return LatentModelKind::BayesianGplvm;
    case ModelFamily::Gplvm:
      return LatentModelKind::Gplvm;
    default:
      return LatentModelKind::Vgpds;
  }
}

double meanFreeEnergy(const Crbm& crbm, const CrbmFrames& frames) {
  if (frames.visible.rows() == 0) return std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd visibleBias, hiddenBias;
  crbmDynamicBiases(crbm, frames.history, visibleBias, hiddenBias);
  return crbmFreeEnergy(crbm, frames.visible, visibleBias, hiddenBias).mean();
}

}  // namespace

// The observer of the one GpLatentModel::fit() call of a run, on the worker thread. It
// forwards cancellation, counts iterations (an evaluation that improves on the best point
// ends a line search: Armijo backtracking accepts the first point with a sufficient
// decrease), emits a snapshot of the model at the best point every `every` iterations and
// blocks while the run is paused. The optimiser holds its observer as const: the counters
// are mutable.
class TrainingWorker::GpObserver : public ProgressObserver {
 public:
  GpObserver(TrainingWorker& worker, const GpLatentModel& model,
             std::shared_ptr<const TrainingData> data, int every, int total)
      : worker_(worker), model_(model), data_(std::move(data)), every_(every), total_(total) {}

  bool cancelRequested() const override { return worker_.cancel_.cancelRequested(); }

  // The optimiser's per-evaluation messages ("bound ...") are not passed on: every change
  // of a label repaints and recomposites the whole window (a GL composite under llvmpipe
  // costs 15-60 ms), and the snapshots already report the bound.

  void optimiserEvaluation(int evaluation, const double* best, std::size_t size, double bestValue,
                           bool improved) const override {
    if (evaluation == 1) {
      ++runs_;  // a new phase starts at the point the last one ended: no iteration
    } else if (improved) {
      ++iteration_;
      bounds_.push_back(-bestValue);  // fit() minimises the negative bound
      // A step ends here: its iteration gets a snapshot whatever `every` says.
      const bool due = iteration_ % every_ == 0 || worker_.stepInProgress();
      if (due && static_cast<int>(size) == model_.numParameters())
        emitSnapshot(Eigen::Map<const Eigen::VectorXd>(best, static_cast<Eigen::Index>(size)));
    }
    // About to hold: the iterations since the last snapshot are shown first, so that the
    // paused plot, status and a step after it count from the same iteration.
    if (!bounds_.empty() && worker_.pauseRequested() && !worker_.stepInProgress() &&
        static_cast<int>(size) == model_.numParameters())
      emitSnapshot(Eigen::Map<const Eigen::VectorXd>(best, static_cast<Eigen::Index>(size)));
    const Clock::time_point before = Clock::now();
    // A step runs through the line search's other evaluations (SCG: the curvature probe) and
    // stops after the next improving one (the end of one iteration).
    worker_.waitWhilePaused(evaluation != 1 && improved);
    pausedSeconds_ += secondsSince(before);  // time held paused does not count in the rate
  }

  // The snapshot after fit() returned: the model itself, with the iterations counted here
  // and plotted (the accepted ones; core's minimise() counts a phase that a cancel or a failed
  // line search ended the same way, so the model's trainedIterations() agrees).
  void emitFinal(const GpLatentModel& model, const FitReport& report,
                 const QString& stopReason) const {
    GpSnapshot s = fill(model);
    s.stopReason = stopReason;
    s.iteration = iteration_;
    s.final = true;
    s.iterationsPerSecond = report.seconds > 0 ? report.iterations / report.seconds : 0.0;
    s.model = std::make_shared<const GpLatentModel>(model);
    emit worker_.gpSnapshot(s);
  }

  // Iteration 0: the model as initialised.
  void emitInitial(const GpLatentModel& model) const {
    bounds_.push_back(model.bound());
    GpSnapshot s = fill(model);
    s.model = std::make_shared<const GpLatentModel>(model);
    emit worker_.gpSnapshot(s);
  }

 private:
  // A copy of the model at the optimiser's best point (the model itself receives it only
  // when its phase ends), made here on the worker thread.
  void emitSnapshot(const Eigen::Map<const Eigen::VectorXd>& best) const {
    GpLatentModel copy(model_);
    copy.setParameters(best);
    GpSnapshot s = fill(copy);
    const int done = iteration_ - lastSnapshotIteration_;
    const double seconds = secondsSince(sinceSnapshot_) - pausedSeconds_;
    s.iterationsPerSecond = seconds > 0 ? done / seconds : 0.0;
    sinceSnapshot_ = Clock::now();
    pausedSeconds_ = 0.0;
    lastSnapshotIteration_ = iteration_;
    s.model = std::make_shared<const GpLatentModel>(std::move(copy));
    emit worker_.gpSnapshot(s);
  }

  GpSnapshot fill(const GpLatentModel& model) const {
    GpSnapshot s;
    s.iteration = iteration_;
    s.totalIterations = total_;
    s.newBounds = std::move(bounds_);
    bounds_.clear();
    s.firstBoundIteration = iteration_ - static_cast<int>(s.newBounds.size()) + 1;
    s.optimiserRuns = runs_;
    s.means = model.latentMeans();
    s.variances = model.latentVariances();
    s.ardWeights = model.ardWeights();
    s.noisePrecision = model.noisePrecision();
    s.data = data_;
    return s;
  }

  TrainingWorker& worker_;
  const GpLatentModel& model_;
  std::shared_ptr<const TrainingData> data_;
  const int every_;
  const int total_;
  mutable int runs_ = 0;
  mutable int iteration_ = 0;
  mutable int lastSnapshotIteration_ = 0;
  mutable std::vector<double> bounds_;
  mutable Clock::time_point sinceSnapshot_ = Clock::now();
  mutable double pausedSeconds_ = 0.0;
};

// Called by trainCrbm after every epoch, when the model is consistent: reports the epoch,
// hands over a copy of the model and waits here while paused.
class TrainingWorker::CrbmObserver : public ProgressObserver {
 public:
  CrbmObserver(TrainingWorker& worker, const Crbm& crbm, CrbmFrames train, CrbmFrames heldOut,
               std::shared_ptr<const TrainingData> data, int epochs)
      : worker_(worker),
        crbm_(crbm),
        train_(std::move(train)),
        heldOut_(std::move(heldOut)),
        data_(std::move(data)),
        epochs_(epochs) {}
  bool cancelRequested() const override { return worker_.cancel_.cancelRequested(); }
  void progress(double, const std::string& message) override {
    // A checkpoint's score ("checkpoint 50: rollout error 0.46"), not an epoch.
    if (message.rfind("checkpoint ", 0) == 0) {
      emit worker_.statusMessage(QString::fromStdString(message));
      return;
    }
    CrbmEpochUpdate update;
    update.epoch = crbm_.trainedEpochs;
    update.totalEpochs = epochs_;
    // trainCrbm's message: "epoch 3/100: reconstruction 0.12[, free-energy gap 0.5]". The
    // free energies are evaluated here on all usable frames, as the run's monitor does.
    const QString text = QString::fromStdString(message);
    const QString key = QStringLiteral("reconstruction ");
    const int at = text.indexOf(key);
    update.reconstructionError = std::numeric_limits<double>::quiet_NaN();
    if (at >= 0) {
      const QString number = text.mid(at + key.size()).section(QLatin1Char(','), 0, 0).trimmed();
      bool ok = false;
      const double value = number.toDouble(&ok);
      if (ok) update.reconstructionError = value;
    }
    update.trainFreeEnergy = meanFreeEnergy(crbm_, train_);
    update.heldOutFreeEnergy = meanFreeEnergy(crbm_, heldOut_);
    update.epochsPerSecond = 1.0 / std::max(1e-9, secondsSince(last_));
    update.model = std::make_shared<const Crbm>(crbm_);
    update.data = data_;
    emit worker_.crbmEpoch(update);
    worker_.waitWhilePaused();
    last_ = Clock::now();
  }

 private:
  TrainingWorker& worker_;
  const Crbm& crbm_;
  CrbmFrames train_, heldOut_;
  std::shared_ptr<const TrainingData> data_;
  int epochs_;
  Clock::time_point last_ = Clock::now();
};

TrainingWorker::TrainingWorker(const TrainingSettings& settings,
                               std::shared_ptr<const Dataset> dataset)
    : settings_(settings), dataset_(std::move(dataset)) {}

TrainingWorker::~TrainingWorker() = default;

void TrainingWorker::requestPause() {
  std::lock_guard<std::mutex> lock(mutex_);
  pauseRequested_ = true;
}

void TrainingWorker::requestResume() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pauseRequested_ = false;
    stepsRequested_ = 0;
  }
  wake_.notify_all();
}

void TrainingWorker::requestCancel() {
  cancel_.requestCancel();
  { std::lock_guard<std::mutex> lock(mutex_); }  // a waiter sees the flag after waking
  wake_.notify_all();
}

void TrainingWorker::requestStep() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pauseRequested_) return;  // running anyway
    ++stepsRequested_;
  }
  wake_.notify_all();
}

bool TrainingWorker::pauseRequested() {
  std::lock_guard<std::mutex> lock(mutex_);
  return pauseRequested_;
}

bool TrainingWorker::stepInProgress() {
  std::lock_guard<std::mutex> lock(mutex_);
  return stepping_;
}

bool TrainingWorker::waitWhilePaused(bool iterationEnded) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (stepping_) {
    if (!iterationEnded) return !cancel_.cancelRequested();  // the step's iteration goes on
    stepping_ = false;                                       // the step is done
  }
  if (pauseRequested_ && !cancel_.cancelRequested()) {
    lock.unlock();
    emit paused();
    lock.lock();
    wake_.wait(lock, [this] {
      return !pauseRequested_ || stepsRequested_ > 0 || cancel_.cancelRequested();
    });
    if (cancel_.cancelRequested()) return false;
    if (pauseRequested_) {  // woken for a step: one iteration, then paused again
      --stepsRequested_;
      stepping_ = true;
      return true;
    }
    stepsRequested_ = 0;
    lock.unlock();
    emit resumed();
  }
  return !cancel_.cancelRequested();
}

void TrainingWorker::run() {
  const BackgroundPriority priority;  // the GUI, GL and X threads come first
  try {
    if (!dataset_) throw std::invalid_argument("no data set is open");
    emit statusMessage(tr("Preparing %1…").arg(QString::fromStdString(dataset_->name)));
    auto data = std::make_shared<const TrainingData>(
        prepareTrainingData(*dataset_, settings_.maxSequences, settings_.walksOnly));
    if (isGpFamily(settings_.family))
      runGp(data);
    else
      runCrbm(data);
    emit finished(cancel_.cancelRequested(), QString());
  } catch (const std::exception& error) {
    emit finished(cancel_.cancelRequested(), QString::fromUtf8(error.what()));
  } catch (...) {
    emit finished(cancel_.cancelRequested(), QStringLiteral("unknown error"));
  }
}

void TrainingWorker::runGp(const std::shared_ptr<const TrainingData>& data) {
  GpTrainingOptions options;
  options.kind = latentKind(settings_.family);
  options.latentDim = settings_.latentDim;
  options.inducing = std::min(settings_.inducing, static_cast<int>(data->rows.rows()));
  options.iterations = settings_.iterations;
  options.fixedBetaIterations = std::min(settings_.fixedBetaIterations, settings_.iterations);
  options.seed = settings_.seed;
  options.sequenceOffsets = settings_.sequenceOffsets;
  options.optimiser = settings_.optimiser;
  options.timeKernel = vgpdsTimeKernel(settings_.timeKernel);
  if (options.kind == LatentModelKind::Vgpds && settings_.walksOnly &&
      options.timeKernel.find("periodic") != std::string::npos) {
    // As `motionlab-cli train --trials walks`: the period starts at the walks' stride (from the
    // kernel's 1 VGPDS switches its periodic part off).
    const double cadence = trainingWalkCadence(*dataset_, *data);
    if (std::isfinite(cadence) && data->times.size() > 1) {
      options.timePeriod =
          strideTimePeriod(cadence, dataset_->frameRate, data->times(1) - data->times(0));
      emit statusMessage(tr("The periodic time kernel starts at the walks' stride: %1 time units "
                            "(%2 steps/min)")
                             .arg(options.timePeriod, 0, 'f', 2)
                             .arg(cadence, 0, 'f', 1));
    }
  }
  emit statusMessage(tr("Initialising %1 on %2 frames…")
                         .arg(modelFamilyName(settings_.family))
                         .arg(data->rows.rows()));
  GpLatentModel model(data->rows, data->ranges, data->times, options);
  GpObserver observer(*this, model, data, std::max(1, settings_.snapshotEvery),
                      settings_.iterations);
  observer.emitInitial(model);
  if (!waitWhilePaused()) return;
  // One fit() for the whole run, so that the optimiser keeps its state (its two phases, the
  // fixed-noise warm-up and the rest, are the model's own); live updates and pauses happen
  // in the observer.
  const FitReport report = model.fit(&observer);
  for (const std::string& warning : report.warnings)
    emit statusMessage(QString::fromStdString(warning));
  observer.emitFinal(model, report, QString::fromStdString(report.stopReason));
}

void TrainingWorker::runCrbm(const std::shared_ptr<const TrainingData>& data) {
  CdTrainingOptions options;
  options.method = settings_.persistent ? CdMethod::Persistent : CdMethod::Cd;
  options.cdSteps = settings_.cdSteps;
  options.epochs = settings_.epochs;
  options.batchSize = settings_.batchSize;
  options.learningRate = settings_.learningRate;
  options.seed = settings_.seed;
  // Monitor on every frame so that the per-epoch free energies reported live are the run's.
  options.monitorFrames = std::numeric_limits<int>::max();
  const std::vector<Sequence> train = data->sequences();
  emit statusMessage(tr("Initialising the CRBM on %1 frames…").arg(data->rows.rows()));
  Crbm crbm = initCrbm(train, settings_.order, settings_.hidden, options);
  CrbmFrames trainFrames = crbmUsableFrames(crbm, train);
  CrbmFrames heldOutFrames;
  if (!data->heldOut.empty()) heldOutFrames = crbmUsableFrames(crbm, data->heldOut);
  CrbmObserver observer(*this, crbm, std::move(trainFrames), std::move(heldOutFrames), data,
                        settings_.epochs);
  if (!waitWhilePaused()) return;
  const std::vector<Sequence>* heldOut = data->heldOut.empty() ? nullptr : &data->heldOut;
  if (settings_.crbmSelectEvery <= 0) {
    trainCrbm(crbm, train, options, &observer, heldOut);
    return;
  }
  RolloutSelectionOptions selection;
  selection.every = settings_.crbmSelectEvery;
  const RolloutSelectionReport report =
      trainCrbmSelectingByRollout(crbm, train, options, selection, &observer, heldOut);
  if (report.checkpoints.empty()) return;  // cancelled before the first checkpoint
  CrbmEpochUpdate chosen;
  chosen.epoch = report.chosenEpoch;
  chosen.totalEpochs = settings_.epochs;
  chosen.reconstructionError = std::numeric_limits<double>::quiet_NaN();
  chosen.trainFreeEnergy = std::numeric_limits<double>::quiet_NaN();
  chosen.heldOutFreeEnergy = std::numeric_limits<double>::quiet_NaN();
  chosen.model = std::make_shared<const Crbm>(crbm);  // the best checkpoint, left in crbm
  chosen.data = data;
  chosen.rolloutError = report.chosenError;
  emit crbmCheckpointChosen(chosen);
}

}  // namespace motionlab
