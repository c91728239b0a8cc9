find_package(GTest REQUIRED)
include(GoogleTest)

# Tier 1 (core, io): one GoogleTest executable over every tests/unit/<folder>/*.cpp; the
# folders mirror core/ (numerics, motion, gp, rbm, experiments, ...) plus io/.
file(GLOB_RECURSE MOTIONLAB_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(motionlab_unit_tests ${MOTIONLAB_UNIT_TEST_SOURCES})
# The shared fixtures (test_support.h, rbm_test_support.h) sit at the top of tests/unit.
target_include_directories(motionlab_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_link_libraries(motionlab_unit_tests PRIVATE motionlab_io motionlab_io_video GTest::gtest GTest::gtest_main motionlab_warnings)
target_compile_definitions(motionlab_unit_tests PRIVATE
  MOTIONLAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MOTIONLAB_SOURCE_DATA_DIR="${MOTIONLAB_SOURCE_DATA_DIR}")
target_precompile_headers(motionlab_unit_tests PRIVATE <Eigen/Dense> <gtest/gtest.h> <vector> <string>)
gtest_discover_tests(motionlab_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Tier 4 (end to end): the CLI on the bundled data and on the bad-input corpus.
add_subdirectory(cli)

# libFuzzer targets (clang builds with -DMOTIONLAB_FUZZ=ON only; ctest -L fuzz).
add_subdirectory(fuzz)

if(MOTIONLAB_BUILD_GUI)
  add_subdirectory(gui)
endif()
