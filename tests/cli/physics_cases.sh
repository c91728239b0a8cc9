#!/usr/bin/env bash
# End-to-end cases for `motionlab-cli physics report` / `physics fix` and `generate --physics`
# on the bundled CMU-35 data: each case well under 30 s.
# Usage: physics_cases.sh CLI DATA_DIR CASE   (DATA_DIR: tests/data)
set -uo pipefail
cli="$1"; data="$2"; case="$3"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cmu="${MOTIONLAB_DATA_DIR:?}/cmu35"

# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
# field LABEL: the first value after LABEL in $out
field() { grep -E "^$1" <<<"$out" | head -1 | sed -E "s/^$1 +//" | awk '{print $1}'; }

case "$case" in
  physics-report)
    run 0 physics report "$cmu/35_02.amc" --json "$work/r.json"
    contains "$out" "^Physics +motion"
    contains "$out" "^contact spans L / R +[1-9]"
    contains "$out" "^skating ratio +0\.[0-9]+"
    contains "$out" "^mean jerk \(m/s\^3\) +[0-9]+\.[0-9]"
    contains "$out" "Settings: h_c 0.050 m, v_c 0.50 m/s over 5 frames, leaving at 1.50x"
    contains "$out" "units ASF"
    contains "$out" "^  real walks +[0-9]+ trials"
    contains "$out" "^Gait verdict"
    below "$(field 'max drift in a span \(mm\)')" 150 "real walk's planted drift (heel-to-toe roll)"
    grep -q '"skating_ratio": ' "$work/r.json" || fail "json: $(cat "$work/r.json")"
    grep -q '"anthropometry": "de Leva 1996, male"' "$work/r.json" || fail "json anthropometry"
    # The benchmark's own rows at 30 fps, with the thresholds as options.
    run 0 physics report cmu35:35_29 --contact-height 0.06 --contact-speed 0.4
    contains "$out" "Settings: h_c 0.060 m, v_c 0.40 m/s"
    contains "$out" "30 fps"
    ;;
  physics-fix)
    run 0 physics fix "$cmu/35_01.amc" --out "$work/fixed.bvh"
    contains "$out" "^Physics +before +after"
    contains "$out" "^Cleanup +[0-9]+ of 358 frames changed, [0-9]+ values clamped to ASF limits, [0-9]+ frames raised, [0-9]+ femur/tibia values left past a limit by the IK"
    contains "$out" "^penetration mean / max \(mm\) +[0-9.]+ / [0-9.]+ +0.00 / 0.0"
    contains "$out" "^Timing +report \+ cleanup \+ report [0-9.]+ ms per frame"
    contains "$out" "^Saved +$work/fixed.bvh"
    # Read back (a MotionLab BVH of 35.asf is read through it): the feet stay pinned.
    run 0 physics report "$work/fixed.bvh"
    contains "$out" "BVH on .*35.asf"
    below "$(field 'max drift in a span \(mm\)')" 2.05 "drift after the cleanup"
    contains "$out" "^contact spans L / R +3 / 3"
    # A BVH that is not 35.asf's (a joint renamed) goes through its own joints, units inferred.
    run 0 physics fix cmu35:35_01 --out "$work/generic_in.bvh" --no-skate --no-ground --no-limits
    sed 's/lhumerus/lupperarm/g' "$work/generic_in.bvh" >"$work/generic.bvh"
    run 0 physics fix "$work/generic.bvh" --out "$work/generic_fixed.bvh"
    contains "$out" "BVH, 38 joints"
    contains "$out" "units CMU unit \(0.0254/0.45 m\) \(inferred from the leg length\)"
    run 0 physics report "$work/generic_fixed.bvh"
    below "$(field 'max drift in a span \(mm\)')" 2.05 "drift after the cleanup of a BVH"
    run 2 physics fix "$work/generic.bvh" --out "$work/generic.amc"
    contains "$err" "can only be written as .bvh"
    # AMC out, and every correction off: nothing changes.
    run 0 physics fix "$cmu/35_01.amc" --out "$work/same.amc" --no-skate --no-ground --no-limits --no-clearance
    contains "$out" "^Cleanup +0 of 358 frames changed"
    # The swing clearance alone: a real walk's swings mostly clear the CMU-35 walks' 25%
    # profile, a few frames are lifted by a couple of centimetres at most.
    run 0 physics fix "$cmu/35_01.amc" --out "$work/lifted.amc" --no-skate --no-ground --no-limits
    contains "$out" " frames with a swing foot lifted to the CMU-35 walks' clearance \(at most (1?[0-9]|2[0-5])\.[0-9] mm\)"
    ;;
  physics-generate)
    run 0 train --model crbm --data cmu35 --order 2 --hidden 20 --epochs 3 --seed 5 --out "$work/small.crbm"
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 60 --out "$work/g.bvh" --physics
    contains "$out" "^Physics +generated +cleaned"
    contains "$out" "^Gait verdict"
    contains "$out" "cleaned motion written to $work/g.bvh"
    run 0 physics report "$work/g.bvh"
    contains "$out" "^outside ASF limits \(deg\) +0.00%"
    ;;
  physics-bad-options)
    run 2 physics report "$cmu/35_01.amc" --contact-height -0.05
    contains "$err" "--contact-height must be a positive number"
    run 2 physics report "$cmu/35_01.amc" --contact-exit 0.5
    contains "$err" "--contact-exit must be at least 1"
    run 2 physics fix "$cmu/35_01.amc" --out "$work/x.txt"
    contains "$err" "--out must end in .bvh, .amc or .csv"
    run 2 physics fix "$cmu/35_01.amc" --out "$work/x.bvh" --blend 2.5
    contains "$err" "--blend must be a whole number"
    run 2 physics report cmu35:35_99
    contains "$err" "cmu35 has no trial '35_99'"
    run 1 physics report "$data/asf/tiny.amc" --skeleton "$data/asf/tiny.asf"
    contains "$err" "the skeleton has no left foot"
    run 1 physics report "$work/missing.bvh"
    contains "$err" "missing.bvh"
    run 1 physics report "$data/bvh/three_joints.bvh" --skeleton "$cmu/35.asf"
    contains "$err" "is not the BVH form of"
    run 1 physics fix "$cmu/35_01.amc" --out "$work/no/such/dir/x.bvh"
    contains "$err" "does not exist"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
