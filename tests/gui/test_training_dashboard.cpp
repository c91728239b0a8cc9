// Tier 2: the training dashboard without GL (QT_QPA_PLATFORM=offscreen): the form, the
// buttons' states, short real runs of tiny models on a synthetic data set through the worker
// thread (one fit() per GP run, paused inside it), and saving the trained models.
#include <qcustomplot.h>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QFile>
#include <QImage>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QtTest>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "core/rbm/crbm.h"
#include "io/crbm_file.h"
#include "io/gp_model_file.h"
#include "widgets/training_dashboard.h"
#include "widgets/training_types.h"

using motionlab::ModelFamily;
using motionlab::TrainingDashboard;
using motionlab::TrainingSettings;

namespace {

// Four smooth 5-channel sequences of 40 frames (two "walk", two "jog"); the last is held out.
std::shared_ptr<const motionlab::Dataset> syntheticDataset() {
  auto data = std::make_shared<motionlab::Dataset>();
  data->name = "synthetic";
  data->frameRate = 30.0;
  data->channelNames = {"a", "b", "c", "d", "e"};
  for (int s = 0; s < 4; ++s) {
    motionlab::Sequence sequence;
    sequence.name = "seq" + std::to_string(s);
    sequence.frames.resize(40, 5);
    const double speed = s % 2 == 0 ? 0.2 : 0.35;
    for (int f = 0; f < 40; ++f) {
      const double phase = speed * f + 0.3 * s;
      sequence.frames.row(f) << std::sin(phase), std::cos(phase), std::sin(2 * phase),
          0.5 * std::cos(2 * phase) + 0.1 * s, 0.2 * std::sin(3 * phase);
    }
    sequence.labels = {s % 2 == 0 ? "walk" : "jog", s < 3 ? "train" : "test"};
    data->sequences.push_back(std::move(sequence));
  }
  return data;
}

QPushButton* button(TrainingDashboard& dashboard, const char* name) {
  return dashboard.findChild<QPushButton*>(name);
}

TrainingSettings tinyGp(int iterations) {
  TrainingSettings s;
  s.family = ModelFamily::Vgpds;
  s.latentDim = 2;
  s.inducing = 8;
  s.iterations = iterations;
  s.snapshotEvery = 2;
  return s;
}

TrainingSettings tinyCrbm(int epochs, bool persistent) {
  TrainingSettings s;
  s.family = ModelFamily::Crbm;
  s.order = 2;
  s.hidden = 12;
  s.epochs = epochs;
  s.batchSize = 20;
  s.learningRate = 1e-2;
  s.persistent = persistent;
  s.aisEveryEpochs = 0;
  return s;
}

QCPGraph* graphNamed(QCustomPlot* plot, const QString& name) {
  for (int i = 0; i < plot->graphCount(); ++i)
    if (plot->graph(i)->name() == name) return plot->graph(i);
  return nullptr;
}

// The plot's graphs of the previous run.
QList<QCPGraph*> previousGraphs(QCustomPlot* plot) {
  QList<QCPGraph*> graphs;
  for (int i = 0; i < plot->graphCount(); ++i)
    if (plot->graph(i)->name().startsWith("previous ")) graphs << plot->graph(i);
  return graphs;
}

bool inLegend(QCustomPlot* plot, QCPGraph* graph) {
  for (int i = 0; i < plot->legend->itemCount(); ++i) {
    auto* item = qobject_cast<QCPPlottableLegendItem*>(plot->legend->item(i));
    if (item && item->plottable() == graph) return true;
  }
  return false;
}

QString readAll(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(file.readAll());
}

}  // namespace

class TestTrainingDashboard : public QObject {
  Q_OBJECT

 private slots:
  void defaultsPerModel();
  void startEnablesCancelAndCancelStops();
  void gpRunsAFewIterationsAndExports();
  void pauseHoldsAndResumeContinues();
  void crbmRunsEpochsWithAis();
  void crbmKeepsTheCheckpointItsRolloutChose();
  void stepAdvancesOneEpochThenHolds();
  void stepAdvancesOneGpIterationThenHolds();
  void previousRunStaysForComparison();
  void aisOfThePreviousRunIsDropped();
  void savesTheTrainedModels();
  void gpTrainsWithPerSequenceOffsetsFromTheForm();
  void gpTrainsWithTheOptimiserChosenOnTheForm();
  void vgpdsTrainsWithTheTimeKernelChosenOnTheForm();
  void everyScheduledAisEpochIsPlotted();
  void axesResetWithTheModel();
  void everyFormControlExplainsItself();
  void figuresExportAtScaleAndAsPdf();
};

void TestTrainingDashboard::defaultsPerModel() {
  TrainingDashboard dashboard;
  auto* model = dashboard.findChild<QComboBox*>("modelCombo");
  QVERIFY(model);
  QCOMPARE(model->count(), 4);
  QCOMPARE(model->itemText(0), QStringLiteral("VGPDS"));
  QCOMPARE(model->itemText(3), QStringLiteral("CRBM"));
  const TrainingSettings s = dashboard.settings();
  QCOMPARE(s.family, ModelFamily::Vgpds);
  QCOMPARE(s.latentDim, 9);
  QCOMPARE(s.inducing, 100);
  QCOMPARE(s.order, 6);
  QCOMPARE(s.hidden, 150);
  QCOMPARE(s.cdSteps, 1);
  QVERIFY(!s.persistent);  // CD-1, as `motionlab-cli train`
  QVERIFY(!s.sequenceOffsets);  // the published models by default
  QCOMPARE(s.optimiser, motionlab::OptimiserMethod::Lbfgs);
  QCOMPARE(s.timeKernel, std::string("rbf"));
  // Without a data set there is nothing to start.
  QVERIFY(!button(dashboard, "startButton")->isEnabled());
  QVERIFY(!button(dashboard, "cancelButton")->isEnabled());
  dashboard.setDataset(syntheticDataset());
  QVERIFY(button(dashboard, "startButton")->isEnabled());
  // Choosing the CRBM shows its page of the form.
  model->setCurrentIndex(3);
  QVERIFY(dashboard.findChild<QSpinBox*>("hiddenSpin")->isVisibleTo(&dashboard));
  QVERIFY(!dashboard.findChild<QSpinBox*>("inducingSpin")->isVisibleTo(&dashboard));
  QCOMPARE(dashboard.settings().family, ModelFamily::Crbm);
}

