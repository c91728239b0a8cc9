#!/usr/bin/env bash
# Gait of a generated walk (issue 16): a CRBM trained with the `train` defaults (the 22
# training walks, order 6, 150 hidden, CD-1, 200 epochs, seed 1) generates 20 s seeded with
# 35_01 whose last 10 s are within 25% of the real walks' mean on root speed and knee range (the
# gait verdict of `generate`), and keeps walking: every 2 s window moves at over 1 m/s. Cadence
# and step length are not asserted: they need detected foot strikes, and the generated feet
# still skate, so on some seeds (and, the rollout being chaotic, on some CPUs) no strike is
# found late in the clip. One seed only (the training takes most of the case's time); the three
# seeds of the issue are in docs/BENCHMARKS.md (bench/gait_benchmark.cpp). Then the same walk
# with --plant-feet, whose planted feet no longer glide.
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
    # --plant-feet: the root follows the planted foot, so the feet stop gliding: the planted
    # ball moves at most 15 cm/s (real walks 10-13; this walk's own feet glide at ~34).
    free="$(grep -oE '^planted foot speed \(cm/s\) +[0-9.]+' <<<"$out" | grep -oE '[0-9.]+$')" ||
      fail "no planted foot speed in: $out"
    run 0 generate --model "$work/walk.crbm" --seed-from cmu35:35_01 --frames 600 --seed 1 --out "$work/planted.bvh" --plant-feet
    contains "$out" "^Planted feet +the root followed a planted foot in [0-9]+ of 600 frames, moved [0-9.]+ mm per frame on average$"
    planted="$(grep -oE '^planted foot speed \(cm/s\) +[0-9.]+' <<<"$out" | grep -oE '[0-9.]+$')" ||
      fail "no planted foot speed in: $out"
    awk -v p="$planted" -v f="$free" 'BEGIN { exit !(p <= 15 && p < f) }' ||
      fail "planted foot speed $planted cm/s with --plant-feet, $free without"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
