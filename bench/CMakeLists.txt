# Micro-benchmarks (not run by ctest). Built by: ninja motionlab_bench_psi
add_executable(motionlab_bench_psi psi_benchmark.cpp)
target_link_libraries(motionlab_bench_psi PRIVATE motionlab_core motionlab_warnings)

# CRBM CD-1 throughput and AIS timing (bench/run_crbm_benchmarks.sh runs it beside PyTorch).
# Built by: ninja motionlab_bench_crbm
add_executable(motionlab_bench_crbm crbm_benchmark.cpp)
target_link_libraries(motionlab_bench_crbm PRIVATE motionlab_io motionlab_warnings)

# One VGPDS / Bayesian GP-LVM bound + gradient on CMU-35. Built by: ninja motionlab_bench_vgpds
add_executable(motionlab_bench_vgpds vgpds_benchmark.cpp)
target_link_libraries(motionlab_bench_vgpds PRIVATE motionlab_io motionlab_warnings)

# One VGPDS bound + gradient on raw-pixel video sizes (dog, ocean, Missa; the Y Y^T path).
# Built by: ninja motionlab_bench_video
add_executable(motionlab_bench_video video_benchmark.cpp)
target_link_libraries(motionlab_bench_video PRIVATE motionlab_core motionlab_warnings)

# Authoring on the CMU-35 model size: decode cost, confidence field, latent IK time and accuracy
# on 35_29. Built by: ninja motionlab_bench_authoring
add_executable(motionlab_bench_authoring authoring_benchmark.cpp)
target_link_libraries(motionlab_bench_authoring PRIVATE motionlab_io motionlab_warnings)

# Gait of generated walks (CRBM / conditional DBN) against the CMU-35 training walks (issue 16).
# Built by: ninja motionlab_bench_gait
add_executable(motionlab_bench_gait gait_benchmark.cpp)
target_link_libraries(motionlab_bench_gait PRIVATE motionlab_io motionlab_warnings)

# Authoring in the window (issue 17's GUI): mouse move on the latent editor -> skeleton frame
# swapped, and the 150 x 150 confidence background. Run under xvfb. Built by: ninja
# motionlab_bench_authoring_drag
if(TARGET motionlab_window)
  find_package(Qt6 6.2 REQUIRED COMPONENTS Test)
  find_package(VTK 9.1 REQUIRED COMPONENTS ${MOTIONLAB_VTK_COMPONENTS})
  add_executable(motionlab_bench_authoring_drag authoring_drag_benchmark.cpp)
  target_link_libraries(motionlab_bench_authoring_drag PRIVATE motionlab_window Qt6::Test motionlab_warnings)
  vtk_module_autoinit(TARGETS motionlab_bench_authoring_drag MODULES ${MOTIONLAB_VTK_LIBRARIES})
endif()

# What decoding video containers in the helper process costs against decoding them in process.
# Built by: ninja motionlab_bench_video_read
find_package(OpenCV REQUIRED COMPONENTS core videoio)
add_executable(motionlab_bench_video_read video_read_benchmark.cpp)
target_include_directories(motionlab_bench_video_read SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(motionlab_bench_video_read PRIVATE motionlab_io_video opencv_core
                      opencv_videoio motionlab_warnings)
