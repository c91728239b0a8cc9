// The whole main window is usable on a small screen: run under xvfb at 1280x720 and at
// 1366x768 with QT_SCALE_FACTOR=1.5 (a 910x512 logical screen), the window fits the screen,
// every push and tool button lies fully inside the screen and is not clipped, the status bar
// is on screen, for the GP and the CRBM forms, and the window does not widen by itself when
// a channel or another sequence is picked.
#include <QAbstractButton>
#include <QAction>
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
#include "widgets/latent_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/vtk_view_widget.h"

using motionlab::LatentPanel;
using motionlab::MainWindow;

class TestWindowFitsScreen : public QObject {
  Q_OBJECT

 private:
  static bool inHiddenTab(const QWidget* widget) {
    for (const QWidget* up = widget; up != nullptr; up = up->parentWidget())
      if (qobject_cast<const QDockWidget*>(up) != nullptr) return up->visibleRegion().isEmpty();
    return false;
  }

  // The part of `widget` that its ancestors do not clip, in window coordinates. (Not
  // visibleRegion(): that also leaves out what the widget's own opaque children cover, so a
  // scroll area's viewport filled by its content would count as cut.)
  static QRect unclipped(const QWidget* widget) {
    const QWidget* top = widget->window();
    QRect shown(widget->mapTo(top, QPoint(0, 0)), widget->size());
    for (const QWidget* up = widget->parentWidget(); up != nullptr && up != top;
         up = up->parentWidget())
      shown &= QRect(up->mapTo(top, QPoint(0, 0)), up->size());
    return shown;
  }

  // Every visible button: inside the screen and drawn whole (not cut by its parent).
  static void checkButtons(MainWindow& window, const QString& when, int atLeast = 10) {
    const QRect screen = window.screen()->geometry();
    int checked = 0;
    for (QAbstractButton* button : window.findChildren<QAbstractButton*>()) {
      if (!qobject_cast<QPushButton*>(button) && !qobject_cast<QToolButton*>(button)) continue;
      if (!button->isVisible() || button->window() != &window) continue;
      // A dock behind another in a tab group is not shown (Qt moves it off-screen rather than
      // hiding it); checkEveryTab raises each tab in turn.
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
      const QSize drawn = unclipped(shown).size();
      QVERIFY2(drawn == shown->size(),
               qPrintable(QStringLiteral("%1: %2 is cut off (%3x%4 of %5x%6 drawn)")
                              .arg(when, name)
                              .arg(drawn.width())
                              .arg(drawn.height())
                              .arg(shown->width())
                              .arg(shown->height())));
      QVERIFY2(button->width() >= button->minimumSizeHint().width() - 1,
               qPrintable(QStringLiteral("%1: %2 is narrower than its text").arg(when, name)));
      ++checked;
    }
    // Start, Pause, Resume, Step, Cancel, Save, PNG, CSV, the playback and latent buttons.
    QVERIFY2(checked >= atLeast,
             qPrintable(QStringLiteral("%1: only %2 buttons found").arg(when).arg(checked)));
    const QRect status(window.statusBar()->mapToGlobal(QPoint(0, 0)), window.statusBar()->size());
    QVERIFY2(window.statusBar()->isVisible() && screen.contains(status),
             qPrintable(when + QStringLiteral(": the status bar is off the screen")));
  }

  // Each dock of a tab group raised in turn (Latent space / Authoring, and any other group):
  // its buttons must fit too, then the first tab is raised again.
  static void checkEveryTab(MainWindow& window, const QString& when) {
    for (QDockWidget* dock : window.findChildren<QDockWidget*>()) {
      const QList<QDockWidget*> group = window.tabifiedDockWidgets(dock);
      if (group.isEmpty() || !dock->isVisible()) continue;
      dock->raise();
      QTest::qWait(150);
      if (qEnvironmentVariableIsSet("FITS_SHOTS"))
        window.grab().save(QStringLiteral("/tmp/fits_%1_%2.png")
                               .arg(dock->objectName())
                               .arg(window.screen()->geometry().width()));
      checkButtons(
          window, when + QStringLiteral(", ") + dock->windowTitle() + QStringLiteral(" tab raised"),
          3);
      if (QTest::currentTestFailed()) return;
    }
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
    checkEveryTab(window, QStringLiteral("CRBM form"));
    if (QTest::currentTestFailed()) return;

    // View > Split latent view: two latent panels side by side in the same dock still fit.
    window.findChild<QDockWidget*>(QStringLiteral("latentDock"))->raise();
    window.findChild<QAction*>(QStringLiteral("splitLatentViewAction"))->trigger();
    QTRY_VERIFY(window.secondLatentPanel()->isVisible());
    QTest::qWait(300);
    if (qEnvironmentVariableIsSet("FITS_SHOTS"))
      window.grab().save(
          QStringLiteral("/tmp/fits_split_%1.png").arg(window.screen()->geometry().width()));
    QCOMPARE(window.size(), before);
    if (qEnvironmentVariableIsSet("FITS_SHOTS"))
      for (QWidget* plot : window.dashboard()->findChildren<QWidget*>())
        if (plot->inherits("QCustomPlot"))
          qInfo("%s %dx%d min %dx%d", qPrintable(plot->objectName()), plot->width(), plot->height(),
                plot->minimumSizeHint().width(), plot->minimumSizeHint().height());
    checkButtons(window, QStringLiteral("split latent view"));
    for (LatentPanel* panel : {window.latentPanel(), window.secondLatentPanel()})
      QVERIFY2(panel->view()->width() >= 120 && panel->view()->height() >= 80,
               qPrintable(QStringLiteral("a latent view of %1x%2 pixels")
                              .arg(panel->view()->width())
                              .arg(panel->view()->height())));
  }
};

int main(int argc, char** argv) {
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  TestWindowFitsScreen test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_window_fits_screen.moc"
