// The QOpenGLWidget that hosts a VTK render window (see vtk_view_widget.h).
#include "widgets/vtk_view_widget.h"

// Qt's GL headers first: they define the GL enums used below. No VTK header included here
// pulls in GLEW (which refuses to follow gl.h); all GL calls go through vtkOpenGLState so
// that VTK's state cache stays in step with the real GL state.
#include <QtGui/qopengl.h>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace motionlab {

namespace {

// VTK's names for the keys its interactor styles react to; printable keys use their text.
const char* keySymbol(int key) {
  switch (key) {
    case Qt::Key_Left:
      return "Left";
    case Qt::Key_Right:
      return "Right";
    case Qt::Key_Up:
      return "Up";
    case Qt::Key_Down:
      return "Down";
    case Qt::Key_PageUp:
      return "Prior";
    case Qt::Key_PageDown:
      return "Next";
    case Qt::Key_Home:
      return "Home";
    case Qt::Key_End:
      return "End";
    case Qt::Key_Return:
      return "Return";
    case Qt::Key_Enter:
      return "KP_Enter";
    case Qt::Key_Escape:
      return "Escape";
    case Qt::Key_Tab:
      return "Tab";
    case Qt::Key_Backspace:
      return "BackSpace";
    case Qt::Key_Delete:
      return "Delete";
    case Qt::Key_Space:
      return "space";
    case Qt::Key_Shift:
      return "Shift_L";
    case Qt::Key_Control:
      return "Control_L";
    case Qt::Key_Alt:
      return "Alt_L";
    default:
      return nullptr;
  }
}

}  // namespace

VtkViewWidget::VtkViewWidget(QWidget* parent)
    : QOpenGLWidget(parent),
      renderWindow_(vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New()),
      renderer_(vtkSmartPointer<vtkRenderer>::New()),
      interactor_(vtkSmartPointer<vtkGenericRenderWindowInteractor>::New()) {
  // No rendering until initializeGL has a context; VTK renders into its own framebuffer and
  // paintGL does the blit into Qt's.
  renderWindow_->SetReadyForRendering(false);
  renderWindow_->SetFrameBlitModeToNoBlit();
  renderWindow_->SetMultiSamples(0);
  renderWindow_->AddRenderer(renderer_);
  // Qt composites the widget with its alpha: an opaque background keeps every pixel opaque
  // (VTK blends translucent geometry keeping the destination's alpha), so paintGL need not
  // clear the alpha channel of the whole widget after the blit on every frame.
  renderer_->SetBackgroundAlpha(1.0);
  windowObservers_.push_back(renderWindow_->AddObserver(vtkCommand::WindowMakeCurrentEvent, this,
                                                        &VtkViewWidget::onMakeCurrent));
  windowObservers_.push_back(renderWindow_->AddObserver(vtkCommand::WindowIsCurrentEvent, this,
                                                        &VtkViewWidget::onIsCurrent));
  windowObservers_.push_back(
      renderWindow_->AddObserver(vtkCommand::WindowFrameEvent, this, &VtkViewWidget::onFrame));

  // The interactor never renders by itself: it asks for a repaint and paintGL renders.
  interactor_->EnableRenderOff();
  interactor_->SetRenderWindow(renderWindow_);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor_->SetInteractorStyle(style);
  interactorObserver_ =
      interactor_->AddObserver(vtkCommand::RenderEvent, this, &VtkViewWidget::onInteractorRender);
  interactor_->Initialize();

  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  // VTK paints every pixel: the widgets behind need not be painted first. Without it every
  // frame also repainted the parents' areas under the view (the main window's and the central
  // widget's: 0.4 million pixels per frame of a drag at 1366 x 768).
  setAttribute(Qt::WA_OpaquePaintEvent);
}

VtkViewWidget::~VtkViewWidget() {
  // The context outlives this subclass: release VTK's GL objects while it is still usable
  // and make sure aboutToBeDestroyed cannot call back into a half-destroyed object.
  QObject::disconnect(contextConnection_);
  releaseGraphics();
  interactor_->RemoveObserver(interactorObserver_);
  for (unsigned long tag : windowObservers_) renderWindow_->RemoveObserver(tag);
}

QSurfaceFormat VtkViewWidget::vtkSurfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  format.setRedBufferSize(8);
  format.setGreenBufferSize(8);
  format.setBlueBufferSize(8);
  format.setDepthBufferSize(24);
  format.setAlphaBufferSize(8);
  format.setStencilBufferSize(0);
  format.setSamples(0);
  return format;
}

void VtkViewWidget::prepareApplication() {
  QSurfaceFormat::setDefaultFormat(vtkSurfaceFormat());
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "xcb");
  // Without a GPU, Mesa's llvmpipe rasterises with one thread per core. On a 2-core machine a
  // frame then waits for whichever of the two is descheduled: measured under xvfb
  // (bench/authoring_drag_benchmark.cpp), a drag step's 95th percentile was 16 ms with 2
  // threads and 12.5-13.5 ms with 4-8, the median unchanged. Only set where the user has not,
  // and only where the default would be fewer than 4; GPU drivers ignore the variable.
  if (qEnvironmentVariableIsEmpty("LP_NUM_THREADS") && std::thread::hardware_concurrency() < 4)
    qputenv("LP_NUM_THREADS", "4");
}

