# Tier 3 (VTK views): QtTest executables that need a real GL context, run under Xvfb.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets Test)
find_package(VTK 9.1 REQUIRED COMPONENTS ${MOTIONLAB_VTK_COMPONENTS})
find_program(XVFB_RUN xvfb-run)

add_executable(test_vtk_view test_vtk_view.cpp)
set_target_properties(test_vtk_view PROPERTIES AUTOMOC ON)
target_link_libraries(test_vtk_view PRIVATE motionlab_widgets Qt6::Test motionlab_warnings)
vtk_module_autoinit(TARGETS test_vtk_view MODULES ${MOTIONLAB_VTK_LIBRARIES})

if(XVFB_RUN)
  add_test(NAME gui.vtk_view
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:test_vtk_view>)
  # Debian's GLEW is GLX-only: QOpenGLWidget must run on xcb, never on offscreen.
  set_tests_properties(gui.vtk_view PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS gui TIMEOUT 120)
else()
  message(STATUS "xvfb-run not found: gui.vtk_view is not registered")
endif()
