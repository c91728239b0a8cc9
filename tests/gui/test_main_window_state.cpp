// The main window remembers its dock layout and recent files (QSettings) and opens files
// dropped on it. Runs under xvfb: the window holds GL views.
#include <QDockWidget>
#include <QDropEvent>
#include <QMimeData>
#include <QSettings>
#include <QSignalSpy>
#include <QTest>
#include <QUrl>

#include "app/gui/main_window.h"
#include "widgets/vtk_view_widget.h"

using motionlab::MainWindow;

class MainWindowStateTest : public QObject {
  Q_OBJECT

 private:
  static void drop(MainWindow& window, const QString& path) {
    QVERIFY(window.acceptDrops());
    QMimeData data;
    data.setUrls({QUrl::fromLocalFile(path)});
    // As a real drag does: enter (accepted by the window), then drop.
    QDragEnterEvent enter(QPoint(20, 20), Qt::CopyAction, &data, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&window, &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent event(QPointF(20, 20), Qt::CopyAction, &data, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&window, &event);
  }

 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
    QCoreApplication::setApplicationName(QStringLiteral("MainWindowState"));
    QSettings().clear();
  }

  void droppedFilesOpenAndBecomeRecent() {
    MainWindow window;
    window.setInteractive(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    const QString bvh = QStringLiteral(MOTIONLAB_TEST_DATA_DIR "/bvh/three_joints.bvh");
    QSignalSpy finished(&window, &MainWindow::datasetLoadFinished);
    drop(window, bvh);
    QVERIFY(finished.wait(20000));
    QCOMPARE(finished.takeFirst().at(0).toBool(), true);
    QCOMPARE(window.recentFiles().value(0), bvh);

    // A bad file is reported, not opened, and does not enter the recent list.
    drop(window, QStringLiteral(MOTIONLAB_TEST_DATA_DIR "/bad/bvh_nan_value.bvh"));
    QVERIFY(finished.wait(20000));
    QCOMPARE(finished.takeFirst().at(0).toBool(), false);
    QCOMPARE(window.recentFiles().size(), 1);
  }

  void dockLayoutIsRestored() {
    {
      MainWindow window;
      window.show();
      QVERIFY(QTest::qWaitForWindowExposed(&window));
      auto* latent = window.findChild<QDockWidget*>(QStringLiteral("latentDock"));
      QVERIFY(latent);
      QVERIFY(latent->isVisible());
      latent->hide();
      window.close();
    }
    MainWindow again;
    again.show();
    QVERIFY(QTest::qWaitForWindowExposed(&again));
    auto* latent = again.findChild<QDockWidget*>(QStringLiteral("latentDock"));
    QVERIFY(latent);
    QVERIFY(!latent->isVisible());
    QVERIFY(again.findChild<QDockWidget*>(QStringLiteral("trainingDock"))->isVisible());
  }
};

int main(int argc, char** argv) {
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  MainWindowStateTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_main_window_state.moc"