bool VtkViewWidget::isOpenGLAvailable() {
  QOpenGLContext probe;
  probe.setFormat(vtkSurfaceFormat());
  if (!probe.create()) return false;
  const QSurfaceFormat format = probe.format();
  return format.majorVersion() > 3 || (format.majorVersion() == 3 && format.minorVersion() >= 2);
}

vtkRenderer* VtkViewWidget::renderer() const { return renderer_; }

vtkRenderWindow* VtkViewWidget::renderWindow() const { return renderWindow_; }

void VtkViewWidget::requestRender() { update(); }

void VtkViewWidget::initializeGL() {
  QOpenGLContext* glContext = context();
  if (!glContext || !glContext->isValid()) return;  // e.g. the offscreen platform
  // A widget moved to another top-level window gets a new context: start again.
  QObject::disconnect(contextConnection_);
  releaseGraphics();
  contextConnection_ = connect(glContext, &QOpenGLContext::aboutToBeDestroyed, this,
                               &VtkViewWidget::releaseGraphics, Qt::DirectConnection);

  renderWindow_->SetOwnContext(false);
  // A core profile has no wide lines; VTK then draws them with its own shaders.
  renderWindow_->SetForceMaximumHardwareLineWidth(1.0f);
  renderWindow_->SetReadyForRendering(true);
  renderWindow_->GetState()->Reset();
  renderWindow_->OpenGLInitContext();
  graphicsInitialized_ = true;
  resizeGL(width(), height());
}

void VtkViewWidget::resizeGL(int, int) {
  // VTK works in device pixels; Qt hands over logical ones.
  const qreal ratio = devicePixelRatioF();
  const int w = std::max(1, static_cast<int>(std::lround(width() * ratio)));
  const int h = std::max(1, static_cast<int>(std::lround(height() * ratio)));
  interactor_->UpdateSize(w, h);  // also resizes the render window
}

void VtkViewWidget::paintGL() {
  if (!graphicsInitialized_ || !context() || !isValid()) return;
  vtkOpenGLState* state = renderWindow_->GetState();
  inPaint_ = true;
  state->Reset();
  state->Push();
  state->vtkglDepthMask(GL_TRUE);  // Qt may leave depth writes off; VTK clears depth
  renderWindow_->Render();
  state->Pop();

  state->Reset();
  state->Push();
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  state->vtkglDrawBuffer(GL_COLOR_ATTACHMENT0);
  state->vtkglDisable(GL_SCISSOR_TEST);
  int source[2] = {0, 0};
  renderWindow_->GetRenderFramebuffer()->GetLastSize(source);
  const qreal ratio = devicePixelRatioF();
  const int w = static_cast<int>(std::lround(width() * ratio));
  const int h = static_cast<int>(std::lround(height() * ratio));
  // Same size (the usual case): a plain copy. Measured under llvmpipe, the filtered blit and
  // the alpha clear that used to follow it took 1.1 ms of a 16 ms drag step; this takes 0.1.
  const bool sameSize = source[0] == w && source[1] == h;
  renderWindow_->BlitDisplayFramebuffer(0, 0, 0, source[0], source[1], 0, 0, w, h,
                                        GL_COLOR_BUFFER_BIT, sameSize ? GL_NEAREST : GL_LINEAR);
  state->Pop();
  inPaint_ = false;
}

void VtkViewWidget::releaseGraphics() {
  if (!graphicsInitialized_) return;
  graphicsInitialized_ = false;
  if (context() && context()->isValid()) {
    makeCurrent();  // VTK is not mid-render here, so rebinding Qt's framebuffer is harmless
    renderWindow_->Finalize();
    doneCurrent();
  }
  renderWindow_->SetReadyForRendering(false);
}

void VtkViewWidget::onMakeCurrent(vtkObject*, unsigned long, void*) {
  // Not QOpenGLWidget::makeCurrent(): that rebinds Qt's framebuffer under VTK's and the
  // widget turns black. Only make the context itself current, and only if it is not.
  QOpenGLContext* glContext = context();
  if (glContext && QOpenGLContext::currentContext() != glContext)
    glContext->makeCurrent(glContext->surface());
}

void VtkViewWidget::onIsCurrent(vtkObject*, unsigned long, void* callData) {
  auto* current = static_cast<bool*>(callData);
  *current = context() != nullptr && QOpenGLContext::currentContext() == context();
}

void VtkViewWidget::onFrame(vtkObject*, unsigned long, void*) {
  // A render started outside paintGL (someone called Render()) reaches the screen only
  // through a repaint.
  if (!inPaint_) update();
}

