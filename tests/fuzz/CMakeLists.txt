# libFuzzer targets, one per parser entry point (ASF, AMC, BVH, CSV, GP model file, CRBM model
# file, the video readers' raw frames / names / options, a video container through the decoder
# helper and OpenCV, the stream that helper sends),
# each with a seed corpus (the bundled and test data and the bad-input corpus) and a
# dictionary of the format's keywords. Built only in a clang build configured with
# -DMOTIONLAB_FUZZ=ON (which instruments core and io too); skipped with a message otherwise.
# ctest -L '^fuzz$' runs each for MOTIONLAB_FUZZ_SECONDS (the CI smoke run).
if(NOT MOTIONLAB_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "MOTIONLAB_FUZZ: libFuzzer needs clang++ (Debian's clang package); fuzz targets skipped")
  return()
endif()
set(MOTIONLAB_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest -L fuzz")

set(data ${PROJECT_SOURCE_DIR}/tests/data)
set(fuzz_seeds_asf ${data}/asf ${data}/bad ${MOTIONLAB_SOURCE_DATA_DIR}/cmu35/35.asf)
set(fuzz_seeds_amc ${data}/asf ${data}/bad)
set(fuzz_seeds_bvh ${data}/bvh ${data}/bad)
set(fuzz_seeds_csv ${data}/bad ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
set(fuzz_seeds_gp_model ${data}/bad ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
set(fuzz_seeds_crbm_model ${data}/bad ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
set(fuzz_seeds_video ${CMAKE_CURRENT_SOURCE_DIR}/seeds/video)
set(fuzz_seeds_video_container ${CMAKE_CURRENT_SOURCE_DIR}/seeds/video_container)
set(fuzz_seeds_video_stream ${CMAKE_CURRENT_SOURCE_DIR}/seeds/video_stream)

# The container target shares the video dictionary (it holds the AVI chunk ids).
foreach(format asf amc bvh csv gp_model crbm_model video video_stream)
  set(dict_${format} ${format})
endforeach()
set(dict_video_container video)
foreach(format asf amc bvh csv gp_model crbm_model video video_container video_stream)
  add_executable(fuzz_${format} fuzz_${format}.cpp fuzz_support.h fuzz_video_support.h)
  target_link_libraries(fuzz_${format} PRIVATE motionlab_io motionlab_warnings)
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz.${format}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${format}>
                   ${MOTIONLAB_FUZZ_SECONDS} ${CMAKE_CURRENT_SOURCE_DIR}/dict/${dict_${format}}.dict
                   ${fuzz_seeds_${format}})
  math(EXPR timeout "${MOTIONLAB_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz.${format} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endforeach()
target_link_libraries(fuzz_video PRIVATE motionlab_io_video)
target_link_libraries(fuzz_video_container PRIVATE motionlab_io_video)
# The stream parser includes io/video_container.h, which uses cv::Mat.
find_package(OpenCV REQUIRED COMPONENTS core)
target_link_libraries(fuzz_video_stream PRIVATE motionlab_io_video opencv_core)
target_include_directories(fuzz_video_stream SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Not in the CI smoke run (label fuzz-container, not fuzz): every input starts the decoder
# helper process twice (probe, read), about 1.3 inputs/s under ASan, so 30 s would test ~40
# inputs. In process it found an out-of-bounds read inside Debian's libswscale (FFmpeg 5.1) on
# an MJPEG AVI whose frames change size (tests/fuzz/findings/); since containers are decoded in
# the helper, such a crash is a VideoError here (docs/BENCHMARKS.md, "Fuzzing the parsers").
set_tests_properties(fuzz.video_container PROPERTIES LABELS fuzz-container)
target_compile_definitions(fuzz_amc PRIVATE MOTIONLAB_FUZZ_SKELETON="${data}/asf/tiny.asf")