void TestTrainingDashboard::startEnablesCancelAndCancelStops() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  dashboard.setSettings(tinyGp(100000));
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  QTest::mouseClick(button(dashboard, "startButton"), Qt::LeftButton);
  QVERIFY(dashboard.isRunning());
  QVERIFY(!button(dashboard, "startButton")->isEnabled());
  QVERIFY(button(dashboard, "cancelButton")->isEnabled());
  QVERIFY(button(dashboard, "pauseButton")->isEnabled());
  QVERIFY(!dashboard.findChild<QComboBox*>("modelCombo")->isEnabled());
  QVERIFY(snapshots.wait(10000));
  QTest::mouseClick(button(dashboard, "cancelButton"), Qt::LeftButton);
  QVERIFY(!button(dashboard, "cancelButton")->isEnabled());
  QVERIFY(finished.wait(10000));
  QCOMPARE(finished.first().at(0).toBool(), true);       // cancelled
  QVERIFY(finished.first().at(1).toString().isEmpty());  // no error
  QVERIFY(!dashboard.isRunning());
  QVERIFY(button(dashboard, "startButton")->isEnabled());
  QVERIFY(!button(dashboard, "cancelButton")->isEnabled());
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  QVERIFY(last.iteration < 100000);
}

void TestTrainingDashboard::gpRunsAFewIterationsAndExports() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  dashboard.setSettings(tinyGp(8));
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(finished.wait(15000));
  QCOMPARE(finished.first().at(0).toBool(), false);
  QVERIFY2(finished.first().at(1).toString().isEmpty(),
           qPrintable(finished.first().at(1).toString()));
  // The initial state, one snapshot every 2 iterations from inside the one fit() call, and
  // the model when fit() has returned.
  QCOMPARE(snapshots.count(), 6);
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  QVERIFY(last.final);
  QCOMPARE(last.iteration, 8);
  QCOMPARE(last.model->trainedIterations(), 8);
  // One fit(): L-BFGS started once per phase (fixed-noise warm-up of 4, then the rest).
  // Fitting in chunks of 2 would have restarted it 4 times.
  QCOMPARE(last.optimiserRuns, 2);
  QCOMPARE(last.means.rows(), 120);  // three training sequences of 40 frames
  QCOMPARE(last.means.cols(), 2);
  QCOMPARE(last.ardWeights.size(), 2);
  QVERIFY(last.model && last.data);
  QCOMPARE(last.data->sequenceCount(), 3);
  // The bound per iteration: iterations 0..8, each once, never decreasing (accepted steps).
  std::vector<double> bound(9, std::nan(""));
  for (int i = 0; i < snapshots.count(); ++i) {
    const auto s = snapshots.at(i).at(0).value<motionlab::GpSnapshot>();
    for (std::size_t k = 0; k < s.newBounds.size(); ++k) {
      const int iteration = s.firstBoundIteration + static_cast<int>(k);
      QVERIFY(iteration >= 0 && iteration <= 8);
      QVERIFY2(std::isnan(bound[static_cast<std::size_t>(iteration)]), "an iteration twice");
      bound[static_cast<std::size_t>(iteration)] = s.newBounds[k];
    }
    if (i > 0 && i < 5) {
      QCOMPARE(s.iteration, 2 * i);
      QVERIFY(s.iterationsPerSecond > 0);
      QVERIFY(!s.final);
    }
  }
  for (std::size_t k = 0; k < bound.size(); ++k) {
    QVERIFY2(std::isfinite(bound[k]), qPrintable(QString("no bound at iteration %1").arg(k)));
    if (k > 0) QVERIFY(bound[k] >= bound[k - 1]);
  }
  QVERIFY(bound[8] > bound[0]);
  // The mid-run snapshot at iteration 8 shows the model the final one is.
  const auto at8 = snapshots.at(4).at(0).value<motionlab::GpSnapshot>();
  QVERIFY((at8.means - last.means).cwiseAbs().maxCoeff() < 1e-9);

  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  const QString csv = dir.filePath("curves.csv");
  QVERIFY(dashboard.exportCsv(csv));
  QFile file(csv);
  QVERIFY(file.open(QIODevice::ReadOnly));
  const QString text = QString::fromUtf8(file.readAll());
  QVERIFY(text.startsWith("series,x,y\n"));
  QVERIFY(text.contains("\nbound,0,"));
  QVERIFY(text.contains("\nARD weight,1,"));
  QVERIFY(text.contains("\niterations per second,8,"));
  const QString png = dir.filePath("plots.png");
  dashboard.resize(420, 700);
  QVERIFY(dashboard.exportPng(png));
  const QImage image(png);
  QVERIFY(!image.isNull());
  QVERIFY(image.width() > 100 && image.height() > 100);
}

