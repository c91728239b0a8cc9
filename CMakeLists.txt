cmake_minimum_required(VERSION 3.22)
# C is needed: VTK's MPI module looks for MPI::MPI_C.
project(MotionLab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOTIONLAB_NATIVE "Optimise for this machine's CPU (-march=native); off for distributable packages" ON)
option(MOTIONLAB_BUILD_GUI "Build the Qt 6 / VTK desktop application and its tests" ON)
option(MOTIONLAB_BUILD_TESTS "Build the test suites" ON)

option(MOTIONLAB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (for the unit and CLI tests)" OFF)
option(MOTIONLAB_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang++; instruments core and io)" OFF)
if(MOTIONLAB_SANITIZE OR MOTIONLAB_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MOTIONLAB_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
if(MOTIONLAB_FUZZ)
  # -O1 compiles the instrumented core quickly (the CI smoke run builds it from scratch) and
  # still fuzzes at a useful rate. Assertions stay off as in the release build the users run.
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -g -DNDEBUG")
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
endif()

# Project code is compiled with warnings on; third-party headers come in as SYSTEM.
add_library(motionlab_warnings INTERFACE)
target_compile_options(motionlab_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(MOTIONLAB_NATIVE)
  target_compile_options(motionlab_warnings INTERFACE -march=native)
  # GCC 12 reports (maybe-)uninitialised '__Y' inside its own avx512fintrin.h when Eigen's
  # AVX-512 kernels are inlined (GCC bug 105593, fixed in GCC 13): not our code. Builds
  # with MOTIONLAB_NATIVE=OFF keep both warnings.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(motionlab_warnings INTERFACE -Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Where the bundled data live in the source tree; installed copies go to share/motionlab/data.
set(MOTIONLAB_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/resources/data")
include(GNUInstallDirs)
set(MOTIONLAB_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/motionlab/data")
# Helper programs (the video decoder process) go outside PATH, in libexec/motionlab.
set(MOTIONLAB_INSTALL_LIBEXEC_SUBDIR "${CMAKE_INSTALL_LIBEXECDIR}/motionlab")
set(MOTIONLAB_INSTALL_VIDEO_DECODER
    "${CMAKE_INSTALL_FULL_LIBEXECDIR}/motionlab/motionlab-video-decode")

add_subdirectory(core)
add_subdirectory(app/video_decoder)
add_subdirectory(io)
add_subdirectory(app/cli)

if(MOTIONLAB_BUILD_GUI)
  add_subdirectory(widgets)
  add_subdirectory(app/gui)
endif()

option(MOTIONLAB_BUILD_BENCHMARKS "Build the benchmark programs (bench/)" ON)
if(MOTIONLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(MOTIONLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(DIRECTORY resources/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/motionlab/data)
include(packaging/CPackConfig.cmake)
