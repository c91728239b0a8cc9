// Tier 3: the latent view on a real GL context (Xvfb + llvmpipe): pixel statistics of
// grabFramebuffer(), picking by a simulated click, and a drag that moves the camera.
#include <QApplication>
#include <QComboBox>
#include <QImage>
#include <QSignalSpy>
#include <QtTest>

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <Eigen/Core>
#include <cmath>

#include "widgets/latent_view.h"
#include "widgets/training_types.h"
#include "widgets/vtk_view_widget.h"

using motionlab::LatentView;
using motionlab::RowRange;
using motionlab::VtkViewWidget;

namespace {

// Two sequences of 30 frames in Q = 4: sequence 0 on a circle of radius 1 in dims (0, 1),
// sequence 1 on a circle of radius 0.4 in dims (0, 1) shifted along dim 3; dim 2 is flat.
void circles(Eigen::MatrixXd& means, Eigen::MatrixXd& variances) {
  means = Eigen::MatrixXd::Zero(60, 4);
  for (int f = 0; f < 30; ++f) {
    const double a = 2.0 * 3.14159265358979 * f / 30.0;
    means.row(f) << std::cos(a), std::sin(a), 0.0, 0.0;
    means.row(30 + f) << 0.4 * std::cos(a), 0.4 * std::sin(a), 0.0, 1.0;
  }
  variances = Eigen::MatrixXd::Constant(60, 4, 1e-4);
}

bool isBackground(QRgb p) {
  return std::abs(qRed(p) - qGreen(p)) < 12 && std::abs(qGreen(p) - qBlue(p)) < 12 && qRed(p) > 200;
}
bool isBlue(QRgb p) { return qBlue(p) > qRed(p) + 60 && qBlue(p) > 120; }   // sequence 0
bool isOrange(QRgb p) { return qRed(p) > qBlue(p) + 80 && qRed(p) > 180; }  // sequence 1
int luminance(QRgb p) { return (qRed(p) * 299 + qGreen(p) * 587 + qBlue(p) * 114) / 1000; }

int count(const QImage& image, const QRect& region, bool (*predicate)(QRgb)) {
  int hits = 0;
  const QRect r = region.intersected(image.rect());
  for (int y = r.top(); y <= r.bottom(); ++y)
    for (int x = r.left(); x <= r.right(); ++x)
      if (predicate(image.pixel(x, y))) ++hits;
  return hits;
}

QImage grab(VtkViewWidget& view) {
  return view.grabFramebuffer().convertToFormat(QImage::Format_ARGB32);
}

QPoint devicePoint(const LatentView& view, const QPointF& p) {
  const qreal r = view.devicePixelRatioF();
  return QPoint(qRound(p.x() * r), qRound(p.y() * r));
}

// The mean colour of the 3 x 3 pixels at the centre of a frame's disc.
QColor discColour(const QImage& image, const LatentView& view, int sequence, int frame) {
  const QPoint c = devicePoint(view, view.displayPosition(sequence, frame));
  int r = 0, g = 0, b = 0, n = 0;
  for (int y = c.y() - 1; y <= c.y() + 1; ++y)
    for (int x = c.x() - 1; x <= c.x() + 1; ++x)
      if (image.rect().contains(x, y)) {
        const QRgb p = image.pixel(x, y);
        r += qRed(p);
        g += qGreen(p);
        b += qBlue(p);
        ++n;
      }
  return n > 0 ? QColor(r / n, g / n, b / n) : QColor();
}

int colourDistance(const QColor& a, const QColor& b) {
  return std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) +
         std::abs(a.blue() - b.blue());
}

QString describe(const QColor& c) {
  return QString("(%1, %2, %3)").arg(c.red()).arg(c.green()).arg(c.blue());
}

}  // namespace

class TestLatentView : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void largestDimensionsOrderByWeight();
  void pointsAreDrawnWhereExpected();
  void clickPicksTheNearestPoint();
  void dragRotatesTheCamera();
  void dimensionsAndColouringChangeThePicture();
  void colouringByTimeRunsAlongEachSequence();
  void panelFollowsArdWeights();
  void captionWrapsToANarrowView();
};

