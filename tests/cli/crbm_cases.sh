#!/usr/bin/env bash
# End-to-end cases for the CRBM verbs of motionlab-cli (train, ais, generate, reconstruct,
# predict): small models and short runs so every case stays well under 30 s.
# Usage: crbm_cases.sh CLI CASE
set -uo pipefail
cli="$1"; case="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT

# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
small_crbm() {  # a small CRBM in $work/small.crbm
  run 0 train --model crbm --data cmu35 --order 2 --hidden 20 --epochs 3 --seed 5 --out "$work/small.crbm"
}

case "$case" in
  crbm-train)
    run 0 train --model crbm --data cmu35 --order 2 --hidden 20 --epochs 3 --seed 5 --out "$work/a.crbm"
    contains "$out" "^Epochs +3$"; contains "$out" "^Reconstruction +[0-9]+\.[0-9]+"
    contains "$out" "^Free-energy gap +-?[0-9]+\.[0-9]+"; contains "$out" "^Seconds +[0-9]"
    contains "$err" "train crbm: +[0-9]+% after"
    head -1 "$work/a.crbm" | grep -q "^motionlab-crbm 1" || fail "model header: $(head -1 "$work/a.crbm")"
    # Same seed, same model file; the persistent variants and the other models train too.
    run 0 train --model crbm --data cmu35 --order 2 --hidden 20 --epochs 3 --seed 5 --out "$work/b.crbm"
    cmp -s "$work/a.crbm" "$work/b.crbm" || fail "training is not reproducible for a fixed seed"
    run 0 train --model crbm --data cmu35 --order 1 --hidden 10 --epochs 2 --cd 2 --fast-weights --out "$work/f.crbm"
    contains "$out" "fpcd-2"
    run 0 train --model rbm --data cmu35 --hidden 10 --epochs 2 --persistent --out "$work/r.crbm"
    contains "$out" "^Model +rbm"
    run 0 train --model cdbn --data cmu35 --order 1 --hidden 10 --epochs 2 --layer2-epochs 3 --out "$work/d.cdbn"
    contains "$out" "^Epochs +2 \+ 3$"
    contains "$out" "^Checkpoint +layer 1 epoch 2 \(every 25 epochs, by the rollout\)$"
    head -1 "$work/d.cdbn" | grep -q "^motionlab-cdbn" || fail "cdbn header"
    ;;
  crbm-ais)
    small_crbm
    run 0 ais --model "$work/small.crbm" --data cmu35 --split test --chains 10 --betas 200
    contains "$out" "^Frames +122 usable frames of the test split$"
    contains "$out" "10 chains x 200 transitions"
    contains "$out" "^log Z +mean -?[0-9]+\.[0-9]+"
    contains "$out" "^Log-likelihood +-?[0-9]+\.[0-9]+ per frame \[-?[0-9]+\.[0-9]+, -?[0-9]+\.[0-9]+\] \(z-scored units\)$"
    # The baselines on the same frames, in both units, and the verdict.
    num='-?[0-9]+\.[0-9]+'
    contains "$out" "^Comparison +mean log-likelihood per frame on the same 122 frames"
    contains "$out" "^  CRBM, AIS +$num +$num +band \[$num, $num\]$"
    contains "$out" "^  Gaussian, full covariance +$num +$num$"
    contains "$out" "^  Gaussian, diagonal +$num +$num$"
    contains "$out" "^  linear AR\(2\), full residual cov\. +$num +$num$"
    contains "$out" "^  linear AR\(2\), diagonal residuals +$num +$num$"
    contains "$out" "^  bound for any such CRBM +-54\.2174 +$num +-D/2 log\(2 pi\), D = 59$"
    contains "$out" "^Verdict +CRBM above: .* \| below: "
    # The bound holds: the CRBM's estimate is below it.
    awk '/^  CRBM, AIS/{c=$3} /^  bound for any/{b=$6} END{exit !(c < b)}' <<<"$out" || fail "CRBM above its bound: $out"
    # Deterministic for a seed, whatever the thread count.
    first="$out"
    run 0 ais --model "$work/small.crbm" --data cmu35 --split test --chains 10 --betas 200 --threads 1
    [ "$(grep Log-likelihood <<<"$out")" = "$(grep Log-likelihood <<<"$first")" ] || fail "AIS depends on --threads"
    # The double-precision path's estimate lies within the single-precision band widened by its
    # own width (the two draw different random numbers).
    run 0 ais --model "$work/small.crbm" --data cmu35 --chains 10 --betas 200 --precision double
    contains "$out" "10 chains x 200 transitions, double precision"
    low="$(awk '/^Log-likelihood/{gsub(/[\[\],]/," "); print $5; exit}' <<<"$first")"
    high="$(awk '/^Log-likelihood/{gsub(/[\[\],]/," "); print $6; exit}' <<<"$first")"
    double="$(awk '/^Log-likelihood/{print $2; exit}' <<<"$out")"
    awk -v l="$low" -v h="$high" -v d="$double" 'BEGIN{w = h - l; exit !(d > l - w && d < h + w)}' ||
      fail "double-precision estimate $double far from the single-precision band [$low, $high]"
    run 2 ais --model "$work/small.crbm" --data cmu35 --precision half; contains "$err" "--precision 'half' is not one of: single, double"
    run 0 train --model cdbn --data cmu35 --order 1 --hidden 5 --epochs 1 --out "$work/d.cdbn"
    run 1 ais --model "$work/d.cdbn" --data cmu35 --chains 2 --betas 10; contains "$err" "d.cdbn"
    run 2 ais --model "$work/small.crbm" --data cmu35 --chains 0; contains "$err" "--chains must be between 1"
    run 2 ais --model "$work/small.crbm" --data cmu35 --split valid; contains "$err" "--split 'valid' is not one of"
    ;;
  crbm-generate)  # also reconstruct and predict, which need the same small model
    small_crbm
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 60 --out "$work/walk.bvh"
    # The range table: one row per channel of the 59 (train min/max, generated min/max, sd of
    # the last half, flag), then the summary.
    contains "$out" "^Generated +60 frames \(2\.0 s at 30 fps\)"
    contains "$out" "^channel +train min +train max +gen min +gen max +sd 2nd half +flag$"
    contains "$out" "^ang:lfemur\.rx( +-?[0-9]+\.[0-9]+){5} +(ok|FROZEN|DIVERGES)$"
    contains "$out" "^dcos:root\.RY\(prev-cur\)( +-?[0-9]+\.[0-9]+){5} +(ok|FROZEN|DIVERGES)$"
    [ "$(grep -cE ' (ok|FROZEN|DIVERGES)$' <<<"$out")" -eq 59 ] || fail "range table: not 59 channel rows"
    contains "$out" "^59 channels over 60 generated frames: [0-9]+ frozen, [0-9]+ diverged$"
    contains "$out" "^Channels +[0-9]+ frozen, [0-9]+ diverged of 59$"
    # The training ranges are the data's: lfemur.rx spans -0.8692 .. 0.3647 rad in the 31 trials.
    contains "$out" "^ang:lfemur\.rx +-0\.8692 +0\.3647 "
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 60 --out "$work/w2.bvh" --report "$work/ranges.txt"
    contains "$out" "^Range report +$work/ranges.txt$"
    [ "$(wc -l <"$work/ranges.txt")" -eq 61 ] || fail "report file: header + 59 rows + summary"
    cmp -s "$work/walk.bvh" "$work/w2.bvh" || fail "--report changed the generated motion"
    run 1 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 5 --out "$work/x.bvh" --report "$work/no/dir/r.txt"
    contains "$err" "no/dir/r.txt"; [ ! -e "$work/x.bvh" ] || fail "a refused generate left a file"
    # reconstruct with the CRBM file: the GP models' prediction format.
    run 0 reconstruct --model "$work/small.crbm" --data cmu35 --missing leg --out "$work/leg.csv"
    contains "$out" "^SC [0-9]+\.[0-9]+$"; contains "$out" "^RA [0-9]+\.[0-9]+$"
    [ "$(wc -l <"$work/leg.csv")" -eq 63 ] || fail "prediction CSV: 1 + 62 lines (frames 63..124)"
    [ "$(head -1 "$work/leg.csv")" = "ang:rfemur.rx,ang:rfemur.ry,ang:rfemur.rz,ang:rtibia.rx,ang:rfoot.rx,ang:rfoot.rz,ang:rtoes.rx" ] ||
      fail "leg header: $(head -1 "$work/leg.csv")"
    awk -F, 'NR>1 { if (NF != 7) exit 1; for (i = 1; i <= NF; ++i) if ($i !~ /^-?[0-9]/ || $i > 3.2 || $i < -3.2) exit 1 }' "$work/leg.csv" ||
      fail "leg rows: 7 finite angles in radians"
    run 0 reconstruct --model "$work/small.crbm" --data cmu35 --missing body --iters 5 --gibbs --out "$work/body.csv"
    [ "$(head -1 "$work/body.csv" | tr ',' '\n' | wc -l)" -eq 30 ] || fail "body block has 30 columns"
    head -1 "$work/body.csv" | grep -q "^ang:thorax.rx," || fail "body header: $(head -1 "$work/body.csv")"
    [ "$(wc -l <"$work/body.csv")" -eq 63 ] || fail "body CSV: 1 + 62 lines"
    run 2 reconstruct --model "$work/small.crbm" --data cmu35 --missing arm --out "$work/a.csv"; contains "$err" "--missing 'arm' is not one of: leg, body"
    run 2 reconstruct --model "$work/small.crbm" --data cmu35 --out "$work/a.csv"; contains "$err" "missing required option --missing"
    run 2 reconstruct --model "$work/small.crbm" --data cmu35 --missing leg --iters 0 --out "$work/a.csv"; contains "$err" "--iters must be between 1"
    run 1 reconstruct --model "$work/small.crbm" --data cmu35 --missing leg --out "$work/no/dir/a.csv"; contains "$err" "no/dir/a.csv"
    [ ! -e "$work/a.csv" ] || fail "a refused reconstruct left a file"
    # predict: N-step-ahead error beside repeat-last and linear AR.
    run 0 predict --model "$work/small.crbm" --data cmu35 --steps 4 --gibbs 5
    contains "$out" "^Positions +11[0-9] start frames of the test split, 4 steps ahead"
    contains "$out" "^ +step +crbm +repeat-last +linear-ar$"
    [ "$(grep -cE '^ +[1-4] +[0-9]+\.[0-9]+ +[0-9]+\.[0-9]+ +[0-9]+\.[0-9]+$' <<<"$out")" -eq 4 ] || fail "predict: not 4 step rows: $out"
    # Repeating the last frame gets worse with every step on a walk.
    awk '$1 == 1 {a = $3} $1 == 4 {b = $3} END {exit !(b > a)}' <<<"$out" || fail "repeat-last error does not grow"
    run 2 predict --model "$work/small.crbm" --data cmu35 --steps 0; contains "$err" "--steps must be between 1"
    run 2 predict --model "$work/small.crbm" --data cmu35 --steps 500; contains "$err" "no test sequence has"
    grep -q "^HIERARCHY" "$work/walk.bvh" || fail "no HIERARCHY"
    grep -q "^Frames: 60$" "$work/walk.bvh" || fail "frame count: $(grep '^Frames' "$work/walk.bvh")"
    run 0 dataset info "$work/walk.bvh"; contains "$out" "^Frames +60$"; contains "$out" "^Frame rate +30"
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_29 --frames 30 --out "$work/walk.csv"
    [ "$(wc -l <"$work/walk.csv")" -eq 31 ] || fail "CSV: 1 + 30 lines"
    head -1 "$work/walk.csv" | grep -q "^root.TX," || fail "CSV header: $(head -1 "$work/walk.csv")"
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 20 --out "$work/walk.amc"
    cmu="$(dirname "$(dirname "$(readlink -f "$0")")")/../resources/data/cmu35"
    run 0 dataset info "$work/walk.amc" --skeleton "$cmu/35.asf"; contains "$out" "^Frames +20$"
    # Continuing from a chosen row: row 1 (order 2: rows 0..1) is the default seed exactly; from
    # row 40 the root goes on from that frame: 38 frames (1.3 s) of walking on, about 1.6 m
    # (28 CMU units) from where the default starts.
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01:1 --frames 60 --out "$work/w3.bvh"
    cmp -s "$work/walk.bvh" "$work/w3.bvh" || fail "cmu35:35_01:1 is not the default seed"
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 5 --free-root --out "$work/start.csv"
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01:40 --frames 5 --free-root --out "$work/later.csv"
    contains "$err" "seeded with rows 39\.\.40 of 35_01"
    awk -F, 'FNR == 2 { if (NR == FNR) { x = $1; z = $3 } else { d = sqrt(($1 - x)^2 + ($3 - z)^2); exit !(d > 20 && d < 40) } }' \
      "$work/start.csv" "$work/later.csv" || fail "from row 40 the root does not start where the trial is then"
    run 2 generate --model "$work/small.crbm" --seed-from cmu35:35_01:0 --frames 5 --out "$work/x.bvh"
    contains "$err" "row 0 of 35_01 cannot seed the model: it needs 2 rows ending there"
    run 2 generate --model "$work/small.crbm" --seed-from cmu35:35_01:5000 --frames 5 --out "$work/x.bvh"
    contains "$err" "the trial has rows 0\.\.8[0-9]"
    run 2 generate --model "$work/small.crbm" --seed-from cmu35:35_01:4x --frames 5 --out "$work/x.bvh"
    contains "$err" "must be a whole number >= 0, got '4x'"
    run 2 generate --model "$work/small.crbm" --seed-from cmu35:35_99 --frames 5 --out "$work/x.bvh"
    contains "$err" "no trial '35_99'"
    run 2 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 5 --out "$work/x.txt"
    contains "$err" "\.bvh, \.amc or \.csv"
    [ ! -e "$work/x.bvh" ] || fail "a failed generate left a file"
    ;;
  crbm-bad-options)
    run 2 train --model crbm --data cmu35 --hidden 0 --out "$work/m.crbm"; contains "$err" "--hidden must be between 1"
    run 2 train --model crbm --data cmu35 --order -1 --out "$work/m.crbm"; contains "$err" "--order must be between 1"
    run 2 train --model xyz --data cmu35 --out "$work/m.crbm"; contains "$err" "--model 'xyz' is not one of: rbm, crbm, cdbn"
    run 2 train --model crbm --data cmu35; contains "$err" "missing required option --out"
    run 2 train --model crbm --data mnist --out "$work/m.crbm"; contains "$err" "--data 'mnist'"
    run 2 train --model crbm --data cmu35 --epochs 2.5 --out "$work/m.crbm"; contains "$err" "--epochs must be an integer"
    run 2 train --model crbm --data cmu35 --out "$work/m.crbm" --frobnicate
    run 2 generate --model "$work/m.crbm" --seed-from cmu35:35_01 --out "$work/x.bvh"; contains "$err" "--frames"
    [ ! -e "$work/m.crbm" ] || fail "a refused command left a model file"
    run 0 train --help; contains "$out" "^usage: motionlab-cli train"; contains "$out" "59-dim"
    run 0 ais --help; contains "$out" "^usage: motionlab-cli ais"
    run 0 generate --help; contains "$out" "^usage: motionlab-cli generate"; contains "$out" "--report F"
    run 0 reconstruct --help; contains "$out" "usage: motionlab-cli reconstruct --model CRBM_MODEL"
    contains "$out" "usage: motionlab-cli reconstruct --model MODEL"  # the GP verb's usage too
    run 0 predict --help; contains "$out" "^usage: motionlab-cli predict"
    run 2 train --model crbm --data cmu35 --ar-scale -1 --out "$work/m.crbm"; contains "$err" "--ar-scale must be >= 0"
    run 2 train --model rbm --data cmu35 --ar-scale 0.1 --out "$work/m.crbm"; contains "$err" "--ar-scale applies to crbm"
    run 2 train --model rbm --data cmu35 --select-every 5 --out "$work/m.crbm"; contains "$err" "--select-every applies to crbm and cdbn models"
    run 2 train --model crbm --data cmu35 --select-every -1 --out "$work/m.crbm"; contains "$err" "select-every"
    run 2 train --model crbm --data cmu35 --layer2-epochs 5 --out "$work/m.crbm"; contains "$err" "--layer2-epochs applies to cdbn models"
    ;;
  crbm-bad-model)
    small_crbm
    # Truncated, damaged and missing model files: exit 1, one line naming the file.
    head -c 300 "$work/small.crbm" >"$work/cut.crbm"
    sed 's/^matrix W .*/matrix W 2 x/' "$work/small.crbm" >"$work/bad.crbm"
    printf 'not a model\n' >"$work/junk.crbm"
    for model in cut bad junk; do
      run 1 ais --model "$work/$model.crbm" --data cmu35 --chains 2 --betas 10
      contains "$err" "$model.crbm"; [ "$(wc -l <<<"$err")" -eq 1 ] || fail "$model: not one line: $err"
      run 1 generate --model "$work/$model.crbm" --seed-from cmu35:35_01 --frames 5 --out "$work/x.bvh"
      contains "$err" "$model.crbm"
      run 1 reconstruct --model "$work/$model.crbm" --data cmu35 --missing leg --out "$work/x.csv"
      contains "$err" "^motionlab-cli reconstruct: error: .*$model.crbm"
      [ "$(wc -l <<<"$err")" -eq 1 ] || fail "reconstruct $model: not one line: $err"
      run 1 predict --model "$work/$model.crbm" --data cmu35; contains "$err" "$model.crbm"
    done
    contains "$err" "not a MotionLab CRBM or conditional-DBN model file"  # junk, from predict
    run 1 reconstruct --model "$work/junk.crbm" --data cmu35 --missing leg --out "$work/x.csv"
    contains "$err" "junk.crbm:1: not a MotionLab CRBM, conditional-DBN or GP model file"
    run 1 reconstruct --model "$work/cut.crbm" --data cmu35 --missing leg --out "$work/x.csv"
    contains "$err" "cut.crbm"; contains "$err" "CRBM file"
    run 1 reconstruct --model "$work/none.crbm" --data cmu35 --missing leg --out "$work/x.csv"
    contains "$err" "none.crbm: cannot open the file for reading"
    [ ! -e "$work/x.bvh" ] || fail "a failed generate left a file"
    [ ! -e "$work/x.csv" ] || fail "a failed reconstruct left a file"
    run 0 train --model cdbn --data cmu35 --order 1 --hidden 5 --epochs 1 --out "$work/d.cdbn"
    run 1 reconstruct --model "$work/d.cdbn" --data cmu35 --missing leg --out "$work/x.csv"
    contains "$err" "d.cdbn: reconstruct needs a crbm or rbm model"
    run 1 ais --model "$work/none.crbm" --data cmu35; contains "$err" "none.crbm"
    run 1 train --model crbm --data cmu35 --hidden 5 --epochs 1 --out "$work/no/such/dir/m.crbm"
    contains "$err" "m.crbm"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
