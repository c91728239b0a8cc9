// Tier 2 (offscreen, no GL): the dataset browser's channel plot shows the channels of the
// sequence it is given, one graph each (or the picked one), and the frame line follows.
#include <qcustomplot.h>
#include <QApplication>
#include <QComboBox>
#include <QtTest>

#include <Eigen/Core>
#include <cmath>

#include "widgets/channel_plot.h"

using motionlab::ChannelPlot;

namespace {

// frames x channels, channel c a sine of its own amplitude and offset.
Eigen::MatrixXd waves(int frames, int channels, double offset) {
  Eigen::MatrixXd m(frames, channels);
  for (int f = 0; f < frames; ++f)
    for (int c = 0; c < channels; ++c) m(f, c) = offset + (c + 1) * std::sin(0.1 * f + c);
  return m;
}

// The graph's keys and values against column `channel` of `frames`.
bool graphShows(QCPGraph* graph, const Eigen::MatrixXd& frames, int channel) {
  if (graph->data()->size() != frames.rows()) return false;
  int f = 0;
  for (auto it = graph->data()->constBegin(); it != graph->data()->constEnd(); ++it, ++f)
    if (it->key != f || std::abs(it->value - frames(f, channel)) > 1e-12) return false;
  return true;
}

}  // namespace

class TestChannelPlot : public QObject {
  Q_OBJECT

 private slots:
  void showsEveryChannelOfTheSequence();
  void pickerShowsOneChannel();
  void frameLineFollowsThePlayback();
};

void TestChannelPlot::showsEveryChannelOfTheSequence() {
  ChannelPlot plot;
  QCOMPARE(plot.plot()->graphCount(), 0);
  QVERIFY(!plot.channelBox()->isEnabled());
  const Eigen::MatrixXd a = waves(50, 6, 0.0);
  plot.setSequence("a", a, {"x", "y", "z", "rx", "ry", "rz"});
  QCOMPARE(plot.plot()->graphCount(), 6);
  QCOMPARE(plot.channelBox()->count(), 7);  // "all channels" and each channel
  for (int c = 0; c < 6; ++c) QVERIFY(graphShows(plot.plot()->graph(c), a, c));
  QCOMPARE(plot.plot()->graph(3)->name(), QStringLiteral("rx"));
  // The axes hold all of it: 0..49 frames, the value range of every channel.
  QCOMPARE(plot.plot()->xAxis->range().lower, 0.0);
  QCOMPARE(plot.plot()->xAxis->range().upper, 49.0);
  QVERIFY(plot.plot()->yAxis->range().lower <= a.minCoeff());
  QVERIFY(plot.plot()->yAxis->range().upper >= a.maxCoeff());
  QVERIFY(plot.plot()->yAxis->range().upper < a.maxCoeff() + 0.1 * (a.maxCoeff() - a.minCoeff()));
  // Another sequence replaces the graphs.
  const Eigen::MatrixXd b = waves(20, 3, 100.0);
  plot.setSequence("b", b, {});
  QCOMPARE(plot.plot()->graphCount(), 3);
  QCOMPARE(plot.frameCount(), 20);
  for (int c = 0; c < 3; ++c) QVERIFY(graphShows(plot.plot()->graph(c), b, c));
  QCOMPARE(plot.plot()->graph(2)->name(), QStringLiteral("channel 3"));
  QVERIFY(plot.plot()->yAxis->range().lower > 90.0);
  plot.clear();
  QCOMPARE(plot.plot()->graphCount(), 0);
}

void TestChannelPlot::pickerShowsOneChannel() {
  ChannelPlot plot;
  const Eigen::MatrixXd a = waves(40, 4, 0.0);
  plot.setSequence("a", a, {"p", "q", "r", "s"});
  plot.channelBox()->setCurrentIndex(3);
  emit plot.channelBox()->activated(3);  // as a user's choice does
  QCOMPARE(plot.shownChannel(), 2);
  QCOMPARE(plot.plot()->graphCount(), 1);
  QVERIFY(graphShows(plot.plot()->graph(0), a, 2));
  QCOMPARE(plot.plot()->yAxis->label(), QStringLiteral("r"));
  // The range is that channel's alone (amplitude 3), not all channels' (4).
  QVERIFY(plot.plot()->yAxis->range().upper < 3.3);
  // The same channels in the next sequence: the choice stays.
  const Eigen::MatrixXd b = waves(25, 4, 1.0);
  plot.setSequence("b", b, {"p", "q", "r", "s"});
  QCOMPARE(plot.shownChannel(), 2);
  QVERIFY(graphShows(plot.plot()->graph(0), b, 2));
  plot.setShownChannel(-1);
  QCOMPARE(plot.plot()->graphCount(), 4);
  QCOMPARE(plot.channelBox()->currentIndex(), 0);
}

void TestChannelPlot::frameLineFollowsThePlayback() {
  ChannelPlot plot;
  plot.resize(400, 200);
  plot.show();
  QVERIFY(QTest::qWaitForWindowExposed(&plot));
  plot.setSequence("a", waves(30, 2, 0.0), {});
  QTest::qWait(50);  // the queued replot
  plot.setCurrentFrame(12);
  QCOMPARE(plot.currentFrame(), 12);
  QCOMPARE(plot.frameLinePosition(), 12.0);
  plot.setCurrentFrame(500);  // clamped to the last frame
  QCOMPARE(plot.frameLinePosition(), 29.0);
  // A shorter sequence pulls the line in.
  plot.setSequence("b", waves(10, 2, 0.0), {});
  QCOMPARE(plot.frameLinePosition(), 9.0);
  // The line is drawn: the pixel column at frame 5 is darker than the one beside it.
  plot.setCurrentFrame(5);
  plot.plot()->replot();
  const QImage image = plot.plot()->toPixmap().toImage();
  const int x = static_cast<int>(std::lround(plot.plot()->xAxis->coordToPixel(5.0)));
  const QRect inside = plot.plot()->axisRect()->rect();
  auto darkPixels = [&](int column) {
    int dark = 0;
    for (int y = inside.top() + 2; y < inside.bottom() - 2; ++y)
      if (qGray(image.pixel(column, y)) < 80) ++dark;
    return dark;
  };
  QVERIFY(darkPixels(x) > inside.height() / 4);
  QVERIFY(darkPixels(x) > 2 * darkPixels(x + 6));
}

int main(int argc, char* argv[]) {
  QApplication app(argc, argv);
  TestChannelPlot test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_channel_plot.moc"