void TestLatentView::initTestCase() {
  QVERIFY2(VtkViewWidget::isOpenGLAvailable(),
           "needs an OpenGL 3.2 context: run under xvfb-run with QT_QPA_PLATFORM=xcb");
}

void TestLatentView::largestDimensionsOrderByWeight() {
  Eigen::VectorXd w(5);
  w << 0.1, 3.0, 0.5, 2.0, 0.01;
  const std::array<int, 3> best = LatentView::largestDimensions(w);
  QCOMPARE(best[0], 1);
  QCOMPARE(best[1], 3);
  QCOMPARE(best[2], 2);
  Eigen::VectorXd two(2);
  two << 1.0, 2.0;
  const std::array<int, 3> few = LatentView::largestDimensions(two);
  QCOMPARE(few[0], 1);
  QCOMPARE(few[1], 0);
  QCOMPARE(few[2], 0);
}

void TestLatentView::pointsAreDrawnWhereExpected() {
  LatentView view;
  view.resize(400, 400);
  Eigen::MatrixXd means, variances;
  circles(means, variances);
  view.setLatent(means, variances, {{0, 30}, {30, 60}}, {"walk", "jog"});
  view.setDimensions({0, 1, 2});
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  const QImage image = grab(view);
  const int w = image.width(), h = image.height();
  QVERIFY2(count(image, image.rect(), [](QRgb p) { return luminance(p) < 20; }) < w * h / 50,
           "the view is black");
  // Corners: background.
  for (const QRect& corner : {QRect(w - 12, 0, 10, 10), QRect(w - 12, h - 12, 10, 10)})
    QCOMPARE(count(image, corner, isBackground), 100);
  // Each point of sequence 0 is a blue disc where the camera projects it; sequence 1 orange.
  for (int f = 0; f < 30; f += 5) {
    const QPoint p0 = devicePoint(view, view.displayPosition(0, f));
    const QPoint p1 = devicePoint(view, view.displayPosition(1, f));
    QVERIFY2(count(image, QRect(p0 - QPoint(3, 3), QSize(7, 7)), isBlue) > 5,
             qPrintable(QString("no blue point at %1,%2").arg(p0.x()).arg(p0.y())));
    QVERIFY2(count(image, QRect(p1 - QPoint(3, 3), QSize(7, 7)), isOrange) > 5,
             qPrintable(QString("no orange point at %1,%2").arg(p1.x()).arg(p1.y())));
  }
  // Looking down z, the outer circle spans most of the view and is centred.
  const QPointF right = view.displayPosition(0, 0), left = view.displayPosition(0, 15);
  QVERIFY(std::abs(0.5 * (right.x() + left.x()) - 200) < 20);
  QVERIFY(right.x() - left.x() > 200);
  // The centre of the circles holds no point.
  QCOMPARE(count(image, QRect(w / 2 - 10, h / 2 - 10, 20, 20), isBlue), 0);
}

void TestLatentView::clickPicksTheNearestPoint() {
  LatentView view;
  view.resize(400, 400);
  Eigen::MatrixXd means, variances;
  circles(means, variances);
  view.setLatent(means, variances, {{0, 30}, {30, 60}}, {"walk", "jog"});
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  grab(view);
  QSignalSpy picked(&view, &LatentView::pointPicked);
  const QPointF target = view.displayPosition(0, 7);
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, target.toPoint());
  QCOMPARE(picked.count(), 1);
  QCOMPARE(picked.first().at(0).toInt(), 0);
  QCOMPARE(picked.first().at(1).toInt(), 7);
  const QPointF inner = view.displayPosition(1, 22);
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, inner.toPoint());
  QCOMPARE(picked.count(), 2);
  QCOMPARE(picked.last().at(0).toInt(), 1);
  QCOMPARE(picked.last().at(1).toInt(), 22);
  // The picked frame is marked: a dark sphere where the point was.
  const QImage image = grab(view);
  const QPoint p = devicePoint(view, inner);
  QVERIFY(count(image, QRect(p - QPoint(2, 2), QSize(5, 5)),
                [](QRgb c) { return luminance(c) < 90; }) > 10);
  // A click on empty space picks nothing.
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, QPoint(200, 200));
  QCOMPARE(picked.count(), 2);
}

