// The dashboard trains walk models as `motionlab-cli train` does (issue 16): its CRBM defaults
// are the CLI's (order 6, 400 epochs, CD-1, walks only: the same rows), "walks only" follows the model and the data
// set (greyed out without walk labels), ticking it for VGPDS picks RBF + periodic, and a VGPDS
// trained on CMU-35 walks starts its period at their stride, the CLI's figure from the same
// measurement (core/physics/walk_gait.h). Offscreen, no GL.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QSignalSpy>
#include <QtTest>
#include <cmath>
#include <memory>
#include <string>

#include "core/gp/gp_latent_model.h"
#include "core/motion/cmu35_representation.h"
#include "core/motion/dataset.h"
#include "core/physics/walk_gait.h"
#include "io/cmu35.h"
#include "io/datasets.h"
#include "widgets/training_dashboard.h"
#include "widgets/training_data.h"
#include "widgets/training_types.h"

using motionlab::ModelFamily;
using motionlab::TrainingDashboard;
using motionlab::TrainingSettings;

class TestWalkModelForm : public QObject {
  Q_OBJECT

 private slots:
  void crbmDefaultsAreTheCliWalkModel() {
    TrainingDashboard dashboard;
    auto* model = dashboard.findChild<QComboBox*>("modelCombo");
    auto* walks = dashboard.findChild<QCheckBox*>("walksOnlyCheck");
    auto* timeKernel = dashboard.findChild<QComboBox*>("timeKernelCombo");
    QVERIFY(model && walks && timeKernel);
    QVERIFY(!walks->toolTip().isEmpty());
    QVERIFY(!dashboard.settings().walksOnly);  // VGPDS first: the published rows use all
    model->setCurrentIndex(model->findData(static_cast<int>(ModelFamily::Crbm)));
    const TrainingSettings crbm = dashboard.settings();
    QCOMPARE(crbm.order, 6);
    QCOMPARE(crbm.epochs, 400);
    QCOMPARE(crbm.crbmSelectEvery, 25);
    QVERIFY(!crbm.persistent);  // plain CD-1, as the CLI trains
    QVERIFY(crbm.walksOnly);
    // Back to VGPDS: its own default, and ticking it picks the periodic time kernel.
    model->setCurrentIndex(model->findData(static_cast<int>(ModelFamily::Vgpds)));
    QVERIFY(!dashboard.settings().walksOnly);
    QCOMPARE(dashboard.settings().timeKernel, std::string("rbf"));
    walks->setChecked(true);
    QCOMPARE(dashboard.settings().timeKernel, std::string("rbf+periodic"));
    walks->setChecked(false);
    QCOMPARE(dashboard.settings().timeKernel, std::string("rbf"));
    // setSettings keeps both as given, whatever the family's default.
    TrainingSettings given;
    given.family = ModelFamily::Vgpds;
    given.walksOnly = true;
    given.timeKernel = "matern32";
    dashboard.setSettings(given);
    QVERIFY(dashboard.settings().walksOnly);
    QCOMPARE(dashboard.settings().timeKernel, std::string("matern32"));
  }

