// The Video dock's panels, checked by pixel statistics on the bundled Missa clip resized to
// 32 x 32 (xvfb): the original panel shows the frame's grey levels; the observed panel has the
// mask colour exactly on the missing rows and the frame elsewhere; the NN panel is the k-NN
// prediction; the error heat map is the colour map's zero where the reconstruction equals the
// truth and its value elsewhere, with a scale bar from zero to the scale; a training frame has
// nothing masked. Playing the test frames at the clip's frame rate keeps up (frames shown
// against the clock; the largest event-loop stall is printed).
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTimer>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <ctime>

#include "io/video.h"
#include "widgets/playback_controls.h"
#include "widgets/video_dock.h"
#include "widgets/video_image.h"

using namespace motionlab;

namespace {

const QString kMissa = QStringLiteral(
    MOTIONLAB_VIDEO_DIR "/missa-shearlab/derived_missamericaseq_128f_128x128_u8.gray");

std::shared_ptr<const VideoClipData> missa(int side) {
  VideoReadOptions options;
  options.width = options.height = side;
  return makeVideoClipData(QStringLiteral("missa"), kMissa,
                           readVideo(kMissa.toStdString(), options));
}

// The panel as drawn on screen, and the colour at the centre of frame pixel (row, col).
struct Drawn {
  QImage image;
  QRect frame;  // where the frame is drawn in `image`
  int width = 0, height = 0;
  QColor at(int row, int col) const {
    const int x = frame.left() + static_cast<int>((col + 0.5) * frame.width() / width);
    const int y = frame.top() + static_cast<int>((row + 0.5) * frame.height() / height);
    return image.pixelColor(x, y);
  }
};

Drawn drawn(VideoFramePanel* panel, int width, int height) {
  Drawn d;
  d.image = panel->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const qreal ratio = d.image.devicePixelRatio();
  const QRect logical = panel->imageRect();
  d.frame =
      QRect(static_cast<int>(logical.left() * ratio), static_cast<int>(logical.top() * ratio),
            static_cast<int>(logical.width() * ratio), static_cast<int>(logical.height() * ratio));
  d.width = width, d.height = height;
  return d;
}

double threadCpuMilliseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return now.tv_sec * 1e3 + now.tv_nsec / 1e6;
}

int grey(double value) { return std::clamp(static_cast<int>(std::lround(value)), 0, 255); }

bool sameColour(const QColor& a, const QColor& b, int tolerance = 0) {
  return std::abs(a.red() - b.red()) <= tolerance && std::abs(a.green() - b.green()) <= tolerance &&
         std::abs(a.blue() - b.blue()) <= tolerance;
}

}  // namespace

class TestVideoDock : public QObject {
  Q_OBJECT

 private slots:
  void protocolAndNearestNeighbour();
  void testFramePanels();
  void errorHeatMap();
  void trainingFrame();
  void playingKeepsUp();
};

void TestVideoDock::protocolAndNearestNeighbour() {
  const auto clip = missa(32);
  QCOMPARE(clip->clip.width, 32);
  QCOMPARE(clip->clip.frames(), 128);
  QCOMPARE(clip->protocol.name, std::string("missa"));
  QCOMPARE(clip->trainingFrames() + clip->testFrames(), 128);
  // Missa: the top round(0.545 * 32) = 17 rows are missing on every test frame.
  QCOMPARE(std::count(clip->protocol.missing.begin(), clip->protocol.missing.end(), true),
           17L * 32);
  QCOMPARE(static_cast<int>(clip->nearest.size()), 5);
  for (const PixelErrors& e : clip->nearestErrors) QVERIFY(e.mae > 0 && e.mae < 255);
  const int best = clip->bestK();
  for (const PixelErrors& e : clip->nearestErrors)
    QVERIFY(clip->nearestErrors[static_cast<std::size_t>(best - 1)].mae <= e.mae);
  // The test frames' time stamps on a time line where the training frames are 1 apart: each
  // lies between its neighbours' stamps.
  Eigen::VectorXd times(clip->trainingFrames());
  for (int i = 0; i < times.size(); ++i) times(i) = i;
  const Eigen::VectorXd test = videoTestTimes(clip->protocol, times);
  for (int i = 0; i < test.size(); ++i) {
    const int frame = clip->protocol.test[static_cast<std::size_t>(i)];
    const auto after =
        std::lower_bound(clip->protocol.train.begin(), clip->protocol.train.end(), frame);
    if (after == clip->protocol.train.end()) {
      QVERIFY(test(i) > times(times.size() - 1));
    } else {
      const auto b = after - clip->protocol.train.begin();
      QVERIFY(test(i) < times(b));
      if (b > 0) QVERIFY(test(i) > times(b - 1));
    }
  }
}

