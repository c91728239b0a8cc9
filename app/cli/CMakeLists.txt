file(GLOB MOTIONLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(motionlab-cli ${MOTIONLAB_CLI_SOURCES})
target_link_libraries(motionlab-cli PRIVATE motionlab_io motionlab_io_video motionlab_warnings)
install(TARGETS motionlab-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
