// TrainingDashboard (training_dashboard.h): the run's controls, its plots and their exports, and
// saving the model (the form is built in training_dashboard_form.cpp).
#include "widgets/training_dashboard.h"

#include <qcustomplot.h>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QFutureWatcher>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QResizeEvent>
#include <QScrollArea>
#include <QScrollBar>
#include <QSpinBox>
#include <QStackedWidget>
#include <QTextStream>
#include <QThread>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "core/numerics/progress.h"
#include "core/rbm/ais.h"
#include "core/rbm/crbm.h"
#include "io/crbm_file.h"
#include "io/gp_model_file.h"
#include "widgets/background_pool.h"
#include "widgets/background_priority.h"
#include "widgets/figure_export.h"
#include "widgets/plot_fitting.h"
#include "widgets/training_data.h"
#include "widgets/training_worker.h"

namespace motionlab {

namespace {

// The Okabe-Ito palette: told apart by viewers with any common colour-vision deficiency.
const QColor kBlue(0, 114, 178);
const QColor kVermillion(213, 94, 0);
const QColor kOrange(230, 159, 0);
const QColor kPurple(204, 121, 167);
const QColor kGreen(0, 158, 115);
const QColor kGrey(110, 110, 110);

void stylePlot(QCustomPlot* plot, const QString& title) {
  // replot() then repaints through update(), with the rest of the window's changes; with the
  // default immediate refresh every plot would recomposite the whole window on its own.
  plot->setPlottingHint(QCP::phImmediateRefresh, false);
  // No fixed minimum height: the plot's own (its heading, axes and legend) holds, and the
  // plots scroll in their dock when it is shorter. The axes keep room for their labels.
  plot->axisRect()->setMinimumSize(0, 80);
  plot->plotLayout()->insertRow(0);
  auto* heading = new QCPTextElement(plot, title, QFont(plot->font().family(), 9, QFont::Bold));
  plot->plotLayout()->addElement(0, 0, heading);
  setPlotHeading(plot, title);
  fitPlotToSize(plot);  // heading, ticks and legend follow the plot's size
  plot->legend->setFont(QFont(plot->font().family(), 8));
  // Compact and translucent: the plots are small and the legend sits on the curves.
  plot->legend->setIconSize(16, 8);
  plot->legend->setRowSpacing(0);
  plot->legend->setMargins(QMargins(4, 2, 4, 2));
  plot->legend->setBrush(Qt::NoBrush);
  plot->legend->setBorderPen(Qt::NoPen);
  // The legend in a row of its own under the axes, never over the curves.
  plot->axisRect()->insetLayout()->take(plot->legend);
  plot->plotLayout()->addElement(2, 0, plot->legend);
  plot->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot->legend->setWrap(2);
  plot->plotLayout()->setRowStretchFactor(2, 0.001);
  plot->plotLayout()->setRowSpacing(0);
  plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
}

QCPGraph* addGraph(QCustomPlot* plot, const QString& name, const QColor& colour,
                   QCPAxis* valueAxis = nullptr) {
  QCPGraph* graph = plot->addGraph(plot->xAxis, valueAxis ? valueAxis : plot->yAxis);
  graph->setName(name);
  graph->setPen(QPen(colour, 1.6));
  return graph;
}

QCPGraph* graphNamed(QCustomPlot* plot, const QString& name) {
  for (int i = 0; i < plot->graphCount(); ++i)
    if (plot->graph(i)->name() == name) return plot->graph(i);
  return nullptr;
}

// -inf (an AIS band edge below zero weight) and NaN are gaps in a plot.
double plottable(double value) {
  return std::isfinite(value) ? value : std::numeric_limits<double>::quiet_NaN();
}

// QProgressBar::setValue repaints at once (a whole-window GL composite under llvmpipe): let
// the change wait for the window's next repaint instead.
void setProgressLater(QProgressBar* bar, int value) {
  bar->setUpdatesEnabled(false);
  bar->setValue(value);
  bar->setUpdatesEnabled(true);  // schedules an update()
}

double finiteMean(const Eigen::VectorXd& values) {
  double sum = 0.0;
  int count = 0;
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (std::isfinite(values(i))) {
      sum += values(i);
      ++count;
    }
  return count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

TrainingDashboard::TrainingDashboard(QWidget* parent) : QWidget(parent) {
  qRegisterMetaType<GpSnapshot>();
  qRegisterMetaType<CrbmEpochUpdate>();
  qRegisterMetaType<AisUpdate>();
  buildForm();
  buildPlots();
  preparePlots(settings().family);
  updateButtons();
}

TrainingDashboard::~TrainingDashboard() {
  if (aisCancel_) aisCancel_->requestCancel();
  if (worker_) {
    disconnect(worker_, nullptr, this, nullptr);
    disconnect(thread_, nullptr, nullptr, nullptr);
    worker_->requestCancel();
    thread_->quit();
    thread_->wait();
    delete worker_;
    delete thread_;
  }
}

void TrainingDashboard::buildPlots() {
  objectivePlot_ = new QCustomPlot;
  objectivePlot_->setObjectName("objectivePlot");
  detailPlot_ = new QCustomPlot;
  detailPlot_->setObjectName("detailPlot");
  ratePlot_ = new QCustomPlot;
  ratePlot_->setObjectName("ratePlot");
  auto* layout = new QVBoxLayout(plotArea_);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(objectivePlot_, 3);
  layout->addWidget(detailPlot_, 3);
  layout->addWidget(ratePlot_, 2);
  stylePlot(objectivePlot_, tr("Objective"));
  stylePlot(detailPlot_, tr("Details"));
  stylePlot(ratePlot_, tr("Speed"));
}

// Empties the plots and sets them up for this model family.
void TrainingDashboard::preparePlots(ModelFamily family) {
  // The axes start afresh with the model: no range of the run before (a -5e6 bound) stays.
  for (QCustomPlot* plot : {objectivePlot_, detailPlot_, ratePlot_}) {
    plot->clearPlottables();
    plot->yAxis2->setVisible(false);
    plot->legend->setVisible(false);
    for (QCPAxis* axis : {plot->xAxis, plot->yAxis, plot->yAxis2}) axis->setRange(0.0, 1.0);
  }
  lastIteration_ = 0;
  ardBars_ = nullptr;
  auto setTitle = [](QCustomPlot* plot, const QString& title) { setPlotHeading(plot, title); };
  if (isGpFamily(family)) {
    setTitle(objectivePlot_, tr("Variational lower bound"));
    objectivePlot_->xAxis->setLabel(tr("iteration"));
    objectivePlot_->yAxis->setLabel(tr("bound (nats)"));
    addGraph(objectivePlot_, tr("bound"), kBlue);
    setTitle(detailPlot_, tr("ARD weights (inverse squared lengthscales)"));
    detailPlot_->xAxis->setLabel(tr("latent dimension"));
    detailPlot_->yAxis->setLabel(tr("weight"));
    ardBars_ = new QCPBars(detailPlot_->xAxis, detailPlot_->yAxis);
    ardBars_->setName(tr("ARD weight"));
    ardBars_->setPen(QPen(kGreen.darker(130)));
    ardBars_->setBrush(kGreen);
    ardBars_->setWidth(0.7);
    setTitle(ratePlot_, tr("Iterations per second"));
    ratePlot_->xAxis->setLabel(tr("iteration"));
    ratePlot_->yAxis->setLabel(tr("it/s"));
    addGraph(ratePlot_, tr("iterations per second"), kGrey);
  } else {
    setTitle(objectivePlot_, tr("Reconstruction error and free energies"));
    objectivePlot_->xAxis->setLabel(tr("epoch"));
    objectivePlot_->yAxis->setLabel(tr("squared error"));
    objectivePlot_->yAxis2->setLabel(tr("free energy (nats)"));
    objectivePlot_->yAxis2->setVisible(true);
    addGraph(objectivePlot_, tr("reconstruction error"), kBlue);
    addGraph(objectivePlot_, tr("train free energy"), kVermillion, objectivePlot_->yAxis2);
    addGraph(objectivePlot_, tr("held-out free energy"), kOrange, objectivePlot_->yAxis2);
    objectivePlot_->legend->setVisible(true);
    setTitle(detailPlot_, tr("Held-out log-likelihood per frame (AIS, ±3σ)"));
    detailPlot_->xAxis->setLabel(tr("epoch"));
    detailPlot_->yAxis->setLabel(tr("nats per frame"));
    const QColor edge(kPurple.red(), kPurple.green(), kPurple.blue(), 120);
    QCPGraph* low = addGraph(detailPlot_, tr("AIS low"), edge);
    QCPGraph* high = addGraph(detailPlot_, tr("AIS high"), edge);
    high->setBrush(QColor(kPurple.red(), kPurple.green(), kPurple.blue(), 60));
    high->setChannelFillGraph(low);
    low->removeFromLegend();  // the band's edges: the mean's entry names the band
    high->removeFromLegend();
    QCPGraph* mean = addGraph(detailPlot_, tr("AIS mean"), kPurple.darker(140));
    detailPlot_->legend->setVisible(true);
    mean->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, 6));
    setTitle(ratePlot_, tr("Epochs per second"));
    ratePlot_->xAxis->setLabel(tr("epoch"));
    ratePlot_->yAxis->setLabel(tr("epochs/s"));
    addGraph(ratePlot_, tr("epochs per second"), kGrey);
  }
  addPreviousGraphs(family);
  for (QCustomPlot* plot : {objectivePlot_, detailPlot_, ratePlot_})
    plot->replot(QCustomPlot::rpQueuedReplot);
}

QString TrainingDashboard::runLabel(const TrainingSettings& s) {
  const QString walks = s.walksOnly ? tr(", walks") : QString();
  if (isGpFamily(s.family))
    return tr("%1 Q %2 M %3").arg(modelFamilyName(s.family)).arg(s.latentDim).arg(s.inducing) +
           walks;
  const TrainingSettings defaults;
  QString label =
      (s.persistent ? QStringLiteral("PCD-") : QStringLiteral("CD-")) + QString::number(s.cdSteps);
  if (s.order != defaults.order) label += tr(", order %1").arg(s.order);
  if (s.hidden != defaults.hidden) label += tr(", %1 hidden").arg(s.hidden);
  if (s.learningRate != defaults.learningRate)
    label += tr(", lr %1").arg(s.learningRate, 0, 'g', 3);
  return label + walks;
}

// The curves of the latest run (as plotted now), kept when it has any: a run that ended
// before its first point leaves the run before it as the previous one.
void TrainingDashboard::keepPreviousRun() {
  if (!hasRun_) return;
  const bool gp = isGpFamily(lastSettings_.family);
  std::vector<PreviousCurve> curves;
  auto take = [this, &curves](QCustomPlot* plot, const QString& series) {
    QCPGraph* graph = graphNamed(plot, series);
    if (!graph || graph->data()->isEmpty()) return;
    PreviousCurve curve;
    curve.plot = plot;
    curve.rightAxis = graph->valueAxis() == plot->yAxis2;
    curve.series = series;
    curve.colour = graph->pen().color();
    for (auto it = graph->data()->constBegin(); it != graph->data()->constEnd(); ++it) {
      curve.keys << it->key;
      curve.values << it->value;
    }
    curves.push_back(std::move(curve));
  };
  if (gp) {
    take(objectivePlot_, tr("bound"));
  } else {
    take(objectivePlot_, tr("reconstruction error"));
    take(objectivePlot_, tr("train free energy"));
    take(objectivePlot_, tr("held-out free energy"));
    take(detailPlot_, tr("AIS mean"));
  }
  if (curves.empty()) return;
  previous_ = std::move(curves);
  previousGp_ = gp;
  // Which data set the curves came from: runs on different data sets are compared too.
  previousLabel_ = lastDatasetName_.isEmpty()
                       ? runLabel(lastSettings_)
                       : tr("%1 on %2").arg(runLabel(lastSettings_), lastDatasetName_);
}

// The previous run's curves in the plots just prepared, when they are of the same kind:
// the series' colour on grey, dashed, one legend entry per plot naming the run.
void TrainingDashboard::addPreviousGraphs(ModelFamily family) {
  if (previous_.empty() || previousGp_ != isGpFamily(family)) return;
  const bool visible = showPrevious_->isChecked();
  std::vector<QCustomPlot*> withLegend;
  for (const PreviousCurve& curve : previous_) {
    QCustomPlot* plot = curve.plot;
    const QColor c = curve.colour;
    const QColor grey((c.red() + 2 * 150) / 3, (c.green() + 2 * 150) / 3, (c.blue() + 2 * 150) / 3);
    QCPGraph* graph = addGraph(plot, tr("previous %1: %2").arg(previousLabel_, curve.series), grey,
                               curve.rightAxis ? plot->yAxis2 : nullptr);
    QPen pen(grey, 1.3, Qt::DashLine);
    graph->setPen(pen);
    graph->setData(curve.keys, curve.values, true);
    graph->setProperty("previousRun", true);
    graph->setVisible(visible);
    graph->removeFromLegend();
    if (std::find(withLegend.begin(), withLegend.end(), plot) == withLegend.end()) {
      withLegend.push_back(plot);
      graph->setProperty("previousLegend", true);
      if (visible) graph->addToLegend();
      plot->legend->setVisible(true);
    }
    plot->rescaleAxes(true);
  }
}

void TrainingDashboard::setShowPrevious(bool show) {
  if (showPrevious_->isChecked() != show) {
    showPrevious_->setChecked(show);  // comes back here through toggled
    return;
  }
  for (QCustomPlot* plot : {objectivePlot_, detailPlot_, ratePlot_}) {
    bool changed = false;
    for (int i = 0; i < plot->graphCount(); ++i) {
      QCPGraph* graph = plot->graph(i);
      if (!graph->property("previousRun").toBool()) continue;
      graph->setVisible(show);
      if (graph->property("previousLegend").toBool()) {
        if (show)
          graph->addToLegend();
        else
          graph->removeFromLegend();
      }
      changed = true;
    }
    if (!changed) continue;
    plot->rescaleAxes(true);
    plot->replot(QCustomPlot::rpQueuedReplot);
  }
}

void TrainingDashboard::setDataset(std::shared_ptr<const Dataset> dataset) {
  dataset_ = std::move(dataset);
  if (!isRunning())
    status_->setText(dataset_ ? tr("Ready to train on %1 (%2 sequences).")
                                    .arg(QString::fromStdString(dataset_->name))
                                    .arg(dataset_->sequences.size())
                              : tr("Open a data set to train on it."));
  updateButtons();
}

TrainingSettings TrainingDashboard::settings() const {
  TrainingSettings s = base_;  // what the form has no field for
  s.family = static_cast<ModelFamily>(model_->currentData().toInt());
  s.maxSequences = sequences_->value();
  // A data set without walk labels trains on everything (the box is greyed out then).
  s.walksOnly = walksOnly_->isChecked() && (!dataset_ || hasWalks(*dataset_));
  s.latentDim = latentDim_->value();
  s.inducing = inducing_->value();
  s.iterations = iterations_->value();
  s.fixedBetaIterations = std::min(base_.fixedBetaIterations, s.iterations / 2);
  s.snapshotEvery = snapshotEvery_->value();
  s.sequenceOffsets = sequenceOffsets_->isChecked();
  s.optimiser = static_cast<OptimiserMethod>(optimiser_->currentData().toInt());
  s.timeKernel = timeKernel_->currentData().toString().toStdString();
  s.order = order_->value();
  s.hidden = hidden_->value();
  s.cdSteps = cdSteps_->value();
  s.persistent = persistent_->isChecked();
  s.epochs = epochs_->value();
  s.learningRate = learningRate_->value();
  s.aisEveryEpochs = aisEveryBox_->value();
  s.crbmSelectEvery = selectEvery_->value();
  return s;
}

void TrainingDashboard::setSettings(const TrainingSettings& s) {
  // Checked first, so that refused settings leave the form as it was.
  const int timeKernel = timeKernel_->findData(QString::fromStdString(s.timeKernel));
  if (timeKernel < 0) throw std::invalid_argument("unknown time kernel '" + s.timeKernel + "'");
  base_ = s;
  model_->setCurrentIndex(model_->findData(static_cast<int>(s.family)));
  sequences_->setValue(s.maxSequences);
  walksOnly_->setChecked(s.walksOnly);  // before the time kernel, which it would change
  latentDim_->setValue(s.latentDim);
  inducing_->setValue(s.inducing);
  iterations_->setValue(s.iterations);
  snapshotEvery_->setValue(s.snapshotEvery);
  sequenceOffsets_->setChecked(s.sequenceOffsets);
  optimiser_->setCurrentIndex(optimiser_->findData(static_cast<int>(s.optimiser)));
  timeKernel_->setCurrentIndex(timeKernel);
  order_->setValue(s.order);
  hidden_->setValue(s.hidden);
  cdSteps_->setValue(s.cdSteps);
  persistent_->setChecked(s.persistent);
  epochs_->setValue(s.epochs);
  learningRate_->setValue(s.learningRate);
  aisEveryBox_->setValue(s.aisEveryEpochs);
  selectEvery_->setValue(s.crbmSelectEvery);
}

bool TrainingDashboard::isAisRunning() const { return aisRunning_ > 0 || !aisQueue_.empty(); }

// The objective's axes on all its points, or on the last kRecentSpan iterations / epochs.
void TrainingDashboard::rescaleObjective() {
  objectivePlot_->rescaleAxes(true);
  if (!recentOnly_->isChecked() || lastIteration_ <= kRecentSpan) return;
  const QCPRange keys(lastIteration_ - kRecentSpan, lastIteration_);
  objectivePlot_->xAxis->setRange(keys);
  for (QCPAxis* axis : {objectivePlot_->yAxis, objectivePlot_->yAxis2}) {
    bool found = false;
    QCPRange values;
    for (int i = 0; i < objectivePlot_->graphCount(); ++i) {
      QCPGraph* graph = objectivePlot_->graph(i);
      if (graph->valueAxis() != axis || !graph->visible()) continue;
      bool graphFound = false;
      const QCPRange range = graph->getValueRange(graphFound, QCP::sdBoth, keys);
      if (!graphFound) continue;
      values =
          found ? QCPRange(std::min(values.lower, range.lower), std::max(values.upper, range.upper))
                : range;
      found = true;
    }
    if (!found) continue;
    const double margin = std::max(1e-9, 0.05 * values.size());
    axis->setRange(values.lower - margin, values.upper + margin);
  }
}

void TrainingDashboard::updateButtons() {
  const bool running = isRunning();
  startButton_->setEnabled(!running && dataset_ != nullptr);
  pauseButton_->setEnabled(running && !paused_ && !cancelling_);
  resumeButton_->setEnabled(running && paused_ && !cancelling_);
  stepButton_->setEnabled(running && paused_ && held_ && !cancelling_);
  cancelButton_->setEnabled(running && !cancelling_);
  saveButton_->setEnabled(!running && !saving_ && hasSavableModel());
  model_->setEnabled(!running);
  sequences_->setEnabled(!running);
  walksOnly_->setEnabled(!running && (!dataset_ || hasWalks(*dataset_)));
  pages_->setEnabled(!running);
}

void TrainingDashboard::start() {
  if (isRunning() || !dataset_) return;
  const TrainingSettings s = settings();
  keepPreviousRun();  // the run before this one, for comparison
  hasRun_ = true;
  runningFamily_ = s.family;
  lastFamily_ = s.family;
  lastSettings_ = s;
  lastGpModel_.reset();
  lastCrbmModel_.reset();
  chosenEpoch_ = 0;
  lastDatasetName_ = QString::fromStdString(dataset_->name);
  stopReason_.clear();
  aisEvery_ = s.aisEveryEpochs;
  paused_ = false;
  held_ = false;
  cancelling_ = false;
  // An estimate still running for the previous run is dropped: its result would land in
  // this run's curves.
  if (aisCancel_) aisCancel_->requestCancel();
  aisCancel_ = std::make_shared<CancellableObserver>();
  aisRunning_ = 0;  // counts this run's estimates only: a dropped one does not hold up the next
  aisQueue_.clear();
  preparePlots(s.family);
  progress_->setRange(0, isGpFamily(s.family) ? s.iterations : s.epochs);
  progress_->setValue(0);

  thread_ = new QThread;
  thread_->setObjectName("training");
  worker_ = new TrainingWorker(s, dataset_);
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::started, worker_, &TrainingWorker::run);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(thread_, &QThread::finished, thread_, &QObject::deleteLater);
  connect(worker_, &TrainingWorker::gpSnapshot, this, &TrainingDashboard::onGpSnapshot);
  connect(worker_, &TrainingWorker::crbmEpoch, this, &TrainingDashboard::onCrbmEpoch);
  connect(worker_, &TrainingWorker::crbmCheckpointChosen, this,
          &TrainingDashboard::onCrbmCheckpointChosen);
  connect(worker_, &TrainingWorker::statusMessage, status_, &QLabel::setText);
  connect(worker_, &TrainingWorker::paused, this, [this] {
    if (!paused_ || cancelling_) return;  // resumed or cancelled since
    held_ = true;
    status_->setText(tr("Paused at %1 %2.")
                         .arg(isGpFamily(runningFamily_) ? tr("iteration") : tr("epoch"))
                         .arg(lastIteration_));
    updateButtons();
  });
  connect(worker_, &TrainingWorker::resumed, this, [this] { status_->setText(tr("Resumed.")); });
  connect(worker_, &TrainingWorker::finished, this, &TrainingDashboard::onFinished);
  thread_->start(QThread::LowPriority);
  status_->setText(tr("Starting %1…").arg(modelFamilyName(s.family)));
  updateButtons();
  emit trainingStarted(s.family);
}

