// The main window behaves as a desktop application (xvfb): Space / arrows / Home / End drive
// playback wherever the focus is except in text fields; VTK's own hotkeys (3 stereo, w
// wireframe) leave the view as it was; the title names what is open and marks an unsaved
// model; closing with unsaved work or during training asks (answered here) and cancels
// training cleanly; Save Model writes the model; the cancel count is the plot's last
// iteration; a file given at start-up opens; a .model file that is not a model says why;
// Help > User guide shows the shipped guide.
#include <qcustomplot.h>
#include <QAction>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QTreeWidget>
#include <QtTest>

#include <memory>

#include "app/gui/main_window.h"
#include "app/gui/reactions/demo_tour.h"
#include "core/motion/dataset.h"
#include "io/datasets.h"
#include "widgets/channel_plot.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/vtk_view_widget.h"

using motionlab::MainWindow;
using motionlab::ModelFamily;
using motionlab::TrainingDashboard;
using motionlab::TrainingSettings;

namespace {

TrainingSettings tinyGp(int iterations) {
  TrainingSettings s;
  s.family = ModelFamily::BayesianGplvm;
  s.maxSequences = 2;
  s.latentDim = 2;
  s.inducing = 10;
  s.iterations = iterations;
  s.snapshotEvery = 1;
  return s;
}

bool openCmu35(MainWindow& window) {
  window.setInteractive(false);
  window.resize(1280, 900);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return false;
  // Window-wide shortcuts need the window active (no window manager under xvfb to do it).
  QApplication::setActiveWindow(&window);
  QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
  window.openDatasetInBackground(QStringLiteral("cmu35"));
  return loaded.wait(20000) && loaded.first().at(0).toBool();
}

bool trainToEnd(MainWindow& window, int iterations) {
  QSignalSpy finished(window.dashboard(), &TrainingDashboard::trainingFinished);
  window.dashboard()->setSettings(tinyGp(iterations));
  window.dashboard()->start();
  return finished.wait(30000);
}

QImage viewImage(motionlab::SkeletonView* view) {
  view->requestRender();
  QTest::qWait(150);
  return view->grabFramebuffer();
}

}  // namespace