void TestLatentView::dragRotatesTheCamera() {
  LatentView view;
  view.resize(400, 400);
  Eigen::MatrixXd means, variances;
  circles(means, variances);
  view.setLatent(means, variances, {{0, 30}, {30, 60}}, {"walk", "jog"});
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  const QImage before = grab(view);
  double position[3];
  view.renderer()->GetActiveCamera()->GetPosition(position);
  const Eigen::Vector3d start(position[0], position[1], position[2]);
  QSignalSpy picked(&view, &LatentView::pointPicked);
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, QPoint(100, 300));
  for (int step = 1; step <= 10; ++step)
    QTest::mouseMove(&view, QPoint(100 + 10 * step, 300 - 6 * step));
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, QPoint(200, 240));
  view.renderer()->GetActiveCamera()->GetPosition(position);
  QVERIFY((Eigen::Vector3d(position[0], position[1], position[2]) - start).norm() > 0.1);
  QCOMPARE(picked.count(), 0);  // a drag is not a click
  const QImage after = grab(view);
  QVERIFY(after != before);
  QVERIFY(count(after, after.rect(), isBlue) > 50);
}

void TestLatentView::dimensionsAndColouringChangeThePicture() {
  LatentView view;
  view.resize(400, 400);
  Eigen::MatrixXd means, variances;
  circles(means, variances);
  view.setLatent(means, variances, {{0, 30}, {30, 60}}, {"walk", "walk"});
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  const QImage bySequence = grab(view);
  QVERIFY(count(bySequence, bySequence.rect(), isOrange) > 50);
  // By label both sequences are walks: all blue.
  view.setColouring(LatentView::Colouring::ByLabel);
  const QImage byLabel = grab(view);
  QCOMPARE(count(byLabel, byLabel.rect(), isOrange), 0);
  QVERIFY(count(byLabel, byLabel.rect(), isBlue) > count(bySequence, bySequence.rect(), isBlue));
  // Dims (2, 3, 0): x is the flat dim 2 and y is dim 3 (0 for sequence 0, 1 for sequence 1),
  // so the circles collapse onto two points one above the other.
  view.setDimensions({2, 3, 0});
  QCOMPARE(view.dimensions()[1], 3);
  const QImage flat = grab(view);
  QVERIFY(flat != byLabel);
  const QPointF a = view.displayPosition(0, 0), b = view.displayPosition(1, 0);
  QVERIFY(std::abs(a.x() - b.x()) < 3);   // same value in dim 2
  QVERIFY(std::abs(a.y() - b.y()) > 50);  // 0 vs 1 in dim 3
}

