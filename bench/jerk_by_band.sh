#!/usr/bin/env bash
# Mean jerk (physics report) of real and generated walks as they are and after a 1-2-1 filter
# over 3 frames of every channel, which keeps 98.9% of the 1 Hz stride at 30 fps and removes
# most content near the frame rate: which band carries the generated walks' jerk gap; and the
# real walks decimated from their 120 fps AMC with and without a 4-frame mean
# (docs/BENCHMARKS.md, Physics and gait, seventh session), and the jerk by part of the body
# (root / feet / other bone ends / the rest, eighth session). Trains the CLI's default CRBM,
# conditional DBN and VGPDS walk model (about a minute), then 600 frames continuing 35_01,
# seeds 1-3, cleaned up. Usage: bench/jerk_by_band.sh [BUILD_DIR]   (needs python3)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli="${1:-$root/build}/app/cli/motionlab-cli"
export MOTIONLAB_DATA_DIR="${MOTIONLAB_DATA_DIR:-$root/resources/data}"
asf="$MOTIONLAB_DATA_DIR/cmu35/35.asf"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
trap 'echo "jerk_by_band: a step failed; its messages:" >&2; tail -20 log >&2' ERR
# CSV -> CSV: the rows of one 'sequence' (or all rows), that column dropped, optionally each
# channel filtered 1-2-1 (the first and last frame kept).
cat >band.py <<'PY'
import csv, sys
src, dst, keep, smooth = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] == "1"
rows = list(csv.reader(open(src)))
head, body = rows[0], rows[1:]
s = head.index("sequence") if "sequence" in head else None
if s is not None and keep != "-":
    body = [r for r in body if r[s] == keep]
cols = [i for i in range(len(head)) if i != s]
v = [[float(r[i]) for i in cols] for r in body]
if smooth:
    v = [v[f] if f in (0, len(v) - 1) else
         [(a + 2 * b + c) / 4 for a, b, c in zip(v[f - 1], v[f], v[f + 1])] for f in range(len(v))]
w = csv.writer(open(dst, "w"))
w.writerow([head[i] for i in cols])
w.writerows([["%.12g" % x for x in r] for r in v])
PY
# A 120 fps CSV (an AMC's channels) -> 30 fps: every 4th frame, as the CMU-35 benchmark was
# made, or the mean of each 4 frames (a mild anti-alias filter) before taking every 4th.
cat >decimate.py <<'PY'
import csv, sys
src, dst, mode = sys.argv[1], sys.argv[2], sys.argv[3]
rows = list(csv.reader(open(src)))
head = rows[0]
s = head.index("sequence") if "sequence" in head else None
cols = [i for i in range(len(head)) if i != s]
v = [[float(r[i]) for i in cols] for r in rows[1:]]
out = [v[f] if mode == "pick" else [sum(v[f + k][c] for k in range(4)) / 4 for c in range(len(cols))]
       for f in range(0, len(v) - 3, 4)]
w = csv.writer(open(dst, "w"))
w.writerow([head[i] for i in cols])
w.writerows([["%.12g" % x for x in r] for r in out])
PY
jerk() {
  "$cli" physics report "$1" --skeleton "$asf" --fps 30 | sed -n 's/^mean jerk (m\/s^3) *\([0-9.]*\).*/\1/p'
}
parts() {  # the report's jerk root / feet / other ends / rest, as is
  "$cli" physics report "$1" --skeleton "$asf" --fps 30 |
    sed -n 's/^jerk root\/feet\/ends\/rest *\([0-9]*\) \/ \([0-9]*\) \/ \([0-9]*\) \/ \([0-9]*\).*/\1\/\2\/\3\/\4/p'
}
row() {  # NAME CSV SEQUENCE|-
  python3 band.py "$2" raw.csv "$3" 0
  python3 band.py "$2" smooth.csv "$3" 1
  printf '%-22s %10s %10s %20s\n' "$1" "$(jerk raw.csv)" "$(jerk smooth.csv)" "$(parts raw.csv)"
}
"$cli" dataset export cmu35 --out real.csv >/dev/null 2>>log
"$cli" train --model crbm --data cmu35 --out crbm.crbm >/dev/null 2>>log
"$cli" train --model cdbn --data cmu35 --out dbn.crbm >/dev/null 2>>log
"$cli" train --model vgpds --data cmu35 --trials walks --out walks.gpm >/dev/null 2>>log
printf '%-22s %10s %10s %20s\n' "motion" "as is" "1-2-1" "root/feet/ends/rest"
for trial in 35_01 35_02 35_03 35_04 35_05; do row "real $trial" real.csv "$trial"; done
# The same walks from their 120 fps AMC: how much of the 30 fps figure the decimation makes.
for trial in 35_01 35_02 35_03 35_04 35_05; do
  "$cli" dataset export "$MOTIONLAB_DATA_DIR/cmu35/$trial.amc" --out amc.csv >/dev/null 2>>log
  python3 decimate.py amc.csv pick.csv pick
  python3 decimate.py amc.csv mean.csv mean
  printf '%-22s %10s %10s\n' "$trial every 4th" "$(jerk pick.csv)" ""
  printf '%-22s %10s %10s\n' "$trial 4-frame mean" "$(jerk mean.csv)" ""
done
for seed in 1 2 3; do
  "$cli" generate --model crbm.crbm --seed-from cmu35:35_01 --frames 600 --seed "$seed" \
    --physics --out "crbm$seed.csv" >/dev/null 2>>log
  "$cli" generate --model dbn.crbm --seed-from cmu35:35_01 --frames 600 --seed "$seed" \
    --physics --out "dbn$seed.csv" >/dev/null 2>>log
  "$cli" sample --model walks.gpm --data cmu35 --sequence 35_01 --seed "$seed" --physics \
    --out "vgpds$seed.csv" >/dev/null 2>>log
  row "CRBM seed $seed" "crbm$seed.csv" -
  row "conditional DBN seed $seed" "dbn$seed.csv" -
  row "VGPDS walks seed $seed" "vgpds$seed.csv" -
done