void TrainingDashboard::pause() {
  if (!worker_ || paused_) return;
  worker_->requestPause();
  paused_ = true;
  status_->setText(isGpFamily(runningFamily_) ? tr("Pausing at the next evaluation…")
                                              : tr("Pausing after this epoch…"));
  updateButtons();
}

void TrainingDashboard::resume() {
  if (!worker_ || !paused_) return;
  worker_->requestResume();
  paused_ = false;
  held_ = false;
  updateButtons();
}

void TrainingDashboard::step() {
  if (!worker_ || !paused_ || !held_ || cancelling_) return;
  worker_->requestStep();
  held_ = false;  // until the worker is held again, after the step
  status_->setText(isGpFamily(runningFamily_) ? tr("Stepping one iteration…")
                                              : tr("Stepping one epoch…"));
  updateButtons();
}

void TrainingDashboard::cancel() {
  if (!worker_ || cancelling_) return;
  worker_->requestCancel();
  if (aisCancel_) aisCancel_->requestCancel();
  aisQueue_.clear();
  cancelling_ = true;
  status_->setText(tr("Cancelling…"));
  updateButtons();
}

void TrainingDashboard::onGpSnapshot(const GpSnapshot& snapshot) {
  if (snapshot.model) lastGpModel_ = snapshot.model;
  if (snapshot.final) stopReason_ = snapshot.stopReason;
  QCPGraph* bound = graphNamed(objectivePlot_, tr("bound"));
  if (bound && !snapshot.newBounds.empty()) {
    int iteration = snapshot.firstBoundIteration;
    for (double value : snapshot.newBounds) bound->addData(iteration++, value);
    rescaleObjective();
    objectivePlot_->replot(QCustomPlot::rpQueuedReplot);
  }
  // The optimiser's accepted iterations: the plot's last point, everywhere it is reported.
  if (!snapshot.newBounds.empty())
    lastIteration_ = snapshot.firstBoundIteration + static_cast<int>(snapshot.newBounds.size()) - 1;
  if (ardBars_ && snapshot.ardWeights.size() > 0) {
    QVector<double> keys, values;
    for (Eigen::Index q = 0; q < snapshot.ardWeights.size(); ++q) {
      keys << static_cast<double>(q + 1);
      values << snapshot.ardWeights(q);
    }
    ardBars_->setData(keys, values);
    detailPlot_->rescaleAxes();
    detailPlot_->xAxis->setRange(0.3, snapshot.ardWeights.size() + 0.7);
    detailPlot_->yAxis->setRangeLower(0.0);
    detailPlot_->replot(QCustomPlot::rpQueuedReplot);
  }
  if (!snapshot.final && snapshot.iteration > 0 && snapshot.iterationsPerSecond > 0) {
    ratePlot_->graph(0)->addData(snapshot.iteration, snapshot.iterationsPerSecond);
    ratePlot_->rescaleAxes();
    ratePlot_->yAxis->setRangeLower(0.0);
    ratePlot_->replot(QCustomPlot::rpQueuedReplot);
  }
  setProgressLater(progress_, lastIteration_);
  if (!snapshot.newBounds.empty() && !paused_ && !cancelling_)
    status_->setText(tr("Iteration %1 of %2: bound %3, %4 it/s")
                         .arg(lastIteration_)
                         .arg(snapshot.totalIterations)
                         .arg(snapshot.newBounds.back(), 0, 'f', 1)
                         .arg(snapshot.iterationsPerSecond, 0, 'g', 3));
  emit gpSnapshot(snapshot);
}

