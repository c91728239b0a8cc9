// Tier 3: the VTK-in-Qt adapter and the skeleton view on a real GL context (Xvfb + llvmpipe).
// Assertions are pixel statistics of grabFramebuffer(), not golden images.
#include <QApplication>
#include <QImage>
#include <QWheelEvent>
#include <QtTest>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

#include "core/motion/skeleton.h"
#include "widgets/skeleton_view.h"
#include "widgets/vtk_view_widget.h"

using motionlab::BoneSegments;
using motionlab::SkeletonView;
using motionlab::VtkViewWidget;

namespace {

bool isRed(QRgb p) { return qRed(p) > 80 && qGreen(p) < 40 && qBlue(p) < 40; }
bool isWhite(QRgb p) { return qRed(p) >= 250 && qGreen(p) >= 250 && qBlue(p) >= 250; }
int luminance(QRgb p) { return (qRed(p) * 299 + qGreen(p) * 587 + qBlue(p) * 114) / 1000; }
// The skeleton's blue bones and orange joints; background and grid are near-grey.
bool isSkeletonColour(QRgb p) { return std::abs(qBlue(p) - qRed(p)) > 40; }

double fraction(const QImage& image, const QRect& region, bool (*predicate)(QRgb)) {
  int hits = 0;
  for (int y = region.top(); y <= region.bottom(); ++y)
    for (int x = region.left(); x <= region.right(); ++x)
      if (predicate(image.pixel(x, y))) ++hits;
  return static_cast<double>(hits) / (region.width() * region.height());
}

QImage grab(VtkViewWidget& view) {
  return view.grabFramebuffer().convertToFormat(QImage::Format_ARGB32);
}

// A unit red sphere at the origin, seen from 5 units away on +Z, on white.
void buildSphereScene(VtkViewWidget& view) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(1.0);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1.0, 0.0, 0.0);
  vtkRenderer* renderer = view.renderer();
  renderer->AddActor(actor);
  renderer->SetBackground(1.0, 1.0, 1.0);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(0.0, 0.0, 5.0);
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCameraClippingRange();
}

Eigen::Vector3d cameraPosition(VtkViewWidget& view) {
  Eigen::Vector3d position;
  view.renderer()->GetActiveCamera()->GetPosition(position.data());
  return position;
}

// A stick figure 1.7 units tall, Y up, arms hanging: taller than wide from any side.
BoneSegments stickFigure() {
  const Eigen::Vector3d pelvis(0, 1.0, 0), chest(0, 1.45, 0), head(0, 1.7, 0);
  const Eigen::Vector3d leftHip(0.12, 0.95, 0), rightHip(-0.12, 0.95, 0);
  const Eigen::Vector3d leftKnee(0.13, 0.5, 0.03), rightKnee(-0.13, 0.5, 0.03);
  const Eigen::Vector3d leftFoot(0.14, 0.0, 0), rightFoot(-0.14, 0.0, 0);
  const Eigen::Vector3d leftShoulder(0.2, 1.42, 0), rightShoulder(-0.2, 1.42, 0);
  const Eigen::Vector3d leftHand(0.25, 0.85, 0.05), rightHand(-0.25, 0.85, 0.05);
  return {{pelvis, chest},          {chest, head},          {pelvis, leftHip},
          {leftHip, leftKnee},      {leftKnee, leftFoot},   {pelvis, rightHip},
          {rightHip, rightKnee},    {rightKnee, rightFoot}, {chest, leftShoulder},
          {leftShoulder, leftHand}, {chest, rightShoulder}, {rightShoulder, rightHand}};
}

}  // namespace

class TestVtkView : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void rendersRedSphereOnWhite();
  void dragRotatesCamera();
  void wheelZoomsIn();
  void asfSegmentsFollowBoneTree();
  void skeletonViewShowsSkeletonInCentre();
};

void TestVtkView::initTestCase() {
  // Fail, not skip: without GL this tier tests nothing (and Qt 6.4 would crash on show).
  QVERIFY2(VtkViewWidget::isOpenGLAvailable(),
           "needs an OpenGL 3.2 context: run under xvfb-run with QT_QPA_PLATFORM=xcb");
}

void TestVtkView::rendersRedSphereOnWhite() {
  VtkViewWidget view;
  view.resize(400, 300);
  buildSphereScene(view);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  const QImage image = grab(view);
  const qreal ratio = view.devicePixelRatioF();
  QCOMPARE(image.width(), qRound(400 * ratio));
  QCOMPARE(image.height(), qRound(300 * ratio));

  const QRect all = image.rect();
  const int w = image.width(), h = image.height();
  QVERIFY2(fraction(image, all, [](QRgb p) { return luminance(p) < 20; }) < 0.05,
           "the view is black");
  QCOMPARE(fraction(image, all, [](QRgb p) { return qAlpha(p) == 255; }), 1.0);
  // The sphere's image has a radius of about 0.37 of the height: the centre is all red.
  const QRect centre(w / 2 - 20, h / 2 - 20, 40, 40);
  QVERIFY2(fraction(image, centre, isRed) > 0.95, "no red sphere at the centre");
  const double red = fraction(image, all, isRed);
  QVERIFY2(red > 0.2 && red < 0.5, qPrintable(QString("red fraction %1").arg(red)));
  for (const QRect& corner : {QRect(0, 0, 10, 10), QRect(w - 10, 0, 10, 10),
                              QRect(0, h - 10, 10, 10), QRect(w - 10, h - 10, 10, 10)})
    QCOMPARE(fraction(image, corner, isWhite), 1.0);
}

