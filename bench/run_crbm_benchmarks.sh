#!/usr/bin/env bash
# Runs the CRBM benchmarks in one go: CD-1 throughput in C++ (motionlab_bench_crbm, one
# thread) and in PyTorch on the CPU (bench/crbm_cd1_torch.py, float64, one thread), their
# ratio, and the AIS timing on the CMU-35 test trial (single precision, then double on a shorter
# schedule, on one CRBM trained as `reproduce cmu35` trains it).
# Usage: bench/run_crbm_benchmarks.sh [BUILD_DIR] [AIS_TRANSITIONS]
#   BUILD_DIR        where motionlab_bench_crbm was built (default build-crbm)
#   AIS_TRANSITIONS  14500 = the full schedule (default); fewer to extrapolate quickly
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../build-crbm}"
transitions="${2:-14500}"
bench="$build/bench/motionlab_bench_crbm"
[ -x "$bench" ] || { echo "no $bench: ninja -C $build motionlab_bench_crbm" >&2; exit 1; }
export MOTIONLAB_DATA_DIR="${MOTIONLAB_DATA_DIR:-$here/../resources/data}"

echo "== CD-1 throughput (order 3, 150 hidden, D = 59, batches of 100, one thread)"
cpp_out="$(OMP_NUM_THREADS=1 "$bench" cd1)"; echo "$cpp_out"
cpp="$(grep '^cd1 frames/s' <<<"$cpp_out" | awk '{print $3}')"
# The first Python that has torch (Debian's python3-torch lives under /usr/bin/python3).
py=""
for candidate in "${PYTHON:-}" python3 /usr/bin/python3; do
  if [ -n "$candidate" ] && "$candidate" -c 'import torch' 2>/dev/null; then py="$candidate"; break; fi
done
if [ -n "$py" ]; then
  torch_out="$(OMP_NUM_THREADS=1 "$py" "$here/crbm_cd1_torch.py")"; echo "$torch_out"
  torch="$(grep '^torch cd1 frames/s' <<<"$torch_out" | awk '{print $4}')"
  "$py" -c "print(f'C++ / PyTorch = {$cpp / $torch:.2f}x (target >= 3x)')"
else
  echo "PyTorch is not installed (Debian: apt-get install -y python3-torch); skipping the reference"
fi

model="$(mktemp -d)/crbm400.crbm"; trap 'rm -rf "$(dirname "$model")"' EXIT
echo "== AIS on every usable frame of 35_29 (100 chains, $transitions transitions, single precision)"
"$bench" ais --transitions "$transitions" --model "$model"  # trains and saves the CRBM first
short=$(( transitions < 1000 ? transitions : 1000 ))
echo "== the same in double precision ($short transitions, extrapolated)"
"$bench" ais --transitions "$short" --model "$model" --precision double