// By time the first and last frames of a sequence differ (dark purple vs yellow) and frames at
// the same time in two sequences agree; by sequence a whole sequence has one colour.
void TestLatentView::colouringByTimeRunsAlongEachSequence() {
  LatentView view;
  view.resize(400, 400);
  Eigen::MatrixXd means, variances;
  circles(means, variances);
  variances.setConstant(0.01);  // the largest discs: several pixels to sample
  view.setLatent(means, variances, {{0, 30}, {30, 60}}, {"walk", "jog"});
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  const QImage bySequence = grab(view);
  const QColor first = discColour(bySequence, view, 0, 0),
               last = discColour(bySequence, view, 0, 29);
  QVERIFY2(colourDistance(first, last) < 40, qPrintable(describe(first) + " vs " + describe(last)));
  QVERIFY2(isBlue(first.rgb()), qPrintable(describe(first)));

  view.setColouring(LatentView::Colouring::ByTime);
  QCOMPARE(view.pointColour(0, 0), LatentView::timeColour(0.0));
  QCOMPARE(view.pointColour(1, 29), LatentView::timeColour(1.0));
  const QImage byTime = grab(view);
  QVERIFY(byTime != bySequence);
  const QColor start = discColour(byTime, view, 0, 0), end = discColour(byTime, view, 0, 29);
  const QColor middle = discColour(byTime, view, 0, 15);
  QVERIFY2(colourDistance(start, end) > 200, qPrintable(describe(start) + " vs " + describe(end)));
  // Dark purple at the start, yellow at the end, in between (teal) half-way.
  QVERIFY2(start.blue() > start.green() + 30 && start.value() < 140, qPrintable(describe(start)));
  QVERIFY2(end.red() > 150 && end.green() > 150 && end.blue() < 110, qPrintable(describe(end)));
  QVERIFY2(colourDistance(middle, start) > 80 && colourDistance(middle, end) > 80,
           qPrintable(describe(middle)));
  // Time, not sequence: the inner circle's first and last frames match the outer one's.
  QVERIFY2(colourDistance(discColour(byTime, view, 1, 0), start) < 40,
           qPrintable(describe(discColour(byTime, view, 1, 0))));
  QVERIFY2(colourDistance(discColour(byTime, view, 1, 29), end) < 40,
           qPrintable(describe(discColour(byTime, view, 1, 29))));
  // The panel's colour box offers it.
  motionlab::LatentPanel panel;
  auto* box = panel.findChild<QComboBox*>("colouringCombo");
  QVERIFY(box);
  QCOMPARE(box->count(), 8);  // sequence, label, time, then the quantities
  box->setCurrentIndex(2);
  QCOMPARE(panel.view()->colouring(), LatentView::Colouring::ByTime);
  box->setCurrentIndex(0);
  QCOMPARE(panel.view()->colouring(), LatentView::Colouring::BySequence);
}

void TestLatentView::panelFollowsArdWeights() {
  motionlab::LatentPanel panel;
  panel.resize(500, 450);
  motionlab::GpSnapshot snapshot;
  circles(snapshot.means, snapshot.variances);
  snapshot.ardWeights.resize(4);
  snapshot.ardWeights << 0.2, 5.0, 1.0, 3.0;
  auto data = std::make_shared<motionlab::TrainingData>();
  data->ranges = {{0, 30}, {30, 60}};
  data->labels = {"walk", "jog"};
  snapshot.data = data;
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  panel.showSnapshot(snapshot);
  QCOMPARE(panel.view()->dimensions()[0], 1);
  QCOMPARE(panel.view()->dimensions()[1], 3);
  QCOMPARE(panel.view()->dimensions()[2], 2);
  QCOMPARE(panel.findChild<QComboBox*>("latentAxisx")->currentIndex(), 1);
  QCOMPARE(panel.view()->pointCount(), 60);
}

// The caption drawn in a narrow view (a split view on a small screen) breaks at spaces
// instead of running off the view's edge.
void TestLatentView::captionWrapsToANarrowView() {
  const QString caption =
      QStringLiteral("VGPDS Q 9 on cmu35\nx: latent 1   y: latent 2   z: latent 3   (2613 frames)");
  QCOMPARE(LatentView::wrapLines(caption, 80), caption);
  const QString wrapped = LatentView::wrapLines(caption, 27);
  QCOMPARE(wrapped,
           QStringLiteral("VGPDS Q 9 on cmu35\nx: latent 1   y: latent 2\nz: latent 3   (2613 "
                          "frames)"));
  for (const QString& line : wrapped.split('\n')) QVERIFY(line.size() <= 27);
  // A word longer than the width keeps a line of its own.
  QCOMPARE(LatentView::wrapLines(QStringLiteral("a verylongword b"), 5),
           QStringLiteral("a\nverylongword\nb"));
}

int main(int argc, char* argv[]) {
  VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  TestLatentView test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_latent_view.moc"
