// Tier 2: the training dashboard without GL (QT_QPA_PLATFORM=offscreen): the form, the
// buttons' states, and short real runs of tiny models on a synthetic data set through the
// worker thread.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QFile>
#include <QImage>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QtTest>

#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "core/dataset.h"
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
  s.chunkIterations = 2;
  return s;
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
  QCOMPARE(s.order, 3);
  QCOMPARE(s.hidden, 150);
  QCOMPARE(s.cdSteps, 1);
  QVERIFY(s.persistent);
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
  // The initial state, then one snapshot per chunk of 2 iterations.
  QCOMPARE(snapshots.count(), 5);
  const auto last = snapshots.last().at(0).value<motionlab::GpSnapshot>();
  QCOMPARE(last.iteration, 8);
  QCOMPARE(last.means.rows(), 120);  // three training sequences of 40 frames
  QCOMPARE(last.means.cols(), 2);
  QCOMPARE(last.ardWeights.size(), 2);
  QVERIFY(last.model && last.data);
  QCOMPARE(last.data->sequenceCount(), 3);
  QVERIFY(last.iterationsPerSecond > 0);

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
  s.chunkIterations = 1;
  dashboard.setSettings(s);
  QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
  QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
  dashboard.start();
  QVERIFY(snapshots.wait(10000));
  QTest::mouseClick(button(dashboard, "pauseButton"), Qt::LeftButton);
  QVERIFY(dashboard.isPaused());
  QVERIFY(button(dashboard, "resumeButton")->isEnabled());
  QVERIFY(!button(dashboard, "pauseButton")->isEnabled());
  // At most the chunk under way completes; then nothing moves.
  QTest::qWait(500);
  const int held = snapshots.count();
  QTest::qWait(700);
  QCOMPARE(snapshots.count(), held);
  QTest::mouseClick(button(dashboard, "resumeButton"), Qt::LeftButton);
  QVERIFY(!dashboard.isPaused());
  QTRY_VERIFY_WITH_TIMEOUT(snapshots.count() > held + 1, 10000);
  // Cancel also ends a paused run.
  dashboard.pause();
  dashboard.cancel();
  QVERIFY(finished.wait(10000));
  QCOMPARE(finished.first().at(0).toBool(), true);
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

int main(int argc, char* argv[]) {
  QApplication app(argc, argv);
  TestTrainingDashboard test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_training_dashboard.moc"