void TrainingDashboard::onCrbmEpoch(const CrbmEpochUpdate& update) {
  if (update.model) lastCrbmModel_ = update.model;
  objectivePlot_->graph(0)->addData(update.epoch, plottable(update.reconstructionError));
  objectivePlot_->graph(1)->addData(update.epoch, plottable(update.trainFreeEnergy));
  objectivePlot_->graph(2)->addData(update.epoch, plottable(update.heldOutFreeEnergy));
  lastIteration_ = update.epoch;
  rescaleObjective();
  objectivePlot_->replot(QCustomPlot::rpQueuedReplot);
  ratePlot_->graph(0)->addData(update.epoch, update.epochsPerSecond);
  ratePlot_->rescaleAxes();
  ratePlot_->yAxis->setRangeLower(0.0);
  ratePlot_->replot(QCustomPlot::rpQueuedReplot);
  setProgressLater(progress_, update.epoch);
  if (!paused_ && !cancelling_)
    status_->setText(tr("Epoch %1 of %2: reconstruction error %3, %4 epochs/s")
                         .arg(update.epoch)
                         .arg(update.totalEpochs)
                         .arg(update.reconstructionError, 0, 'g', 4)
                         .arg(update.epochsPerSecond, 0, 'g', 3));
  const bool due =
      aisEvery_ > 0 && (update.epoch % aisEvery_ == 0 || update.epoch == update.totalEpochs);
  if (due && update.data && !update.data->heldOut.empty()) {
    aisQueue_.push_back(update);
    startNextAis();
  }
  emit crbmEpoch(update);
}

