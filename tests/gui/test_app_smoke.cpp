// End to end through the GUI (Xvfb): the main window opens CMU-35, the browser's channel plot
// follows the selection and the playback, the dashboard trains a few iterations of each model
// kind (Bayesian GP-LVM, GP-LVM, VGPDS, CRBM) and cancels a CRBM mid-run, a click in the latent
// space selects that frame everywhere, and the trained models are saved and reopened through
// the main window's open path in a new window; damaged model files give an error, no crash.
#include <qcustomplot.h>
#include <QApplication>
#include <QComboBox>
#include <QFile>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTreeWidget>
#include <QtTest>

#include <memory>

#include "app/gui/main_window.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "widgets/channel_plot.h"
#include "widgets/latent_view.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/vtk_view_widget.h"

using namespace motionlab;

namespace {

QPushButton* button(TrainingDashboard* dashboard, const char* name) {
  return dashboard->findChild<QPushButton*>(name);
}

TrainingSettings tinyGp(ModelFamily family) {
  TrainingSettings gp;
  gp.family = family;
  gp.maxSequences = 3;
  gp.latentDim = 3;
  gp.inducing = 20;
  gp.iterations = 4;
  gp.snapshotEvery = 2;
  return gp;
}

// A new window with CMU-35 open, as a user starting the application would have.
bool openWindow(MainWindow& window) {
  window.setInteractive(false);
  window.resize(1280, 800);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return false;
  QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
  window.openDatasetInBackground(QStringLiteral("cmu35"));
  return loaded.wait(20000) && loaded.first().at(0).toBool();
}

}  // namespace

class TestAppSmoke : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void channelPlotFollowsSelectionAndPlayback();
  void trainsEachGpKindFromTheDashboard();
  void latentClickSelectsTheFrame();
  void crbmTrainsAndCancelsMidRun();
  void savedModelsReopenInANewWindow();
  void damagedModelFilesGiveAnErrorNoCrash();
  void cleanupTestCase();

 private:
  std::unique_ptr<MainWindow> window_;
  QTemporaryDir dir_;
  QString gpPath_, crbmPath_;
  int gpPoints_ = 0;
};

void TestAppSmoke::initTestCase() {
  QVERIFY2(VtkViewWidget::isOpenGLAvailable(),
           "needs an OpenGL 3.2 context: run under xvfb-run with QT_QPA_PLATFORM=xcb");
  QVERIFY(dir_.isValid());
  window_ = std::make_unique<MainWindow>();
  QVERIFY(openWindow(*window_));
  QCOMPARE(window_->currentSequenceIndex(), 0);
  QVERIFY(!window_->skeletonView()->segments().empty());
}

void TestAppSmoke::channelPlotFollowsSelectionAndPlayback() {
  MainWindow& window = *window_;
  ChannelPlot* plot = window.channelPlot();
  auto* tree = window.findChild<QTreeWidget*>();
  QVERIFY(plot && tree);
  // The first sequence is selected: one graph per raw CMU channel, one point per frame.
  QTreeWidgetItem* top = tree->topLevelItem(0);
  QVERIFY(top->childCount() > 2);
  const int frames0 = top->child(0)->text(1).toInt();
  QCOMPARE(plot->plot()->graphCount(), 62);
  QCOMPARE(plot->channelCount(), 62);
  QCOMPARE(plot->frameCount(), frames0);
  QCOMPARE(plot->plot()->graph(0)->data()->size(), frames0);
  QCOMPARE(plot->plot()->xAxis->range().upper, static_cast<double>(frames0 - 1));
  // Selecting another sequence in the browser redraws the plot with its frames.
  tree->setCurrentItem(top->child(2));
  QCOMPARE(window.currentSequenceIndex(), 2);
  const int frames2 = top->child(2)->text(1).toInt();
  QVERIFY(frames2 != frames0);
  QCOMPARE(plot->frameCount(), frames2);
  QCOMPARE(plot->plot()->graph(61)->data()->size(), frames2);
  // The value range covers the data: root.TX (channel 0) lies inside the y axis.
  double low = 1e300, high = -1e300;
  for (auto it = plot->plot()->graph(0)->data()->constBegin();
       it != plot->plot()->graph(0)->data()->constEnd(); ++it) {
    low = std::min(low, it->value);
    high = std::max(high, it->value);
  }
  QVERIFY(low < high);
  QVERIFY(plot->plot()->yAxis->range().contains(low));
  QVERIFY(plot->plot()->yAxis->range().contains(high));
  // The playback frame is the vertical line.
  window.playback()->setCurrentFrame(17);
  QTRY_COMPARE(plot->frameLinePosition(), 17.0);
  window.selectFrame(0, 0, 5);
  QCOMPARE(plot->frameCount(), frames0);
  QCOMPARE(plot->frameLinePosition(), 5.0);
}

