// TaylorPanel (taylor_panel.h): the form, the background run and the skeleton it shows.
#include "widgets/taylor_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <exception>
#include <mutex>
#include <utility>
#include <vector>

#include "core/gp/gp_latent_model.h"
#include "core/numerics/progress.h"
#include "core/rbm/crbm.h"
#include "widgets/background_pool.h"
#include "widgets/background_priority.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"

namespace motionlab {

namespace {

// What each Table 1 row is, for the source list.
QString methodDescription(const std::string& method) {
  if (method == "nn") return QObject::tr("nearest neighbour (normalised)");
  if (method == "nn-scaled") return QObject::tr("nearest neighbour (centred)");
  if (method == "gplvm3") return QObject::tr("GP-LVM, Q 3");
  if (method == "gplvm4") return QObject::tr("GP-LVM, Q 4");
  if (method == "gplvm5") return QObject::tr("GP-LVM, Q 5");
  if (method == "bgplvm") return QObject::tr("Bayesian GP-LVM, Q 9");
  if (method == "vgpds-rbf") return QObject::tr("VGPDS, RBF time kernel");
  if (method == "vgpds-matern") return QObject::tr("VGPDS, Matern 3/2 time kernel");
  if (method == "crbm") return QObject::tr("CRBM, order 3");
  return {};
}

constexpr double kCmu35FramesPerSecond = 30.0;  // the benchmark's raw rate

}  // namespace

// A run on the pool: its request, its progress (written by the run, read by the GUI's poll)
// and its result. Shared, so that a run outliving a cancel still has somewhere to write.
struct TaylorPanel::Job : CancellableObserver {
  TaylorRequest request;
  std::shared_ptr<const TaylorTask> task;
  TaylorOutcome outcome;
  QString error;

  void progress(double value, const std::string& text) override {
    const std::lock_guard<std::mutex> lock(mutex);
    fraction = value;
    message = text;
  }
  std::pair<double, std::string> latest() {
    const std::lock_guard<std::mutex> lock(mutex);
    return {fraction, message};
  }