void TrainingDashboard::onCrbmCheckpointChosen(const CrbmEpochUpdate& update) {
  if (update.model) lastCrbmModel_ = update.model;
  chosenEpoch_ = update.epoch;
  chosenError_ = update.rolloutError;
  emit crbmCheckpointChosen(update);
}

void TrainingDashboard::startNextAis() {
  if (aisRunning_ > 0 || aisQueue_.empty()) return;
  const CrbmEpochUpdate update = aisQueue_.front();
  aisQueue_.pop_front();
  startAis(update);
}

// A quick AIS estimate on a copy of the model, on the thread pool, one at a time: an epoch
// that falls due while an estimate is still running waits its turn (every scheduled epoch
// gets its point).
void TrainingDashboard::startAis(const CrbmEpochUpdate& update) {
  ++aisRunning_;
  const TrainingSettings s = settings();
  AisOptions options;
  options.chains = s.aisChains;
  options.betas = aisSchedule(s.aisTransitions);
  options.seed = static_cast<std::uint64_t>(update.epoch);
  options.threads = 1;  // leave a core to the training and the GUI
  std::shared_ptr<const Crbm> model = update.model;
  std::shared_ptr<const TrainingData> data = update.data;
  std::shared_ptr<CancellableObserver> cancel = aisCancel_;
  const int epoch = update.epoch;
  auto* watcher = new QFutureWatcher<AisUpdate>(this);
  connect(watcher, &QFutureWatcher<AisUpdate>::finished, this, [this, watcher, cancel] {
    const AisUpdate result = watcher->result();
    watcher->deleteLater();
    if (cancel != aisCancel_) return;  // of an earlier run, dropped
    --aisRunning_;
    startNextAis();
    if (!std::isfinite(result.meanLogLikelihood)) return;  // cancelled
    detailPlot_->graph(0)->addData(result.epoch, plottable(result.low));
    detailPlot_->graph(1)->addData(result.epoch, plottable(result.high));
    detailPlot_->graph(2)->addData(result.epoch, result.meanLogLikelihood);
    detailPlot_->rescaleAxes(true);
    detailPlot_->xAxis->setRange(0, std::max(1.0, detailPlot_->xAxis->range().upper + 1));
    detailPlot_->replot(QCustomPlot::rpQueuedReplot);
    emit aisUpdated(result);
  });
  watcher->setFuture(
      QtConcurrent::run(backgroundPool(), [model, data, cancel, options, epoch]() -> AisUpdate {
        const BackgroundPriority priority;
        const auto begin = std::chrono::steady_clock::now();
        AisUpdate result;
        result.epoch = epoch;
        result.meanLogLikelihood = std::numeric_limits<double>::quiet_NaN();
        try {
          const CrbmLogLikelihood ll =
              crbmLogLikelihood(*model, data->heldOut, options, cancel.get());
          if (ll.cancelled) return result;
          result.meanLogLikelihood = ll.meanLogLikelihood;
          result.low = finiteMean(ll.low);
          result.high = finiteMean(ll.high);
        } catch (const std::exception&) {
          return result;
        }
        result.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        return result;
      }));
}