void TestAppSmoke::trainsEachGpKindFromTheDashboard() {
  MainWindow& window = *window_;
  TrainingDashboard* dashboard = window.dashboard();
  LatentView* latent = window.latentPanel()->view();
  // VGPDS last: the latent click and the saved model below use it.
  for (ModelFamily family : {ModelFamily::BayesianGplvm, ModelFamily::Gplvm, ModelFamily::Vgpds}) {
    dashboard->setSettings(tinyGp(family));
    QSignalSpy finished(dashboard, &TrainingDashboard::trainingFinished);
    QSignalSpy snapshots(dashboard, &TrainingDashboard::gpSnapshot);
    QTest::mouseClick(button(dashboard, "startButton"), Qt::LeftButton);
    QVERIFY(dashboard->isRunning());
    QVERIFY(finished.wait(30000));
    QCOMPARE(finished.first().at(0).toBool(), false);
    QVERIFY2(finished.first().at(1).toString().isEmpty(),
             qPrintable(finished.first().at(1).toString()));
    // The initial model, iteration 2 (and 4, unless a line search ends the run early) from
    // inside the one fit() call, the final model.
    QVERIFY(snapshots.count() >= 3 && snapshots.count() <= 4);
    const auto first = snapshots.first().at(0).value<GpSnapshot>();
    QCOMPARE(first.iteration, 0);
    QCOMPARE(snapshots.at(1).at(0).value<GpSnapshot>().iteration, 2);
    const auto last = snapshots.last().at(0).value<GpSnapshot>();
    QVERIFY(last.final);
    QVERIFY(last.iteration >= 1 && last.iteration <= 4);
    QVERIFY(!last.stopReason.isEmpty());
    QVERIFY(last.optimiserRuns <= 2);
    QVERIFY(last.model->bound() > first.model->bound());
    QCOMPARE(last.data->sequenceCount(), 3);
    // The latent view shows the last model once its coalesced update is drawn.
    QVERIFY(!window.latentPanel()->hasPendingSnapshot());
    QCOMPARE(latent->pointCount(), static_cast<int>(last.means.rows()));
    QVERIFY(button(dashboard, "saveModelButton")->isEnabled());
    if (family == ModelFamily::Gplvm) QCOMPARE(last.variances.cwiseAbs().maxCoeff(), 0.0);
  }
  gpPoints_ = latent->pointCount();
  // Save the VGPDS through the dashboard.
  gpPath_ = dir_.filePath(QStringLiteral("vgpds.model"));
  QSignalSpy saved(dashboard, &TrainingDashboard::modelSaved);
  QVERIFY(dashboard->saveModel(gpPath_));
  QVERIFY(saved.wait(20000));
  QVERIFY2(saved.first().at(1).toString().isEmpty(), qPrintable(saved.first().at(1).toString()));
  QVERIFY(MainWindow::isModelFile(gpPath_));
}

