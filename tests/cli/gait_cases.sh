#!/usr/bin/env bash
# Gait of a generated walk (issue 16): a CRBM trained with the `train` defaults (the 22
# training walks, order 6, 150 hidden, CD-1, 400 epochs, the checkpoint every 25 epochs whose
# rollout swings like the data, seed 1) generates 20 s seeded with 35_01 with `generate`'s
# defaults (the root follows the planted foot) whose last 10 s are within 25% of the real
# walks' mean on root speed, cadence and knee range (the gait verdict of `generate`), and
# keeps walking: every 2 s window above 0.8 m/s. Step length (speed x 60 / cadence) is not
# asserted on its own: the rollout is chaotic, so on another CPU the walk differs a little.
# One seed only (the training takes most of the case's time); the three seeds of the issue
# are in docs/BENCHMARKS.md (bench/gait_benchmark.cpp). Then the same walk with --free-root,
# whose planted feet glide.
# Usage: gait_cases.sh CLI CASE
set -uo pipefail
cli="$1"; case="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT

# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

# Fails unless each MEASURE:PERCENT given is within PERCENT of the real walks in the gait
# verdict of $out (e.g. speed:25).
verdict_within() {
  local verdict measure percent
  verdict="$(grep -E "^Gait verdict +last 10 s vs the real walks' mean: " <<<"$out")" ||
    fail "no gait verdict in: $out"
  for measure in "$@"; do
    percent="$(grep -oE "${measure%:*} -?[0-9]+%" <<<"$verdict" | grep -oE -- "-?[0-9]+")" ||
      fail "no ${measure%:*} in: $verdict"
    [ "${percent#-}" -le "${measure#*:}" ] || fail "${measure%:*} $percent% off the real walks: $verdict"
  done
}

# Fails unless $out's gait report has its ten 2 s windows all above 0.8 m/s (the walk does not
# slow to a shuffle) and, with "stepping", each with a cadence (foot strikes).
windows_keep_walking() {
  local windows
  windows="$(grep -E '^  window ' <<<"$out")"
  [ "$(wc -l <<<"$windows")" -eq 10 ] || fail "expected 10 gait windows: $windows"
  awk -v stepping="${1:-}" '{ if ($4 + 0 <= 0.8 || (stepping != "" && $5 == "n/a")) exit 1 }' \
    <<<"$windows" || fail "a window below 0.8 m/s${1:+ or without a step}: $windows"
}

