# File formats and data sets. Depends on core only (OpenCV will come for video only).
file(GLOB MOTIONLAB_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB MOTIONLAB_IO_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(motionlab_io STATIC ${MOTIONLAB_IO_SOURCES} ${MOTIONLAB_IO_HEADERS})
target_link_libraries(motionlab_io PUBLIC motionlab_core PRIVATE motionlab_warnings)
target_compile_definitions(motionlab_io PRIVATE
  MOTIONLAB_SOURCE_DATA_DIR="${MOTIONLAB_SOURCE_DATA_DIR}"
  MOTIONLAB_INSTALL_DATA_DIR="${MOTIONLAB_INSTALL_DATA_DIR}")
target_precompile_headers(motionlab_io PRIVATE <Eigen/Dense> <vector> <string> <fstream>)
