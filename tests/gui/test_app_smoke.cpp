// End to end through the GUI (Xvfb): the main window opens CMU-35, trains a few iterations of
// a VGPDS and some epochs of a CRBM from the dashboard, cancels the CRBM mid-run, and a click
// in the latent space selects that frame in the browser, the playback and the skeleton view.
#include <QApplication>
#include <QComboBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QTreeWidget>
#include <QtTest>

#include "app/gui/main_window.h"
#include "widgets/latent_view.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/vtk_view_widget.h"

using namespace motionlab;

class TestAppSmoke : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void opensTrainsPicksAndCancels();
};

void TestAppSmoke::initTestCase() {
  QVERIFY2(VtkViewWidget::isOpenGLAvailable(),
           "needs an OpenGL 3.2 context: run under xvfb-run with QT_QPA_PLATFORM=xcb");
}

void TestAppSmoke::opensTrainsPicksAndCancels() {
  MainWindow window;
  window.setInteractive(false);
  window.resize(1280, 800);
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
  window.openDatasetInBackground(QStringLiteral("cmu35"));
  QVERIFY(loaded.wait(20000));
  QCOMPARE(loaded.first().at(0).toBool(), true);
  QCOMPARE(window.currentSequenceIndex(), 0);
  QVERIFY(!window.skeletonView()->segments().empty());

  // A short VGPDS on the first three training sequences, from the dashboard's Start button.
  TrainingDashboard* dashboard = window.dashboard();
  TrainingSettings gp;
  gp.family = ModelFamily::Vgpds;
  gp.maxSequences = 3;
  gp.latentDim = 3;
  gp.inducing = 20;
  gp.iterations = 4;
  gp.chunkIterations = 2;
  dashboard->setSettings(gp);
  QSignalSpy finished(dashboard, &TrainingDashboard::trainingFinished);
  QSignalSpy snapshots(dashboard, &TrainingDashboard::gpSnapshot);
  QTest::mouseClick(dashboard->findChild<QPushButton*>("startButton"), Qt::LeftButton);
  QVERIFY(finished.wait(30000));
  QCOMPARE(finished.first().at(0).toBool(), false);
  QVERIFY2(finished.first().at(1).toString().isEmpty(),
           qPrintable(finished.first().at(1).toString()));
  QCOMPARE(snapshots.count(), 3);
  LatentView* latent = window.latentPanel()->view();
  const auto last = snapshots.last().at(0).value<GpSnapshot>();
  QCOMPARE(latent->pointCount(), static_cast<int>(last.means.rows()));
  QCOMPARE(last.data->sequenceCount(), 3);

  // Click the 11th point of the second training sequence.
  latent->grabFramebuffer();
  QSignalSpy picked(latent, &LatentView::pointPicked);
  const QPointF at = latent->displayPosition(1, 10);
  QTest::mouseClick(latent, Qt::LeftButton, Qt::NoModifier, at.toPoint());
  QCOMPARE(picked.count(), 1);
  const int sequence = picked.first().at(0).toInt(), row = picked.first().at(1).toInt();
  QCOMPARE(window.currentSequenceIndex(), last.data->datasetSequence[sequence]);
  QCOMPARE(window.playback()->currentFrame(), row + 1);  // the 59-column rows skip frame 0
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

  // A CRBM with many epochs, cancelled after a few.
  TrainingSettings crbm;
  crbm.family = ModelFamily::Crbm;
  crbm.maxSequences = 3;
  crbm.hidden = 30;
  crbm.epochs = 100000;
  crbm.aisEveryEpochs = 0;
  dashboard->setSettings(crbm);
  QSignalSpy epochs(dashboard, &TrainingDashboard::crbmEpoch);
  finished.clear();
  QTest::mouseClick(dashboard->findChild<QPushButton*>("startButton"), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(epochs.count() >= 3, 15000);
  QVERIFY(dashboard->findChild<QPushButton*>("cancelButton")->isEnabled());
  QTest::mouseClick(dashboard->findChild<QPushButton*>("cancelButton"), Qt::LeftButton);
  QVERIFY(finished.wait(10000));
  QCOMPARE(finished.first().at(0).toBool(), true);
  QVERIFY(epochs.count() < 100000);
  QVERIFY(dashboard->findChild<QPushButton*>("startButton")->isEnabled());
  // The CRBM's generation is offered as an overlay too.
  QVERIFY(window.playback()->overlayBox()->findText(QStringLiteral("CRBM generation")) > 0);
}

int main(int argc, char* argv[]) {
  VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  TestAppSmoke test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_app_smoke.moc"
