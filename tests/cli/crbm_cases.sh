#!/usr/bin/env bash
# End-to-end cases for the CRBM verbs of motionlab-cli (train, ais, generate): small models
# and short runs so every case stays well under 30 s.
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
    run 0 train --model cdbn --data cmu35 --order 1 --hidden 10 --epochs 2 --out "$work/d.cdbn"
    contains "$out" "^Epochs +2 \+ 2$"
    head -1 "$work/d.cdbn" | grep -q "^motionlab-cdbn" || fail "cdbn header"
    ;;
  crbm-ais)
    small_crbm
    run 0 ais --model "$work/small.crbm" --data cmu35 --split test --chains 10 --betas 200
    contains "$out" "^Frames +122 usable frames of the test split$"
    contains "$out" "10 chains x 200 transitions"
    contains "$out" "^log Z +mean -?[0-9]+\.[0-9]+"
    contains "$out" "^Log-likelihood +-?[0-9]+\.[0-9]+ per frame \[-?[0-9]+\.[0-9]+, -?[0-9]+\.[0-9]+\] \(z-scored units\)$"
    # Deterministic for a seed, whatever the thread count.
    first="$out"
    run 0 ais --model "$work/small.crbm" --data cmu35 --split test --chains 10 --betas 200 --threads 1
    [ "$(grep Log-likelihood <<<"$out")" = "$(grep Log-likelihood <<<"$first")" ] || fail "AIS depends on --threads"
    run 0 train --model cdbn --data cmu35 --order 1 --hidden 5 --epochs 1 --out "$work/d.cdbn"
    run 1 ais --model "$work/d.cdbn" --data cmu35 --chains 2 --betas 10; contains "$err" "d.cdbn"
    run 2 ais --model "$work/small.crbm" --data cmu35 --chains 0; contains "$err" "--chains must be between 1"
    run 2 ais --model "$work/small.crbm" --data cmu35 --split valid; contains "$err" "--split 'valid' is not one of"
    ;;
  crbm-generate)
    small_crbm
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 60 --out "$work/walk.bvh"
    grep -q "^HIERARCHY" "$work/walk.bvh" || fail "no HIERARCHY"
    grep -q "^Frames: 60$" "$work/walk.bvh" || fail "frame count: $(grep '^Frames' "$work/walk.bvh")"
    run 0 dataset info "$work/walk.bvh"; contains "$out" "^Frames +60$"; contains "$out" "^Frame rate +30"
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_29 --frames 30 --out "$work/walk.csv"
    [ "$(wc -l <"$work/walk.csv")" -eq 31 ] || fail "CSV: 1 + 30 lines"
    head -1 "$work/walk.csv" | grep -q "^root.TX," || fail "CSV header: $(head -1 "$work/walk.csv")"
    run 0 generate --model "$work/small.crbm" --seed-from cmu35:35_01 --frames 20 --out "$work/walk.amc"
    cmu="$(dirname "$(dirname "$(readlink -f "$0")")")/../resources/data/cmu35"
    run 0 dataset info "$work/walk.amc" --skeleton "$cmu/35.asf"; contains "$out" "^Frames +20$"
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
    run 0 generate --help; contains "$out" "^usage: motionlab-cli generate"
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
    done
    [ ! -e "$work/x.bvh" ] || fail "a failed generate left a file"
    run 1 ais --model "$work/none.crbm" --data cmu35; contains "$err" "none.crbm"
    run 1 train --model crbm --data cmu35 --hidden 5 --epochs 1 --out "$work/no/such/dir/m.crbm"
    contains "$err" "m.crbm"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
