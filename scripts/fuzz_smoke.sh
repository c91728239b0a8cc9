#!/usr/bin/env bash
# The CI smoke run of the libFuzzer targets (tests/fuzz): builds them with clang++ and
# -fsanitize=fuzzer,address,undefined in ${FUZZ_BUILD_DIR:-build-fuzz} and runs each for
# ${FUZZ_SECONDS:-30} s on its seed corpus and dictionary; fails on any crash, sanitizer report,
# timeout or memory blow-up (tests/fuzz/run_fuzzer.sh). Skipped, with a message, without clang.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
seconds="${FUZZ_SECONDS:-30}"
if ! command -v clang++ >/dev/null || ! command -v clang >/dev/null; then
  echo "fuzz-smoke: skipped (no clang++; install Debian's clang and libclang-rt-dev)"
  exit 0
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DMOTIONLAB_FUZZ=ON -DMOTIONLAB_FUZZ_SECONDS="$seconds" \
  -DMOTIONLAB_BUILD_GUI=OFF -DMOTIONLAB_BUILD_BENCHMARKS=OFF -DMOTIONLAB_NATIVE=OFF >/dev/null
targets=(fuzz_asf fuzz_amc fuzz_bvh fuzz_csv fuzz_gp_model fuzz_crbm_model fuzz_video fuzz_video_stream)
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
ctest --test-dir "$build" -L '^fuzz$' --output-on-failure -j "$(nproc)"
