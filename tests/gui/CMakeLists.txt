# Tier 3 (VTK views): QtTest executables that need a real GL context, run under Xvfb.
# Tier 2 (widgets without GL): QtTest on the offscreen platform.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets Test)
find_package(VTK 9.1 REQUIRED COMPONENTS ${MOTIONLAB_VTK_COMPONENTS})
find_program(XVFB_RUN xvfb-run)

function(motionlab_gui_test target)
  add_executable(${target} ${ARGN})
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_link_libraries(${target} PRIVATE motionlab_widgets Qt6::Test motionlab_warnings)
  vtk_module_autoinit(TARGETS ${target} MODULES ${MOTIONLAB_VTK_LIBRARIES})
endfunction()

motionlab_gui_test(test_vtk_view test_vtk_view.cpp)
motionlab_gui_test(test_latent_view test_latent_view.cpp)
motionlab_gui_test(test_training_dashboard test_training_dashboard.cpp)
motionlab_gui_test(test_channel_plot test_channel_plot.cpp)
motionlab_gui_test(test_plot_fitting test_plot_fitting.cpp)
motionlab_gui_test(test_walk_model_form test_walk_model_form.cpp)
# The whole window (app/gui's motionlab_window library: the window and its reactions).
motionlab_gui_test(test_app_smoke test_app_smoke.cpp)
target_link_libraries(test_app_smoke PRIVATE motionlab_window)
motionlab_gui_test(test_main_window_state test_main_window_state.cpp)
target_link_libraries(test_main_window_state PRIVATE motionlab_window)
target_compile_definitions(test_main_window_state PRIVATE MOTIONLAB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
motionlab_gui_test(test_window_fits_screen test_window_fits_screen.cpp)
target_link_libraries(test_window_fits_screen PRIVATE motionlab_window)
motionlab_gui_test(test_latent_colouring test_latent_colouring.cpp)
target_link_libraries(test_latent_colouring PRIVATE motionlab_window)
target_compile_definitions(test_latent_colouring PRIVATE MOTIONLAB_SOURCE_DATA_DIR="${MOTIONLAB_SOURCE_DATA_DIR}")
motionlab_gui_test(test_foot_contacts test_foot_contacts.cpp)
target_link_libraries(test_foot_contacts PRIVATE motionlab_window)
motionlab_gui_test(test_window_behaviour test_window_behaviour.cpp)
target_link_libraries(test_window_behaviour PRIVATE motionlab_window)
target_compile_definitions(test_window_behaviour PRIVATE MOTIONLAB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
# Playback on the data's clock (no GL); the analysts' tools: close a data set, figure export,
# the Taylor reconstruction panel.
motionlab_gui_test(test_playback_clock test_playback_clock.cpp)
motionlab_gui_test(test_analyst_tools test_analyst_tools.cpp)
target_link_libraries(test_analyst_tools PRIVATE motionlab_window)
target_compile_definitions(test_analyst_tools PRIVATE MOTIONLAB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
# Authoring (app/gui/authoring/): undo, drag, projects, recovery, on a small CMU-35 GP-LVM.
motionlab_gui_test(test_authoring test_authoring.cpp)
target_link_libraries(test_authoring PRIVATE motionlab_window)
# The Video dock (widgets/video_*, app/gui/video_controller) on the bundled Missa clip.
motionlab_gui_test(test_video_dock test_video_dock.cpp)
motionlab_gui_test(test_video_window test_video_window.cpp)
target_link_libraries(test_video_window PRIVATE motionlab_window)
foreach(name video_dock video_window)
  target_compile_definitions(test_${name} PRIVATE
    MOTIONLAB_VIDEO_DIR="${PROJECT_SOURCE_DIR}/resources/data/video")
endforeach()

# No GL in the dashboard or the channel plot: the offscreen platform, no X server needed.
foreach(name training_dashboard channel_plot playback_clock plot_fitting walk_model_form)
  add_test(NAME gui.${name} COMMAND test_${name})
  set_tests_properties(gui.${name} PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS gui TIMEOUT 120)
endforeach()

if(XVFB_RUN)
  foreach(name vtk_view latent_view latent_colouring app_smoke main_window_state analyst_tools
          foot_contacts)
    add_test(NAME gui.${name}
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:test_${name}>)
    # Debian's GLEW is GLX-only: QOpenGLWidget must run on xcb, never on offscreen.
    set_tests_properties(gui.${name} PROPERTIES
      ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS gui TIMEOUT 120)
  endforeach()
  add_test(NAME gui.window_behaviour
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:test_window_behaviour>)
  set_tests_properties(gui.window_behaviour PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS gui TIMEOUT 120)
  # A laptop screen, and one at 150% scaling (910 x 512 logical pixels).
  add_test(NAME gui.fits_1280x720
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:test_window_fits_screen>)
  add_test(NAME gui.fits_1366x768_scale_1.5
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1366x768x24" $<TARGET_FILE:test_window_fits_screen>)
  set_tests_properties(gui.fits_1280x720 PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS gui TIMEOUT 120)
  set_tests_properties(gui.fits_1366x768_scale_1.5 PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=xcb;QT_SCALE_FACTOR=1.5" LABELS gui TIMEOUT 120)
  # The video panels by pixel statistics, at the README screenshot's screen size.
  foreach(name video_dock video_window)
    add_test(NAME gui.${name}
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1366x768x24" $<TARGET_FILE:test_${name}>)
    set_tests_properties(gui.${name} PROPERTIES
      ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS gui TIMEOUT 120)
  endforeach()
  add_test(NAME gui.authoring
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1366x768x24" $<TARGET_FILE:test_authoring>)
  set_tests_properties(gui.authoring PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS gui TIMEOUT 120)
else()
  message(STATUS "xvfb-run not found: the GL tests (gui.vtk_view, gui.latent_view, gui.app_smoke) are not registered")
endif()

# The application's command-line checks run before any window opens: no X server needed.
add_test(NAME gui.command_line
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/command_line_cases.sh $<TARGET_FILE:motionlab>)
set_tests_properties(gui.command_line PROPERTIES
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS gui TIMEOUT 60)
