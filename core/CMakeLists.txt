# The model core: Eigen and the standard library only, one static library built from the
# family folders below (see core/README.md and docs/ARCHITECTURE.md).
#
# Each folder may include only the folders listed after it (and itself). A new folder must be
# added here, or configuring fails: every core source belongs to a family.
set(MOTIONLAB_CORE_LAYERS
  "numerics:"
  "motion:numerics"
  "physics:numerics,motion"
  "gp:numerics,motion"
  "rbm:numerics,motion"
  "authoring:numerics,motion,physics,gp,rbm"
  "experiments:numerics,motion,physics,gp,rbm")

file(GLOB_RECURSE MOTIONLAB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB_RECURSE MOTIONLAB_CORE_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)

set(known_folders "")
foreach(layer IN LISTS MOTIONLAB_CORE_LAYERS)
  string(REPLACE ":" ";" parts "${layer}")
  list(GET parts 0 folder)
  list(APPEND known_folders ${folder})
  list(LENGTH parts part_count)
  set(allowed_${folder} ${folder})
  if(part_count GREATER 1)
    list(GET parts 1 below)
    string(REPLACE "," ";" below "${below}")
    list(APPEND allowed_${folder} ${below})
  endif()
endforeach()

# Enforce the layering at configure time: no Qt, VTK, OpenCV or upper-layer header in core,
# and no core folder including one it does not build on.
foreach(source IN LISTS MOTIONLAB_CORE_SOURCES MOTIONLAB_CORE_HEADERS)
  file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${source})
  string(REGEX MATCH "^[a-z_]+/[^/]+$" in_family "${relative}")
  if(NOT in_family)
    message(FATAL_ERROR "core/${relative}: every core file lives in one family folder (${known_folders})")
  endif()
  string(REGEX REPLACE "/.*" "" folder "${relative}")
  if(NOT folder IN_LIST known_folders)
    message(FATAL_ERROR "core/${relative}: unknown core folder '${folder}' (add it to MOTIONLAB_CORE_LAYERS in core/CMakeLists.txt)")
  endif()
  file(STRINGS ${source} forbidden REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](Q[A-Za-z]|qt|vtk|opencv|io/|widgets/|app/)")
  if(forbidden)
    message(FATAL_ERROR "core/ must not depend on Qt, VTK, OpenCV or upper layers: ${source}: ${forbidden}")
  endif()
  file(STRINGS ${source} core_includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"core/")
  foreach(line IN LISTS core_includes)
    string(REGEX REPLACE ".*\"core/([a-z_]+)/.*" "\\1" included "${line}")
    if(NOT included IN_LIST allowed_${folder})
      message(FATAL_ERROR "core/${folder} must not include core/${included} (allowed: ${allowed_${folder}}): ${source}: ${line}")
    endif()
  endforeach()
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