void TrainingDashboard::setRecentOnly(bool recent) { recentOnly_->setChecked(recent); }

// The settings take what the plots' minimum heights leave, up to their whole form: a tall
// dock shows every field, a short one scrolls them.
void TrainingDashboard::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // At least three whole rows of the form (a combo box's height each, with the spacing),
  // so that a short dock (1366 x 768 at 150%) shows the model, the sequences and "walks
  // only" rather than a row cut in half.
  const int row = std::max(model_->sizeHint().height(), sequences_->sizeHint().height()) +
                  std::max(0, layout()->spacing());
  // Room for the sideways scroll bar, which a narrow dock shows under the rows.
  const int sideways = settingsScroll_->horizontalScrollBar()->sizeHint().height();
  const int baseline = std::max(3 * fontMetrics().lineSpacing(), 3 * row + sideways);
  const int whole = settingsScroll_->widget()->sizeHint().height() + 4;
  const int others = layout()->minimumSize().height() - settingsScroll_->minimumHeight();
  const int plotsWanted = 3 * 165 - 120;  // room for curves and legends, beyond the minimum
  const int wanted =
      std::clamp(height() - others - plotsWanted, baseline, std::max(baseline, whole));
  if (wanted != settingsScroll_->minimumHeight()) settingsScroll_->setMinimumHeight(wanted);
}