void TestTrainingDashboard::pauseHoldsAndResumeContinues() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  TrainingSettings s = tinyGp(100000);
  s.snapshotEvery = 1;  // a snapshot per iteration
  dashboard.setSettings(s);
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QTRY_VERIFY_WITH_TIMEOUT(snapshots.count() >= 4, 10000);
  QTest::mouseClick(button(dashboard, "pauseButton"), Qt::LeftButton);
  QVERIFY(dashboard.isPaused());
  QVERIFY(button(dashboard, "resumeButton")->isEnabled());
  QVERIFY(!button(dashboard, "pauseButton")->isEnabled());
  QVERIFY(!button(dashboard, "saveModelButton")->isEnabled());  // still running
  // The worker stops at its next evaluation, inside fit(): then no iteration happens.
  QTest::qWait(400);
  const int held = snapshots.count();
  const int heldIteration = snapshots.last().at(0).value<motionlab::GpSnapshot>().iteration;
  QTest::qWait(800);
  QCOMPARE(snapshots.count(), held);
  QTest::mouseClick(button(dashboard, "resumeButton"), Qt::LeftButton);
  QVERIFY(!dashboard.isPaused());
  QTRY_VERIFY_WITH_TIMEOUT(snapshots.count() > held + 3, 10000);
  // The same fit() carried on: the iterations continue where they stopped, one by one, and
  // the optimiser was not restarted by the pause (one start per phase at most).
  for (int i = held; i < snapshots.count(); ++i) {
    const auto snapshot = snapshots.at(i).at(0).value<motionlab::GpSnapshot>();
    QCOMPARE(snapshot.iteration, heldIteration + (i - held) + 1);
    QVERIFY(snapshot.optimiserRuns <= 2);
  }
  // Cancel also ends a paused run, and the model at the best point is kept.
  dashboard.pause();
  dashboard.cancel();
  QVERIFY(finished.wait(10000));
  QCOMPARE(finished.first().at(0).toBool(), true);
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  QVERIFY(last.final);
  QVERIFY(last.model);
  QVERIFY(dashboard.hasSavableModel());
  QVERIFY(button(dashboard, "saveModelButton")->isEnabled());
}

void TestTrainingDashboard::crbmRunsEpochsWithAis() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  TrainingSettings s;
  s.family = ModelFamily::Crbm;
  s.order = 2;
  s.hidden = 12;
  s.epochs = 6;
  s.batchSize = 20;
  s.learningRate = 1e-2;
  s.aisEveryEpochs = 3;
  dashboard.setSettings(s);
  QCOMPARE(dashboard.settings().family, ModelFamily::Crbm);
  QSignalSpy epochs(&dashboard, &TrainingDashboard::crbmEpoch);
  QSignalSpy ais(&dashboard, &TrainingDashboard::aisUpdated);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(finished.wait(15000));
  QVERIFY2(finished.first().at(1).toString().isEmpty(),
           qPrintable(finished.first().at(1).toString()));
  QCOMPARE(finished.first().at(0).toBool(), false);
  QCOMPARE(epochs.count(), 6);
  for (int i = 0; i < epochs.count(); ++i) {
    const auto update = epochs.at(i).at(0).value<motionlab::CrbmEpochUpdate>();
    QCOMPARE(update.epoch, i + 1);
    QVERIFY(std::isfinite(update.reconstructionError));
    QVERIFY(std::isfinite(update.trainFreeEnergy));
    QVERIFY(std::isfinite(update.heldOutFreeEnergy));  // seq3 is held out
    QVERIFY(update.model);
  }
  // The background AIS estimate of epoch 3 (and maybe 6) arrives after training.
  QTRY_VERIFY_WITH_TIMEOUT(ais.count() >= 1, 15000);
  const auto estimate = ais.first().at(0).value<motionlab::AisUpdate>();
  QVERIFY(estimate.epoch == 3 || estimate.epoch == 6);
  QVERIFY(std::isfinite(estimate.meanLogLikelihood));
  QVERIFY(estimate.high >= estimate.meanLogLikelihood - 1e-9);
  QTRY_VERIFY_WITH_TIMEOUT(!dashboard.isAisRunning(), 15000);
}

