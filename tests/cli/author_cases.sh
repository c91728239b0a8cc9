#!/usr/bin/env bash
# End-to-end cases for motionlab-cli author (latent paths and transitions). Each trains a tiny
# model first. Usage: author_cases.sh CLI CASE
set -uo pipefail
cli="$1"; case="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

# latent coordinate k of training frame TRIAL:ROW, from a --latent CSV row
column() { awk -F, -v row="$2" -v col="$3" 'NR == row + 2 { print $(col + 3) }' "$1"; }

case "$case" in
  author-path)
    run 0 train --model vgpds --data cmu35 --latent 3 --inducing 15 --iters 4 --out "$work/v.model"
    cat >"$work/p.json" <<'JSON'
{"format": "motionlab-latent-path", "version": 1, "interpolation": "catmull-rom",
 "controlPoints": [{"time": 0, "frame": "35_01:10"},
                   {"time": 0.5, "latent": [0.5, -0.25, 0.125]},
                   {"time": 2, "frame": "35_02:30"}]}
JSON
    run 0 author --model "$work/v.model" --path "$work/p.json" --out "$work/a.bvh" --latent "$work/a.csv"
    contains "$out" "^authored +61 frames \(3 control points, catmull-rom\)"
    contains "$out" "^variance +mean [0-9.e-]+, max [0-9.e-]+ \(training frames: median"
    grep -q "^Frames: 61$" "$work/a.bvh" || fail "the BVH does not hold 61 frames"
    # --plant-feet: the root follows the planted foot (by default the decoded steps are kept).
    grep -q "^Planted feet" <<<"$out" && fail "the feet were planted without --plant-feet"
    run 0 author --model "$work/v.model" --path "$work/p.json" --out "$work/planted.bvh" --plant-feet
    contains "$out" "^Planted feet +the root followed a planted foot in [0-9]+ of 61 frames"
    cmp -s "$work/a.bvh" "$work/planted.bvh" && fail "--plant-feet wrote the same motion"
    head -1 "$work/a.csv" | grep -q "^frame,time,x0,x1,x2,variance$" || fail "latent CSV header"
    # The path hits its control point at its time: frame 15 (0.5 s at 30 fps).
    [ "$(column "$work/a.csv" 15 0)" = "0.5" ] && [ "$(column "$work/a.csv" 15 1)" = "-0.25" ] &&
      [ "$(column "$work/a.csv" 15 2)" = "0.125" ] || fail "frame 15 is not the control point: $(sed -n 17p "$work/a.csv")"
    # Linear and the temporal GP give other paths through the same points.
    sed 's/catmull-rom/linear/' "$work/p.json" >"$work/l.json"
    run 0 author --model "$work/v.model" --path "$work/l.json" --out "$work/l.csv" --latent "$work/l_latent.csv"
    [ "$(column "$work/l_latent.csv" 15 1)" = "-0.25" ] || fail "linear: frame 15 is not the control point"
    cmp -s "$work/a.csv" "$work/l_latent.csv" && fail "linear and catmull-rom gave the same path"
    [ "$(wc -l <"$work/l.csv")" -eq 62 ] || fail "CSV motion: 1 + 61 lines"
    sed 's/catmull-rom/gp/' "$work/p.json" >"$work/g.json"
    run 0 author --model "$work/v.model" --path "$work/g.json" --out "$work/g.amc" --latent "$work/g.csv"
    awk -v x="$(column "$work/g.csv" 15 1)" 'BEGIN{exit !(x > -0.2501 && x < -0.2499)}' || fail "gp: frame 15 misses its pin: $(column "$work/g.csv" 15 1)"
    # A new path from the temporal prior: 2 s at 30 fps, reproducible for a seed.
    run 0 author --model "$work/v.model" --prior 2 --seed 3 --out "$work/p1.bvh"
    contains "$out" "^authored +61 frames \(a draw from the temporal prior, seed 3\)"
    run 0 author --model "$work/v.model" --prior 2 --seed 3 --out "$work/p2.bvh"
    cmp -s "$work/p1.bvh" "$work/p2.bvh" || fail "the same seed gave another prior path"
    run 0 author --model "$work/v.model" --prior 2 --seed 4 --out "$work/p3.bvh"
    cmp -s "$work/p1.bvh" "$work/p3.bvh" && fail "another seed gave the same prior path"
    # A transition between two trials: the root continues from the first trial's row.
    run 0 author --model "$work/v.model" --transition 35_01:40,35_17:10 --out "$work/t.bvh" --latent "$work/t.csv"
    contains "$out" "^authored +[0-9]+ frames \(transition 35_01:40,35_17:10 through [0-9]+ training frames of [0-9]+ trials\)"
    grep -q "^Frames: " "$work/t.bvh" || fail "no transition BVH"
    # The transition's first latent point is 35_01's row 40, its last 35_17's row 10: the same as
    # a path file pinned to them gives at its ends.
    cat >"$work/ends.json" <<'JSON'
{"format": "motionlab-latent-path", "version": 1,
 "controlPoints": [{"time": 0, "frame": "35_01:40"}, {"time": 1, "frame": "35_17:10"}]}
