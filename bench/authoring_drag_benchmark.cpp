// Authoring interactivity in the real window (issue 17's GUI targets): the time from a mouse
// move on the latent editor to the skeleton view's next frame on screen (QOpenGLWidget::
// frameSwapped), over a drag of many steps, and the confidence background on a 150 x 150
// grid. Run under xvfb:
//   xvfb-run -a -s "-screen 0 1366x768x24" motionlab_bench_authoring_drag MODEL [STEPS]
// MODEL: a GP model file trained on cmu35 (the window opens CMU-35 first, as the app does).
#include <QApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "app/gui/authoring/authoring_controller.h"
#include "app/gui/authoring/authoring_panel.h"
#include "app/gui/main_window.h"
#include "core/numerics/parallel.h"
#include "widgets/latent_editor.h"
#include "widgets/skeleton_view.h"
#include "widgets/vtk_view_widget.h"

namespace {

void mouse(QWidget* widget, QEvent::Type type, const QPointF& at, Qt::MouseButton button,
           Qt::MouseButtons held) {
  QMouseEvent event(type, at, widget->mapToGlobal(at), button, held, Qt::NoModifier);
  QCoreApplication::sendEvent(widget, &event);
}

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(std::ceil(p * values.size())) - 1;
  return values[std::min(values.size() - 1, index)];
}

void report(const char* what, const std::vector<double>& ms) {
  std::printf("%s: %zu samples, median %.2f ms, p95 %.2f ms, max %.2f ms\n", what, ms.size(),
              percentile(ms, 0.5), percentile(ms, 0.95), percentile(ms, 1.0));
}

}  // namespace

int main(int argc, char** argv) {
  // As the app's main() does: without it every 18 MB temporary of the confidence field is a
  // fresh mmap, page-faulted in again (measured: 287 ms instead of 21 ms per background).
  motionlab::keepFreedMemoryForReuse();
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s GP_MODEL [STEPS]\n", argv[0]);
    return 2;
  }
  const int steps = argc > 2 ? std::max(10, std::atoi(argv[2])) : 300;
  QCoreApplication::setOrganizationName(QStringLiteral("MotionLabBench"));
  QCoreApplication::setApplicationName(QStringLiteral("AuthoringDrag"));
  motionlab::MainWindow window;
  window.setInteractive(false);
  window.resize(1366, 768);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return 1;
  QSignalSpy data(&window, &motionlab::MainWindow::datasetLoadFinished);
  window.openDatasetInBackground(QStringLiteral("cmu35"));
  if (!data.wait(120000)) return 1;
  motionlab::AuthoringPanel* panel = window.authoring()->panel();
  window.authoring()->dockWidget()->raise();
  QSignalSpy ready(panel, &motionlab::AuthoringPanel::modelReady);
  QElapsedTimer clock;
  clock.start();
  window.openModelInBackground(QString::fromLocal8Bit(argv[1]));
  if (!ready.wait(120000) || !ready.takeFirst().at(0).toBool()) {
    std::fprintf(stderr, "the model could not be bound: %s\n", qPrintable(window.lastError()));
    return 1;
  }
  std::printf("model opened and bound for authoring in %.0f ms (Q %d)\n",
              static_cast<double>(clock.elapsed()), panel->model()->latentDim());
  QSignalSpy background(panel, &motionlab::AuthoringPanel::backgroundUpdated);
  if (!panel->backgroundReady()) background.wait(60000);

  std::vector<double> field;
  for (int r = 0; r < 20; ++r) {
    QElapsedTimer t;
    t.start();
    panel->model()->confidenceImage(panel->dimX(), panel->dimY(), panel->state().point, 150,
                                    nullptr, nullptr);
    field.push_back(t.nsecsElapsed() / 1e6);
  }
  report("confidence background 150 x 150 (field + image)", field);
  std::vector<double> core;
  const motionlab::LatentDecoder& decoder = panel->model()->decoder();
  for (int r = 0; r < 20; ++r) {
    QElapsedTimer t;
    t.start();
    motionlab::confidenceField(decoder, panel->dimX(), panel->dimY(), panel->state().point,
                               motionlab::latentAxis(decoder, panel->dimX()),
                               motionlab::latentAxis(decoder, panel->dimY()));
    core.push_back(t.nsecsElapsed() / 1e6);
  }
  report("  of which core/authoring confidenceField alone", core);

  motionlab::LatentEditor* editor = panel->editor();
  QWidget* view = window.skeletonView();
  auto* gl = qobject_cast<QOpenGLWidget*>(view);
  if (!gl) return 1;
  QSignalSpy swapped(gl, &QOpenGLWidget::frameSwapped);
  const QPointF centre(editor->width() * 0.5, editor->height() * 0.5);
  const double radius = 0.3 * std::min(editor->width(), editor->height());
  mouse(editor, QEvent::MouseButtonPress, centre, Qt::LeftButton, Qt::LeftButton);
  QTest::qWait(200);
  std::vector<double> latency;
  int missed = 0;
  for (int i = 0; i < steps; ++i) {
    const double angle = 2.0 * 3.14159265358979 * i / 60.0;
    const QPointF at = centre + radius * QPointF(std::cos(angle), std::sin(angle));
    const int before = swapped.count();
    QElapsedTimer t;
    t.start();
    mouse(editor, QEvent::MouseMove, at, Qt::NoButton, Qt::LeftButton);
    while (swapped.count() == before && t.elapsed() < 1000)
      QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
    if (swapped.count() == before) ++missed;
    latency.push_back(t.nsecsElapsed() / 1e6);
  }
  mouse(editor, QEvent::MouseButtonRelease, centre, Qt::LeftButton, Qt::NoButton);
  report("drag step -> skeleton frame swapped", latency);
  if (missed > 0) std::printf("(%d steps drew no frame within 1 s)\n", missed);
  return 0;
}