// With "Best checkpoint every 10 epochs" a 30-epoch run scores epochs 10, 20 and 30 by a 20 s
// rollout (shown in the status line) and keeps one of them: the update that says so carries
// that epoch's model (its trainedEpochs), which Save model then writes; every epoch still
// arrives once. With "never" no checkpoint is chosen and the last epoch's model is kept.
void TestTrainingDashboard::crbmKeepsTheCheckpointItsRolloutChose() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  TrainingSettings s = tinyCrbm(30, false);
  s.crbmSelectEvery = 10;
  dashboard.setSettings(s);
  QCOMPARE(dashboard.settings().crbmSelectEvery, 10);
  QCOMPARE(dashboard.findChild<QSpinBox*>(QStringLiteral("selectEverySpin"))->value(), 10);
  QSignalSpy epochs(&dashboard, &TrainingDashboard::crbmEpoch);
  QSignalSpy chosen(&dashboard, &TrainingDashboard::crbmCheckpointChosen);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(finished.wait(30000));
  QVERIFY2(finished.first().at(1).toString().isEmpty(),
           qPrintable(finished.first().at(1).toString()));
  QCOMPARE(epochs.count(), 30);
  for (int i = 0; i < epochs.count(); ++i)
    QCOMPARE(epochs.at(i).at(0).value<motionlab::CrbmEpochUpdate>().epoch, i + 1);
  QCOMPARE(chosen.count(), 1);
  const auto kept = chosen.first().at(0).value<motionlab::CrbmEpochUpdate>();
  QVERIFY(kept.epoch == 10 || kept.epoch == 20 || kept.epoch == 30);
  QVERIFY(kept.model);
  QCOMPARE(kept.model->trainedEpochs, kept.epoch);
  QVERIFY(std::isfinite(kept.rolloutError));
  auto* status = dashboard.findChild<QLabel*>(QStringLiteral("trainingStatus"));
  QVERIFY(status);
  QVERIFY2(status->text().contains(QStringLiteral("kept epoch %1").arg(kept.epoch)),
           qPrintable(status->text()));
  // Save model writes the kept checkpoint.
  QTemporaryDir folder;
  const QString path = folder.filePath(QStringLiteral("kept.crbm"));
  QSignalSpy saved(&dashboard, &TrainingDashboard::modelSaved);  // written on the pool
  QVERIFY(dashboard.saveModel(path));
  QVERIFY(saved.wait(10000));
  QVERIFY2(saved.last().at(1).toString().isEmpty(), qPrintable(saved.last().at(1).toString()));
  QCOMPARE(motionlab::loadCrbmFile(path.toStdString()).trainedEpochs, kept.epoch);

  s.crbmSelectEvery = 0;
  dashboard.setSettings(s);
  QSignalSpy none(&dashboard, &TrainingDashboard::crbmCheckpointChosen);
  QSignalSpy again(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(again.wait(30000));
  QCOMPARE(none.count(), 0);
  QVERIFY(dashboard.saveModel(path));
  QVERIFY(saved.wait(10000));
  QCOMPARE(motionlab::loadCrbmFile(path.toStdString()).trainedEpochs, 30);
}

// Pause, then Step: exactly one more epoch arrives (with its usual update) and the run stays
// held; Resume then runs the rest, every epoch once.
void TestTrainingDashboard::stepAdvancesOneEpochThenHolds() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  // Enough epochs that the run cannot end before the pause lands, even when the GUI thread
  // is descheduled for a while right after start() (a 20-epoch run once did, under load).
  constexpr int kEpochs = 400;
  dashboard.setSettings(tinyCrbm(kEpochs, true));
  QPushButton* step = button(dashboard, "stepButton");
  QVERIFY(step);
  QVERIFY(!step->isEnabled());  // nothing runs
  QSignalSpy epochs(&dashboard, &TrainingDashboard::crbmEpoch);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(!step->isEnabled());  // running, not paused
  // Paused at once: the worker holds before its first epoch (or after an early one).
  QTest::mouseClick(button(dashboard, "pauseButton"), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(step->isEnabled(), 10000);  // held
  QVERIFY(dashboard.isHeld());
  const int held = epochs.count();
  QVERIFY(held < kEpochs);
  QTest::qWait(300);
  QCOMPARE(epochs.count(), held);
  for (int k = 1; k <= 2; ++k) {
    QTest::mouseClick(step, Qt::LeftButton);
    QVERIFY(!step->isEnabled());  // until the worker holds again
    QTRY_VERIFY_WITH_TIMEOUT(step->isEnabled(), 10000);
    QCOMPARE(epochs.count(), held + k);
    const auto update = epochs.last().at(0).value<motionlab::CrbmEpochUpdate>();
    QCOMPARE(update.epoch, held + k);
    QVERIFY(std::isfinite(update.reconstructionError));
    QVERIFY(update.model);
    // ... and no more: still paused.
    QTest::qWait(500);
    QCOMPARE(epochs.count(), held + k);
    QVERIFY(dashboard.isPaused());
    QVERIFY(button(dashboard, "resumeButton")->isEnabled());
    QCOMPARE(finished.count(), 0);
  }
  // The epoch plot got the stepped epochs.
  auto* plot = dashboard.findChild<QCustomPlot*>("objectivePlot");
  QCOMPARE(graphNamed(plot, "reconstruction error")->dataCount(), held + 2);
  QTest::mouseClick(button(dashboard, "resumeButton"), Qt::LeftButton);
  QVERIFY(!step->isEnabled());
  QVERIFY(finished.wait(15000));
  QCOMPARE(finished.first().at(0).toBool(), false);
  QVERIFY(finished.first().at(1).toString().isEmpty());
  QCOMPARE(epochs.count(), kEpochs);
  for (int i = 0; i < epochs.count(); ++i)
    QCOMPARE(epochs.at(i).at(0).value<motionlab::CrbmEpochUpdate>().epoch, i + 1);
  QVERIFY(!step->isEnabled());
}