JSON
    run 0 author --model "$work/v.model" --path "$work/ends.json" --out "$work/e.csv" --latent "$work/e.csv.latent.csv"
    [ "$(sed -n 2p "$work/t.csv" | cut -d, -f3-5)" = "$(sed -n 2p "$work/e.csv.latent.csv" | cut -d, -f3-5)" ] || fail "the transition does not start at 35_01:40"
    [ "$(tail -1 "$work/t.csv" | cut -d, -f3-5)" = "$(tail -1 "$work/e.csv.latent.csv" | cut -d, -f3-5)" ] || fail "the transition does not end at 35_17:10"
    # --physics: the authored motion cleaned up (as generate --physics), reports before / after,
    # and the file written is the cleaned one (no DOF outside the ASF limits).
    run 0 author --model "$work/v.model" --path "$work/p.json" --out "$work/clean.bvh" --physics
    contains "$out" "^authored +61 frames"
    contains "$out" "^Physics +generated +cleaned"
    contains "$out" "cleaned motion written to $work/clean.bvh"
    cmp -s "$work/a.bvh" "$work/clean.bvh" && fail "--physics wrote the uncleaned motion"
    run 0 physics report "$work/clean.bvh"
    contains "$out" "^outside ASF limits \(deg\) +0.00%"
    # --detail alone: the real walks' high band, the file rewritten, the report of the result.
    run 0 author --model "$work/v.model" --path "$work/p.json" --out "$work/detail.bvh" --detail
    contains "$out" "^Detail +the high band \(above ~5 Hz\) of the 22 CMU-35 training walks, [0-9]+ runs"
    contains "$out" "^Physics +generated *$"
    cmp -s "$work/a.bvh" "$work/detail.bvh" && fail "--detail wrote the motion as authored"
    ;;
  author-crbm)
    run 0 train --model bgplvm --data cmu35 --latent 3 --inducing 15 --iters 3 --out "$work/b.model"
    run 0 train --model crbm --data cmu35 --order 2 --hidden 10 --epochs 1 --out "$work/c.model"
    run 0 author --model "$work/b.model" --transition 35_01:40,35_01:60 --crbm "$work/c.model" --continue 25 --seed 2 --out "$work/t.csv"
    contains "$out" "^continued +25 frames with the CRBM"
    frames=$(sed -n 's/^authored *\([0-9]*\) frames.*/\1/p' <<<"$out")
    [ "$(wc -l <"$work/t.csv")" -eq $((frames + 25 + 1)) ] || fail "CSV: 1 + $frames + 25 lines"
    run 2 author --model "$work/b.model" --transition 35_01:40,35_01:60 --crbm "$work/c.model" --out "$work/x.csv"; contains "$err" "go together"
    ;;
  author-bad-input)
    run 0 train --model bgplvm --data cmu35 --latent 3 --inducing 15 --iters 2 --out "$work/b.model"
    printf '{"format": "motionlab-latent-path", "version": 1,\n "controlPoints": [\n  {"time": 0 "latent": [0, 0, 0]}]}\n' >"$work/syntax.json"
    run 1 author --model "$work/b.model" --path "$work/syntax.json" --out "$work/x.bvh"
    contains "$err" "syntax.json: not valid JSON: .*line 3"
    bad() {  # bad NAME JSON MESSAGE: the file is refused with exit 1 and a message naming it
      printf '%s\n' "$2" >"$work/$1.json"
      run 1 author --model "$work/b.model" --path "$work/$1.json" --out "$work/x.bvh"
      contains "$err" "$1.json: $3"
    }
    bad format '{"format": "csv", "version": 1, "controlPoints": []}' '"format" must be "motionlab-latent-path"'
    bad version '{"format": "motionlab-latent-path", "version": 9, "controlPoints": []}' "version 9 is not supported"
    bad empty '{"format": "motionlab-latent-path", "version": 1, "controlPoints": []}' '"controlPoints" must be a non-empty array'
    bad order '{"format": "motionlab-latent-path", "version": 1, "controlPoints": [{"time": 1, "latent": [0,0,0]}, {"time": 0.5, "latent": [1,1,1]}]}' "controlPoints\[1\]: time 0.5 is not after the previous point's 1"
    bad width '{"format": "motionlab-latent-path", "version": 1, "controlPoints": [{"time": 0, "latent": [0, 0]}]}' 'controlPoints\[0\]: "latent" has 2 numbers, the model has 3 latent dimensions'
    bad trial '{"format": "motionlab-latent-path", "version": 1, "controlPoints": [{"time": 0, "frame": "35_99:3"}]}' "controlPoints\[0\]: '35_99:3': cmu35 has no trial '35_99'"
    bad test '{"format": "motionlab-latent-path", "version": 1, "controlPoints": [{"time": 0, "frame": "35_29:3"}]}' "controlPoints\[0\]: '35_29:3': 35_29 is a test trial"
    bad row '{"format": "motionlab-latent-path", "version": 1, "controlPoints": [{"time": 0, "frame": "35_01:5000"}]}' "controlPoints\[0\]: '35_01:5000': row '5000' is not one of 0\.\.88 of 35_01"
    bad both '{"format": "motionlab-latent-path", "version": 1, "controlPoints": [{"time": 0, "frame": "35_01:3", "latent": [0,0,0]}]}' 'controlPoints\[0\] needs exactly one of "frame" and "latent"'
    bad long '{"format": "motionlab-latent-path", "version": 1, "controlPoints": [{"time": 0, "latent": [0,0,0]}, {"time": 1e12, "latent": [0,0,0]}]}' "the path lasts 1e\+12 s, more than 10\^6 frames at 30 fps"
    bad key '{"format": "motionlab-latent-path", "version": 1, "colour": 3, "controlPoints": [{"time": 0, "latent": [0,0,0]}]}' 'unknown key "colour"'
    bad gp '{"format": "motionlab-latent-path", "version": 1, "interpolation": "gp", "controlPoints": [{"time": 0, "latent": [0,0,0]}]}' 'interpolation "gp" needs the temporal prior of a vgpds model'
    run 1 author --model "$work/b.model" --path "$work/missing.json" --out "$work/x.bvh"; contains "$err" "missing.json: cannot open"
    run 2 author --model "$work/b.model" --transition 35_01:40 --out "$work/x.bvh"; contains "$err" "TRIAL:ROW,TRIAL:ROW"
    run 2 author --model "$work/b.model" --transition 35_01:40,35_29:3 --out "$work/x.bvh"; contains "$err" "test trial"
    run 2 author --model "$work/b.model" --transition 35_01:x,35_02:3 --out "$work/x.bvh"; contains "$err" "row 'x'"
    run 2 author --model "$work/b.model" --path "$work/order.json" --transition 35_01:1,35_01:2 --out "$work/x.bvh"; contains "$err" "exactly one of --path, --transition and --prior"
    run 2 author --model "$work/b.model" --transition 35_01:1,35_01:2 --out "$work/x.txt"; contains "$err" "must end in"
    run 2 author --model "$work/b.model" --prior 2 --out "$work/x.bvh"; contains "$err" "--prior needs the temporal prior of a vgpds model"
    run 2 author --model "$work/b.model" --prior 999 --out "$work/x.bvh"; contains "$err" "must be a duration in \(0, 60\]"
    [ ! -e "$work/x.bvh" ] || fail "a refused authoring left a file"
    ;;
  *) fail "unknown case '$case'" ;;
esac
echo "PASS [$case]"
