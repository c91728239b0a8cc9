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