// The same for a GP fit: one Step is one more iteration inside the one fit() call, with a
// live snapshot of it even between the scheduled ones (every 5 iterations here).
void TestTrainingDashboard::stepAdvancesOneGpIterationThenHolds() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  TrainingSettings s = tinyGp(12);
  s.snapshotEvery = 5;
  dashboard.setSettings(s);
  QPushButton* step = button(dashboard, "stepButton");
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  dashboard.pause();  // held before fit() starts, after the initial snapshot
  QTRY_VERIFY_WITH_TIMEOUT(step->isEnabled(), 10000);
  QCOMPARE(snapshots.count(), 1);
  QCOMPARE(snapshots.last().at(0).value<motionlab::GpSnapshot>().iteration, 0);
  for (int k = 1; k <= 2; ++k) {
    QTest::mouseClick(step, Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(step->isEnabled(), 10000);
    QCOMPARE(snapshots.count(), 1 + k);
    const auto snapshot = snapshots.last().at(0).value<motionlab::GpSnapshot>();
    QCOMPARE(snapshot.iteration, k);
    QCOMPARE(static_cast<int>(snapshot.newBounds.size()), 1);  // the bound of iteration k
    QCOMPARE(snapshot.firstBoundIteration, k);
    QVERIFY(!snapshot.final);
    QVERIFY(snapshot.model);
    QTest::qWait(500);
    QCOMPARE(snapshots.count(), 1 + k);
    QVERIFY(dashboard.isPaused());
  }
  QTest::mouseClick(button(dashboard, "resumeButton"), Qt::LeftButton);
  QVERIFY(finished.wait(15000));
  QCOMPARE(finished.first().at(0).toBool(), false);
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  QVERIFY(last.final);
  QCOMPARE(last.iteration, 12);
  QVERIFY(last.optimiserRuns <= 2);  // stepping did not restart the optimiser
  // Scheduled snapshots after the steps: iterations 5 and 10, then the final one.
  QCOMPARE(snapshots.at(3).at(0).value<motionlab::GpSnapshot>().iteration, 5);
  QCOMPARE(snapshots.at(4).at(0).value<motionlab::GpSnapshot>().iteration, 10);
  QCOMPARE(snapshots.count(), 6);
}

// A new run keeps the previous run's curves (grey, dashed, named by its settings) beside its
// own; the checkbox hides them; CSV export carries them while shown.
void TestTrainingDashboard::previousRunStaysForComparison() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  auto* plot = dashboard.findChild<QCustomPlot*>("objectivePlot");
  QVERIFY(plot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.setSettings(tinyCrbm(5, false));  // CD-1
  dashboard.start();
  QVERIFY(finished.wait(15000));
  QVERIFY(previousGraphs(plot).isEmpty());  // a first run has none
  QCOMPARE(graphNamed(plot, "reconstruction error")->dataCount(), 5);

  dashboard.setSettings(tinyCrbm(3, true));  // PCD-1
  finished.clear();
  dashboard.start();
  const QString label = dashboard.previousRunLabel();
  QVERIFY2(label.startsWith("CD-1"), qPrintable(label));
  QCPGraph* previous = graphNamed(plot, "previous " + label + ": reconstruction error");
  QVERIFY(previous);
  QCOMPARE(previous->dataCount(), 5);
  QVERIFY(previous->visible());
  QVERIFY(previous->pen().style() == Qt::DashLine);
  QVERIFY(inLegend(plot, previous));
  QCPGraph* freeEnergy = graphNamed(plot, "previous " + label + ": train free energy");
  QVERIFY(freeEnergy);
  QCOMPARE(freeEnergy->dataCount(), 5);
  QVERIFY(freeEnergy->valueAxis() == plot->yAxis2);
  QVERIFY(finished.wait(15000));
  QCOMPARE(graphNamed(plot, "reconstruction error")->dataCount(), 3);
  QCOMPARE(previous->dataCount(), 5);  // untouched by the new run
  QCOMPARE(previousGraphs(plot).size(), 3);

  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  const QString csv = dir.filePath("curves.csv");
  QVERIFY(dashboard.exportCsv(csv));
  QString text = readAll(csv);
  QString csvName = QString(previous->name()).replace(',', ';');
  QCOMPARE(text.count("\n" + csvName + ","), 5);
  QCOMPARE(text.count("\nreconstruction error,"), 3);
  // Hidden: not drawn, not in the legend, not exported.
  auto* show = dashboard.findChild<QCheckBox*>("showPreviousCheck");
  QVERIFY(show && show->isChecked());
  show->setChecked(false);
  QVERIFY(!previous->visible());
  QVERIFY(!inLegend(plot, previous));
  QVERIFY(dashboard.exportCsv(csv));
  text = readAll(csv);
  QVERIFY(!text.contains("previous "));
  QCOMPARE(text.count("\nreconstruction error,"), 3);
  show->setChecked(true);
  QVERIFY(previous->visible());
  QVERIFY(inLegend(plot, previous));

  // The next run compares with the PCD run; its older CD-1 curves are gone.
  dashboard.setSettings(tinyCrbm(2, false));
  finished.clear();
  dashboard.start();
  QVERIFY2(dashboard.previousRunLabel().startsWith("PCD-1"),
           qPrintable(dashboard.previousRunLabel()));
  QCOMPARE(previousGraphs(plot).size(), 3);
  QCPGraph* pcd =
      graphNamed(plot, "previous " + dashboard.previousRunLabel() + ": reconstruction error");
  QVERIFY(pcd);
  QCOMPARE(pcd->dataCount(), 3);
  QVERIFY(finished.wait(15000));

  // A GP run does not show CRBM curves; the next GP run shows the GP run's bound.
  dashboard.setSettings(tinyGp(4));
  finished.clear();
  dashboard.start();
  QVERIFY(previousGraphs(plot).isEmpty());
  QVERIFY(finished.wait(15000));
  TrainingSettings gp = tinyGp(3);
  gp.latentDim = 3;
  dashboard.setSettings(gp);
  finished.clear();
  dashboard.start();
  // Named by its settings and the data set it was trained on.
  QCOMPARE(dashboard.previousRunLabel(), QStringLiteral("VGPDS Q 2 M 8 on synthetic"));
  QCPGraph* bound = graphNamed(plot, "previous VGPDS Q 2 M 8 on synthetic: bound");
  QVERIFY(bound);
  QCOMPARE(bound->dataCount(), 5);  // iterations 0..4
  QVERIFY(finished.wait(15000));
}

