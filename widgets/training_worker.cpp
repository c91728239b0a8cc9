#include "widgets/training_worker.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <limits>
#include <utility>

#include "core/crbm.h"
#include "core/dataset.h"
#include "core/gp_latent_model.h"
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

// Forwards cancellation and passes the optimiser's per-evaluation messages on, at most ten a
// second.
class TrainingWorker::GpObserver : public ProgressObserver {
 public:
  explicit GpObserver(TrainingWorker& worker) : worker_(worker) {}
  bool cancelRequested() const override { return worker_.cancel_.cancelRequested(); }
  void progress(double, const std::string& message) override {
    if (secondsSince(last_) < 0.1) return;
    last_ = Clock::now();
    emit worker_.statusMessage(QString::fromStdString(message));
  }

 private:
  TrainingWorker& worker_;
  Clock::time_point last_ = Clock::now();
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
  }
  wake_.notify_all();
}

void TrainingWorker::requestCancel() {
  cancel_.requestCancel();
  { std::lock_guard<std::mutex> lock(mutex_); }  // a waiter sees the flag after waking
  wake_.notify_all();
}

bool TrainingWorker::waitWhilePaused() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (pauseRequested_ && !cancel_.cancelRequested()) {
    lock.unlock();
    emit paused();
    lock.lock();
    wake_.wait(lock, [this] { return !pauseRequested_ || cancel_.cancelRequested(); });
    lock.unlock();
    if (!cancel_.cancelRequested()) emit resumed();
  }
  return !cancel_.cancelRequested();
}

void TrainingWorker::run() {
  try {
    if (!dataset_) throw std::invalid_argument("no data set is open");
    emit statusMessage(tr("Preparing %1…").arg(QString::fromStdString(dataset_->name)));
    auto data = std::make_shared<const TrainingData>(
        prepareTrainingData(*dataset_, settings_.maxSequences));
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
  emit statusMessage(tr("Initialising %1 on %2 frames…")
                         .arg(modelFamilyName(settings_.family))
                         .arg(data->rows.rows()));
  auto model = std::make_unique<GpLatentModel>(data->rows, data->ranges, data->times, options);

  auto snapshot = [&](int done, std::vector<double> bounds, double rate) {
    GpSnapshot s;
    s.iteration = done;
    s.totalIterations = settings_.iterations;
    s.newBounds = std::move(bounds);
    s.iterationsPerSecond = rate;
    s.means = model->latentMeans();
    s.variances = model->latentVariances();
    s.ardWeights = model->ardWeights();
    s.noisePrecision = model->noisePrecision();
    s.model = std::make_shared<const GpLatentModel>(*model);
    s.data = data;
    emit gpSnapshot(s);
  };
  snapshot(0, {model->bound()}, 0.0);

  // Repeated fit(observer, n) calls continue where the last stopped (the fixed-noise warm-up
  // counts iterations over all of them), so chunks only add pause points and live updates.
  const int total = settings_.iterations;
  const int chunk = std::max(1, settings_.chunkIterations);
  GpObserver observer(*this);
  int done = 0;
  while (done < total) {
    if (!waitWhilePaused()) return;
    const int n = std::min(chunk, total - done);
    const FitReport report = model->fit(&observer, n);
    done += n;
    snapshot(done, report.boundTrace,
             report.seconds > 0 ? report.iterations / report.seconds : 0.0);
    for (const std::string& warning : report.warnings)
      emit statusMessage(QString::fromStdString(warning));
    if (report.cancelled) return;
  }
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
  trainCrbm(crbm, train, options, &observer, data->heldOut.empty() ? nullptr : &data->heldOut);
}

}  // namespace motionlab
