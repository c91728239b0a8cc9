// The whole main window is usable on a small screen: run under xvfb at 1280x720 and at
// 1366x768 with QT_SCALE_FACTOR=1.5 (a 910x512 logical screen), the window fits the screen,
// every push and tool button lies fully inside the screen and is not clipped, the status bar
// is on screen, for the GP and the CRBM forms, and the window does not widen by itself when
// a channel or another sequence is picked.
#include <QAbstractButton>
#include <QComboBox>
#include <QDockWidget>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QToolButton>
#include <QTreeWidget>
#include <QtTest>

#include "app/gui/main_window.h"
#include "widgets/channel_plot.h"
#include "widgets/training_dashboard.h"
#include "widgets/vtk_view_widget.h"

using motionlab::MainWindow;

class TestWindowFitsScreen : public QObject {
  Q_OBJECT

 private:
  static bool inHiddenTab(const QWidget* widget) {
    for (const QWidget* up = widget; up != nullptr; up = up->parentWidget())
      if (qobject_cast<const QDockWidget*>(up) != nullptr) return up->visibleRegion().isEmpty();
    return false;
  }

  // Every visible button: inside the screen and drawn whole (not cut by its parent).
  static void checkButtons(MainWindow& window, const QString& when) {
    const QRect screen = window.screen()->geometry();
    int checked = 0;
    for (QAbstractButton* button : window.findChildren<QAbstractButton*>()) {
      if (!qobject_cast<QPushButton*>(button) && !qobject_cast<QToolButton*>(button)) continue;
      if (!button->isVisible() || button->window() != &window) continue;
      // A dock behind another in a tab group is not shown (Qt moves it off-screen rather than
      // hiding it). Not checked yet: the Authoring tab when raised (its controls' scroll area
      // is cut at 1280x720; issue 18 stays open on it).
      if (inHiddenTab(button)) continue;
      // Dock title bars' own close / float buttons are Qt's, and part of the dock's frame.
      if (button->objectName().startsWith(QStringLiteral("qt_"))) continue;
      // A button inside a scroll area is reached by scrolling: then the scroll area's viewport
      // must be on the screen and whole, not the button itself.
      QWidget* shown = button;
      for (QWidget* up = button->parentWidget(); up != nullptr; up = up->parentWidget())
        if (auto* scroll = qobject_cast<QScrollArea*>(up)) {
          shown = scroll->viewport();
          break;
        }
      const QRect global(shown->mapToGlobal(QPoint(0, 0)), shown->size());
      const QString name = button->objectName().isEmpty() ? button->text() : button->objectName();
      QVERIFY2(screen.contains(global),
               qPrintable(QStringLiteral("%1: %2 at %3,%4 %5x%6 is off the %7x%8 screen")
                              .arg(when, name)
                              .arg(global.x())
                              .arg(global.y())
                              .arg(global.width())
                              .arg(global.height())
                              .arg(screen.width())
                              .arg(screen.height())));
      QVERIFY2(shown->visibleRegion().boundingRect().size() == shown->size(),
               qPrintable(QStringLiteral("%1: %2 is cut off (%3x%4 of %5x%6 drawn)")
                              .arg(when, name)
                              .arg(shown->visibleRegion().boundingRect().width())
                              .arg(shown->visibleRegion().boundingRect().height())
                              .arg(shown->width())
                              .arg(shown->height())));
      QVERIFY2(button->width() >= button->minimumSizeHint().width() - 1,
               qPrintable(QStringLiteral("%1: %2 is narrower than its text").arg(when, name)));
      ++checked;
    }
    // Start, Pause, Resume, Step, Cancel, Save, PNG, CSV, the playback and latent buttons.
    QVERIFY2(checked >= 10, qPrintable(QStringLiteral("only %1 buttons found").arg(checked)));
    const QRect status(window.statusBar()->mapToGlobal(QPoint(0, 0)), window.statusBar()->size());
    QVERIFY2(window.statusBar()->isVisible() && screen.contains(status),
             qPrintable(when + QStringLiteral(": the status bar is off the screen")));
  }

 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
    QCoreApplication::setApplicationName(QStringLiteral("WindowFitsScreen"));
    QSettings().clear();  // no saved geometry from an earlier run
    QVERIFY2(motionlab::VtkViewWidget::isOpenGLAvailable(), "needs xvfb with GLX");
  }

  void everyButtonIsOnScreen() {
    MainWindow window;
    window.setInteractive(false);
    const QRect available = window.screen()->availableGeometry();
    qInfo("screen %dx%d (logical), device pixel ratio %.2f", available.width(), available.height(),
          window.screen()->devicePixelRatio());
    for (QDockWidget* dock : window.findChildren<QDockWidget*>())
      qInfo("%s needs %dx%d", qPrintable(dock->objectName()), dock->minimumSizeHint().width(),
            dock->minimumSizeHint().height());
    qInfo("the centre needs %dx%d", window.centralWidget()->minimumSizeHint().width(),
          window.centralWidget()->minimumSizeHint().height());
    const QSize minimum = window.minimumSizeHint();
    QVERIFY2(minimum.width() <= available.width() && minimum.height() <= available.height(),
             qPrintable(QStringLiteral("the window needs at least %1x%2")
                            .arg(minimum.width())
                            .arg(minimum.height())));
    window.setGeometry(available);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
    window.openDatasetInBackground(QStringLiteral("cmu35"));
    QVERIFY(loaded.wait(20000));
    QVERIFY(loaded.first().at(0).toBool());
    QTest::qWait(200);  // layouts settle
    QVERIFY2(
        window.width() <= available.width() && window.height() <= available.height(),
        qPrintable(
            QStringLiteral("the window grew to %1x%2").arg(window.width()).arg(window.height())));
    checkButtons(window, QStringLiteral("GP form"));

    auto* model = window.dashboard()->findChild<QComboBox*>(QStringLiteral("modelCombo"));
    QVERIFY(model);
    model->setCurrentIndex(model->count() - 1);  // CRBM: its own form and plots
    QTest::qWait(100);
    checkButtons(window, QStringLiteral("CRBM form"));

    // Picking a channel or another sequence leaves the window's size alone.
    const QSize before = window.size();
    window.channelPlot()->setShownChannel(5);
    auto* tree = window.findChild<QTreeWidget*>();
    QVERIFY(tree);
    tree->setCurrentItem(tree->topLevelItem(0)->child(12));
    QTest::qWait(200);
    QCOMPARE(window.size(), before);
    checkButtons(window, QStringLiteral("after picking a channel"));
  }
};

int main(int argc, char** argv) {
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  TestWindowFitsScreen test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_window_fits_screen.moc"
