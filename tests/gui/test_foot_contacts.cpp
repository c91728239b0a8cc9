// Tier 3 (xvfb): View > Foot Contacts. The planted bones of a frame are the skeleton's own
// foot bones as the view draws them (on CMU 35_01 as ASF, and the same walk converted to BVH),
// the contacts are the core's (physics report's) per frame, and the window draws them: the
// planted colour on screen, the grid at the fitted floor, the status bar naming the planted
// foot; turned off, neither marks nor colour remain. The Physics dock reports the sequence
// and a CRBM's generation of it side by side, its detail switch the generation with the
// other walks' detail, and its cleanup switch puts the cleaned
// generation (no DOF outside the ASF limits, less skating) on the skeleton.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QRegularExpression>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QtTest>

#include <memory>

#include "app/gui/foot_contacts.h"
#include "app/gui/main_window.h"
#include "core/motion/cmu35_representation.h"
#include "core/motion/dataset.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/physics_report.h"
#include "io/datasets.h"
#include "widgets/physics_display.h"
#include "widgets/physics_panel.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/training_data.h"

using motionlab::BoneSegments;
using motionlab::Dataset;
using motionlab::FootContactDisplay;
using motionlab::MainWindow;
using motionlab::SkeletonView;

namespace {

double distance(const BoneSegments& a, const BoneSegments& b) {
  if (a.size() != b.size()) return 1e300;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max({worst, (a[i].first - b[i].first).norm(), (a[i].second - b[i].second).norm()});
  return worst;
}

// Pixels within a small distance of the planted colour.
int plantedPixels(SkeletonView& view) {
  const QImage image = view.grabFramebuffer().convertToFormat(QImage::Format_ARGB32);
  const QColor planted =
      QColor::fromRgbF(SkeletonView::kPlantedColour[0], SkeletonView::kPlantedColour[1],
                       SkeletonView::kPlantedColour[2]);
  int count = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c(image.pixel(x, y));
      // Shaded tubes: the hue of the planted colour, green well above red.
      if (c.green() > c.red() + 60 && c.green() > 60 && std::abs(c.green() - c.blue()) < 90 &&
          std::abs(c.hue() - planted.hue()) < 25)
        ++count;
    }
  return count;
}

int firstFrameWhere(const FootContactDisplay& display, bool planted) {
  for (int f = 0; f < display.frameCount(); ++f)
    if (display.anyPlanted(f) == planted) return f;
  return -1;
}

// The shares of frame-DOFs outside the ASF limits, one per column of the Physics dock's
// report ("4.94" for 4.94%); empty when the report has no such row.
QStringList asfLimitShares(const QString& report) {
  QStringList shares;
  for (const QString& line : report.split('\n'))
    if (line.startsWith(QStringLiteral("outside ASF limits"))) {
      QRegularExpressionMatchIterator it =
          QRegularExpression(QStringLiteral("([0-9.]+)%")).globalMatch(line);
      while (it.hasNext()) shares << it.next().captured(1);
    }
  return shares;
}

}  // namespace

