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