case "$case" in
  gait-default-crbm)
    run 0 train --model crbm --data cmu35 --out "$work/walk.crbm"
    contains "$out" "^Model +crbm \(order 6, 150 hidden, cd-1, data cmu35 gplvm59: [0-9]+ frames in 22 walks\)$"
    contains "$out" "^Epochs +400$"
    contains "$out" "^Checkpoint +epoch [0-9]+ of 400, rollout error [0-9.]+ \(every 25 epochs: 25:[0-9.]+ "
    run 0 generate --model "$work/walk.crbm" --seed-from cmu35:35_01 --frames 600 --seed 1 --out "$work/walk.bvh"
    contains "$out" "^Planted feet +the root followed a planted foot in [0-9]+ of 600 frames, moved [0-9.]+ mm per frame on average$"
    verdict_within speed:25 cadence:25 knee:25
    # The walk does not slow to a shuffle: every 2 s window of the clip above 0.8 m/s.
    windows_keep_walking
    planted="$(grep -oE '^planted foot speed \(cm/s\) +[0-9.]+' <<<"$out" | grep -oE '[0-9.]+$')" ||
      fail "no planted foot speed in: $out"
    # --free-root: the model's own root, whose planted feet glide (at ~30 cm/s here); the
    # default (root following the planted foot) keeps them at most 15 cm/s (real walks 10-13).
    run 0 generate --model "$work/walk.crbm" --seed-from cmu35:35_01 --frames 600 --seed 1 --out "$work/free.bvh" --free-root
    grep -q "^Planted feet" <<<"$out" && fail "--free-root still planted the feet"
    free="$(grep -oE '^planted foot speed \(cm/s\) +[0-9.]+' <<<"$out" | grep -oE '[0-9.]+$')" ||
      fail "no planted foot speed in: $out"
    awk -v p="$planted" -v f="$free" 'BEGIN { exit !(p <= 15 && p < f) }' ||
      fail "planted foot speed $planted cm/s by default, $free with --free-root"
    # --physics: after the cleanup (the swing foot lifted to the real walks' clearance among
    # the rest) the skating ratio is at most the real walks' (0.26-0.37) and the jerk rises
    # by at most 10%.
    run 0 generate --model "$work/walk.crbm" --seed-from cmu35:35_01 --frames 600 --seed 1 --out "$work/clean.bvh" --physics
    contains "$out" " frames with a swing foot lifted to the CMU-35 walks' clearance "
    awk '/^skating ratio / { exit !($4 <= 0.37 && $4 < $3) }' <<<"$out" ||
      fail "skating ratio after cleanup: $(grep '^skating ratio' <<<"$out")"
    awk '/^mean jerk / { exit !($5 <= 1.10 * $4) }' <<<"$out" ||
      fail "the cleanup raised the jerk by more than 10%: $(grep '^mean jerk' <<<"$out")"
    ;;
  gait-default-cdbn)
    # The conditional DBN with the `train` defaults (layer 1 as the CRBM, layer 2 50 epochs)
    # and `generate`'s: its closed-loop generation keeps the pace (open loop, one walk in
    # three slowed to a shuffle). Speed and cadence within 25%, every 2 s window above 0.8
    # m/s; the knee range within 30% only (seed 1 is 21% short here, and the rollout is
    # chaotic: on another CPU it differs a little). 18 walks in docs/BENCHMARKS.md.
    run 0 train --model cdbn --data cmu35 --out "$work/walk.cdbn"
    contains "$out" "^Model +cdbn \(order 6 \+ 6, 150 \+ 150 hidden, cd-1, 22 walks\)$"
    run 0 generate --model "$work/walk.cdbn" --seed-from cmu35:35_01 --frames 600 --seed 1 --out "$work/walk.bvh"
    verdict_within speed:25 cadence:25 knee:30
    windows_keep_walking
    # --detail --physics: the high band of the real walks (the DBN's own walk is 35-45% less
    # jerky than they are), then the cleanup. After both: the jerk within 20% of the real
    # walks' (216.6 m/s^3: 173-260), a drift of at most 2 mm in any planted span, no value
    # outside the ASF limits, the cleanup raising the jerk by at most 10%, and the gait kept.
    run 0 generate --model "$work/walk.cdbn" --seed-from cmu35:35_01 --frames 600 --seed 1 --out "$work/detail.bvh" --detail --physics
    detail="$(grep -E '^Detail +the high band \(above ~5 Hz\) of the 22 CMU-35 training walks, [0-9]+ runs of real frames, match [0-9.]+ deviations; mean jerk [0-9.]+ -> [0-9.]+ m/s\^3 \([0-9]+ ms\)$' <<<"$out")" ||
      fail "no detail line in: $out"
    awk '{ exit !($(NF - 3) >= 1.3 * $(NF - 5)) }' <<<"$detail" || fail "the detail added little jerk: $detail"
    awk '/^mean jerk / { exit !($5 >= 173 && $5 <= 260 && $5 <= 1.10 * $4) }' <<<"$out" ||
      fail "jerk after --detail --physics: $(grep '^mean jerk' <<<"$out")"
    awk '/^max drift in a span / { exit !($8 <= 2.0) }' <<<"$out" ||
      fail "drift after cleanup: $(grep '^max drift' <<<"$out")"
    contains "$out" "^outside ASF limits \(deg\) +[0-9.]+% \(max [0-9.]+\) +0\.00% \(max 0\.0\)"
    verdict_within speed:25 cadence:25 knee:30
    ;;
  gait-walk-vgpds)
    # VGPDS samples walk too: a walk model with the `train` defaults (--trials walks: the 22
    # walks, RBF + periodic time kernel started at their stride, 300 iterations), one draw
    # of 20 s continuing 35_01 with `sample`'s defaults, within 25% of the real walks on all
    # four measures. The draw is not a chaotic rollout: on another CPU it differs only
    # through the training's rounding.
    run 0 train --model vgpds --data cmu35 --trials walks --out "$work/walk.model"
    contains "$out" "^model +cmu35 vgpds Q=9 M=100 kernel rbf\+white time rbf\+periodic\+bias\+white iters 300 seed 1 trials walks period 1\.5[0-9]*$"
    run 0 sample --model "$work/walk.model" --data cmu35 --sequence 35_01 --seed 1 --out "$work/walk.bvh"
    contains "$out" "^Gait verdict +last 10 s vs the real walks' mean: .* -> within 25%$"
    # Still stepping at the end: every 2 s window has a cadence (foot strikes) and moves.
    windows_keep_walking stepping
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
