# Qt 6 widgets and VTK views. Depends on core and io, Qt Widgets/OpenGLWidgets, VTK, QCustomPlot.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets OpenGL OpenGLWidgets PrintSupport Concurrent Svg)
# QCustomPlot's package expects Qt6::PrintSupport to exist already.
find_package(QCustomPlotQt6 REQUIRED)
# An explicit list: without COMPONENTS VTK drags in GUISupportQt, which loads Qt 5.
# Cached so that app/gui and tests/gui find and autoinit the same modules.
set(MOTIONLAB_VTK_COMPONENTS
  CommonCore CommonDataModel CommonColor FiltersSources FiltersCore
  RenderingCore RenderingOpenGL2 RenderingUI RenderingFreeType RenderingAnnotation
  InteractionStyle
  CACHE INTERNAL "VTK components of the widgets")
find_package(VTK 9.1 REQUIRED COMPONENTS ${MOTIONLAB_VTK_COMPONENTS})
set(MOTIONLAB_VTK_LIBRARIES ${VTK_LIBRARIES} CACHE INTERNAL "VTK modules the widgets link")

file(GLOB MOTIONLAB_WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB MOTIONLAB_WIDGETS_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(motionlab_widgets STATIC ${MOTIONLAB_WIDGETS_SOURCES} ${MOTIONLAB_WIDGETS_HEADERS})
set_target_properties(motionlab_widgets PROPERTIES AUTOMOC ON)
# Qt and VTK are imported targets, so their include directories are SYSTEM: project code
# keeps its warnings, third-party headers add none.
target_link_libraries(motionlab_widgets
  PUBLIC motionlab_io Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL Qt6::PrintSupport Qt6::Concurrent
         Qt6::Svg
         QCustomPlotQt6::QCustomPlotQt6 ${VTK_LIBRARIES}
  PRIVATE motionlab_warnings)
vtk_module_autoinit(TARGETS motionlab_widgets MODULES ${VTK_LIBRARIES})
# The video panels (video_*.cpp): io/video.h, and OpenCV core / imgproc for the frame images.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
target_link_libraries(motionlab_widgets PUBLIC motionlab_io_video PRIVATE opencv_core opencv_imgproc)
target_include_directories(motionlab_widgets SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_precompile_headers(motionlab_widgets PRIVATE
  <Eigen/Core> <vector> <QtWidgets/QWidget> <QtOpenGLWidgets/QOpenGLWidget>
  <vtkSmartPointer.h> <vtkRenderer.h> <vtkActor.h>)
