#!/usr/bin/env bash
# Issue 16's after-cleanup targets on the generated 20 s walks, with and without the real
# walks' detail (`--detail`, core/motion/motion_detail.h): trains the CLI's default CRBM,
# conditional DBN and VGPDS walk model (about a minute), then for seeds 1-3 draws 600 frames
# continuing 35_01 with `--physics` and with `--detail --physics`, and prints per walk the
# cleaned motion's largest drift in a planted span, skating ratio, penetration, share outside
# the ASF limits, mean jerk (and its rise over the uncleaned motion), jerk by part (root /
# feet / other bone ends / rest), the gait verdict and the time of the detail step
# (docs/BENCHMARKS.md, Physics and gait, eighth session). Real walks for the targets: jerk
# 216.6 m/s^3 (within 20%: 173-260), skating ratio 0.26-0.37.
# Usage: bench/detail_walks.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli="${1:-$root/build}/app/cli/motionlab-cli"
export MOTIONLAB_DATA_DIR="${MOTIONLAB_DATA_DIR:-$root/resources/data}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
trap 'echo "detail_walks: a step failed; its messages:" >&2; tail -20 log >&2' ERR
"$cli" train --model crbm --data cmu35 --out crbm.crbm >/dev/null 2>>log
"$cli" train --model cdbn --data cmu35 --out dbn.crbm >/dev/null 2>>log
"$cli" train --model vgpds --data cmu35 --trials walks --out walks.gpm >/dev/null 2>>log
# The cleaned column of the report rows of one run's output.
row() {  # NAME OUTPUT
  awk -v name="$1" '
    /^max drift in a span/ { drift = $8 }
    /^skating ratio/ { skate = $4 }
    /^penetration mean/ { pen = $9 }
    /^outside ASF limits/ { asf = $8 }
    /^mean jerk/ { jerk = $5; rise = 100 * ($5 / $4 - 1) }
    /^jerk root/ { parts = $10 "/" $12 "/" $14 "/" $16 }
    /^Detail/ { ms = $(NF - 1); sub(/\(/, "", ms) }
    /^Gait verdict/ { verdict = $(NF - 1) " " $NF }
    END { printf "%-16s %6s %6s %6s %6s %7s %+6.1f%% %16s %11s %6s\n", name, drift, skate, pen,
          asf, jerk, rise, parts, verdict, (ms == "" ? "-" : ms " ms") }' <<<"$2"
}
printf '%-16s %6s %6s %6s %6s %7s %7s %16s %11s %6s\n' walk "drift" skate "pen" "ASF" jerk rise \
  "root/feet/ends/rest" verdict detail
for detail in "" "--detail"; do
  for seed in 1 2 3; do
    out="$("$cli" generate --model crbm.crbm --seed-from cmu35:35_01 --frames 600 --seed "$seed" \
      $detail --physics --out "crbm$seed.csv" 2>>log)"
    row "CRBM $seed${detail:+ +d}" "$out"
    out="$("$cli" generate --model dbn.crbm --seed-from cmu35:35_01 --frames 600 --seed "$seed" \
      $detail --physics --out "dbn$seed.csv" 2>>log)"
    row "DBN $seed${detail:+ +d}" "$out"
    out="$("$cli" sample --model walks.gpm --data cmu35 --sequence 35_01 --seed "$seed" $detail \
      --physics --out "vgpds$seed.csv" 2>>log)"
    row "VGPDS $seed${detail:+ +d}" "$out"
  done
done