void TrainingDashboard::onFinished(bool cancelled, const QString& error) {
  trainedCount_ = lastIteration_;
  thread_->quit();  // worker and thread delete themselves once the thread has ended
  worker_ = nullptr;
  thread_ = nullptr;
  paused_ = false;
  held_ = false;
  cancelling_ = false;
  if (!error.isEmpty())
    status_->setText(tr("Training failed: %1").arg(error));
  else if (cancelled)
    status_->setText(tr("Cancelled after %1 %2.")
                         .arg(lastIteration_)
                         .arg(isGpFamily(runningFamily_) ? tr("iterations") : tr("epochs")));
  else if (isGpFamily(runningFamily_) && !stopReason_.isEmpty() &&
           stopReason_ != QStringLiteral("iterations"))
    status_->setText(tr("Finished %1 after %2 iterations: %3.")
                         .arg(modelFamilyName(runningFamily_))
                         .arg(lastIteration_)
                         .arg(stopReason_));
  else if (!isGpFamily(runningFamily_) && chosenEpoch_ > 0)
    status_->setText(tr("Finished CRBM: kept epoch %1, whose 20 s rollout spreads most like "
                        "the data (error %2).")
                         .arg(chosenEpoch_)
                         .arg(chosenError_, 0, 'g', 3));
  else
    status_->setText(tr("Finished %1.").arg(modelFamilyName(runningFamily_)));
  updateButtons();
  emit trainingFinished(cancelled, error);
}