void TestAppSmoke::latentClickSelectsTheFrame() {
  MainWindow& window = *window_;
  LatentView* latent = window.latentPanel()->view();
  QVERIFY(latent->pointCount() > 0);
  latent->grabFramebuffer();
  // Click the 11th point of the second training sequence.
  QSignalSpy picked(latent, &LatentView::pointPicked);
  const QPointF at = latent->displayPosition(1, 10);
  QTest::mouseClick(latent, Qt::LeftButton, Qt::NoModifier, at.toPoint());
  QCOMPARE(picked.count(), 1);
  const int sequence = picked.first().at(0).toInt(), row = picked.first().at(1).toInt();
  QVERIFY(sequence >= 0 && sequence < 3);
  QVERIFY(row >= 0);
  QVERIFY(window.currentSequenceIndex() >= 0);
  QCOMPARE(window.playback()->currentFrame(), row + 1);  // the 59-column rows skip frame 0
  QCOMPARE(window.channelPlot()->frameLinePosition(), static_cast<double>(row + 1));
  // The overlay (the pose the latent points decode to) arrives from the thread pool.
  QCOMPARE(window.playback()->overlayBox()->currentText(), QStringLiteral("GP reconstruction"));
  QTRY_VERIFY_WITH_TIMEOUT(!window.skeletonView()->overlaySegments().empty(), 10000);
  QCOMPARE(window.skeletonView()->overlaySegments().size(),
           window.skeletonView()->segments().size());
  // Playback moves the frame on and the overlay follows.
  window.playback()->setSpeed(4.0);
  window.playback()->play();
  QTRY_VERIFY_WITH_TIMEOUT(window.playback()->currentFrame() > row + 5, 5000);
  window.playback()->pause();
}