class TestWindowBehaviour : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
    QCoreApplication::setApplicationName(QStringLiteral("WindowBehaviour"));
    QSettings().clear();
    QVERIFY2(motionlab::VtkViewWidget::isOpenGLAvailable(), "needs xvfb with GLX");
  }

  void playbackKeysWorkAnywhereButTextFields() {
    MainWindow window;
    QVERIFY(openCmu35(window));
    motionlab::PlaybackControls* playback = window.playback();
    QVERIFY(playback->frameCount() > 10);
    // Focus on a button of the dashboard: Space plays, not presses the button.
    auto* start = window.dashboard()->findChild<QPushButton*>(QStringLiteral("startButton"));
    start->setFocus();
    QTest::keyClick(start, Qt::Key_Space);
    QVERIFY(playback->isPlaying());
    QVERIFY(!window.dashboard()->isRunning());
    QTest::keyClick(window.findChild<QTreeWidget*>(), Qt::Key_Space);
    QVERIFY(!playback->isPlaying());
    QTest::keyClick(start, Qt::Key_End);
    QCOMPARE(playback->currentFrame(), playback->frameCount() - 1);
    QTest::keyClick(start, Qt::Key_Home);
    QCOMPARE(playback->currentFrame(), 0);
    QTest::keyClick(start, Qt::Key_Right);
    QTest::keyClick(start, Qt::Key_Right);
    QCOMPARE(playback->currentFrame(), 2);
    QTest::keyClick(start, Qt::Key_Left);
    QCOMPARE(playback->currentFrame(), 1);
    // In a spin box the keys edit the number.
    auto* iterations = window.dashboard()->findChild<QSpinBox*>(QStringLiteral("iterationsSpin"));
    iterations->setFocus();
    QTest::keyClick(iterations, Qt::Key_Space);
    QTest::keyClick(iterations, Qt::Key_Home);
    QVERIFY(!playback->isPlaying());
    QCOMPARE(playback->currentFrame(), 1);
    // Playing says so in the status bar, pausing gives the frame again.
    playback->play();
    QVERIFY(window.statusBar()->currentMessage().startsWith(QStringLiteral("Playing")));
    playback->pause();
    QVERIFY(window.statusBar()->currentMessage().contains(QStringLiteral("frame ")));
  }

  void vtkHotkeysLeaveTheViewAlone() {
    MainWindow window;
    QVERIFY(openCmu35(window));
    motionlab::SkeletonView* view = window.skeletonView();
    const QImage before = viewImage(view);
    view->setFocus();
    for (const char key : {'3', 'w', 's', 'f', 'j'}) QTest::keyClick(view, key);
    QTest::qWait(100);
    QVERIFY(window.isVisible());  // 'e' / 'q' would have asked VTK to exit; none reached it
    const QImage after = viewImage(view);
    QCOMPARE(after.size(), before.size());
    QVERIFY2(after == before, "a VTK hotkey changed the picture (stereo or wireframe)");
    // R (and View > Reset view) frames the skeleton again after a zoom.
    auto* reset = window.findChild<QAction*>(QStringLiteral("resetViewAction"));
    QVERIFY(reset);
    QCOMPARE(reset->shortcut(), QKeySequence(Qt::Key_R));
    QTest::keyClick(view, Qt::Key_R);
    QCOMPARE(window.statusBar()->currentMessage(), QStringLiteral("Views reset"));
  }

  void titleMarksUnsavedModelAndCloseAsks() {
    QTemporaryDir dir;
    auto window = std::make_unique<MainWindow>();
    QVERIFY(openCmu35(*window));
    QVERIFY(window->windowTitle().startsWith(QStringLiteral("cmu35")));
    QVERIFY(!window->isWindowModified());
    QVERIFY(trainToEnd(*window, 3));
    QVERIFY(window->isWindowModified());
    QVERIFY(window->windowTitle().contains(QStringLiteral("unsaved Bayesian GP-LVM")));
    QVERIFY(window->windowTitle().contains(QStringLiteral("[*]")));

    int asked = 0;
    MainWindow::UnsavedAnswer answer = MainWindow::UnsavedAnswer::Cancel;
    window->setUnsavedPrompt([&](const QString& question) {
      ++asked;
      return question.contains(QStringLiteral("not saved")) ? answer
                                                            : MainWindow::UnsavedAnswer::Cancel;
    });
    const QString path = dir.filePath(QStringLiteral("kept.model"));
    window->setSavePathPrompt([&](const QString&) { return path; });
    // Cancel: the window stays.
    QVERIFY(!window->close());
    QCOMPARE(asked, 1);
    QVERIFY(window->isVisible());
    // Ctrl+S saves (as Save As the first time); the mark goes and the title names the file.
    QSignalSpy saved(window.get(), &MainWindow::modelSaveFinished);
    auto* save = window->findChild<QAction*>(QStringLiteral("saveModelAction"));
    QVERIFY(save && save->isEnabled());
    QCOMPARE(save->shortcut(), QKeySequence(QKeySequence::Save));
    save->trigger();
    QVERIFY(saved.wait(10000));
    QVERIFY(saved.first().at(0).toBool());
    QVERIFY(QFile::exists(path));
    QVERIFY(!window->isWindowModified());
    QVERIFY(window->windowTitle().startsWith(QStringLiteral("kept.model")));
    QCOMPARE(window->modelPath(), path);
    // Saved: closing asks nothing.
    QVERIFY(window->close());
    QCOMPARE(asked, 1);

    // Save on close: a new unsaved model is written, then the window closes.
    auto second = std::make_unique<MainWindow>();
    QVERIFY(openCmu35(*second));
    QVERIFY(trainToEnd(*second, 2));
    const QString onClose = dir.filePath(QStringLiteral("on_close.model"));
    second->setUnsavedPrompt([&](const QString&) {
      ++asked;
      return MainWindow::UnsavedAnswer::Save;
    });
    second->setSavePathPrompt([&](const QString&) { return onClose; });
    QSignalSpy secondSaved(second.get(), &MainWindow::modelSaveFinished);
    second->close();
    QCOMPARE(asked, 2);
    QVERIFY(secondSaved.wait(10000));
    QTRY_VERIFY_WITH_TIMEOUT(!second->isVisible(), 5000);
    QVERIFY(QFile::exists(onClose));
  }

  void closeDuringTrainingCancelsCleanly() {
    MainWindow window;
    QVERIFY(openCmu35(window));
    TrainingDashboard* dashboard = window.dashboard();
    QSignalSpy snapshots(dashboard, &TrainingDashboard::gpSnapshot);
    QSignalSpy finished(dashboard, &TrainingDashboard::trainingFinished);
    dashboard->setSettings(tinyGp(100000));
    dashboard->start();
    QTRY_VERIFY_WITH_TIMEOUT(snapshots.count() >= 5, 20000);
    QString asked;
    window.setUnsavedPrompt([&](const QString& question) {
      asked = question;
      return MainWindow::UnsavedAnswer::Discard;
    });
    window.close();
    QVERIFY(asked.contains(QStringLiteral("training")));
    QVERIFY(finished.wait(20000));
    QCOMPARE(finished.first().at(0).toBool(), true);  // cancelled, not killed
    QTRY_VERIFY_WITH_TIMEOUT(!window.isVisible(), 5000);
    // The count the status gives is the plot's last iteration.
    auto* plot = dashboard->findChild<QCustomPlot*>(QStringLiteral("objectivePlot"));
    QVERIFY(plot && plot->graphCount() > 0 && !plot->graph(0)->data()->isEmpty());
    const int lastPlotted = static_cast<int>((plot->graph(0)->data()->constEnd() - 1)->key);
    QCOMPARE(dashboard->lastIteration(), lastPlotted);
    auto* status = dashboard->findChild<QLabel*>(QStringLiteral("trainingStatus"));
    QCOMPARE(status->text(), QStringLiteral("Cancelled after %1 iterations.").arg(lastPlotted));
  }

  void startupFileOpensAndBadModelFileSaysWhy() {
    QTemporaryDir dir;
    MainWindow window;
    window.setInteractive(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
    window.openStartupFile(QStringLiteral(MOTIONLAB_TEST_DATA_DIR "/bvh/three_joints.bvh"));
    QVERIFY(loaded.wait(20000));
    QVERIFY(loaded.first().at(0).toBool());
    QCOMPARE(window.findChild<QTreeWidget*>()->topLevelItemCount(), 1);
    QVERIFY(window.windowTitle().startsWith(QStringLiteral("three_joints")));

    const QString fake = dir.filePath(QStringLiteral("notes.model"));
    QFile file(fake);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write("HIERARCHY\nROOT hips\n");
    file.close();
    QSignalSpy modelDone(&window, &MainWindow::modelLoadFinished);
    window.openFileInBackground(fake);
    QVERIFY(modelDone.count() == 1 || modelDone.wait(5000));
    QCOMPARE(modelDone.first().at(0).toBool(), false);
    QVERIFY2(window.lastError().contains(QStringLiteral("is not a MotionLab model")) &&
                 window.lastError().contains(QStringLiteral("'HIERARCHY'")),
             qPrintable(window.lastError()));
    QVERIFY(!window.lastError().contains(QStringLiteral("unknown file type")));
  }

  void startupModelFileOpensWithCmu35() {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("tiny.model"));
    {
      MainWindow trainer;
      QVERIFY(openCmu35(trainer));
      QVERIFY(trainToEnd(trainer, 2));
      QSignalSpy saved(&trainer, &MainWindow::modelSaveFinished);
      QVERIFY(trainer.saveModelTo(path));
      QVERIFY(saved.wait(10000));
    }
    MainWindow window;
    window.setInteractive(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QSignalSpy model(&window, &MainWindow::modelLoadFinished);
    window.openStartupFile(path);
    QVERIFY(model.wait(30000));
    QVERIFY2(model.first().at(0).toBool(), qPrintable(window.lastError()));
    QCOMPARE(window.findChild<QTreeWidget*>()->topLevelItemCount(), 1);  // CMU-35 with it
    QVERIFY(window.windowTitle().startsWith(QStringLiteral("tiny.model")));
  }

  // File > Export Motion writes the shown sequence (BVH from the ASF skeleton, CSV); a second
  // Open CMU-35 benchmark shows the open one instead of a copy.
  void exportMotionAndBenchmarkOnce() {
    QTemporaryDir dir;
    MainWindow window;
    QVERIFY(openCmu35(window));
    QCOMPARE(window.exportableMotion(), QStringLiteral("35_01"));
    const QString bvh = dir.filePath(QStringLiteral("walk.bvh"));
    window.exportMotion(bvh);
    const motionlab::Dataset back = motionlab::openDataset(bvh.toStdString());
    QCOMPARE(back.sequences.size(), std::size_t{1});
    QCOMPARE(back.sequences.front().frames.rows(), static_cast<Eigen::Index>(90));
    QCOMPARE(back.frameRate, 30.0);
    window.exportMotion(dir.filePath(QStringLiteral("walk.csv")));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("walk.csv"))));
    QVERIFY_THROWS_EXCEPTION(std::exception, window.exportMotion(dir.filePath("walk.txt")));

    auto* benchmark = [&]() -> QAction* {
      for (QAction* action : window.findChildren<QAction*>())
        if (action->text().contains(QStringLiteral("CMU-35"))) return action;
      return nullptr;
    }();
    QVERIFY(benchmark);
    benchmark->trigger();
    QTest::qWait(300);
    QCOMPARE(window.findChild<QTreeWidget*>()->topLevelItemCount(), 1);
    QCOMPARE(window.trainingDatasetIndex(), 0);
  }

  // Help > Demo tour: a panel whose steps open CMU-35, train a small VGPDS, then a CRBM.
  void demoTourWalksThrough() {
    MainWindow window;
    window.setInteractive(false);
    window.resize(1280, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
    auto* tour = window.findChild<QAction*>(QStringLiteral("demoTourAction"));
    QVERIFY(tour);
    tour->trigger();
    auto* panel = window.findChild<motionlab::DemoTourPanel*>(QStringLiteral("demoTour"));
    QVERIFY(panel && panel->isVisible());
    QCOMPARE(panel->currentStep(), 0);
    QVERIFY(loaded.wait(20000));
    QTRY_VERIFY(window.playback()->isPlaying());
    auto* next = panel->findChild<QPushButton*>(QStringLiteral("demoTourNext"));
    QSignalSpy gp(window.dashboard(), &TrainingDashboard::gpSnapshot);
    QTest::mouseClick(next, Qt::LeftButton);  // one joint
    QCOMPARE(window.channelPlot()->shownChannel() >= 0, true);
    QTest::mouseClick(next, Qt::LeftButton);  // VGPDS
    QVERIFY(window.dashboard()->isRunning());
    QCOMPARE(window.dashboard()->settings().family, ModelFamily::Vgpds);
    QVERIFY(gp.wait(20000));
    QTest::mouseClick(next, Qt::LeftButton);  // the latent space
    QSignalSpy crbm(window.dashboard(), &TrainingDashboard::crbmEpoch);
    QTest::mouseClick(next, Qt::LeftButton);  // CRBM: the VGPDS run is cancelled first
    QTRY_VERIFY_WITH_TIMEOUT(crbm.count() >= 1, 30000);
    QCOMPARE(window.dashboard()->settings().family, ModelFamily::Crbm);
    QSignalSpy finished(window.dashboard(), &TrainingDashboard::trainingFinished);
    window.dashboard()->cancel();
    QVERIFY(finished.wait(20000));
    QTest::mouseClick(next, Qt::LeftButton);
    QTest::mouseClick(next, Qt::LeftButton);
    QCOMPARE(panel->currentStep(), panel->stepCount() - 1);
    window.setUnsavedPrompt([](const QString&) { return MainWindow::UnsavedAnswer::Discard; });
  }

  void userGuideIsShipped() {
    MainWindow window;
    window.setInteractive(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto* guide = window.findChild<QAction*>(QStringLiteral("userGuideAction"));
    QVERIFY(guide);
    QCOMPARE(guide->shortcut(), QKeySequence(QKeySequence::HelpContents));
    guide->trigger();
    auto* browser = window.findChild<QTextBrowser*>(QStringLiteral("userGuideBrowser"));
    QVERIFY(browser);
    const QString text = browser->toPlainText();
    QVERIFY2(text.contains(QStringLiteral("What the plots show")) &&
                 text.contains(QStringLiteral("VGPDS")) && text.contains(QStringLiteral("Space")),
             qPrintable(text.left(200)));
  }
};

int main(int argc, char** argv) {
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  TestWindowBehaviour test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_window_behaviour.moc"
