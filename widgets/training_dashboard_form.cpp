// TrainingDashboard (training_dashboard.h), its form: the model choice and each family's
// settings, every control with a one-sentence tooltip, and the run's buttons. The run, the
// plots and the exports are in training_dashboard.cpp.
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
#include "widgets/background_priority.h"
#include "widgets/training_worker.h"

namespace motionlab {

namespace {

QSpinBox* spinBox(int minimum, int maximum, int value, const QString& name,
                  const QString& toolTip) {
  auto* box = new QSpinBox;
  box->setRange(minimum, maximum);
  box->setValue(value);
  box->setObjectName(name);
  box->setToolTip(toolTip);
  return box;
}

// A form row's label that shows its control's tool tip too.
void addRow(QFormLayout* form, const QString& label, QWidget* field) {
  auto* text = new QLabel(label);
  text->setToolTip(field->toolTip());
  text->setBuddy(field);
  form->addRow(text, field);
}

}  // namespace

void TrainingDashboard::buildForm() {
  model_ = new QComboBox;
  model_->setObjectName("modelCombo");
  model_->setToolTip(
      tr("The model to train: VGPDS (a GP latent space with a prior in time), the Bayesian or "
         "plain GP-LVM (no time prior), or a conditional RBM (a generative model of the next "
         "frame given the last few)"));
  for (ModelFamily family :
       {ModelFamily::Vgpds, ModelFamily::BayesianGplvm, ModelFamily::Gplvm, ModelFamily::Crbm})
    model_->addItem(modelFamilyName(family), static_cast<int>(family));
  sequences_ = spinBox(0, 1000, 0, "sequencesSpin",
                       tr("Train on the first N training sequences, 1 up to the data set's "
                          "count (all: the whole set; 3-5 train in seconds)"));
  sequences_->setSpecialValueText(tr("all"));
  walksOnly_ = new QCheckBox(tr("walks only"));
  walksOnly_->setObjectName("walksOnlyCheck");
  walksOnly_->setChecked(false);  // VGPDS first; ticked for the CRBM (below)
  walksOnly_->setToolTip(
      tr("Train on the sequences labelled walk only: a walk model whose generated motion keeps "
         "walking (with the jogs a CRBM's walks slow down). For VGPDS it also picks the RBF + "
         "periodic time kernel, whose period starts at the walks' stride. Off: every training "
         "sequence (the published CMU-35 rows)"));
  connect(walksOnly_, &QCheckBox::toggled, this, [this](bool on) {
    if (static_cast<ModelFamily>(model_->currentData().toInt()) != ModelFamily::Vgpds) return;
    timeKernel_->setCurrentIndex(
        timeKernel_->findData(on ? QStringLiteral("rbf+periodic") : QStringLiteral("rbf")));
  });

  const TrainingSettings defaults;
  auto* gpPage = new QWidget;
  auto* gpForm = new QFormLayout(gpPage);
  gpForm->setContentsMargins(0, 0, 0, 0);
  latentDim_ =
      spinBox(1, 30, defaults.latentDim, "latentDimSpin",
              tr("Latent dimensions Q the model starts with; ARD switches off the ones it does not "
                 "need (2-10; the published CMU-35 rows use 9)"));
  inducing_ = spinBox(1, 2000, defaults.inducing, "inducingSpin",
                      tr("Inducing points M of the sparse approximation: more fit better and "
                         "cost M² per frame (20-200; the published rows use 100)"));
  iterations_ = spinBox(1, 100000, defaults.iterations, "iterationsSpin",
                        tr("Optimiser iterations of the whole fit, the first 50 with the noise "
                           "fixed (100-3000; VGPDS on CMU-35 converges after ~2500)"));
  snapshotEvery_ = spinBox(
      1, 1000, defaults.snapshotEvery, "snapshotEverySpin",
      tr("Iterations between live updates of the latent view and the plots (1-50; the model "
         "is fitted in one run either way)"));
  snapshotEvery_->setSuffix(tr(" iterations"));
  addRow(gpForm, tr("Latent dimensions Q"), latentDim_);
  addRow(gpForm, tr("Inducing points M"), inducing_);
  addRow(gpForm, tr("Iterations"), iterations_);
  addRow(gpForm, tr("Update every"), snapshotEvery_);
  sequenceOffsets_ = new QCheckBox(tr("per-sequence offsets"));
  sequenceOffsets_->setObjectName("sequenceOffsetsCheck");
  sequenceOffsets_->setChecked(defaults.sequenceOffsets);
  sequenceOffsets_->setToolTip(
      tr("Fit each training sequence's own constant offset per channel (its posture), so that "
         "the latent space keeps what the sequences share; needs two or more sequences"));
  gpForm->addRow(QString(), sequenceOffsets_);
  optimiser_ = new QComboBox;
  optimiser_->setObjectName("optimiserCombo");
  optimiser_->addItem(tr("L-BFGS"), static_cast<int>(OptimiserMethod::Lbfgs));
  optimiser_->addItem(tr("scaled conjugate gradient"),
                      static_cast<int>(OptimiserMethod::ScaledConjugateGradient));
  optimiser_->setCurrentIndex(optimiser_->findData(static_cast<int>(defaults.optimiser)));
  optimiser_->setToolTip(
      tr("L-BFGS reaches a higher bound in fewer evaluations; the scaled conjugate gradient is "
         "what the original GP-LVM / VGPDS toolboxes train with (two evaluations per "
         "iteration)"));
  addRow(gpForm, tr("Optimiser"), optimiser_);
  timeKernel_ = new QComboBox;
  timeKernel_->setObjectName("timeKernelCombo");
  for (const std::string& name : vgpdsTimeKernelChoices())
    timeKernel_->addItem(timeKernelLabel(name), QString::fromStdString(name));
  timeKernel_->setCurrentIndex(timeKernel_->findData(QString::fromStdString(defaults.timeKernel)));
  timeKernel_->setToolTip(
      tr("VGPDS: the prior over each latent dimension's path in time (bias and white noise are "
         "added). The published CMU-35 rows use RBF and Matern 3/2"));
  addRow(gpForm, tr("Time kernel"), timeKernel_);

  auto* crbmPage = new QWidget;
  auto* crbmForm = new QFormLayout(crbmPage);
  crbmForm->setContentsMargins(0, 0, 0, 0);
  order_ = spinBox(1, 30, defaults.order, "orderSpin",
                   tr("Past frames the CRBM conditions on (1-10; Taylor's walks use 3)"));
  hidden_ = spinBox(1, 5000, defaults.hidden, "hiddenSpin",
                    tr("Hidden units: more capture more styles and train slower (50-600; "
                       "Taylor uses 150)"));
  cdSteps_ = spinBox(1, 100, defaults.cdSteps, "cdStepsSpin",
                     tr("Gibbs steps k of contrastive divergence per update (1-10; CD-1 is "
                        "the usual choice, larger k is slower and less biased)"));
  persistent_ = new QCheckBox(tr("persistent chains (PCD)"));
  persistent_->setObjectName("persistentCheck");
  persistent_->setChecked(defaults.persistent);
  persistent_->setToolTip(
      tr("Keep the negative-phase chains from one update to the next (persistent CD) instead "
         "of restarting them at the data: better likelihoods, noisier free energies"));
  epochs_ = spinBox(1, 100000, defaults.epochs, "epochsSpin",
                    tr("Passes over the training frames (50-1000; the published CRBM row "
                       "trains 400)"));
  learningRate_ = new QDoubleSpinBox;
  learningRate_->setObjectName("learningRateSpin");
  learningRate_->setToolTip(
      tr("Step size of the weight updates (1e-4 to 1e-2; 1e-3 is Taylor's, larger ones "
         "diverge on the 59-dim walks)"));
  learningRate_->setDecimals(5);
  learningRate_->setRange(1e-5, 1.0);
  learningRate_->setSingleStep(1e-4);
  learningRate_->setValue(defaults.learningRate);
  aisEveryBox_ = spinBox(
      0, 10000, defaults.aisEveryEpochs, "aisEverySpin",
      tr("Epochs between estimates of the held-out log-likelihood by AIS (%1 chains) in the "
         "background, and one after the last epoch (5-50; never: no estimate)")
          .arg(defaults.aisChains));
  aisEveryBox_->setSpecialValueText(tr("never"));
  aisEveryBox_->setSuffix(tr(" epochs"));
  addRow(crbmForm, tr("Order"), order_);
  addRow(crbmForm, tr("Hidden units"), hidden_);
  addRow(crbmForm, tr("CD-k steps"), cdSteps_);
  crbmForm->addRow(QString(), persistent_);
  addRow(crbmForm, tr("Epochs"), epochs_);
  addRow(crbmForm, tr("Learning rate"), learningRate_);
  addRow(crbmForm, tr("AIS every"), aisEveryBox_);
  selectEvery_ =
      spinBox(0, 10000, defaults.crbmSelectEvery, "selectEverySpin",
              tr("Epochs between checkpoints scored by a 20 s rollout; the run keeps the one whose "
                 "generated motion spreads most like the data (a CRBM's swing decays or grows with "
                 "training). Never: the last epoch is kept"));
  selectEvery_->setSpecialValueText(tr("never"));
  selectEvery_->setSuffix(tr(" epochs"));
  addRow(crbmForm, tr("Best checkpoint every"), selectEvery_);

  pages_ = new QStackedWidget;
  pages_->addWidget(gpPage);
  pages_->addWidget(crbmPage);
  connect(model_, &QComboBox::currentIndexChanged, this, [this] {
    const auto family = static_cast<ModelFamily>(model_->currentData().toInt());
    pages_->setCurrentIndex(isGpFamily(family) ? 0 : 1);
    // The static models have no prior in time.
    timeKernel_->setEnabled(family == ModelFamily::Vgpds);
    // Each family's default, as `motionlab-cli train`: the CRBM learns a walk model.
    walksOnly_->setChecked(family == ModelFamily::Crbm);
    if (isRunning()) return;
    keepPreviousRun();  // the finished run's curves become the previous run's
    preparePlots(family);
  });

  startButton_ = new QPushButton(tr("Start"));
  startButton_->setObjectName("startButton");
  startButton_->setToolTip(tr("Train the model above on the data set shown (Ctrl+R)"));
  pauseButton_ = new QPushButton(tr("Pause"));
  pauseButton_->setObjectName("pauseButton");
  pauseButton_->setToolTip(tr("Hold the run after the current iteration or epoch"));
  resumeButton_ = new QPushButton(tr("Resume"));
  resumeButton_->setObjectName("resumeButton");
  resumeButton_->setToolTip(tr("Go on with a paused run"));
  stepButton_ = new QPushButton(tr("Step"));
  stepButton_->setObjectName("stepButton");
  stepButton_->setToolTip(
      tr("While paused: one more iteration (GP) or epoch (CRBM), then paused again"));
  cancelButton_ = new QPushButton(tr("Cancel"));
  cancelButton_->setObjectName("cancelButton");
  cancelButton_->setToolTip(
      tr("Stop the run; its model so far (the best point found) can still be saved"));
  connect(startButton_, &QPushButton::clicked, this, &TrainingDashboard::start);
  connect(pauseButton_, &QPushButton::clicked, this, &TrainingDashboard::pause);
  connect(resumeButton_, &QPushButton::clicked, this, &TrainingDashboard::resume);
  connect(stepButton_, &QPushButton::clicked, this, &TrainingDashboard::step);
  connect(cancelButton_, &QPushButton::clicked, this, &TrainingDashboard::cancel);
  exportButton_ = new QPushButton(tr("Export…"));
  exportButton_->setObjectName("exportPlotsButton");
  exportButton_->setToolTip(
      tr("Export the plots as one figure: SVG or PDF (vectors), or a PNG image at "
         "screen size, 2x or 3x"));
  csvButton_ = new QPushButton(tr("CSV…"));
  csvButton_->setObjectName("csvButton");
  csvButton_->setToolTip(tr("Export the plotted curves as CSV (series, x, y)"));
  connect(exportButton_, &QPushButton::clicked, this, &TrainingDashboard::exportFigureInteractive);
  connect(csvButton_, &QPushButton::clicked, this, &TrainingDashboard::exportCsvInteractive);
  saveButton_ = new QPushButton(tr("Save model…"));
  saveButton_->setObjectName("saveModelButton");
  saveButton_->setToolTip(tr("Save the model of the latest run, finished or cancelled (Ctrl+S)"));
  connect(saveButton_, &QPushButton::clicked, this, &TrainingDashboard::saveModelInteractive);

  progress_ = new QProgressBar;
  progress_->setObjectName("trainingProgress");
  progress_->setRange(0, 1);
  progress_->setValue(0);
  status_ = new QLabel(tr("Open a data set to train on it."));
  status_->setObjectName("trainingStatus");
  status_->setWordWrap(true);
  // Long messages wrap instead of widening the dock (and the window).
  status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  status_->setMinimumHeight(2 * status_->fontMetrics().lineSpacing());

  auto* common = new QFormLayout;
  common->setContentsMargins(0, 0, 0, 0);
  common->addRow(tr("Model"), model_);
  common->addRow(tr("Sequences"), sequences_);
  common->addRow(QString(), walksOnly_);
  // Two rows of buttons: the dock stays narrow enough for a 1280-pixel screen.
  auto* buttons = new QGridLayout;
  buttons->addWidget(startButton_, 0, 0);
  buttons->addWidget(pauseButton_, 0, 1);
  buttons->addWidget(resumeButton_, 0, 2);
  buttons->addWidget(stepButton_, 1, 0);
  buttons->addWidget(cancelButton_, 1, 1);
  auto* exports = new QHBoxLayout;
  exports->addWidget(saveButton_);
  exports->addWidget(exportButton_);
  exports->addWidget(csvButton_);

  // The settings scroll when the dock is short; the buttons, the progress and the status
  // stay in view whatever its height.
  auto* settingsPanel = new QWidget;
  auto* settingsLayout = new QVBoxLayout(settingsPanel);
  settingsLayout->setContentsMargins(0, 0, 0, 0);
  settingsLayout->addLayout(common);
  settingsLayout->addWidget(pages_);
  settingsScroll_ = new QScrollArea;
  QScrollArea* settingsScroll = settingsScroll_;
  settingsScroll->setObjectName("settingsScroll");
  settingsScroll->setWidget(settingsPanel);
  settingsScroll->setWidgetResizable(true);
  settingsScroll->setFrameShape(QFrame::NoFrame);
  // Narrower than the form: scroll sideways rather than cut the fields off.
  settingsScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  settingsScroll->setMinimumHeight(3 * fontMetrics().lineSpacing());
  settingsScroll->setMaximumHeight(settingsPanel->sizeHint().height() + 4);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(settingsScroll, 1);
  layout->addLayout(buttons);
  layout->addWidget(progress_);
  layout->addWidget(status_);
  showPrevious_ = new QCheckBox(tr("Previous run"));
  showPrevious_->setObjectName("showPreviousCheck");
  showPrevious_->setChecked(true);
  showPrevious_->setToolTip(
      tr("Keep the curves of the previous run of the same kind of model in the plots (grey, "
         "dashed), to compare settings (e.g. CD-1 with persistent CD)"));
  connect(showPrevious_, &QCheckBox::toggled, this, &TrainingDashboard::setShowPrevious);
  layout->addWidget(showPrevious_);
  recentOnly_ = new QCheckBox(tr("Last %1 only").arg(kRecentSpan));
  recentOnly_->setObjectName("recentOnlyCheck");
  recentOnly_->setToolTip(
      tr("Show only the last %1 iterations or epochs of the objective, on an axis fitted to "
         "them (the start of a GP fit sits far below where it ends)")
          .arg(kRecentSpan));
  connect(recentOnly_, &QCheckBox::toggled, this, [this] {
    rescaleObjective();
    objectivePlot_->replot(QCustomPlot::rpQueuedReplot);
  });
  auto* options = new QHBoxLayout;
  options->addWidget(showPrevious_);
  options->addWidget(recentOnly_);
  options->addStretch(1);
  layout->addLayout(options);
  plotArea_ = new QWidget;
  // The plots scroll too when the dock is shorter than their minimum heights.
  auto* plotScroll = new QScrollArea;
  plotScroll->setObjectName("plotScroll");
  plotScroll->setWidget(plotArea_);
  plotScroll->setWidgetResizable(true);
  plotScroll->setFrameShape(QFrame::NoFrame);
  plotScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  plotScroll->setMinimumHeight(120);
  layout->addWidget(plotScroll, 4);
  layout->addLayout(exports);
}

}  // namespace motionlab
