# motionlab-video-decode: the helper process that decodes video containers (io/video_container.h
# runs it), installed outside PATH in libexec/motionlab/.
find_package(OpenCV REQUIRED COMPONENTS core videoio)
add_executable(motionlab-video-decode main.cpp)
target_include_directories(motionlab-video-decode PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(motionlab-video-decode SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(motionlab-video-decode PRIVATE opencv_core opencv_videoio motionlab_warnings)
install(TARGETS motionlab-video-decode RUNTIME DESTINATION ${MOTIONLAB_INSTALL_LIBEXEC_SUBDIR})
