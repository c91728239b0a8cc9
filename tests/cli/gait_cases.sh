#!/usr/bin/env bash
# Gait of a generated walk (issue 16): a CRBM trained with the `train` defaults (the 22
# training walks, order 6, 150 hidden, CD-1, 200 epochs, seed 1) generates 20 s seeded with
# 35_01 whose last 10 s are within 25% of the real walks' mean on root speed and knee range (the
# gait verdict of `generate`), and keeps walking: every 2 s window moves at over 1 m/s. Cadence
# and step length are not asserted: they need detected foot strikes, and the generated feet
# still skate, so on some seeds (and, the rollout being chaotic, on some CPUs) no strike is
# found late in the clip. One seed only (the training takes most of the case's time); the three
# seeds of the issue are in docs/BENCHMARKS.md (bench/gait_benchmark.cpp).
# Usage: gait_cases.sh CLI CASE
set -uo pipefail
cli="$1"; case="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT

# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

case "$case" in
  gait-default-crbm)
    run 0 train --model crbm --data cmu35 --out "$work/walk.crbm"
    contains "$out" "^Model +crbm \(order 6, 150 hidden, cd-1, data cmu35 gplvm59: [0-9]+ frames in 22 walks\)$"
    contains "$out" "^Epochs +200$"
    run 0 generate --model "$work/walk.crbm" --seed-from cmu35:35_01 --frames 600 --seed 1 --out "$work/walk.bvh"
    verdict="$(grep -E "^Gait verdict +last 10 s vs the real walks' mean: " <<<"$out")" ||
      fail "no gait verdict in: $out"
    for measure in speed knee; do
      percent="$(grep -oE "$measure -?[0-9]+%" <<<"$verdict" | grep -oE -- "-?[0-9]+")" ||
        fail "no $measure in: $verdict"
      [ "${percent#-}" -le 25 ] || fail "$measure $percent% off the real walks: $verdict"
    done
    # The walk does not slow down: every 2 s window of the clip above 1 m/s.
    windows="$(grep -E '^  window ' <<<"$out")"
    [ "$(wc -l <<<"$windows")" -eq 10 ] || fail "expected 10 gait windows: $windows"
    awk '{ if ($4 + 0 <= 1.0) exit 1 }' <<<"$windows" || fail "a window below 1 m/s: $windows"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