void TestAppSmoke::crbmTrainsAndCancelsMidRun() {
  MainWindow& window = *window_;
  TrainingDashboard* dashboard = window.dashboard();
  TrainingSettings crbm;
  crbm.family = ModelFamily::Crbm;
  crbm.maxSequences = 3;
  crbm.hidden = 30;
  crbm.aisEveryEpochs = 0;
  // A short run to the end.
  crbm.epochs = 3;
  dashboard->setSettings(crbm);
  QSignalSpy epochs(dashboard, &TrainingDashboard::crbmEpoch);
  QSignalSpy finished(dashboard, &TrainingDashboard::trainingFinished);
  QTest::mouseClick(button(dashboard, "startButton"), Qt::LeftButton);
  QVERIFY(finished.wait(30000));
  QCOMPARE(finished.first().at(0).toBool(), false);
  QVERIFY2(finished.first().at(1).toString().isEmpty(),
           qPrintable(finished.first().at(1).toString()));
  QCOMPARE(epochs.count(), 3);
  // Many epochs, cancelled after a few.
  crbm.epochs = 100000;
  dashboard->setSettings(crbm);
  epochs.clear();
  finished.clear();
  QTest::mouseClick(button(dashboard, "startButton"), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(epochs.count() >= 3, 15000);
  QVERIFY(button(dashboard, "cancelButton")->isEnabled());
  QVERIFY(!button(dashboard, "saveModelButton")->isEnabled());
  QTest::mouseClick(button(dashboard, "cancelButton"), Qt::LeftButton);
  QVERIFY(finished.wait(10000));
  QCOMPARE(finished.first().at(0).toBool(), true);
  QVERIFY(epochs.count() < 100000);
  QVERIFY(button(dashboard, "startButton")->isEnabled());
  // The CRBM's generation is offered as an overlay, and the cancelled model can be saved.
  QVERIFY(window.playback()->overlayBox()->findText(QStringLiteral("CRBM generation")) > 0);
  QVERIFY(button(dashboard, "saveModelButton")->isEnabled());
  crbmPath_ = dir_.filePath(QStringLiteral("crbm.model"));
  QSignalSpy saved(dashboard, &TrainingDashboard::modelSaved);
  QVERIFY(dashboard->saveModel(crbmPath_));
  QVERIFY(saved.wait(20000));
  QVERIFY2(saved.first().at(1).toString().isEmpty(), qPrintable(saved.first().at(1).toString()));
}

void TestAppSmoke::savedModelsReopenInANewWindow() {
  QVERIFY(!gpPath_.isEmpty() && !crbmPath_.isEmpty());
  window_.reset();  // a fresh start: nothing trained in this window
  MainWindow window;
  QVERIFY(openWindow(window));
  LatentView* latent = window.latentPanel()->view();
  QComboBox* overlay = window.playback()->overlayBox();
  QCOMPARE(latent->pointCount(), 0);
  QCOMPARE(overlay->findText(QStringLiteral("GP reconstruction")), -1);

  // The GP model, through the path File > Open and drag and drop take.
  QSignalSpy opened(&window, &MainWindow::modelLoadFinished);
  window.openFileInBackground(gpPath_);
  QVERIFY(opened.wait(30000));
  QVERIFY2(opened.first().at(0).toBool(), qPrintable(window.lastError()));
  QCOMPARE(latent->pointCount(), gpPoints_);
  QCOMPARE(latent->latentDimensions(), 3);
  const int gpChoice = overlay->findText(QStringLiteral("GP reconstruction"));
  QVERIFY(gpChoice > 0);
  // Linked to the open CMU-35: its reconstruction of the shown training sequence appears.
  window.selectFrame(0, 1, 20);
  overlay->setCurrentIndex(gpChoice);
  QTRY_VERIFY_WITH_TIMEOUT(!window.skeletonView()->overlaySegments().empty(), 10000);
  QCOMPARE(window.recentFiles().value(0), gpPath_);

  // The CRBM: its generation is offered too, seeded from the shown sequence.
  opened.clear();
  window.openFileInBackground(crbmPath_);
  QVERIFY(opened.wait(30000));
  QVERIFY2(opened.first().at(0).toBool(), qPrintable(window.lastError()));
  const int crbmChoice = overlay->findText(QStringLiteral("CRBM generation"));
  QVERIFY(crbmChoice > 0);
  overlay->setCurrentIndex(0);
  QTRY_VERIFY_WITH_TIMEOUT(window.skeletonView()->overlaySegments().empty(), 10000);
  overlay->setCurrentIndex(overlay->findText(QStringLiteral("CRBM generation")));
  window.selectFrame(0, 1, 40);
  QTRY_VERIFY_WITH_TIMEOUT(!window.skeletonView()->overlaySegments().empty(), 15000);
  QCOMPARE(latent->pointCount(), gpPoints_);  // the GP model stays where it was
  window_ = nullptr;
}

void TestAppSmoke::damagedModelFilesGiveAnErrorNoCrash() {
  QVERIFY(!gpPath_.isEmpty() && !crbmPath_.isEmpty());
  MainWindow window;
  window.setInteractive(false);
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QFile good(gpPath_);
  QVERIFY(good.open(QIODevice::ReadOnly));
  const QByteArray text = good.readAll();
  struct Case {
    QString name;
    QByteArray contents;
    QString expected;  // part of the I/O layer's message
  };
  const QList<Case> cases = {
      {"truncated.model", text.left(text.lastIndexOf('\n', text.size() / 2) + 1), "truncated"},
      {"garbage.model", "motionlab-gp-model 1\ndescription x\nkind vgpds\nlatent banana\n",
       "latent"},
      {"newer.model", "motionlab-gp-model 99\n", "newer"},
      {"damaged_crbm.model", "motionlab-crbm 1\norder -4\n", "crbm"},
  };
  for (const Case& c : cases) {
    const QString path = dir_.filePath(c.name);
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly | QIODevice::Truncate));
    file.write(c.contents);
    file.close();
    QVERIFY2(MainWindow::isModelFile(path), qPrintable(c.name));
    QSignalSpy opened(&window, &MainWindow::modelLoadFinished);
    window.openFileInBackground(path);
    QVERIFY(opened.wait(20000));
    QCOMPARE(opened.first().at(0).toBool(), false);
    const QString error = window.lastError();
    QVERIFY2(error.contains(c.name), qPrintable(error));  // names the file
    QVERIFY2(error.contains(c.expected, Qt::CaseInsensitive), qPrintable(error));
    QVERIFY(!window.recentFiles().contains(path));
  }
  QCOMPARE(window.latentPanel()->view()->pointCount(), 0);
  QCOMPARE(window.playback()->overlayBox()->count(), 1);  // no model overlay offered
}

void TestAppSmoke::cleanupTestCase() { window_.reset(); }

int main(int argc, char* argv[]) {
  VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
  QCoreApplication::setApplicationName(QStringLiteral("AppSmoke"));
  TestAppSmoke test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_app_smoke.moc"
