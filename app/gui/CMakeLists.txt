# The desktop application: wiring, actions and settings only.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets Concurrent)
find_package(VTK 9.1 REQUIRED COMPONENTS ${MOTIONLAB_VTK_COMPONENTS})

add_executable(motionlab main.cpp main_window.cpp main_window.h)
set_target_properties(motionlab PROPERTIES AUTOMOC ON)
target_link_libraries(motionlab PRIVATE motionlab_widgets Qt6::Concurrent motionlab_warnings)
target_compile_definitions(motionlab PRIVATE MOTIONLAB_VERSION="${PROJECT_VERSION}")
vtk_module_autoinit(TARGETS motionlab MODULES ${MOTIONLAB_VTK_LIBRARIES})
install(TARGETS motionlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