bool TrainingDashboard::exportPng(const QString& path) {
  return plotArea_->grab().save(path, "PNG");
}

bool TrainingDashboard::exportFigure(const QString& path, double scale, QString* error) {
  try {
    writePlotFigure({objectivePlot_, detailPlot_, ratePlot_}, path, scale);
    return true;
  } catch (const std::exception& failure) {
    if (error) *error = QString::fromUtf8(failure.what());
    return false;
  }
}

bool TrainingDashboard::exportCsv(const QString& path) const {
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Text | QIODevice::Truncate)) return false;
  QTextStream out(&file);
  out << "series,x,y\n";
  for (QCustomPlot* plot : {objectivePlot_, detailPlot_, ratePlot_}) {
    for (int i = 0; i < plot->plottableCount(); ++i) {
      QCPAbstractPlottable* plottableItem = plot->plottable(i);
      if (!plottableItem->visible()) continue;  // a hidden previous run
      const QString name =
          QString(plottableItem->name()).replace(QLatin1Char(','), QLatin1Char(';'));
      if (auto* graph = qobject_cast<QCPGraph*>(plottableItem)) {
        for (auto it = graph->data()->constBegin(); it != graph->data()->constEnd(); ++it)
          out << name << ',' << QString::number(it->key, 'g', 10) << ','
              << QString::number(it->value, 'g', 10) << '\n';
      } else if (auto* bars = qobject_cast<QCPBars*>(plottableItem)) {
        for (auto it = bars->data()->constBegin(); it != bars->data()->constEnd(); ++it)
          out << name << ',' << QString::number(it->key, 'g', 10) << ','
              << QString::number(it->value, 'g', 10) << '\n';
      }
    }
  }
  out.flush();
  return file.error() == QFileDevice::NoError;
}