  void walksOnlyIsGreyedOutWithoutWalkLabels() {
    auto unlabelled = std::make_shared<motionlab::Dataset>();
    unlabelled->name = "unlabelled";
    unlabelled->frameRate = 30;
    unlabelled->channelNames = {"a"};
    motionlab::Sequence sequence;
    sequence.name = "s";
    sequence.frames = Eigen::MatrixXd::Random(10, 1);
    unlabelled->sequences.push_back(sequence);
    TrainingDashboard dashboard;
    dashboard.setDataset(unlabelled);
    auto* model = dashboard.findChild<QComboBox*>("modelCombo");
    auto* walks = dashboard.findChild<QCheckBox*>("walksOnlyCheck");
    model->setCurrentIndex(model->findData(static_cast<int>(ModelFamily::Crbm)));
    QVERIFY(walks->isChecked());
    QVERIFY(!walks->isEnabled());
    QVERIFY(!dashboard.settings().walksOnly);  // trains on what there is
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             motionlab::prepareTrainingData(*unlabelled, 0, true));
  }

  void cmu35WalksOnlyKeepsTheWalks() {
    const motionlab::Dataset dataset = motionlab::openDataset("cmu35");
    const motionlab::TrainingData all = motionlab::prepareTrainingData(dataset);
    const motionlab::TrainingData walks = motionlab::prepareTrainingData(dataset, 0, true);
    QCOMPARE(static_cast<int>(all.names.size()), 31);
    QCOMPARE(static_cast<int>(walks.names.size()), 22);
    for (const std::string& label : walks.labels) QCOMPARE(label, std::string("walk"));
    // The rows the CLI's walk model trains on (verbs_crbm.cpp), row for row.
    const motionlab::Cmu35Benchmark benchmark = motionlab::loadCmu35();
    const std::vector<motionlab::Sequence> cli = motionlab::sequencesLabelled(
        motionlab::cmu35Gplvm59Split(benchmark.train, benchmark.test).train, benchmark.train,
        "walk");
    QCOMPARE(cli.size(), walks.ranges.size());
    for (std::size_t s = 0; s < cli.size(); ++s) {
      const Eigen::MatrixXd ours =
          walks.rows.middleRows(walks.ranges[s].start, walks.ranges[s].size());
      QCOMPARE(walks.names[s], cli[s].name);
      QVERIFY(ours.rows() == cli[s].frames.rows() && ours == cli[s].frames);
    }
    // The walks' stride in the representation's time units: the CLI's 1.59 (113.2 steps/min,
    // 30 rows per second, 0.05 per row).
    const double cadence = motionlab::trainingWalkCadence(dataset, walks);
    QVERIFY2(std::abs(cadence - 113.2) < 0.5, qPrintable(QString::number(cadence)));
    const double period = motionlab::strideTimePeriod(cadence, dataset.frameRate,
                                                      walks.times(1) - walks.times(0));
    QVERIFY2(std::abs(period - 1.59) < 0.01, qPrintable(QString::number(period)));
  }

  // A (tiny) VGPDS on the first two CMU-35 walks with the periodic kernel starts its period at
  // those walks' stride, and says so.
  void vgpdsOnWalksStartsItsPeriodAtTheStride() {
    auto dataset = std::make_shared<const motionlab::Dataset>(motionlab::openDataset("cmu35"));
    TrainingDashboard dashboard;
    dashboard.setDataset(dataset);
    TrainingSettings s;
    s.family = ModelFamily::Vgpds;
    s.walksOnly = true;
    s.timeKernel = "rbf+periodic";
    s.maxSequences = 2;
    s.latentDim = 2;
    s.inducing = 10;
    s.iterations = 2;
    s.snapshotEvery = 1;
    dashboard.setSettings(s);
    QSignalSpy snapshots(&dashboard, &TrainingDashboard::gpSnapshot);
    QSignalSpy finished(&dashboard, &TrainingDashboard::trainingFinished);
    dashboard.start();
    QVERIFY(finished.wait(60000));
    QVERIFY2(finished.first().at(1).toString().isEmpty(),
             qPrintable(finished.first().at(1).toString()));
    QVERIFY(!snapshots.isEmpty());
    const auto first = snapshots.first().at(0).value<motionlab::GpSnapshot>();
    QVERIFY(first.model);
    const motionlab::TrainingData walks = motionlab::prepareTrainingData(*dataset, 2, true);
    const double expected =
        motionlab::strideTimePeriod(motionlab::trainingWalkCadence(*dataset, walks), 30.0, 0.05);
    QVERIFY2(std::abs(first.model->options().timePeriod - expected) < 1e-12,
             qPrintable(QString::number(first.model->options().timePeriod)));
    QVERIFY(expected > 1.3 && expected < 1.9);
  }
};

QTEST_MAIN(TestWalkModelForm)
#include "test_walk_model_form.moc"
