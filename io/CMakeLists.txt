# File formats and data sets. Depends on core only (OpenCV will come for video only).
file(GLOB MOTIONLAB_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB MOTIONLAB_IO_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
# Video (OpenCV) is its own target, so only what reads video links OpenCV.
list(FILTER MOTIONLAB_IO_SOURCES EXCLUDE REGEX "/video[^/]*\\.cpp$")
list(FILTER MOTIONLAB_IO_HEADERS EXCLUDE REGEX "/video[^/]*\\.h$")
add_library(motionlab_io STATIC ${MOTIONLAB_IO_SOURCES} ${MOTIONLAB_IO_HEADERS})
target_link_libraries(motionlab_io PUBLIC motionlab_core PRIVATE motionlab_warnings)
target_compile_definitions(motionlab_io PRIVATE
  MOTIONLAB_SOURCE_DATA_DIR="${MOTIONLAB_SOURCE_DATA_DIR}"
  MOTIONLAB_INSTALL_DATA_DIR="${MOTIONLAB_INSTALL_DATA_DIR}")
target_precompile_headers(motionlab_io PRIVATE <Eigen/Dense> <vector> <string> <fstream>)

# Video readers and writers: OpenCV core / imgproc / imgcodecs / videoio only (never highgui).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
file(GLOB MOTIONLAB_IO_VIDEO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/video*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/video*.h)
add_library(motionlab_io_video STATIC ${MOTIONLAB_IO_VIDEO_SOURCES})
target_link_libraries(motionlab_io_video PUBLIC motionlab_io
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
                              motionlab_warnings)
target_include_directories(motionlab_io_video SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Containers are decoded by the helper motionlab-video-decode (app/video_decoder/): where to
# find it in the build tree and once installed; it is built before anything reading video.
target_compile_definitions(motionlab_io_video PRIVATE
  MOTIONLAB_BUILD_VIDEO_DECODER="$<TARGET_FILE:motionlab-video-decode>"
  MOTIONLAB_INSTALL_VIDEO_DECODER="${MOTIONLAB_INSTALL_VIDEO_DECODER}"
  MOTIONLAB_LIBEXEC_RELATIVE="${MOTIONLAB_INSTALL_LIBEXEC_SUBDIR}")
add_dependencies(motionlab_io_video motionlab-video-decode)
