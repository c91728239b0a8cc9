// Authoring interactivity in the real window (issue 17's GUI targets): the time from a mouse
// move on the latent editor to the skeleton view's next frame on screen (QOpenGLWidget::
// frameSwapped), over a drag of many steps, and the confidence background on a 150 x 150
// grid. Run under xvfb:
//   xvfb-run -a -s "-screen 0 1366x768x24" motionlab_bench_authoring_drag MODEL [STEPS]
// MODEL: a GP model file trained on cmu35 (the window opens CMU-35 first, as the app does).
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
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

#include <map>
#include <string>

namespace {

// Counts the paint events of every widget while it is on: which widgets a drag step repaints
// and how much of them (each pixel painted is also uploaded for the window's composition).
class PaintCounter : public QObject {
 public:
  bool on = false;
  std::map<std::string, int> events;  // "class objectName" -> paint events
  double pixels = 0.0;
  bool eventFilter(QObject* object, QEvent* event) override {
    if (on && event->type() == QEvent::Paint) {
      const QRect r = static_cast<QPaintEvent*>(event)->rect();
      ++events[std::string(object->metaObject()->className()) + " " +
               object->objectName().toStdString()];
      pixels += static_cast<double>(r.width()) * r.height();
    }
    return false;
  }
};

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
  // Where a step's time goes: the mouse handler (decoding, forward kinematics, scheduling
  // repaints), the wait for the window's repaint (the raster widgets painted first), VTK's
  // Render() of the skeleton, the blit into Qt's framebuffer, and the composition of the
  // whole window with the swap (QOpenGLWidget::aboutToCompose to frameSwapped).
  QElapsedTimer stepClock;
  double renderStart = -1.0, renderEnd = -1.0;
  auto* skeletonView = qobject_cast<motionlab::VtkViewWidget*>(view);
  if (!skeletonView) return 1;
  struct Marks {
    QElapsedTimer* clock;
    double* start;
    double* end;
  } marks{&stepClock, &renderStart, &renderEnd};
  vtkNew<vtkCallbackCommand> onStart, onEnd;
  onStart->SetClientData(&marks);
  onStart->SetCallback([](vtkObject*, unsigned long, void* client, void*) {
    auto* m = static_cast<Marks*>(client);
    *m->start = m->clock->nsecsElapsed() / 1e6;
  });
  onEnd->SetClientData(&marks);
  onEnd->SetCallback([](vtkObject*, unsigned long, void* client, void*) {
    auto* m = static_cast<Marks*>(client);
    *m->end = m->clock->nsecsElapsed() / 1e6;
  });
  skeletonView->renderWindow()->AddObserver(vtkCommand::StartEvent, onStart);
  skeletonView->renderWindow()->AddObserver(vtkCommand::EndEvent, onEnd);
  double composeStart = -1.0;
  QObject::connect(gl, &QOpenGLWidget::aboutToCompose, gl,
                   [&] { composeStart = stepClock.nsecsElapsed() / 1e6; });
  std::vector<double> handler, waitForPaint, render, blit, compose;
  const QPointF centre(editor->width() * 0.5, editor->height() * 0.5);
  const double radius = 0.3 * std::min(editor->width(), editor->height());
  mouse(editor, QEvent::MouseButtonPress, centre, Qt::LeftButton, Qt::LeftButton);
  QTest::qWait(200);
  PaintCounter counter;
  app.installEventFilter(&counter);
  counter.on = true;
  std::vector<double> latency;
  int missed = 0;
  for (int i = 0; i < steps; ++i) {
    const double angle = 2.0 * 3.14159265358979 * i / 60.0;
    const QPointF at = centre + radius * QPointF(std::cos(angle), std::sin(angle));
    const int before = swapped.count();
    renderStart = renderEnd = composeStart = -1.0;
    stepClock.start();
    mouse(editor, QEvent::MouseMove, at, Qt::NoButton, Qt::LeftButton);
    const double handled = stepClock.nsecsElapsed() / 1e6;
    while (swapped.count() == before && stepClock.elapsed() < 1000)
      QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
    const double total = stepClock.nsecsElapsed() / 1e6;
    if (swapped.count() == before) ++missed;
    latency.push_back(total);
    if (renderStart >= 0.0 && renderEnd >= renderStart && composeStart >= renderEnd) {
      handler.push_back(handled);
      waitForPaint.push_back(renderStart - handled);
      render.push_back(renderEnd - renderStart);
      blit.push_back(composeStart - renderEnd);
      compose.push_back(total - composeStart);
    }
  }
  counter.on = false;
  app.removeEventFilter(&counter);
  mouse(editor, QEvent::MouseButtonRelease, centre, Qt::LeftButton, Qt::NoButton);
  report("drag step -> skeleton frame swapped", latency);
  std::printf("  widgets painted per step: %.0f pixels on average, by widget (paint events):\n",
              counter.pixels / steps);
  for (const auto& [widget, count] : counter.events)
    std::printf("    %s %d\n", widget.c_str(), count);
  if (!render.empty()) {
    report("  of which the mouse handler (decode, kinematics)", handler);
    report("  of which the wait until VTK renders (raster widgets painted)", waitForPaint);
    report("  of which VTK's Render() of the skeleton", render);
    report("  of which the blit into Qt's framebuffer (and other views' paintGL)", blit);
    report("  of which the window's composition and the swap", compose);
  }
  if (missed > 0) std::printf("(%d steps drew no frame within 1 s)\n", missed);
  // The floor under a drag step: the skeleton view repainted with nothing else changed (no
  // decoding, no raster widget repainted), so VTK's Render(), the blit and the composition.
  std::vector<double> alone, aloneCompose;
  for (int i = 0; i < 100; ++i) {
    const int before = swapped.count();
    composeStart = -1.0;
    stepClock.start();
    skeletonView->requestRender();
    while (swapped.count() == before && stepClock.elapsed() < 1000)
      QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
    const double total = stepClock.nsecsElapsed() / 1e6;
    alone.push_back(total);
    if (composeStart >= 0.0) aloneCompose.push_back(total - composeStart);
  }
  report("skeleton view repainted alone (nothing else changed)", alone);
  if (!aloneCompose.empty()) report("  of which the composition and the swap", aloneCompose);
  return 0;
}