void TestVtkView::dragRotatesCamera() {
  VtkViewWidget view;
  view.resize(400, 300);
  buildSphereScene(view);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  grab(view);  // the first frame, as a user would see it before dragging
  const Eigen::Vector3d before = cameraPosition(view);

  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, QPoint(200, 150));
  for (int step = 1; step <= 10; ++step)
    QTest::mouseMove(&view, QPoint(200 + 8 * step, 150 + 2 * step));
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, QPoint(280, 170));

  const Eigen::Vector3d after = cameraPosition(view);
  QVERIFY2((after - before).norm() > 0.1, "the drag did not move the camera");
  // Trackball rotation: the camera orbits the focal point at the same distance.
  QVERIFY(std::abs(after.norm() - before.norm()) < 1e-6 * before.norm());
  const QImage image = grab(view);
  const QRect centre(image.width() / 2 - 20, image.height() / 2 - 20, 40, 40);
  QVERIFY(fraction(image, centre, isRed) > 0.95);
}

void TestVtkView::wheelZoomsIn() {
  VtkViewWidget view;
  view.resize(400, 300);
  buildSphereScene(view);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  const QImage before = grab(view);
  const double distanceBefore = cameraPosition(view).norm();

  const QPointF at(200, 150);
  QWheelEvent wheel(at, view.mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton,
                    Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&view, &wheel);

  QVERIFY(cameraPosition(view).norm() < distanceBefore);
  const QImage after = grab(view);
  QVERIFY(fraction(after, after.rect(), isRed) > fraction(before, before.rect(), isRed));
}

void TestVtkView::asfSegmentsFollowBoneTree() {
  // Root, a bone 2 up, and a bone 1 along +X that can turn about Z.
  motionlab::AsfSkeleton skeleton;
  motionlab::AsfBone up;
  up.id = 1;
  up.name = "up";
  up.direction = Eigen::Vector3d::UnitY();
  up.length = 2.0;
  up.children = {1};
  motionlab::AsfBone side;
  side.id = 2;
  side.name = "side";
  side.direction = Eigen::Vector3d::UnitX();
  side.length = 1.0;
  side.dofs = {motionlab::Dof::Rz};
  side.limits = {{-180.0, 180.0}};
  side.parent = 0;
  skeleton.bones = {up, side};
  skeleton.rootChildren = {0};

  Eigen::VectorXd frame = Eigen::VectorXd::Zero(skeleton.channelCount());
  frame[0] = 3.0;  // root tx
  BoneSegments segments = motionlab::skeletonSegments(skeleton, frame);
  QCOMPARE(segments.size(), std::size_t{2});
  QVERIFY(segments[0].first.isApprox(Eigen::Vector3d(3, 0, 0)));
  QVERIFY(segments[0].second.isApprox(Eigen::Vector3d(3, 2, 0)));
  QVERIFY(segments[1].first.isApprox(Eigen::Vector3d(3, 2, 0)));
  QVERIFY(segments[1].second.isApprox(Eigen::Vector3d(4, 2, 0)));

  frame[skeleton.firstChannelOfBone(1)] = 180.0;  // turn "side" to point along -X
  segments = motionlab::skeletonSegments(skeleton, frame);
  QVERIFY((segments[1].second - Eigen::Vector3d(2, 2, 0)).norm() < 1e-9);

  QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                           motionlab::skeletonSegments(skeleton, Eigen::VectorXd::Zero(3)));
}

void TestVtkView::skeletonViewShowsSkeletonInCentre() {
  SkeletonView view;
  view.resize(400, 400);
  view.setSegments(stickFigure());
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  const QImage image = grab(view);
  const int w = image.width(), h = image.height();

  QCOMPARE(fraction(image, image.rect(), [](QRgb p) { return qAlpha(p) == 255; }), 1.0);
  // A light background, not black, at all four corners.
  for (const QPoint& corner :
       {QPoint(2, 2), QPoint(w - 3, 2), QPoint(2, h - 3), QPoint(w - 3, h - 3)})
    QVERIFY2(luminance(image.pixel(corner)) > 180,
             qPrintable(QString("dark corner, luminance %1").arg(luminance(image.pixel(corner)))));

  QRect box;
  int hits = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (isSkeletonColour(image.pixel(x, y))) {
        box |= QRect(x, y, 1, 1);
        ++hits;
      }
  QVERIFY2(hits > w * h / 100, qPrintable(QString("only %1 skeleton pixels").arg(hits)));
  // Framed by the camera reset: centred, most of the height, inside the border, upright.
  QVERIFY2(
      std::abs(box.center().x() - w / 2) < w / 5 && std::abs(box.center().y() - h / 2) < h / 5,
      qPrintable(QString("skeleton centred at %1,%2").arg(box.center().x()).arg(box.center().y())));
  QVERIFY2(box.height() > h * 4 / 10, qPrintable(QString("skeleton %1 px tall").arg(box.height())));
  QVERIFY2(box.left() > 5 && box.top() > 5 && box.right() < w - 6 && box.bottom() < h - 6,
           qPrintable(QString("skeleton box %1,%2 %3x%4")
                          .arg(box.left())
                          .arg(box.top())
                          .arg(box.width())
                          .arg(box.height())));
  QVERIFY(box.height() > box.width());

  // Clearing leaves only background (and no grid): no skeleton colour anywhere.
  view.setSegments({});
  const QImage cleared = grab(view);
  QCOMPARE(fraction(cleared, cleared.rect(), isSkeletonColour), 0.0);
}

int main(int argc, char* argv[]) {
  VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  TestVtkView test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_vtk_view.moc"