// A slow AIS estimate still running when the next run starts is cancelled: it neither lands
// in the new run's curve nor holds up the new run's own estimate.
void TestTrainingDashboard::aisOfThePreviousRunIsDropped() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  auto* detail = dashboard.findChild<QCustomPlot*>("detailPlot");
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  QSignalSpy ais(&dashboard, &TrainingDashboard::aisUpdated);
  TrainingSettings slow = tinyCrbm(1, true);
  slow.aisEveryEpochs = 1;
  slow.aisChains = 64;
  slow.aisTransitions = 200000;  // many seconds
  dashboard.setSettings(slow);
  dashboard.start();
  QVERIFY(finished.wait(15000));
  QVERIFY(dashboard.isAisRunning());  // epoch 1's estimate
  TrainingSettings quick = tinyCrbm(2, true);
  quick.aisEveryEpochs = 2;
  quick.aisChains = 8;
  quick.aisTransitions = 50;
  dashboard.setSettings(quick);
  finished.clear();
  dashboard.start();
  QVERIFY(!dashboard.isAisRunning());
  QVERIFY(finished.wait(15000));
  QTRY_VERIFY_WITH_TIMEOUT(ais.count() >= 1, 15000);
  QTest::qWait(1000);
  QCOMPARE(ais.count(), 1);
  QCOMPARE(ais.first().at(0).value<motionlab::AisUpdate>().epoch, 2);
  QCPGraph* mean = graphNamed(detail, "AIS mean");
  QVERIFY(mean);
  QCOMPARE(mean->dataCount(), 1);
  QCOMPARE(mean->data()->constBegin()->key, 2.0);
  QVERIFY(!dashboard.isAisRunning());
}

void TestTrainingDashboard::savesTheTrainedModels() {
  TrainingDashboard dashboard;
  QVERIFY(!button(dashboard, "saveModelButton")->isEnabled());  // nothing trained yet
  QVERIFY(!dashboard.hasSavableModel());
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  QVERIFY(!dashboard.saveModel(dir.filePath("none.model")));
  dashboard.setDataset(syntheticDataset());
  dashboard.setSettings(tinyGp(6));
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  QSignalSpy saved(&dashboard, &TrainingDashboard::modelSaved);
  dashboard.start();
  QVERIFY(!button(dashboard, "saveModelButton")->isEnabled());
  QVERIFY(finished.wait(15000));
  QVERIFY(button(dashboard, "saveModelButton")->isEnabled());
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  const QString gpPath = dir.filePath("vgpds.model");
  QVERIFY(dashboard.saveModel(gpPath));
  QVERIFY(saved.wait(10000));
  QCOMPARE(saved.first().at(0).toString(), gpPath);
  QVERIFY2(saved.first().at(1).toString().isEmpty(), qPrintable(saved.first().at(1).toString()));
  std::string description;
  const motionlab::GpLatentModel loaded =
      motionlab::loadGpModelFile(gpPath.toStdString(), &description);
  QCOMPARE(loaded.kind(), motionlab::LatentModelKind::Vgpds);
  QCOMPARE(loaded.trainedIterations(), 6);
  QVERIFY((loaded.latentMeans() - last.means).cwiseAbs().maxCoeff() < 1e-8);
  QVERIFY(QString::fromStdString(description).contains("VGPDS on synthetic"));

  // A CRBM, cancelled after a few epochs: its last complete epoch is saved (no checkpoint
  // choice here: with one, the best checkpoint scored so far is kept, as the CLI does).
  TrainingSettings c;
  c.family = ModelFamily::Crbm;
  c.order = 2;
  c.hidden = 8;
  c.epochs = 100000;
  c.batchSize = 20;
  c.aisEveryEpochs = 0;
  c.crbmSelectEvery = 0;
  dashboard.setSettings(c);
  QSignalSpy epochs(&dashboard, &TrainingDashboard::crbmEpoch);
  finished.clear();
  dashboard.start();
  QTRY_VERIFY_WITH_TIMEOUT(epochs.count() >= 2, 10000);
  dashboard.cancel();
  QVERIFY(finished.wait(10000));
  QCOMPARE(finished.first().at(0).toBool(), true);
  QCOMPARE(dashboard.savableFamily(), ModelFamily::Crbm);
  const auto lastEpoch = epochs.last().at(0).value<motionlab::CrbmEpochUpdate>();
  const QString crbmPath = dir.filePath("crbm.model");
  saved.clear();
  QVERIFY(dashboard.saveModel(crbmPath));
  QVERIFY(saved.wait(10000));
  QVERIFY(saved.first().at(1).toString().isEmpty());
  const motionlab::Crbm crbm = motionlab::loadCrbmFile(crbmPath.toStdString());
  QCOMPARE(crbm.trainedEpochs, lastEpoch.model->trainedEpochs);
  QCOMPARE(crbm.hiddenCount(), 8);
  QVERIFY((crbm.W - lastEpoch.model->W).cwiseAbs().maxCoeff() < 1e-9);

  // A save that cannot be written says why.
  saved.clear();
  QVERIFY(dashboard.saveModel(dir.filePath("no/such/folder/crbm.model")));
  QVERIFY(saved.wait(10000));
  QVERIFY(!saved.first().at(1).toString().isEmpty());
}

