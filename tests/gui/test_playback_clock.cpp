// Playback keeps the data's time (offscreen, no GL): a 120 fps motion played at 1x for about
// a second advances about 120 frames, frames being dropped (the timer ticks at most ~60 times
// a second), and a stalled event loop (a slow draw) is caught up by a jump, not by playing
// slower. Asserted against the elapsed time each frame was shown at (within one tick), never
// against how fast this machine is.
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QThread>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <vector>

#include "widgets/playback_controls.h"

using motionlab::PlaybackControls;

namespace {

constexpr double kRate = 120.0;  // frames per second of the motion

// Each frame shown and when (seconds since play()).
struct Shown {
  int frame;
  double seconds;
};

}  // namespace

class TestPlaybackClock : public QObject {
  Q_OBJECT

 private slots:
  void followsTheClockAndDropsFrames() {
    PlaybackControls controls;
    controls.setSequence(1200, kRate);  // 10 s: never reaches the end here
    controls.setLoop(false);
    controls.setSpeed(1.0);
    QCOMPARE(controls.speed(), 1.0);
    std::vector<Shown> shown;
    QElapsedTimer clock;
    connect(&controls, &PlaybackControls::frameChanged, this, [&](int frame) {
      shown.push_back({frame, clock.nsecsElapsed() * 1e-9});
    });
    clock.start();
    controls.play();
    QVERIFY(controls.isPlaying());
    QTest::qWait(1000);
    const double elapsed = clock.nsecsElapsed() * 1e-9;
    const int last = controls.currentFrame();
    controls.pause();
    QVERIFY2(shown.size() >= 5, qPrintable(QStringLiteral("%1 frames shown").arg(shown.size())));

    // Never ahead of the clock; behind it by at most the time since the tick that showed it.
    double longestGap = shown.front().seconds;
    for (std::size_t i = 0; i < shown.size(); ++i) {
      QVERIFY2(
          shown[i].frame <= std::ceil(shown[i].seconds * kRate) + 1,
          qPrintable(
              QStringLiteral("frame %1 shown at %2 s").arg(shown[i].frame).arg(shown[i].seconds)));
      if (i > 0) longestGap = std::max(longestGap, shown[i].seconds - shown[i - 1].seconds);
    }
    // About 120 frames in about a second: the tolerance is one tick (the longest gap seen).
    const double tolerance = (longestGap + elapsed - shown.back().seconds) * kRate + 2.0;
    QVERIFY2(std::abs(last - elapsed * kRate) <= tolerance,
             qPrintable(QStringLiteral("frame %1 after %2 s (expected %3 +- %4)")
                            .arg(last)
                            .arg(elapsed)
                            .arg(elapsed * kRate)
                            .arg(tolerance)));
    QVERIFY2(last >= 100,
             qPrintable(QStringLiteral("only %1 frames in %2 s").arg(last).arg(elapsed)));
    // Dropped frames: the timer runs at most ~60 Hz, so 120 fps shows about every other one.
    QVERIFY2(
        static_cast<double>(last) / static_cast<double>(shown.size()) > 1.5,
        qPrintable(QStringLiteral("%1 frames advanced in %2 ticks").arg(last).arg(shown.size())));
  }

  // A draw that holds the event loop for 300 ms: the next tick jumps to the clock's frame.
  void aStallIsCaughtUpByAJump() {
    PlaybackControls controls;
    controls.setSequence(1200, kRate);
    controls.setLoop(false);
    std::vector<Shown> shown;
    QElapsedTimer clock;
    connect(&controls, &PlaybackControls::frameChanged, this, [&](int frame) {
      shown.push_back({frame, clock.nsecsElapsed() * 1e-9});
    });
    clock.start();
    controls.play();
    QTest::qWait(200);
    QVERIFY(!shown.empty());
    const std::size_t before = shown.size();
    const double stallStart = clock.nsecsElapsed() * 1e-9;
    QThread::msleep(300);  // the GUI thread is busy: no tick can run
    QTRY_VERIFY(shown.size() > before);
    const Shown after = shown[before];
    const int jump = after.frame - shown[before - 1].frame;
    QVERIFY2(jump >= static_cast<int>(0.3 * kRate) - 2,
             qPrintable(QStringLiteral("jumped %1 frames over a 300 ms stall").arg(jump)));
    QVERIFY(after.seconds >= stallStart + 0.3);
    QVERIFY2(std::abs(after.frame - after.seconds * kRate) <= 0.05 * kRate,
             qPrintable(QStringLiteral("frame %1 at %2 s").arg(after.frame).arg(after.seconds)));
    controls.pause();
  }

  // At 0.25x (30 frames a second, slower than the timer) it follows the slower clock and
  // shows every frame.
  void speedScalesTheClock() {
    PlaybackControls controls;
    controls.setSequence(1200, kRate);
    controls.setLoop(false);
    controls.setSpeed(0.25);
    std::vector<Shown> shown;
    QElapsedTimer clock;
    connect(&controls, &PlaybackControls::frameChanged, this, [&](int frame) {
      shown.push_back({frame, clock.nsecsElapsed() * 1e-9});
    });
    clock.start();
    controls.play();
    QTest::qWait(400);
    controls.pause();
    QVERIFY(!shown.empty());
    for (const Shown& s : shown) QVERIFY(s.frame <= std::ceil(s.seconds * kRate * 0.25) + 1);
    // 30 frames per second is slower than the timer: each tick shows the next frame, or none.
    for (std::size_t i = 1; i < shown.size(); ++i)
      QVERIFY2(shown[i].frame - shown[i - 1].frame <= 2 ||
                   shown[i].seconds - shown[i - 1].seconds > 0.05,
               "skipped frames at 0.25x without a stall");
  }
};

QTEST_MAIN(TestPlaybackClock)
#include "test_playback_clock.moc"
