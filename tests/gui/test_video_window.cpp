// The window's video side end to end (xvfb), on the bundled Missa clip at 32 x 32: opening it
// gives a data set of its training and test frames with the Video dock shown and the
// dashboard's video defaults; a VGPDS trained from the dashboard decodes the training frames
// live and, when it ends, reconstructs the test frames' missing pixels better than filling them
// with the training frames' mean; picking a latent point shows its frame decoded in the dock,
// the playback shows the test frames masked; the panels export as PNG and the reconstruction
// as MP4 (read back: the clip's frames, close to what was shown); a new video sampled from the
// model opens as a data set, plays and exports; playing while a model trains
// keeps up; a bad file says why. With MOTIONLAB_VIDEO_SCREENSHOT=FILE the window (1366 x 768)
// is saved there (scripts/screenshots.sh), with MOTIONLAB_VIDEO_SAMPLE_SCREENSHOT=FILE the
// window showing a sampled video.
#include <QDockWidget>
#include <QElapsedTimer>
#include <QPainter>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTimer>
#include <QTreeWidget>
#include <QtTest>
#include <cmath>
#include <ctime>

#include "app/gui/main_window.h"
#include "app/gui/video_controller.h"
#include "io/video.h"
#include "widgets/latent_view.h"
#include "widgets/playback_controls.h"
#include "widgets/training_dashboard.h"
#include "widgets/video_dock.h"
#include "widgets/video_image.h"
#include "widgets/vtk_view_widget.h"

using namespace motionlab;

namespace {

const QString kMissa = QStringLiteral(
    MOTIONLAB_VIDEO_DIR "/missa-shearlab/derived_missamericaseq_128f_128x128_u8.gray");

bool trainAndReconstruct(MainWindow& window, int iterations) {
  TrainingDashboard* dashboard = window.dashboard();
  TrainingSettings settings = dashboard->settings();
  settings.iterations = iterations;
  settings.fixedBetaIterations = std::min(10, iterations);
  dashboard->setSettings(settings);
  QSignalSpy finished(dashboard, &TrainingDashboard::trainingFinished);
  QSignalSpy ready(window.video(), &VideoController::modelOutputReady);
  dashboard->start();
  if (!finished.wait(60000) || !finished.first().at(1).toString().isEmpty()) return false;
  // The final snapshot's job reconstructs the test frames (the live ones only decode).
  VideoDock* dock = window.video()->dock();
  for (int i = 0; i < 200 && !dock->hasReconstruction(); ++i) ready.wait(300);
  return dock->hasReconstruction();
}

double threadCpuMilliseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return now.tv_sec * 1e3 + now.tv_nsec / 1e6;
}

QImage grabWindow(MainWindow& window) {
  QImage image = window.grab().toImage().convertToFormat(QImage::Format_RGB32);
  QPainter painter(&image);
  for (VtkViewWidget* view : window.findChildren<VtkViewWidget*>()) {
    if (!view->isVisible()) continue;
    painter.drawImage(QRect(view->mapTo(&window, QPoint(0, 0)), view->size()),
                      view->grabFramebuffer());
  }
  return image;
}

}  // namespace

class TestVideoWindow : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
    QCoreApplication::setApplicationName(QStringLiteral("test_video_window"));
    QSettings().clear();  // no dock layout from an earlier run
  }
  void endToEnd();
  void badFile();
};