bool TrainingDashboard::hasSavableModel() const {
  return isGpFamily(lastFamily_) ? lastGpModel_ != nullptr : lastCrbmModel_ != nullptr;
}

bool TrainingDashboard::saveModel(const QString& path) {
  if (isRunning() || saving_ || !hasSavableModel()) return false;
  saving_ = true;
  updateButtons();
  status_->setText(tr("Saving the model to %1…").arg(path));
  const std::string file = path.toStdString();
  const std::shared_ptr<const GpLatentModel> gp = isGpFamily(lastFamily_) ? lastGpModel_ : nullptr;
  const std::shared_ptr<const Crbm> crbm = gp ? nullptr : lastCrbmModel_;
  QString sequences = lastSettings_.maxSequences > 0
                          ? tr("the first %1 training sequences").arg(lastSettings_.maxSequences)
                          : tr("all training sequences");
  const std::string description =
      tr("trained in the MotionLab window: %1 on %2 (%3), %4 of %5 "
         "iterations, seed %6")
          .arg(modelFamilyName(lastFamily_), lastDatasetName_, sequences)
          .arg(trainedCount_)
          .arg(lastSettings_.iterations)
          .arg(lastSettings_.seed)
          .toStdString();
  auto* watcher = new QFutureWatcher<QString>(this);
  connect(watcher, &QFutureWatcher<QString>::finished, this, [this, watcher, path] {
    const QString error = watcher->result();
    watcher->deleteLater();
    saving_ = false;
    status_->setText(error.isEmpty() ? tr("Saved the model to %1.").arg(path)
                                     : tr("Could not save the model: %1").arg(error));
    updateButtons();
    emit modelSaved(path, error);
  });
  watcher->setFuture(
      QtConcurrent::run(backgroundPool(), [file, gp, crbm, description]() -> QString {
        try {
          if (gp)
            saveGpModelFile(file, *gp, description);
          else
            saveCrbmFile(file, *crbm);
          return {};
        } catch (const std::exception& error) {
          return QString::fromUtf8(error.what());
        }
      }));
  return true;
}

void TrainingDashboard::saveModelInteractive() {
  const QString name = isGpFamily(lastFamily_)
                           ? modelFamilyName(lastFamily_).toLower().remove(QLatin1Char(' '))
                           : QStringLiteral("crbm");
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Save model"), name + QStringLiteral(".model"),
                                   tr("MotionLab model (*.model);;All files (*)"));
  if (!path.isEmpty()) saveModel(path);
}

void TrainingDashboard::exportFigureInteractive() {
  const QString svg = tr("SVG, vector (*.svg)");
  const QString pdf = tr("PDF, vector (*.pdf)");
  const QString png1 = tr("PNG image, screen size (*.png)");
  const QString png2 = tr("PNG image, 2x (*.png)");
  const QString png3 = tr("PNG image, 3x (*.png)");
  QString filter = png2;
  QString path = QFileDialog::getSaveFileName(
      this, tr("Export plots"), QStringLiteral("training.png"),
      QStringList{svg, pdf, png1, png2, png3}.join(QStringLiteral(";;")), &filter);
  if (path.isEmpty()) return;
  // A name typed without an extension takes the chosen format's.
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix != QStringLiteral("svg") && suffix != QStringLiteral("pdf") &&
      suffix != QStringLiteral("png"))
    path += filter == svg   ? QStringLiteral(".svg")
            : filter == pdf ? QStringLiteral(".pdf")
                            : QStringLiteral(".png");
  const double scale = filter == png3 ? 3.0 : filter == png2 ? 2.0 : 1.0;
  QString error;
  if (!exportFigure(path, scale, &error))
    status_->setText(tr("Cannot export the plots: %1").arg(error));
  else
    status_->setText(tr("Plots exported to %1").arg(path));
}

void TrainingDashboard::exportCsvInteractive() {
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export curves"), QStringLiteral("training.csv"), tr("CSV (*.csv)"));
  if (!path.isEmpty() && !exportCsv(path)) status_->setText(tr("Cannot write %1").arg(path));
}

}  // namespace motionlab
