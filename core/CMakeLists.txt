# The model core: Eigen and the standard library only.
file(GLOB MOTIONLAB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB MOTIONLAB_CORE_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)

# Enforce the layering at configure time: no Qt, VTK, OpenCV or upper-layer header in core.
foreach(source IN LISTS MOTIONLAB_CORE_SOURCES MOTIONLAB_CORE_HEADERS)
  file(STRINGS ${source} forbidden REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](Q[A-Za-z]|qt|vtk|opencv|io/|widgets/|app/)")
  if(forbidden)
    message(FATAL_ERROR "core/ must not depend on Qt, VTK, OpenCV or upper layers: ${source}: ${forbidden}")
  endif()
endforeach()

add_library(motionlab_core STATIC ${MOTIONLAB_CORE_SOURCES} ${MOTIONLAB_CORE_HEADERS})
target_include_directories(motionlab_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motionlab_core PUBLIC Eigen3::Eigen PRIVATE motionlab_warnings)
target_precompile_headers(motionlab_core PRIVATE <Eigen/Dense> <vector> <string>)

# Belt and braces: the core's link interface must stay Eigen-only.
get_target_property(core_links motionlab_core LINK_LIBRARIES)
foreach(lib IN LISTS core_links)
  if(lib MATCHES "Qt|VTK|vtk|opencv")
    message(FATAL_ERROR "motionlab_core must not link ${lib}")
  endif()
endforeach()