// Every AIS epoch the schedule names gets its point (none skipped while an estimate runs),
// and so does the last epoch.
void TestTrainingDashboard::everyScheduledAisEpochIsPlotted() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  TrainingSettings s = tinyCrbm(7, true);
  s.aisEveryEpochs = 2;
  s.aisChains = 8;
  s.aisTransitions = 400;  // slower than an epoch: estimates queue up behind each other
  dashboard.setSettings(s);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(finished.wait(15000));
  QTRY_VERIFY_WITH_TIMEOUT(!dashboard.isAisRunning(), 30000);
  QCPGraph* mean = graphNamed(dashboard.findChild<QCustomPlot*>("detailPlot"), "AIS mean");
  QVERIFY(mean);
  QList<double> epochs;
  for (auto it = mean->data()->constBegin(); it != mean->data()->constEnd(); ++it)
    epochs << it->key;
  QCOMPARE(epochs, (QList<double>{2, 4, 6, 7}));
  QCOMPARE(dashboard.lastIteration(), 7);
}

// The "last N" view fits the objective's axes to the last epochs only; the axes of one model
// family do not stay when the form switches to the other (a -5e6 bound axis on a CRBM plot).
void TestTrainingDashboard::axesResetWithTheModel() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  auto* objective = dashboard.findChild<QCustomPlot*>("objectivePlot");
  dashboard.setSettings(tinyCrbm(60, false));
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(finished.wait(20000));
  const int last = dashboard.lastIteration();
  QCOMPARE(last, 60);
  QCOMPARE(objective->xAxis->range().upper, 60.0);
  QVERIFY(objective->xAxis->range().lower < 2.0);
  dashboard.setRecentOnly(true);
  QCOMPARE(objective->xAxis->range().lower,
           static_cast<double>(last - TrainingDashboard::kRecentSpan));
  QCPGraph* error = graphNamed(objective, "reconstruction error");
  bool found = false;
  const QCPRange recent = error->getValueRange(
      found, QCP::sdBoth, QCPRange(last - TrainingDashboard::kRecentSpan, last));
  QVERIFY(found);
  // The value axis hugs the recent values (the first epochs' larger errors are off it).
  QVERIFY(objective->yAxis->range().upper <= recent.upper + 0.1 * recent.size() + 1e-9);
  QVERIFY(objective->yAxis->range().lower >= recent.lower - 0.1 * recent.size() - 1e-9);
  dashboard.setRecentOnly(false);
  QVERIFY(objective->xAxis->range().lower < 2.0);

  dashboard.setSettings(tinyGp(5));  // the form switches to a GP: its plots start afresh
  QCOMPARE(objective->yAxis->range().lower, 0.0);
  QCOMPARE(objective->yAxis->range().upper, 1.0);
  QCOMPARE(objective->xAxis->range().upper, 1.0);
}

// One sentence with a range in every training-form control's tool tip.
void TestTrainingDashboard::everyFormControlExplainsItself() {
  TrainingDashboard dashboard;
  int controls = 0;
  for (QWidget* widget : dashboard.findChildren<QWidget*>()) {
    const bool control = qobject_cast<QAbstractSpinBox*>(widget) ||
                         qobject_cast<QComboBox*>(widget) || qobject_cast<QAbstractButton*>(widget);
    if (!control || widget->objectName().startsWith(QStringLiteral("qt_"))) continue;
    if (qobject_cast<QAbstractSpinBox*>(widget->parentWidget())) continue;  // a spin box's parts
    QVERIFY2(widget->toolTip().size() > 20,
             qPrintable(widget->objectName() + QStringLiteral(" has no tool tip")));
    if (qobject_cast<QSpinBox*>(widget) || qobject_cast<QDoubleSpinBox*>(widget))
      QVERIFY2(widget->toolTip().contains(QRegularExpression(QStringLiteral("\\d.*\\d"))),
               qPrintable(widget->objectName() + QStringLiteral(": no range in its tool tip")));
    ++controls;
  }
  QVERIFY(controls >= 20);
}

// Figures for print: a PNG at 2x the plots' pixels, a PDF and an SVG; an unknown format is
// refused with a reason.
void TestTrainingDashboard::figuresExportAtScaleAndAsPdf() {
  TrainingDashboard dashboard;
  dashboard.resize(420, 700);
  dashboard.show();
  QTemporaryDir dir;
  const QString png = dir.filePath("plots.png"), pdf = dir.filePath("plots.pdf");
  QVERIFY(dashboard.exportFigure(png, 2.0));
  QVERIFY(dashboard.exportFigure(pdf));
  auto* area = dashboard.findChild<QCustomPlot*>("objectivePlot")->parentWidget();
  const QImage image(png);
  QCOMPARE(image.width(), 2 * area->width());
  QCOMPARE(image.height(), 2 * area->height());
  QFile file(pdf);
  QVERIFY(file.open(QIODevice::ReadOnly));
  QVERIFY(file.read(5) == "%PDF-");
  QVERIFY(file.size() > 2000);
  const QString svg = dir.filePath("plots.svg");
  QVERIFY(dashboard.exportFigure(svg));
  QFile svgFile(svg);
  QVERIFY(svgFile.open(QIODevice::ReadOnly | QIODevice::Text));
  const QByteArray svgText = svgFile.readAll();
  QVERIFY(svgText.contains("<svg"));
  QVERIFY(svgText.contains("<path") || svgText.contains("<polyline"));
  QString error;
  QVERIFY(!dashboard.exportFigure(dir.filePath("plots.bmp"), 2.0, &error));
  QVERIFY2(error.contains("plots.bmp"), qPrintable(error));
  QVERIFY(!QFile::exists(dir.filePath("plots.bmp")));
  // The Export… button is the one that offers these.
  QVERIFY(dashboard.findChild<QPushButton*>("exportPlotsButton"));
}

