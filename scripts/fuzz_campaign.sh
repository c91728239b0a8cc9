#!/usr/bin/env bash
# The longer fuzzing campaign of issue 19 (docs/BENCHMARKS.md, "Fuzzing the parsers"): each
# libFuzzer target of an existing clang build (scripts/fuzz_smoke.sh makes build-fuzz) runs
# until RUNS executions (default 10 million) or SECONDS (default 3600) have passed, whichever
# comes first, on the same seeds and dictionaries as the smoke run; prints each target's
# executions, coverage and peak memory, and fails on the first finding.
# Usage: scripts/fuzz_campaign.sh [TARGET...]   (default: all eight, fastest first)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
runs="${RUNS:-10000000}"
seconds="${SECONDS_PER_TARGET:-3600}"
data="$root/tests/data"
fuzz="$root/tests/fuzz"
seeds_for() {
  case "$1" in
    asf) echo "$data/asf $data/bad $root/resources/data/cmu35/35.asf" ;;
    amc) echo "$data/asf $data/bad" ;;
    bvh) echo "$data/bvh $data/bad" ;;
    csv | gp_model | crbm_model) echo "$data/bad $fuzz/seeds" ;;
    video) echo "$fuzz/seeds/video" ;;
    video_container) echo "$fuzz/seeds/video_container" ;;
    video_stream) echo "$fuzz/seeds/video_stream" ;;
    *) echo "fuzz-campaign: unknown target '$1'" >&2; exit 2 ;;
  esac
}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(amc csv asf gp_model crbm_model bvh video video_stream video_container)
for format in "${targets[@]}"; do
  binary="$build/tests/fuzz/fuzz_$format"
  [ -x "$binary" ] || { echo "fuzz-campaign: $binary not built (run scripts/fuzz_smoke.sh)" >&2; exit 1; }
  started=$(date +%s)
  # shellcheck disable=SC2046
  dictionary="$fuzz/dict/${format%_container}.dict"  # the container target uses video's
  line=$(FUZZ_RUNS="$runs" bash "$fuzz/run_fuzzer.sh" "$binary" "$seconds" "$dictionary" \
    $(seeds_for "$format")) || { echo "fuzz_$format: FINDING"; echo "$line"; exit 1; }
  executions=$(echo "$line" | sed -n 's/^stat::number_of_executed_units: *//p')
  rss=$(echo "$line" | sed -n 's/^stat::peak_rss_mb: *//p')
  coverage=$(echo "$line" | grep -o 'cov: [0-9]*' | tail -1)
  echo "$line" | grep "^slow unit " || true
  short=""
  [ "${executions:-0}" -lt "$runs" ] && short=" (short of $runs)"
  echo "fuzz_$format: $executions executions$short in $(( $(date +%s) - started )) s, $coverage, peak RSS ${rss} MB, no finding"
done
