# The desktop application: wiring, actions and settings only.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets Concurrent)
find_package(VTK 9.1 REQUIRED COMPONENTS ${MOTIONLAB_VTK_COMPONENTS})

# The window and its menu handlers (reactions/: one object per action), in a library so the
# app and the GUI tests compile them once.
file(GLOB MOTIONLAB_REACTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reactions/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reactions/*.h)
# Authoring (issue 17): the dock, its undo stack, projects and autosave.
file(GLOB MOTIONLAB_AUTHORING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/authoring/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/authoring/*.h)
add_library(motionlab_window STATIC main_window.cpp main_window_files.cpp main_window_latent.cpp
            main_window.h
            video_controller.cpp video_controller.h foot_contacts.cpp foot_contacts.h
            overlay_job.cpp overlay_job.h
            ${MOTIONLAB_REACTION_SOURCES} ${MOTIONLAB_AUTHORING_SOURCES})
set_target_properties(motionlab_window PROPERTIES AUTOMOC ON)
target_link_libraries(motionlab_window PUBLIC motionlab_widgets Qt6::Concurrent PRIVATE motionlab_warnings)
vtk_module_autoinit(TARGETS motionlab_window MODULES ${MOTIONLAB_VTK_LIBRARIES})
# The user guide (Help > User guide), compiled into the window's library.
qt_add_resources(motionlab_window "user_guide" PREFIX "/guide"
  BASE ${PROJECT_SOURCE_DIR}/resources/guide
  FILES ${PROJECT_SOURCE_DIR}/resources/guide/user_guide.html)

add_executable(motionlab main.cpp)
target_link_libraries(motionlab PRIVATE motionlab_window motionlab_warnings)
target_compile_definitions(motionlab PRIVATE MOTIONLAB_VERSION="${PROJECT_VERSION}")
vtk_module_autoinit(TARGETS motionlab MODULES ${MOTIONLAB_VTK_LIBRARIES})
install(TARGETS motionlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