int main(int argc, char* argv[]) {
  QApplication app(argc, argv);
  TestTrainingDashboard test;
  return QTest::qExec(&test, argc, argv);
}

void TestTrainingDashboard::gpTrainsWithPerSequenceOffsetsFromTheForm() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  dashboard.setSettings(tinyGp(8));
  auto* offsets = dashboard.findChild<QCheckBox*>("sequenceOffsetsCheck");
  QVERIFY(offsets);
  QVERIFY(!offsets->isChecked());
  offsets->setChecked(true);
  QVERIFY(dashboard.settings().sequenceOffsets);
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(!offsets->isEnabled());  // the form is locked while the model trains
  QVERIFY(finished.wait(15000));
  QVERIFY2(finished.first().at(1).toString().isEmpty(),
           qPrintable(finished.first().at(1).toString()));
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  QVERIFY(last.final && last.model);
  QVERIFY(last.model->options().sequenceOffsets);
  // One offset per training sequence (three) and channel (five), fitted away from zero.
  const Eigen::MatrixXd b = last.model->trainingSequenceOffsets();
  QCOMPARE(b.rows(), 3);
  QCOMPARE(b.cols(), 5);
  QVERIFY(b.cwiseAbs().maxCoeff() > 1e-3);
  QVERIFY(offsets->isEnabled());
}

#include "test_training_dashboard.moc"

void TestTrainingDashboard::gpTrainsWithTheOptimiserChosenOnTheForm() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  dashboard.setSettings(tinyGp(8));
  auto* optimiser = dashboard.findChild<QComboBox*>("optimiserCombo");
  QVERIFY(optimiser);
  QCOMPARE(optimiser->count(), 2);
  optimiser->setCurrentIndex(
      optimiser->findData(static_cast<int>(motionlab::OptimiserMethod::ScaledConjugateGradient)));
  QCOMPARE(dashboard.settings().optimiser, motionlab::OptimiserMethod::ScaledConjugateGradient);
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(!optimiser->isEnabled());  // locked with the rest of the form
  QVERIFY(finished.wait(15000));
  QVERIFY2(finished.first().at(1).toString().isEmpty(),
           qPrintable(finished.first().at(1).toString()));
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  QVERIFY(last.final && last.model);
  QCOMPARE(last.model->options().optimiser, motionlab::OptimiserMethod::ScaledConjugateGradient);
  QCOMPARE(last.iteration, 8);
  // The plotted bound: the start, then one value per accepted step (the curvature probes are
  // not plotted), rising.
  std::vector<double> bounds;
  for (const QList<QVariant>& signal : snapshots) {
    const auto s = signal.at(0).value<motionlab::GpSnapshot>();
    bounds.insert(bounds.end(), s.newBounds.begin(), s.newBounds.end());
  }
  QVERIFY(bounds.size() >= 2 && bounds.size() <= 9);
  for (size_t i = 1; i < bounds.size(); ++i) QVERIFY(bounds[i] > bounds[i - 1]);
  QVERIFY(optimiser->isEnabled());
}

void TestTrainingDashboard::vgpdsTrainsWithTheTimeKernelChosenOnTheForm() {
  TrainingDashboard dashboard;
  dashboard.setDataset(syntheticDataset());
  dashboard.setSettings(tinyGp(6));
  auto* timeKernel = dashboard.findChild<QComboBox*>("timeKernelCombo");
  auto* model = dashboard.findChild<QComboBox*>("modelCombo");
  QVERIFY(timeKernel && model);
  QCOMPARE(timeKernel->count(), 5);
  QCOMPARE(timeKernel->currentData().toString(), QStringLiteral("rbf"));
  // Only VGPDS has a prior in time.
  model->setCurrentIndex(model->findData(static_cast<int>(ModelFamily::Gplvm)));
  QVERIFY(!timeKernel->isEnabled());
  model->setCurrentIndex(model->findData(static_cast<int>(ModelFamily::Vgpds)));
  QVERIFY(timeKernel->isEnabled());
  timeKernel->setCurrentIndex(timeKernel->findData(QStringLiteral("matern32")));
  QCOMPARE(timeKernel->currentText(), QStringLiteral("Matern 3/2"));
  QCOMPARE(dashboard.settings().timeKernel, std::string("matern32"));
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(finished.wait(15000));
  QVERIFY2(finished.first().at(1).toString().isEmpty(),
           qPrintable(finished.first().at(1).toString()));
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  QVERIFY(last.final && last.model);
  QCOMPARE(last.model->options().timeKernel, std::string("matern32+bias+white"));
  // The settings round trip, and a name the form does not offer is refused, not replaced.
  TrainingSettings periodic = tinyGp(6);
  periodic.timeKernel = "rbf+periodic";
  dashboard.setSettings(periodic);
  QCOMPARE(dashboard.settings().timeKernel, std::string("rbf+periodic"));
  TrainingSettings unknown = tinyGp(6);
  unknown.timeKernel = "matern72";
  unknown.latentDim = 4;
  QVERIFY_THROWS_EXCEPTION(std::invalid_argument, dashboard.setSettings(unknown));
  QCOMPARE(dashboard.settings().timeKernel, std::string("rbf+periodic"));
  QCOMPARE(dashboard.settings().latentDim, periodic.latentDim);  // nothing else changed either
}
