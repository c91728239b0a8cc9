# Micro-benchmarks (not run by ctest). Built by: ninja motionlab_bench_psi
add_executable(motionlab_bench_psi psi_benchmark.cpp)
target_link_libraries(motionlab_bench_psi PRIVATE motionlab_core motionlab_warnings)