void TestVideoDock::testFramePanels() {
  const auto clip = missa(32);
  VideoDock dock;
  dock.resize(1000, 320);
  dock.show();
  QVERIFY(QTest::qWaitForWindowExposed(&dock));
  dock.setClip(clip);
  QCOMPARE(dock.nearestK(), clip->bestK());
  const int test = 3;
  const int frame = clip->protocol.test[test];
  dock.showClipFrame(frame);
  QCOMPARE(dock.currentClipFrame(), frame);
  const Eigen::RowVectorXd truth = clip->clip.values.row(frame);

  const Drawn original = drawn(dock.panels()->panel(VideoPanels::Original), 32, 32);
  const Drawn observed = drawn(dock.panels()->panel(VideoPanels::Observed), 32, 32);
  QVERIFY(original.frame.width() >= 32);  // at least a screen pixel per frame pixel
  const QColor mask = videoMaskColour();
  int masked = 0, shown = 0;
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c) {
      const QColor o = original.at(r, c);
      QVERIFY2(sameColour(o, QColor(grey(truth(r * 32 + c)), grey(truth(r * 32 + c)),
                                    grey(truth(r * 32 + c)))),
               qPrintable(QStringLiteral("original pixel %1,%2").arg(r).arg(c)));
      const QColor v = observed.at(r, c);
      if (clip->protocol.missing[static_cast<std::size_t>(r) * 32 + c]) {
        QVERIFY2(sameColour(v, mask), qPrintable(QStringLiteral("masked %1,%2").arg(r).arg(c)));
        ++masked;
      } else {
        QVERIFY(sameColour(v, o));  // a present pixel is the frame's own
        ++shown;
      }
    }
  QCOMPARE(masked, 17 * 32);
  QCOMPARE(shown, 15 * 32);

  // The NN panel is the k-NN prediction of this test frame.
  const int k = 2;
  dock.setNearestK(k);
  const Drawn nearest = drawn(dock.panels()->panel(VideoPanels::Nearest), 32, 32);
  const Eigen::RowVectorXd predicted = clip->nearest[k - 1].row(test);
  for (int r = 0; r < 32; r += 3)
    for (int c = 0; c < 32; c += 3) {
      const int g = grey(predicted(r * 32 + c));
      // OpenCV rounds halves to even (k = 2 averages two frames): one grey level of slack.
      QVERIFY(sameColour(nearest.at(r, c), QColor(g, g, g), 1));
    }
  QVERIFY(dock.panels()->title(VideoPanels::Nearest).contains(QStringLiteral("k=2")));
  // Without a model the model panel says what to do, and the heat map shows NN's error.
  QVERIFY(dock.panels()->panel(VideoPanels::Vgpds)->image().isNull());
  QVERIFY(!dock.panels()->panel(VideoPanels::Vgpds)->placeholder().isEmpty());
  QVERIFY(!dock.panels()->panel(VideoPanels::Error)->image().isNull());
}

void TestVideoDock::errorHeatMap() {
  const auto clip = missa(32);
  VideoDock dock;
  dock.resize(1000, 320);
  dock.show();
  QVERIFY(QTest::qWaitForWindowExposed(&dock));
  dock.setClip(clip);
  QSignalSpy changed(&dock, &VideoDock::modelOutputChanged);

  // A reconstruction equal to the truth: the heat map is the colour map's zero everywhere.
  auto exact = std::make_shared<VideoModelOutput>();
  exact->label = QStringLiteral("exact");
  exact->testReconstructed = clip->testTruth();
  dock.setModelOutput(exact);
  QCOMPARE(changed.count(), 1);
  const int test = 5;
  dock.showClipFrame(clip->protocol.test[test]);
  const QColor zero = errorHeatMapColour(0, 1);
  QVERIFY(sameColour(zero, QColor(68, 1, 84), 2));  // viridis' dark purple end
  {
    const Drawn error = drawn(dock.panels()->panel(VideoPanels::Error), 32, 32);
    for (int r = 0; r < 32; ++r)
      for (int c = 0; c < 32; ++c) QVERIFY(sameColour(error.at(r, c), zero));
  }

  // 40 grey levels off on the missing pixels: their colour is the map's at 40 of a scale of 50,
  // the present ones stay at zero, and the scale bar runs from zero (bottom) to 50 (top).
  auto off = std::make_shared<VideoModelOutput>(*exact);
  for (Eigen::Index c = 0; c < off->testReconstructed.cols(); ++c)
    if (clip->protocol.missing[static_cast<std::size_t>(c)])
      off->testReconstructed.col(c).array() += 40.0;
  off->errors =
      missingPixelErrors(off->testReconstructed, clip->testTruth(), clip->protocol.missing);
  QCOMPARE(off->errors.mae, 40.0);
  dock.setModelOutput(off);
  QCOMPARE(dock.errorScale(), 50.0);
  const Eigen::RowVectorXd truth = clip->clip.values.row(clip->protocol.test[test]);
  const Drawn error = drawn(dock.panels()->panel(VideoPanels::Error), 32, 32);
  int atForty = 0;
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c) {
      const bool missing = clip->protocol.missing[static_cast<std::size_t>(r) * 32 + c];
      // Clipping at 255 makes a few bright pixels' error smaller than 40.
      const double expected = missing ? std::min(255.0, std::round(truth(r * 32 + c)) + 40) -
                                            std::round(truth(r * 32 + c))
                                      : 0.0;
      if (missing && expected == 40.0) ++atForty;
      QVERIFY2(sameColour(error.at(r, c), errorHeatMapColour(expected, 50.0), 3),
               qPrintable(QStringLiteral("error pixel %1,%2").arg(r).arg(c)));
    }
  QVERIFY(atForty > 17 * 32 / 2);
  QVERIFY(dock.summary().contains(QStringLiteral("model 40.00")));

  const QImage bar = dock.panels()->scaleBar()->grab().toImage();
  const qreal ratio = bar.devicePixelRatio();
  const int x = static_cast<int>(6 * ratio);
  const int text = dock.panels()->scaleBar()->fontMetrics().height();
  QVERIFY(sameColour(bar.pixelColor(x, static_cast<int>((text / 2 + 1) * ratio)),
                     errorHeatMapColour(50, 50), 12));
  QVERIFY(sameColour(bar.pixelColor(x, bar.height() - static_cast<int>((text / 2 + 2) * ratio)),
                     zero, 12));

  // NN's error instead: the same frame's heat map changes on the missing rows only.
  dock.setErrorOf(VideoDock::ErrorOf::Nearest);
  const Drawn nnError = drawn(dock.panels()->panel(VideoPanels::Error), 32, 32);
  QVERIFY(sameColour(nnError.at(31, 0), zero));  // a present pixel: NN copies it
  QVERIFY(dock.panels()->title(VideoPanels::Error).contains(QStringLiteral("NN")));
}

