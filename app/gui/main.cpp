// motionlab: the desktop application.
#include <QApplication>
#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QImage>
#include <QPainter>
#include <QTimer>

#include <cstdio>

#include "app/gui/main_window.h"
#include "widgets/skeleton_view.h"

namespace {

// The window as it looks on screen. QWidget::grab leaves the GL view to chance, so the
// view's own framebuffer is painted over its place.
QImage grabWindow(motionlab::MainWindow& window) {
  QImage image = window.grab().toImage().convertToFormat(QImage::Format_RGB32);
  motionlab::SkeletonView* view = window.skeletonView();
  QPainter painter(&image);
  const QRect target(view->mapTo(&window, QPoint(0, 0)), view->size());
  painter.drawImage(target, view->grabFramebuffer());
  return image;
}

}  // namespace

int main(int argc, char* argv[]) {
  // Before QApplication: the GL format VTK needs and a GLX-capable platform.
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("MotionLab"));
  QApplication::setApplicationVersion(QStringLiteral(MOTIONLAB_VERSION));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Models of human motion capture data."));
  parser.addHelpOption();
  parser.addVersionOption();
  const QCommandLineOption screenshotOption(
      QStringLiteral("screenshot"),
      QStringLiteral("Open the CMU-35 benchmark, save the window as <file> (PNG) and exit."),
      QStringLiteral("file"));
  parser.addOption(screenshotOption);
  parser.process(app);
  const QString screenshot = parser.value(screenshotOption);

  if (!motionlab::VtkViewWidget::isOpenGLAvailable()) {
    std::fprintf(stderr,
                 "motionlab: no OpenGL 3.2 context on the '%s' platform; the 3-D view needs "
                 "X11 with GLX (headless: xvfb-run motionlab ...)\n",
                 qUtf8Printable(QApplication::platformName()));
    return 1;
  }

  motionlab::MainWindow window;
  window.resize(1280, 800);
  window.setInteractive(screenshot.isEmpty());
  if (!screenshot.isEmpty()) {
    QObject::connect(&window, &motionlab::MainWindow::datasetLoadFinished, &app,
                     [&window, screenshot](bool succeeded) {
                       // Let the layout settle and the view paint the new pose first.
                       QTimer::singleShot(200, &window, [&window, screenshot, succeeded] {
                         if (!grabWindow(window).save(screenshot, "PNG")) {
                           std::fprintf(stderr, "motionlab: cannot write %s\n",
                                        qUtf8Printable(screenshot));
                           QApplication::exit(2);
                           return;
                         }
                         QApplication::exit(succeeded ? 0 : 1);
                       });
                     });
  }
  window.show();
  window.openDatasetInBackground(QStringLiteral("cmu35"));
  return QApplication::exec();
}