void VtkViewWidget::onInteractorRender(vtkObject*, unsigned long, void*) { update(); }

void VtkViewWidget::setEventPosition(const QPointF& position, Qt::KeyboardModifiers modifiers,
                                     int repeat) {
  const qreal ratio = devicePixelRatioF();
  interactor_->SetAltKey(modifiers.testFlag(Qt::AltModifier) ? 1 : 0);
  interactor_->SetEventInformationFlipY(static_cast<int>(std::lround(position.x() * ratio)),
                                        static_cast<int>(std::lround(position.y() * ratio)),
                                        modifiers.testFlag(Qt::ControlModifier) ? 1 : 0,
                                        modifiers.testFlag(Qt::ShiftModifier) ? 1 : 0, 0, repeat);
}

void VtkViewWidget::forwardButton(QMouseEvent* event, bool press, int repeat) {
  unsigned long vtkEvent = 0;
  switch (event->button()) {
    case Qt::LeftButton:
      vtkEvent = press ? vtkCommand::LeftButtonPressEvent : vtkCommand::LeftButtonReleaseEvent;
      break;
    case Qt::MiddleButton:
      vtkEvent = press ? vtkCommand::MiddleButtonPressEvent : vtkCommand::MiddleButtonReleaseEvent;
      break;
    case Qt::RightButton:
      vtkEvent = press ? vtkCommand::RightButtonPressEvent : vtkCommand::RightButtonReleaseEvent;
      break;
    default:
      event->ignore();
      return;
  }
  setEventPosition(event->position(), event->modifiers(), repeat);
  interactor_->InvokeEvent(vtkEvent);
  event->accept();
}

void VtkViewWidget::mousePressEvent(QMouseEvent* event) { forwardButton(event, true); }

void VtkViewWidget::mouseReleaseEvent(QMouseEvent* event) { forwardButton(event, false); }

void VtkViewWidget::mouseDoubleClickEvent(QMouseEvent* event) { forwardButton(event, true, 1); }

void VtkViewWidget::mouseMoveEvent(QMouseEvent* event) {
  setEventPosition(event->position(), event->modifiers());
  interactor_->InvokeEvent(vtkCommand::MouseMoveEvent);
  event->accept();
}

void VtkViewWidget::wheelEvent(QWheelEvent* event) {
  setEventPosition(event->position(), event->modifiers());
  const QPoint delta = event->angleDelta();
  if (delta.y() > 0) interactor_->InvokeEvent(vtkCommand::MouseWheelForwardEvent);
  if (delta.y() < 0) interactor_->InvokeEvent(vtkCommand::MouseWheelBackwardEvent);
  if (delta.x() > 0) interactor_->InvokeEvent(vtkCommand::MouseWheelRightEvent);
  if (delta.x() < 0) interactor_->InvokeEvent(vtkCommand::MouseWheelLeftEvent);
  event->accept();
}

void VtkViewWidget::forwardKey(QKeyEvent* event, bool press) {
  const QString text = event->text();
  const char keyCode = text.size() == 1 && text.at(0).unicode() < 128 ? text.at(0).toLatin1() : 0;
  const QByteArray textSymbol = keyCode > 32 ? QByteArray(1, keyCode) : QByteArray();
  const char* symbol = keySymbol(event->key());
  if (!symbol && !textSymbol.isEmpty()) symbol = textSymbol.constData();
  const Qt::KeyboardModifiers modifiers = event->modifiers();
  interactor_->SetAltKey(modifiers.testFlag(Qt::AltModifier) ? 1 : 0);
  interactor_->SetKeyEventInformation(modifiers.testFlag(Qt::ControlModifier) ? 1 : 0,
                                      modifiers.testFlag(Qt::ShiftModifier) ? 1 : 0, keyCode,
                                      event->isAutoRepeat() ? 1 : 0, symbol);
  // No CharEvent: the interactor styles' one-letter hotkeys (3 stereo, w wireframe, s
  // surface, r reset to a distant camera, e / q exit, f fly to, p pick, j / t joystick) would
  // surprise; the window offers its own reset-view key and button instead.
  if (press) {
    interactor_->InvokeEvent(vtkCommand::KeyPressEvent);
  } else {
    interactor_->InvokeEvent(vtkCommand::KeyReleaseEvent);
  }
  event->accept();
}

void VtkViewWidget::keyPressEvent(QKeyEvent* event) { forwardKey(event, true); }

void VtkViewWidget::keyReleaseEvent(QKeyEvent* event) { forwardKey(event, false); }

void VtkViewWidget::enterEvent(QEnterEvent* event) {
  setEventPosition(event->position(), event->modifiers());
  interactor_->InvokeEvent(vtkCommand::EnterEvent);
  QOpenGLWidget::enterEvent(event);
}

void VtkViewWidget::leaveEvent(QEvent* event) {
  interactor_->InvokeEvent(vtkCommand::LeaveEvent);
  QOpenGLWidget::leaveEvent(event);
}

}  // namespace motionlab
