#!/usr/bin/env bash
# End-to-end cases for motionlab-cli: exit codes, printed figures, files written (and not
# written on error). Usage: cli_cases.sh CLI TEST_DATA_DIR CASE
set -uo pipefail
cli="$1"; data="$2"; case="$3"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cmu="$(cd "$data/../.." && pwd)/resources/data/cmu35"

# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

case "$case" in
  help)
    run 0 --help; contains "$out" "dataset info"
    for verb in "dataset info" "dataset export" convert baseline demo; do
      # shellcheck disable=SC2086
      run 0 $verb --help; contains "$out" "^usage: motionlab-cli"
    done
    run 2; run 2 frobnicate; contains "$err" "unknown command 'frobnicate'"
    ;;
  dataset-info)
    run 0 dataset info cmu35
    contains "$out" "^Sequences +33$"; contains "$out" "^Frames +2813$"; contains "$out" "^Dimensions +62$"
    contains "$out" "^Frame rate +30"; contains "$out" "ASF 'VICON', 30 bones"
    contains "$out" "^35_01 +90 +3.00  walk train$"; contains "$out" "^35_29 +125 .* walk test$"
    contains "$out" "^35_17 +42 .* jog train$"
    run 0 dataset info "$cmu/35_01.amc"; contains "$out" "^Frames +358$"; contains "$out" "^Frame rate +120"
    run 0 dataset info "$cmu/35.asf"; contains "$out" "^Sequences +0$"
    ;;
  dataset-export)
    run 0 dataset export cmu35 --representation gplvm59 --split train --out "$work/train.csv"
    [ "$(wc -l <"$work/train.csv")" -eq 2614 ] || fail "train CSV should have 1 + 2613 lines"
    head -1 "$work/train.csv" | grep -q "^ang:lfemur.rx," || fail "header: $(head -1 "$work/train.csv")"
    [ "$(head -2 "$work/train.csv" | tail -1 | tr ',' '\n' | wc -l)" -eq 59 ] || fail "rows need 59 columns"
    run 0 dataset export cmu35 --representation gplvm59 --split test --out "$work/test.csv"
    [ "$(wc -l <"$work/test.csv")" -eq 125 ] || fail "test CSV should have 1 + 124 lines"
    run 0 dataset export cmu35 --split test --out "$work/raw.csv"
    [ "$(wc -l <"$work/raw.csv")" -eq 170 ] || fail "raw test CSV should have 1 + 169 lines"
    run 0 dataset info "$work/raw.csv"; contains "$out" "^Sequences +2$"; contains "$out" "^Dimensions +62$"
    run 2 dataset export cmu35 --representation pca --out "$work/x.csv"; contains "$err" "not one of"
    run 2 dataset export cmu35 --representation gplvm59 --split all --out "$work/x.csv"
    run 2 dataset export cmu35 --representation gplvm59; contains "$err" "missing required option --out"
    run 1 dataset export cmu35 --out "$work/no/such/folder/x.csv"; contains "$err" "x.csv"
    [ ! -e "$work/x.csv" ] || fail "a failed export left a file"
    ;;
  baseline)
    run 0 baseline cmu35 --missing leg --method nn;        contains "$out" "^SC 13\.49[7-9]"; contains "$out" "^RA 4\.443[5-7]"
    run 0 baseline cmu35 --missing body --method nn;       contains "$out" "^SC 20\.85[5-7]"; contains "$out" "^RA 2\.622[1-3]"
    # --by-column: 30 rows whose shares add up to the SC line; NN's offsets are 4.745 of it.
    run 0 baseline cmu35 --missing body --method nn --by-column
    contains "$out" "^total SC 20\.855[5-7], of which constant offsets 4\.745"
    [ "$(grep -c '^[0-9]* *ang:' <<<"$out")" -eq 30 ] || fail "by-column: 30 body columns expected"
    contains "$out" "^26 *ang:lowerneck.rz *2\.332"
    run 0 baseline cmu35 --missing leg --method nn-scaled; contains "$out" "^SC 14\.0(09|10|11)"; contains "$out" "^RA 4\.112[2-4]"
    run 0 baseline cmu35 --missing body --method nn-scaled --predictions "$work/pred.csv"
    contains "$out" "^SC 30\.88[7-9]"; contains "$out" "^RA 3\.19[78]"
    [ "$(wc -l <"$work/pred.csv")" -eq 63 ] || fail "predictions: 1 + 62 lines"
    run 2 baseline cmu35 --missing arm --method nn; contains "$err" "--missing 'arm' is not one of: leg, body"
    run 2 baseline cmu36 --missing leg --method nn
    ;;
  demo)
    # The tour without its VGPDS row (seconds, not a minute): NN's figures exactly, the short
    # CRBM's in a band beside them, and a generated walk that reads back as 120 frames, with
    # its physics and gait report.
    run 0 demo --skip-gp --frames 120 --out "$work/demo"
    contains "$out" "33 sequences"; contains "$out" "train 2613 x 59"
    contains "$out" "^nn +13\.498 +4\.444 +20\.856 +2\.622 .* 13\.5, 4\.44, 20\.8, 2\.62$"
    contains "$out" "^nn-scaled +14\.010 +4\.112 +30\.888 +3\.198 "
    crbm="$(grep -E '^crbm ' <<<"$out")" || fail "no crbm row in: $out"
    read -r _ lsc lra bsc bra _ <<<"$crbm"
    below "$lsc" 16 "CRBM leg SC"; below 8 "$lsc" "CRBM leg SC"; below "$bsc" 20.8 "CRBM body SC (NN's 20.856)"
    below "$lra" 6 "CRBM leg RA"; below "$bra" 4 "CRBM body RA"
    contains "$out" "generated_walk.bvh"; contains "$out" "motionlab-cli reproduce cmu35"
    # The walk's physics and gait report, against the real walks.
    contains "$out" "^skating ratio +[0-9.]+"; contains "$out" "^  real walks +22 trials "
    contains "$out" "motionlab-cli physics fix "
    run 0 dataset info "$work/demo/generated_walk.bvh"; contains "$out" "^Frames +120$"
    run 2 demo --frames 3; contains "$err" "--frames 3 must be an integer in \[10, 100000\]"
    ;;
  convert)
    run 0 convert "$cmu/35_01.amc" --out "$work/walk.bvh"
    grep -q "^HIERARCHY" "$work/walk.bvh" || fail "no HIERARCHY"
    grep -q "^Frames: 358" "$work/walk.bvh" || fail "frame count"
    grep -q "^Frame Time: 0.00833333" "$work/walk.bvh" || fail "frame time for 120 fps"
    # The default rotation order is ZYX (Blender imports it most exactly; docs/BENCHMARKS.md).
    grep -q "CHANNELS 3 Zrotation Yrotation Xrotation" "$work/walk.bvh" || fail "default order ZYX"
    run 0 dataset info "$work/walk.bvh"; contains "$out" "^Frames +358$"
    run 0 convert "$work/walk.bvh" --out "$work/back.amc"
    [ -s "$work/back.asf" ] || fail "BVH -> AMC must write the ASF beside it"
    run 0 dataset info "$work/back.amc"; contains "$out" "^Frames +358$"
    run 2 convert "$work/walk.bvh" --out "$work/back.amc"; contains "$err" "exists"
    run 0 convert "$work/walk.bvh" --out "$work/back.amc" --force
    run 0 convert "$cmu/35_01.amc" --skeleton "$cmu/35.asf" --fps 30 --order XYZ --out "$work/walk30.bvh"
    grep -q "^Frame Time: 0.0333333" "$work/walk30.bvh" || fail "frame time for 30 fps"
    grep -q "Xrotation Yrotation Zrotation" "$work/walk30.bvh" || fail "requested channel order"
    run 2 convert "$cmu/35_01.amc" --out "$work/x.txt"
    run 2 convert "$cmu/35_01.amc" --out "$work/x.bvh" --fps -3
    run 2 convert "$cmu/35_01.amc" --out "$work/x.bvh" --order XXZ
    ;;
  bad-input)
    # Every corpus file: non-zero exit, a one-line message naming the file, no output left.
    for file in "$data"/bad/*; do
      base="$(basename "$file")"
      case "$base" in
        amc_*) run 1 convert "$file" --skeleton "$data/asf/tiny.asf" --out "$work/out.bvh" ;;
        asf_*) run 1 dataset info "$file" ;;
        gpmodel_* | crbm_*) run 1 reconstruct --model "$file" --data cmu35 --missing leg --out "$work/out.bvh" ;;
        *) run 1 dataset info "$file" ;;
      esac
      contains "$err" "$base"
      [ "$(wc -l <<<"$err")" -eq 1 ] || fail "$base: message is not one line: $err"
      [ ! -e "$work/out.bvh" ] || fail "$base: partial output left behind"
    done
    run 1 dataset info "$work/missing.bvh"; contains "$err" "missing.bvh: no such file"
    ;;
  reliability)
    # Bad data in the benchmark (1e308 in a channel): exit 1 naming file, line and column, for
    # every model verb, instead of a usage error (exit 2) or a silently dropped channel.
    mkdir "$work/data"; cp -r "$cmu" "$work/data/cmu35"
    awk -F, -v OFS=, 'NR == 3 { $3 = "1e308" } { print }' "$cmu/cmu35WalkJog_train_raw62.csv" \
      >"$work/data/cmu35/cmu35WalkJog_train_raw62.csv"
    for verb in "train --model gplvm --data cmu35 --iters 1 --out $work/m.model" \
                "train --model crbm --data cmu35 --epochs 1 --out $work/m.crbm" \
                "baseline cmu35 --missing leg --method nn"; do
      # shellcheck disable=SC2086
      MOTIONLAB_DATA_DIR="$work/data" run 1 $verb
      contains "$err" "cmu35WalkJog_train_raw62.csv:3: column 'root.TY' holds 1e\+308"
    done
    [ ! -e "$work/m.model" ] && [ ! -e "$work/m.crbm" ] || fail "a model was written from bad data"
    # Inputs that are not files, and an empty output name.
    mkdir "$work/folder.bvh"; mkfifo "$work/pipe.bvh"
    run 1 dataset info "$work/folder.bvh"; contains "$err" "folder.bvh: is a directory"
    run 1 dataset info "$work/pipe.bvh"; contains "$err" "pipe.bvh: is not a regular file"
    run 1 dataset export cmu35 --out ""; contains "$err" "empty output file name"
    # /dev/null is written, not replaced (as root the old code renamed a file over it).
    run 0 dataset export cmu35 --split test --out /dev/null; [ -c /dev/null ] || fail "/dev/null replaced"
    # Writers refuse up front what the readers would refuse.
    printf 'HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n' >"$work/empty.bvh"
    run 1 convert "$work/empty.bvh" --out "$work/empty.amc"; contains "$err" "empty.bvh: cannot convert: AMC writer: no frames"
    [ ! -e "$work/empty.amc" ] && [ ! -e "$work/empty.asf" ] || fail "a refused conversion left files"
    # --units metres: the CMU skeleton's lengths are inches x 0.45, so every OFFSET scales by
    # 0.0254 / 0.45.
    run 0 convert "$cmu/35_01.amc" --out "$work/units.bvh"
    run 0 convert "$cmu/35_01.amc" --units metres --out "$work/metres.bvh"
    paste <(grep OFFSET "$work/units.bvh") <(grep OFFSET "$work/metres.bvh") | awk '
      { for (k = 2; k <= 4; ++k) { a = $k; b = $(k + 4); if (a * a > 1e-6 && (b / a - 0.0254 / 0.45) ^ 2 > 1e-18) bad = 1 } }
      END { exit bad }' || fail "--units metres does not scale the offsets by 0.0254 / 0.45"
    run 2 convert "$work/units.bvh" --units metres --out "$work/x.amc"; contains "$err" "AMC -> BVH"
    # dataset info prints the frame rate in full.
    sed 's/^Frame Time: .*/Frame Time: 0.0416670/' "$data/bvh/three_joints.bvh" >"$work/film.bvh"
    run 0 dataset info "$work/film.bvh"; contains "$out" "^Frame rate +23\.9998 fps$"
    sed 's/^Frame Time: .*/Frame Time: 0.0000001/' "$data/bvh/three_joints.bvh" >"$work/fast.bvh"
    run 0 dataset info "$work/fast.bvh"; contains "$out" "^Frame rate +10000000 fps$"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