 private:
  std::mutex mutex;
  double fraction = -1.0;
  std::string message;
};

TaylorPanel::TaylorPanel(QWidget* parent) : QWidget(parent) {
  source_ = new QComboBox;
  source_->setObjectName("taylorSource");
  source_->setToolTip(
      tr("What fills in the missing frames: a model the window holds (trained in the Training "
         "dock or opened), or a row of the survey's Table 1 trained here as `motionlab-cli "
         "reproduce cmu35` does"));
  source_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  source_->setMinimumContentsLength(18);
  block_ = new QComboBox;
  block_->setObjectName("taylorBlock");
  block_->addItem(tr("right leg (7 columns)"), QStringLiteral("leg"));
  block_->addItem(tr("upper body (30 columns)"), QStringLiteral("body"));
  block_->setToolTip(tr("The columns missing from frame 63 to 124 of 35_29"));
  testIterations_ = new QSpinBox;
  testIterations_->setObjectName("taylorIterations");
  testIterations_->setRange(0, 5000);
  testIterations_->setValue(150);
  testIterations_->setToolTip(
      tr("GP model: test-time optimiser iterations for the test frames' latent points (150 as "
         "in the CLI; 0: start from the nearest training frames)"));
  quick_ = new QCheckBox(tr("quick schedule"));
  quick_->setObjectName("taylorQuick");
  quick_->setToolTip(
      tr("Table 1 rows: the short training of `reproduce cmu35 --quick` (seconds to a minute) "
         "instead of the published schedule (minutes)"));
  run_ = new QPushButton(tr("Reconstruct"));
  run_->setObjectName("taylorRun");
  cancel_ = new QPushButton(tr("Cancel"));
  cancel_->setObjectName("taylorCancel");
  progress_ = new QProgressBar;
  progress_->setRange(0, 1000);
  progress_->setTextVisible(false);
  status_ = new QLabel;
  status_->setObjectName("taylorStatus");
  status_->setWordWrap(true);
  result_ = new QLabel(tr("No reconstruction yet."));
  result_->setObjectName("taylorResult");
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  auto* form = new QFormLayout;
  form->addRow(tr("Source"), source_);
  form->addRow(tr("Missing"), block_);
  form->addRow(tr("Test iterations"), testIterations_);
  form->addRow(QString(), quick_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  auto* left = new QVBoxLayout;
  left->addLayout(form);
  left->addLayout(buttons);
  left->addWidget(progress_);
  left->addWidget(status_);
  left->addWidget(result_);
  auto* legend =
      new QLabel(tr("Blue bones: 35_29 as recorded. Magenta bones: the "
                    "reconstruction (it differs from frame 63 on)."));
  legend->setWordWrap(true);
  left->addWidget(legend);
  left->addStretch(1);
  auto* leftWidget = new QWidget;
  leftWidget->setLayout(left);
  leftWidget->setMaximumWidth(340);

  view_ = new SkeletonView;
  view_->setMinimumSize(200, 160);
  playback_ = new PlaybackControls;
  playback_->setEnabled(false);
  auto* right = new QVBoxLayout;
  right->setContentsMargins(0, 0, 0, 0);
  right->addWidget(view_, 1);
  right->addWidget(playback_);
  auto* layout = new QHBoxLayout(this);
  layout->addWidget(leftWidget);
  layout->addLayout(right, 1);

  poll_ = new QTimer(this);
  poll_->setInterval(100);
  connect(poll_, &QTimer::timeout, this, &TaylorPanel::pollProgress);
  connect(run_, &QPushButton::clicked, this, &TaylorPanel::start);
  connect(cancel_, &QPushButton::clicked, this, &TaylorPanel::cancel);
  connect(source_, &QComboBox::currentIndexChanged, this, &TaylorPanel::updateControls);
  connect(playback_, &PlaybackControls::frameChanged, this, &TaylorPanel::showFrame);
  connect(playback_, &PlaybackControls::resetViewRequested, this, [this] {
    view_->resetCamera();
    view_->requestRender();
  });
  // The reconstruction is always the overlay here: the controls' overlay picker has no use.
  playback_->overlayBox()->hide();
  for (QLabel* label : playback_->findChildren<QLabel*>())
    if (label->text() == PlaybackControls::tr("overlay")) label->hide();
  setModels(nullptr, {}, nullptr, {});
}

TaylorPanel::~TaylorPanel() {
  if (job_) job_->requestCancel();
  if (watcher_) {
    watcher_->disconnect(this);
    watcher_->waitForFinished();
  }
}

void TaylorPanel::setModels(std::shared_ptr<const GpLatentModel> gp, const QString& gpName,
                            std::shared_ptr<const Crbm> crbm, const QString& crbmName) {
  // A model new to the panel is picked (it is what the user has just trained or opened);
  // otherwise the source picked stays.
  QString previous = sourceKey();
  if (gp && gp != gp_)
    previous = QStringLiteral("gp");
  else if (crbm && crbm != crbm_)
    previous = QStringLiteral("crbm");
  gp_ = std::move(gp);
  crbm_ = std::move(crbm);
  {
    const QSignalBlocker block(source_);
    source_->clear();
    if (gp_) source_->addItem(tr("GP model in the window: %1").arg(gpName), QStringLiteral("gp"));
    if (crbm_) source_->addItem(tr("CRBM in the window: %1").arg(crbmName), QStringLiteral("crbm"));
    // The rows in the table's order (the fast baselines first), then any others.
    std::vector<std::string> rows{"nn",     "nn-scaled", "gplvm3",       "gplvm4", "gplvm5",
                                  "bgplvm", "vgpds-rbf", "vgpds-matern", "crbm"};
    for (const auto& method : cmu35Methods())
      if (std::find(rows.begin(), rows.end(), method.first) == rows.end())
        rows.push_back(method.first);
    for (const std::string& method : rows) {
      if (cmu35Methods().count(method) == 0) continue;
      const QString key = QString::fromStdString(method);
      source_->addItem(tr("Table 1 row: %1 (%2)").arg(key, methodDescription(method)),
                       QStringLiteral("table:") + key);
    }
    for (int i = 0; i < source_->count(); ++i)
      source_->setItemData(i, source_->itemText(i), Qt::ToolTipRole);
    const int keep = source_->findData(previous);
    source_->setCurrentIndex(keep >= 0 ? keep : 0);
  }
  updateControls();
}

bool TaylorPanel::selectSource(const QString& key) {
  const int index = source_->findData(key);
  if (index < 0) return false;
  source_->setCurrentIndex(index);
  return true;
}

QString TaylorPanel::sourceKey() const { return source_->currentData().toString(); }

QString TaylorPanel::sourceProblem() const {
  const QString key = sourceKey();
  if (key == QStringLiteral("gp") && gp_ && gp_->outputDim() != kCmu35Gplvm59Columns)
    return tr("this GP model has %1 outputs: it was not trained on the CMU-35 representation "
              "(59 columns)")
        .arg(gp_->outputDim());
  if (key == QStringLiteral("crbm") && crbm_ &&
      (crbm_->visible != VisibleUnits::Gaussian || crbm_->inputDimension() != kCmu35Gplvm59Columns))
    return tr("this CRBM has %1 inputs: it was not trained on the CMU-35 representation (59 "
              "columns)")
        .arg(crbm_->inputDimension());
  return {};
}

void TaylorPanel::setBlock(const QString& block) {
  const int index = block_->findData(block);
  if (index >= 0) block_->setCurrentIndex(index);
}

void TaylorPanel::setTestIterations(int iterations) { testIterations_->setValue(iterations); }

void TaylorPanel::setQuick(bool quick) { quick_->setChecked(quick); }

TaylorRequest TaylorPanel::request() const {
  TaylorRequest request;
  const QString key = sourceKey();
  if (key == QStringLiteral("gp")) {
    request.source = TaylorSource::GpModel;
    request.gp = gp_;
  } else if (key == QStringLiteral("crbm")) {
    request.source = TaylorSource::Crbm;
    request.crbm = crbm_;
  } else {
    request.source = TaylorSource::TableMethod;
    request.method = key.mid(QStringLiteral("table:").size()).toStdString();
  }
  request.quick = quick_->isChecked();
  request.block = block_->currentData().toString().toStdString();
  request.testIterations = testIterations_->value();
  return request;
}

void TaylorPanel::updateControls() {
  const QString key = sourceKey();
  testIterations_->setEnabled(key == QStringLiteral("gp"));
  quick_->setEnabled(key.startsWith(QStringLiteral("table:")) &&
                     key != QStringLiteral("table:nn") && key != QStringLiteral("table:nn-scaled"));
  source_->setEnabled(!running_);
  block_->setEnabled(!running_);
  run_->setEnabled(!running_ && sourceProblem().isEmpty());
  cancel_->setEnabled(running_);
  if (!running_) status_->setText(sourceProblem());
}

bool TaylorPanel::start() {
  if (running_) {
    status_->setText(tr("A reconstruction is under way."));
    return false;
  }
  const QString problem = sourceProblem();
  if (!problem.isEmpty()) {
    status_->setText(problem);
    return false;
  }
  job_ = std::make_shared<Job>();
  job_->request = request();
  job_->task = task_;
  running_ = true;
  progress_->setValue(0);
  status_->setText(task_ ? tr("Reconstructing…") : tr("Reading the CMU-35 benchmark…"));
  updateControls();
  watcher_ = new QFutureWatcher<void>(this);
  connect(watcher_, &QFutureWatcher<void>::finished, this, &TaylorPanel::onJobFinished);
  const std::shared_ptr<Job> job = job_;
  watcher_->setFuture(QtConcurrent::run(backgroundPool(), [job] {
    const BackgroundPriority priority;  // the window stays responsive on a busy machine
    try {
      if (!job->task) job->task = loadTaylorTask();
      job->outcome = runTaylorReconstruction(*job->task, job->request, job.get());
    } catch (const std::exception& error) {
      job->error = QString::fromUtf8(error.what());
    } catch (...) {
      job->error = QStringLiteral("unknown error");
    }
  }));
  poll_->start();
  return true;
}

void TaylorPanel::cancel() {
  if (!running_ || !job_) return;
  job_->requestCancel();
  status_->setText(tr("Cancelling…"));
  cancel_->setEnabled(false);
}

void TaylorPanel::pollProgress() {
  if (!job_) return;
  const auto [fraction, message] = job_->latest();
  if (fraction >= 0.0) progress_->setValue(static_cast<int>(fraction * 1000.0));
  if (!message.empty() && !job_->cancelRequested())
    status_->setText(QString::fromStdString(message));
}

void TaylorPanel::onJobFinished() {
  poll_->stop();
  watcher_->deleteLater();
  watcher_ = nullptr;
  const std::shared_ptr<Job> job = std::move(job_);
  running_ = false;
  if (job->task) task_ = job->task;
  const bool succeeded = job->error.isEmpty() && !job->outcome.cancelled;
  updateControls();
  if (!job->error.isEmpty()) {
    status_->setText(tr("Could not reconstruct: %1").arg(job->error));
  } else if (job->outcome.cancelled) {
    status_->setText(tr("Cancelled."));
  } else {
    progress_->setValue(progress_->maximum());
    outcome_ = std::move(job->outcome);
    ran_ = job->request;
    hasOutcome_ = true;
    status_->setText(outcome_.notes.empty()
                         ? tr("Done.")
                         : tr("Done: %1.").arg(QString::fromStdString(outcome_.notes)));
    result_->setText(resultText());
    reframe_ = true;
    playback_->setSequence(static_cast<int>(outcome_.truthRaw.rows()), kCmu35FramesPerSecond);
    // From the first reconstructed frame: that is where the two skeletons part.
    playback_->setCurrentFrame(kCmu35FirstMissingFrame);
    showFrame(playback_->currentFrame());
  }
  emit finished(succeeded);
}

QString TaylorPanel::resultText() const {
  if (!hasOutcome_) return tr("No reconstruction yet.");
  const QString block = ran_.block == "leg" ? tr("Right leg") : tr("Upper body");
  QString text = tr("%1 missing, frames 63–124 of 35_29:\nSC %2   RA %3°")
                     .arg(block)
                     .arg(outcome_.score.sc, 0, 'f', 4)
                     .arg(outcome_.score.ra, 0, 'f', 4);
  if (ran_.source == TaylorSource::TableMethod) {
    const QString method = QString::fromStdString(ran_.method);
    text += tr("\nAs `motionlab-cli reproduce cmu35 --methods %1%2` prints.")
                .arg(method, ran_.quick ? QStringLiteral(" --quick") : QString());
    const auto published = cmu35PublishedFigures().find(ran_.method);
    if (published != cmu35PublishedFigures().end()) {
      const Cmu35Published& p = published->second;
      const bool leg = ran_.block == "leg";
      text += tr("\nSurvey Table 1: SC %1   RA %2°")
                  .arg(QString::fromStdString(leg ? p.legSc : p.bodySc),
                       QString::fromStdString(leg ? p.legRa : p.bodyRa));
    }
  } else {
    text += tr("\nAs `motionlab-cli reconstruct --model FILE --data cmu35 --missing %1%2` "
               "prints for this model saved.")
                .arg(QString::fromStdString(ran_.block),
                     ran_.source == TaylorSource::GpModel && ran_.testIterations != 150
                         ? QStringLiteral(" --iters %1").arg(ran_.testIterations)
                         : QString());
  }
  return text;
}

QString TaylorPanel::statusText() const { return status_->text(); }

void TaylorPanel::showFrame(int frame) {
  if (!hasOutcome_ || !task_ || frame < 0 || frame >= outcome_.truthRaw.rows()) return;
  try {
    const BoneSegments truth =
        skeletonSegments(task_->skeleton, outcome_.truthRaw.row(frame).transpose());
    const BoneSegments reconstructed =
        skeletonSegments(task_->skeleton, outcome_.reconstructedRaw.row(frame).transpose());
    view_->setPose(truth, reconstructed, !reframe_);
    reframe_ = false;
  } catch (const std::exception& error) {
    status_->setText(
        tr("Cannot pose frame %1: %2").arg(frame + 1).arg(QString::fromUtf8(error.what())));
  }
}

}  // namespace motionlab