void TestVideoDock::trainingFrame() {
  const auto clip = missa(32);
  VideoDock dock;
  dock.resize(1000, 320);
  dock.show();
  QVERIFY(QTest::qWaitForWindowExposed(&dock));
  dock.setClip(clip);
  auto output = std::make_shared<VideoModelOutput>();
  output->label = QStringLiteral("decoded");
  output->trainingDecoded = Eigen::MatrixXd::Constant(clip->trainingFrames(), 32 * 32, 100.0);
  dock.setModelOutput(output);
  dock.showClipFrame(clip->protocol.train[2]);
  const Drawn observed = drawn(dock.panels()->panel(VideoPanels::Observed), 32, 32);
  const QColor mask = videoMaskColour();
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c) QVERIFY(!sameColour(observed.at(r, c), mask));
  // The model panel shows the training frame's decoded latent point; NN has nothing to fill.
  const Drawn model = drawn(dock.panels()->panel(VideoPanels::Vgpds), 32, 32);
  QVERIFY(sameColour(model.at(0, 0), QColor(100, 100, 100)));
  QVERIFY(sameColour(model.at(31, 31), QColor(100, 100, 100)));
  QVERIFY(dock.panels()->panel(VideoPanels::Nearest)->image().isNull());
  QVERIFY(!dock.hasReconstruction());
}

// The 128 x 128 clip, its 57 test frames played at its 25 frames per second through the
// playback controls, as the window plays them.
void TestVideoDock::playingKeepsUp() {
  const auto clip = missa(128);
  VideoDock dock;
  PlaybackControls controls;
  dock.resize(1000, 320);
  dock.show();
  controls.show();
  QVERIFY(QTest::qWaitForWindowExposed(&dock));
  dock.setClip(clip);
  int shown = 0;
  QObject::connect(&controls, &PlaybackControls::frameChanged, &dock, [&](int frame) {
    dock.showClipFrame(clip->protocol.test[static_cast<std::size_t>(frame)]);
    dock.repaint();  // drawn now, as a frame of playback must be
    ++shown;
  });
  const double fps = clip->clip.fps;
  QVERIFY(fps > 0);
  controls.setSequence(clip->testFrames(), fps);
  QElapsedTimer clock;
  qint64 last = 0, stall = 0;
  QTimer probe;
  probe.setInterval(5);
  QObject::connect(&probe, &QTimer::timeout, &dock, [&] {
    const qint64 now = clock.elapsed();
    stall = std::max(stall, now - last - 5);
    last = now;
  });
  clock.start();
  probe.start();
  controls.play();
  const int seconds = 2;
  const double cpuBefore = threadCpuMilliseconds();
  QTest::qWait(seconds * 1000);
  controls.pause();
  const double cpu = threadCpuMilliseconds() - cpuBefore;
  const double expected = seconds * fps;
  // What the GUI thread spends per frame shown (its own CPU time, so that a busy machine
  // does not decide the result) must fit in one frame period; the frames shown and the
  // largest stall depend on the machine's load and are printed.
  const double perFrame = cpu / std::max(1, shown);
  qInfo(
      "played %d frames of %.0f due at %.0f fps; GUI thread %.1f ms CPU per frame (period "
      "%.0f ms); largest event-loop stall %lld ms",
      shown, expected, fps, perFrame, 1000.0 / fps, static_cast<long long>(stall));
  QVERIFY(shown > 0);
  QVERIFY2(perFrame < 1000.0 / fps, qPrintable(QStringLiteral("%1 ms per frame").arg(perFrame)));
}

QTEST_MAIN(TestVideoDock)
#include "test_video_dock.moc"