void TestVideoWindow::endToEnd() {
  MainWindow window;
  window.setInteractive(false);
  window.resize(1366, 768);
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QVERIFY(MainWindow::isModelFile(kMissa) == false);
  QVERIFY(VideoController::isVideoPath(kMissa));
  QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
  window.video()->open(kMissa, 32, 32);
  QVERIFY(loaded.wait(20000));
  QVERIFY(loaded.first().at(0).toBool());

  VideoDock* dock = window.video()->dock();
  const auto clip = dock->clip();
  QVERIFY(clip);
  QVERIFY(window.video()->dockWidget()->isVisible());
  QCOMPARE(clip->clip.width, 32);
  QVERIFY(window.video()->clipOf(window.trainingDatasetIndex()) == clip);
  // The browser shows the training frames first; the dashboard has the video defaults.
  QCOMPARE(window.currentSequenceIndex(), 0);
  QCOMPARE(dock->currentClipFrame(), clip->protocol.train[0]);
  const TrainingSettings defaults = window.dashboard()->settings();
  QCOMPARE(defaults.family, ModelFamily::Vgpds);
  QCOMPARE(defaults.latentDim, 6);
  QCOMPARE(defaults.timeKernel, std::string("matern32"));  // Missa's protocol
  QVERIFY(defaults.iterations <= 100);

  // Train, and playing the test frames meanwhile keeps up.
  const int dataset = window.trainingDatasetIndex();
  window.selectFrame(dataset, 1, 0);
  QCOMPARE(dock->currentClipFrame(), clip->protocol.test[0]);
  QElapsedTimer clock;
  qint64 last = 0, stall = 0;
  int shown = 0;
  QTimer probe;
  probe.setInterval(5);
  connect(&probe, &QTimer::timeout, this, [&] {
    const qint64 now = clock.elapsed();
    stall = std::max(stall, now - last - 5);
    last = now;
  });
  const auto counter = connect(dock, &VideoDock::frameShown, this, [&] { ++shown; });
  clock.start();
  probe.start();
  window.playback()->setLoop(true);
  window.playback()->play();
  const double cpuBefore = threadCpuMilliseconds();
  QVERIFY(trainAndReconstruct(window, 40));
  const double cpu = threadCpuMilliseconds() - cpuBefore;
  window.playback()->pause();
  probe.stop();
  disconnect(counter);
  const double seconds = clock.elapsed() / 1000.0;
  // The GUI thread's own CPU time per frame shown (everything it did meanwhile included: the
  // dashboard's plots, the latent view, the dock) fits in a frame period; the frames shown
  // and the largest stall depend on the machine's load (and llvmpipe's threads) and are printed.
  const double perFrame = cpu / std::max(1, shown);
  qInfo(
      "while training: %d frames shown in %.1f s at %.0f fps; GUI thread %.1f ms CPU per "
      "frame; largest event-loop stall %lld ms",
      shown, seconds, clip->clip.fps, perFrame, static_cast<long long>(stall));
  QVERIFY(shown > 0);
  QVERIFY(perFrame < 1000.0 / clip->clip.fps);

  // The reconstruction beats filling the missing pixels with the training frames' mean.
  const auto output = dock->modelOutput();
  QVERIFY(output);
  QCOMPARE(output->testReconstructed.rows(), static_cast<Eigen::Index>(clip->testFrames()));
  QCOMPARE(output->trainingDecoded.rows(), static_cast<Eigen::Index>(clip->trainingFrames()));
  Eigen::MatrixXd train(clip->trainingFrames(), clip->clip.values.cols());
  for (int i = 0; i < clip->trainingFrames(); ++i)
    train.row(i) = clip->clip.values.row(clip->protocol.train[static_cast<std::size_t>(i)]);
  const Eigen::MatrixXd meanFill = train.colwise().mean().replicate(clip->testFrames(), 1);
  const PixelErrors mean = missingPixelErrors(meanFill, clip->testTruth(), clip->protocol.missing);
  qInfo("missing-pixel MAE: VGPDS %.2f, best k-NN %.2f (k=%d), training mean %.2f",
        output->errors.mae, clip->nearestErrors[clip->bestK() - 1].mae, clip->bestK(), mean.mae);
  QVERIFY(output->errors.mae < mean.mae);
  QVERIFY(output->label.contains(QStringLiteral("VGPDS")));

  // A latent point picked shows its training frame, decoded, in the dock.
  emit window.latentPanel()->view()->pointPicked(0, 5);
  QCOMPARE(window.currentSequenceIndex(), 0);
  QCOMPARE(dock->currentClipFrame(), clip->protocol.train[5]);
  QVERIFY(!dock->panels()->panel(VideoPanels::Vgpds)->image().isNull());
  // The playback's test frames: masked, reconstructed by the model.
  window.selectFrame(dataset, 1, 4);
  QCOMPARE(dock->currentClipFrame(), clip->protocol.test[4]);
  const QImage observed = dock->panels()->panel(VideoPanels::Observed)->image();
  QCOMPARE(observed.pixelColor(0, 0), videoMaskColour());
  QVERIFY(!dock->panels()->panel(VideoPanels::Vgpds)->image().isNull());

  if (const QByteArray path = qgetenv("MOTIONLAB_VIDEO_SCREENSHOT"); !path.isEmpty()) {
    QTest::qWait(300);
    QVERIFY(grabWindow(window).save(QString::fromLocal8Bit(path), "PNG"));
  }

  // Exports: the panels as PNG, the reconstruction as MP4.
  QTemporaryDir dir;
  const QString png = dir.filePath(QStringLiteral("panels.png"));
  QVERIFY(dock->exportPanelsPng(png));
  const QImage panels(png);
  QCOMPARE(panels.size(), dock->panels()->grab().size());
  QVERIFY(!dock->exportPanelsPng(dir.filePath(QStringLiteral("missing/folder/p.png"))));
  const QString mp4 = dir.filePath(QStringLiteral("reconstruction.mp4"));
  QSignalSpy exported(window.video(), &VideoController::exportFinished);
  QVERIFY(window.video()->exportReconstruction(mp4));
  QVERIFY(exported.wait(20000));
  QVERIFY2(exported.first().at(1).toString().isEmpty(),
           qPrintable(exported.first().at(1).toString()));
  const VideoFrames back = readVideo(mp4.toStdString());
  QCOMPARE(back.frames(), clip->clip.frames());
  QCOMPARE(back.width, 32);
  const VideoFrames written = dock->reconstructedClip();
  const double mae = (back.values - written.values).cwiseAbs().mean();
  qInfo("MP4 read back: mean |difference| %.2f grey levels (lossy MPEG-4)", mae);
  QVERIFY(mae < 12.0);

  // A new video drawn from the model (the dock's Sample button): it opens as a data set of
  // its own, plays, looks like the clip (its grey levels) without being one still frame, and
  // exports as MP4.
  QPushButton* sample = dock->findChild<QPushButton*>(QStringLiteral("sampleVideoButton"));
  QVERIFY(sample);
  QVERIFY(sample->isEnabled());
  const int datasets = window.datasetCount();
  QSignalSpy sampled(window.video(), &VideoController::sampleFinished);
  sample->click();
  QVERIFY(sampled.wait(30000));
  QVERIFY2(sampled.first().at(0).toString().isEmpty(),
           qPrintable(sampled.first().at(0).toString()));
  QCOMPARE(window.datasetCount(), datasets + 1);
  const auto drawn = dock->clip();
  QVERIFY(drawn && drawn->isSample());
  QCOMPARE(drawn->clip.frames(), dock->sampleFrameCount());
  QCOMPARE(drawn->clip.width, 32);
  QVERIFY(window.playback()->isPlaying());
  window.playback()->pause();
  QCOMPARE(dock->panels()->title(VideoPanels::Original), QStringLiteral("Sampled"));
  QVERIFY(!dock->panels()->panel(VideoPanels::Original)->image().isNull());
  const double trainMean = train.mean(), sampleMean = drawn->clip.values.mean();
  const double change =
      (drawn->clip.values.bottomRows(1) - drawn->clip.values.topRows(1)).cwiseAbs().mean();
  const double spread =
      std::sqrt((drawn->clip.values.rowwise() - drawn->clip.values.colwise().mean()).squaredNorm() /
                drawn->clip.values.size());
  qInfo(
      "sampled %d frames: mean grey level %.1f (training %.1f), first-to-last mean |change| "
      "%.2f, spread over time %.2f grey levels",
      drawn->clip.frames(), sampleMean, trainMean, change, spread);
  if (const QByteArray path = qgetenv("MOTIONLAB_VIDEO_SAMPLE_SCREENSHOT"); !path.isEmpty()) {
    window.selectFrame(window.currentDatasetIndex(), 0, 40);
    QTest::qWait(300);
    QVERIFY(grabWindow(window).save(QString::fromLocal8Bit(path), "PNG"));
  }
  QVERIFY(std::abs(sampleMean - trainMean) < 25.0);
  QVERIFY(change > 0.5);
  QVERIFY(dock->hasReconstruction());
  const QString sampleMp4 = dir.filePath(QStringLiteral("sample.mp4"));
  QSignalSpy sampleExported(window.video(), &VideoController::exportFinished);
  QVERIFY(window.video()->exportReconstruction(sampleMp4));
  QVERIFY(sampleExported.wait(20000));
  QCOMPARE(readVideo(sampleMp4.toStdString()).frames(), drawn->clip.frames());
  // Again from the sample's own dock: a new seed, a different video.
  QVERIFY(sample->isEnabled());
  sampled.clear();
  sample->click();
  QVERIFY(sampled.wait(30000));
  QCOMPARE(window.datasetCount(), datasets + 2);
  QVERIFY(dock->clip()->name != drawn->name);
  QVERIFY((dock->clip()->clip.values - drawn->clip.values).cwiseAbs().mean() > 0.1);
}

void TestVideoWindow::badFile() {
  MainWindow window;
  window.setInteractive(false);
  QTemporaryDir dir;
  const QString bad = dir.filePath(QStringLiteral("broken.avi"));
  {
    QFile file(bad);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write("this is not a video");
  }
  QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
  window.openFileInBackground(bad);  // what File > Open does with a video file
  QVERIFY(loaded.wait(20000));
  QCOMPARE(loaded.first().at(0).toBool(), false);
  QVERIFY2(window.lastError().contains(QStringLiteral("broken.avi")),
           qPrintable(window.lastError()));
  QVERIFY(!window.video()->dock()->clip());
}

QTEST_MAIN(TestVideoWindow)
#include "test_video_window.moc"
