#pragma once
// A QOpenGLWidget that hosts a VTK render window. Debian's VTK Qt module is built against
// Qt 5, so this small adapter takes the place of QVTKOpenGLNativeWidget: VTK renders into
// its own framebuffer inside Qt's context and paintGL blits the result into the widget.
#include <vtkSmartPointer.h>
#include <QOpenGLWidget>
#include <vector>

class QSurfaceFormat;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkObject;
class vtkRenderWindow;
class vtkRenderer;

namespace motionlab {

class VtkViewWidget : public QOpenGLWidget {
  Q_OBJECT

 public:
  explicit VtkViewWidget(QWidget* parent = nullptr);
  ~VtkViewWidget() override;

  // The format VTK 9.1 needs: OpenGL 3.2 core, depth 24, alpha 8, no multisampling.
  static QSurfaceFormat vtkSurfaceFormat();
  // Call before constructing the QApplication: sets vtkSurfaceFormat() as the default and
  // picks the xcb platform unless QT_QPA_PLATFORM is set (Debian's GLEW is GLX-only).
  static void prepareApplication();
  // Whether this platform can create the context VTK needs. Needs a QGuiApplication. Qt 6.4
  // crashes when a window holding any QOpenGLWidget is shown without one (offscreen
  // platform): check first and do not show a view there.
  static bool isOpenGLAvailable();

  vtkRenderer* renderer() const;
  vtkRenderWindow* renderWindow() const;
  // Schedules a repaint; VTK renders inside the next paintGL.
  void requestRender();

 protected:
  void initializeGL() override;
  void resizeGL(int width, int height) override;
  void paintGL() override;

  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void keyReleaseEvent(QKeyEvent* event) override;
  void enterEvent(QEnterEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void onMakeCurrent(vtkObject* caller, unsigned long event, void* callData);
  void onIsCurrent(vtkObject* caller, unsigned long event, void* callData);
  void onFrame(vtkObject* caller, unsigned long event, void* callData);
  void onInteractorRender(vtkObject* caller, unsigned long event, void* callData);
  void releaseGraphics();
  // Sets position and modifiers on the interactor, in device pixels with y up.
  void setEventPosition(const QPointF& position, Qt::KeyboardModifiers modifiers, int repeat = 0);
  void forwardButton(QMouseEvent* event, bool press, int repeat = 0);
  void forwardKey(QKeyEvent* event, bool press);

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> renderWindow_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  std::vector<unsigned long> windowObservers_;
  unsigned long interactorObserver_ = 0;
  QMetaObject::Connection contextConnection_;
  bool graphicsInitialized_ = false;
  bool inPaint_ = false;
};

}  // namespace motionlab