class TestFootContacts : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
    QCoreApplication::setApplicationName(QStringLiteral("FootContacts"));
    QSettings().clear();
  }

  void plantedBonesAreTheFeetOfTheShownSkeleton() {
    const Dataset cmu = motionlab::openDataset("cmu35");
    const motionlab::Sequence& walk = cmu.sequences.front();  // 35_01
    const FootContactDisplay display = motionlab::footContactDisplay(cmu, walk);
    QCOMPARE(display.frameCount(), static_cast<int>(walk.frames.rows()));
    // A walk: each foot is planted for a good part of the clip, and not all of it.
    for (std::size_t side = 0; side < 2; ++side) {
      const auto planted =
          std::count(display.planted[side].begin(), display.planted[side].end(), true);
      QVERIFY2(planted > display.frameCount() / 5 && planted < display.frameCount(),
               qPrintable(QString("foot %1 planted in %2 of %3 frames")
                              .arg(side)
                              .arg(planted)
                              .arg(display.frameCount())));
    }
    const auto& asf = std::get<motionlab::AsfSkeleton>(*cmu.skeleton);
    int checked = 0;
    for (int f = 0; f < display.frameCount(); f += 7) {
      const BoneSegments shown = motionlab::skeletonSegments(asf, walk.frames.row(f).transpose());
      BoneSegments expected;
      for (std::size_t side = 0; side < 2; ++side)
        if (display.planted[side][static_cast<std::size_t>(f)])
          for (int bone : {display.feet[side].foot, display.feet[side].toes})
            if (bone >= 0) expected.push_back(shown[static_cast<std::size_t>(bone)]);
      QVERIFY(distance(display.plantedSegments(f), expected) < 1e-9);
      // The floor lies at the feet: within 5 cm (in units) of the lowest foot point of a
      // planted frame.
      if (display.anyPlanted(f)) {
        double lowest = 1e300;
        for (const auto& segment : display.plantedSegments(f))
          lowest = std::min({lowest, segment.first.y(), segment.second.y()});
        QVERIFY2(std::abs(lowest - display.floorUnits) < 0.05 / 0.0564,
                 qPrintable(QString("frame %1: foot at %2, floor %3")
                                .arg(f)
                                .arg(lowest)
                                .arg(display.floorUnits)));
        ++checked;
      }
    }
    QVERIFY(checked > 3);

    // The same walk as BVH: the planted bones (on its Acclaim conversion) coincide with the
    // BVH skeleton's own foot segments as the view draws them.
    const motionlab::BvhConversion bvh = motionlab::asfToBvh(asf, walk.frames);
    Dataset asBvh;
    asBvh.name = "35_01 as BVH";
    asBvh.frameRate = cmu.frameRate;
    motionlab::Sequence sequence;
    sequence.name = "35_01";
    sequence.frames = bvh.frames;
    asBvh.sequences.push_back(sequence);
    asBvh.channelNames.resize(static_cast<std::size_t>(bvh.frames.cols()));
    asBvh.skeleton = std::make_shared<const motionlab::SkeletonVariant>(bvh.skeleton);
    const FootContactDisplay fromBvh = motionlab::footContactDisplay(asBvh, asBvh.sequences[0]);
    const int f = firstFrameWhere(fromBvh, true);
    QVERIFY(f >= 0);
    const BoneSegments drawn =
        motionlab::skeletonSegments(bvh.skeleton, bvh.frames.row(f).transpose());
    for (const auto& segment : fromBvh.plantedSegments(f)) {
      bool found = false;
      for (const auto& own : drawn)
        found |= (own.first - segment.first).norm() < 1e-6 &&
                 (own.second - segment.second).norm() < 1e-6;
      QVERIFY2(found, "a planted bone is not one of the BVH skeleton's segments");
    }
    QCOMPARE(fromBvh.planted[0], display.planted[0]);  // the same contacts either way
    QCOMPARE(fromBvh.planted[1], display.planted[1]);
  }

  void windowDrawsPlantedFeetAndTheFloor() {
    MainWindow window;
    window.setInteractive(false);
    window.resize(1366, 768);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QSignalSpy ready(window.footContacts(), &motionlab::FootContacts::contactsReady);
    QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
    window.openDatasetInBackground(QStringLiteral("cmu35"));
    QVERIFY(loaded.wait(30000));
    QVERIFY(ready.count() > 0 || ready.wait(30000));
    QVERIFY2(window.footContacts()->ready(), qPrintable(window.footContacts()->problem()));

    const Dataset cmu = motionlab::openDataset("cmu35");
    const FootContactDisplay display = motionlab::footContactDisplay(cmu, cmu.sequences.front());
    const int planted = firstFrameWhere(display, true);
    const int free = firstFrameWhere(display, false);
    QVERIFY(planted >= 0);
    SkeletonView& view = *window.skeletonView();
    window.selectFrame(window.datasetIndexNamed("cmu35"), 0, planted);
    QTest::qWait(100);
    QVERIFY(distance(view.plantedFeet(), display.plantedSegments(planted)) < 1e-9);
    QVERIFY(view.floorHeight().has_value());
    QCOMPARE(*view.floorHeight(), display.floorUnits);
    QVERIFY2(window.statusBar()->currentMessage().contains("planted"),
             qPrintable(window.statusBar()->currentMessage()));
    const int green = plantedPixels(view);
    QVERIFY2(green > 20, qPrintable(QString("%1 planted-colour pixels").arg(green)));
    if (free >= 0) {  // a frame with both feet in the air: no planted colour
      window.selectFrame(window.datasetIndexNamed("cmu35"), 0, free);
      QTest::qWait(100);
      QVERIFY(view.plantedFeet().empty());
      QVERIFY(plantedPixels(view) < green / 4);
    }

    // Off: the same planted frame without marks, colour or floor.
    window.footContacts()->action()->setChecked(false);
    window.selectFrame(window.datasetIndexNamed("cmu35"), 0, planted);
    QTest::qWait(100);
    QVERIFY(view.plantedFeet().empty());
    QVERIFY(!view.floorHeight().has_value());
    QVERIFY(plantedPixels(view) < green / 4);
    window.footContacts()->action()->setChecked(true);
    QVERIFY(!view.plantedFeet().empty());  // toggling redraws the frame shown
  }

  // The overlay's CRBM generation goes through plantGeneratedFeet: on CMU-35 data, a root
  // that runs ahead of the legs (0.3 units, +0.5 m/s of gliding feet, added to 35_01's own
  // rows) is brought back to the legs' pace; data without the CMU-35 representation are left.
  void generatedFeetFollowThePlantedFoot() {
    const motionlab::Dataset dataset = motionlab::openDataset("cmu35");
    const motionlab::TrainingData data = motionlab::prepareTrainingData(dataset);
    QVERIFY(data.cmu35);
    const motionlab::RowRange range = data.ranges.front();
    const Eigen::MatrixXd& raw = dataset.sequences.front().frames;
    const Eigen::MatrixXd real = data.rows.middleRows(range.start + 1, range.size() - 1);
    auto speed = [](const Eigen::MatrixXd& rows) {  // mean ground-plane step, units per frame
      return rows.middleCols(motionlab::kCmu35Gplvm59DxColumn, 2).rowwise().norm().mean();
    };
    Eigen::MatrixXd slid = real;
    slid.col(motionlab::kCmu35Gplvm59DzColumn).array() -= 0.3;
    QVERIFY(speed(slid) > speed(real) + 0.25);
    QVERIFY(motionlab::plantGeneratedFeet(data, dataset, raw, range, 1, slid));
    QVERIFY2(std::abs(speed(slid) - speed(real)) < 0.08 * speed(real),
             qPrintable(QStringLiteral("%1 vs %2").arg(speed(slid)).arg(speed(real))));
    motionlab::TrainingData other = data;
    other.cmu35 = false;
    Eigen::MatrixXd kept = real;
    QVERIFY(!motionlab::plantGeneratedFeet(other, dataset, raw, range, 1, kept));
    QCOMPARE(kept, real);
  }

  void physicsDockReportsAndCleansTheOverlay() {
    MainWindow window;
    window.setInteractive(false);
    window.resize(1366, 768);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
    window.openDatasetInBackground(QStringLiteral("cmu35"));
    QVERIFY(loaded.wait(30000));
    // A tiny CRBM on three walks: its generation of 35_01 is the overlay.
    motionlab::TrainingSettings s;
    s.family = motionlab::ModelFamily::Crbm;
    s.maxSequences = 3;
    s.hidden = 20;
    s.epochs = 2;
    s.aisEveryEpochs = 0;
    QSignalSpy finished(window.dashboard(), &motionlab::TrainingDashboard::trainingFinished);
    window.dashboard()->setSettings(s);
    window.dashboard()->start();
    QVERIFY(finished.wait(60000));
    window.selectFrame(window.datasetIndexNamed("cmu35"), 0, 10);
    const int choice = window.playback()->overlayBox()->findText(QStringLiteral("CRBM generation"));
    QVERIFY(choice > 0);
    window.playback()->overlayBox()->setCurrentIndex(choice);
    QTRY_VERIFY_WITH_TIMEOUT(!window.skeletonView()->overlaySegments().empty(), 20000);

    auto* dock = window.findChild<QDockWidget*>(QStringLiteral("physicsDock"));
    QVERIFY(dock);
    motionlab::PhysicsPanel* panel = window.physicsPanel();
    dock->raise();
    QTRY_VERIFY_WITH_TIMEOUT(panel->reportText().contains(QStringLiteral("CRBM generation")),
                             20000);
    const QString before = panel->reportText();
    QVERIFY2(before.contains(QStringLiteral("35_01")), qPrintable(before));
    QVERIFY2(before.contains(QStringLiteral("skating")), qPrintable(before));
    const motionlab::BoneSegments uncleaned = window.skeletonView()->overlaySegments();

    panel->setCleanupOverlay(true);
    QTRY_VERIFY_WITH_TIMEOUT(
        panel->reportText().contains(QStringLiteral("CRBM generation cleaned")), 30000);
    QTRY_VERIFY_WITH_TIMEOUT(window.skeletonView()->overlaySegments() != uncleaned, 10000);
    QVERIFY2(panel->statusText() == QStringLiteral("Report up to date"),
             qPrintable(panel->statusText()));
    // The cleaned column: no frame-DOF outside the ASF limits. Three columns (35_01, the
    // generation, cleaned): the last share is 0.
    QStringList shares = asfLimitShares(panel->reportText());
    QCOMPARE(shares.size(), 3);
    QVERIFY2(shares.last() == QStringLiteral("0.00"), qPrintable(panel->reportText()));
    panel->setCleanupOverlay(false);
    QTRY_VERIFY_WITH_TIMEOUT(window.skeletonView()->overlaySegments() == uncleaned, 20000);

    // Real-walk detail: a column of its own, and the overlay drawn changes; with the cleanup
    // too, four columns, the last cleaned of the detailed overlay.
    panel->setDetailOverlay(true);
    QTRY_VERIFY_WITH_TIMEOUT(
        panel->reportText().contains(QStringLiteral("CRBM generation + detail")), 30000);
    QTRY_VERIFY_WITH_TIMEOUT(window.skeletonView()->overlaySegments() != uncleaned, 10000);
    QVERIFY2(!panel->reportText().contains(QStringLiteral("cleaned")),
             qPrintable(panel->reportText()));
    const motionlab::BoneSegments detailed = window.skeletonView()->overlaySegments();
    panel->setCleanupOverlay(true);
    QTRY_VERIFY_WITH_TIMEOUT(
        panel->reportText().contains(QStringLiteral("CRBM generation + detail cleaned")), 30000);
    QTRY_VERIFY_WITH_TIMEOUT(window.skeletonView()->overlaySegments() != detailed, 10000);
    shares = asfLimitShares(panel->reportText());
    QCOMPARE(shares.size(), 4);
    QVERIFY2(shares.last() == QStringLiteral("0.00"), qPrintable(panel->reportText()));
    QVERIFY2(panel->statusText() == QStringLiteral("Report up to date"),
             qPrintable(panel->statusText()));
    panel->setDetailOverlay(false);
    panel->setCleanupOverlay(false);
    QTRY_VERIFY_WITH_TIMEOUT(window.skeletonView()->overlaySegments() == uncleaned, 20000);
  }
};

int main(int argc, char** argv) {
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  TestFootContacts test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_foot_contacts.moc"
