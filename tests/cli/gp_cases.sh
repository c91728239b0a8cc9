#!/usr/bin/env bash
# End-to-end cases for the GP verbs of motionlab-cli. Usage: gp_cases.sh CLI CASE
set -uo pipefail
cli="$1"; case="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

case "$case" in
  train-reconstruct)
    run 0 train --model vgpds --data cmu35 --latent 4 --inducing 20 --iters 6 --out "$work/v.model" --trace "$work/trace.csv"
    contains "$out" "^iterations +[0-9]+"
    head -1 "$work/trace.csv" | grep -q "^evaluation,bound$" || fail "trace header"
    [ "$(wc -l <"$work/trace.csv")" -ge 7 ] || fail "trace: one row per evaluation"
    # The bound rises: the last traced value is above the first.
    awk -F, 'NR==2{first=$2} END{exit !($2 > first)}' "$work/trace.csv" || fail "the traced bound did not rise"; contains "$out" "^saved +"; [ -s "$work/v.model" ] || fail "no model file"
    head -1 "$work/v.model" | grep -q "^motionlab-gp-model 4$" || fail "model header"
    grep -q "^optimiser lbfgs$" "$work/v.model" || fail "the model file does not name its optimiser"
    # The toolboxes' scaled conjugate gradient: recorded, and it raises the bound too.
    run 0 train --model vgpds --data cmu35 --latent 4 --inducing 20 --iters 6 --optimiser scg --out "$work/s.model" --trace "$work/strace.csv"
    contains "$out" "^model .* optimiser scg$"
    grep -q "^optimiser scg$" "$work/s.model" || fail "the SCG model file does not record it"
    awk -F, 'NR==2{first=$2} END{exit !($2 > first)}' "$work/strace.csv" || fail "SCG: the traced bound did not rise"
    run 0 reconstruct --model "$work/v.model" --data cmu35 --missing leg --iters 3 --out "$work/leg.csv"
    contains "$out" "^SC [0-9]+\.[0-9]+$"; contains "$out" "^RA [0-9]+\.[0-9]+$"
    [ "$(wc -l <"$work/leg.csv")" -eq 63 ] || fail "prediction CSV: 1 + 62 lines"
    head -1 "$work/leg.csv" | grep -q "^ang:rfemur.rx," || fail "prediction header: $(head -1 "$work/leg.csv")"
    run 0 reconstruct --model "$work/v.model" --data cmu35 --missing leg --variant decoupled --iters 3 --out "$work/legd.csv"
    contains "$out" "^SC [0-9]+\.[0-9]+$"
    [ "$(wc -l <"$work/legd.csv")" -eq 63 ] || fail "decoupled prediction CSV: 1 + 62 lines"
    cmp -s "$work/leg.csv" "$work/legd.csv" && fail "the two variants gave identical predictions"
    run 0 train --model gplvm --data cmu35 --latent 3 --inducing 15 --iters 4 --out "$work/g.model"
    run 0 reconstruct --model "$work/g.model" --data cmu35 --missing body --iters 2 --out "$work/body.csv" --by-column
    sc=$(sed -n 's/^SC //p' <<<"$out"); total=$(sed -n 's/^total SC \([0-9.]*\),.*/\1/p' <<<"$out")
    [ -n "$sc" ] && [ "$sc" = "$total" ] || fail "by-column total '$total' is not the SC '$sc'"
    [ "$(head -1 "$work/body.csv" | tr ',' '\n' | wc -l)" -eq 30 ] || fail "body block has 30 columns"
    ;;
  sequence-offset)
    # Trial 35_29 holds its head, chest and arms differently from the training average (see
    # BENCHMARKS): fitting its own offset per column from frames 1..62 must lower both blocks'
    # errors clearly, even for a short-trained model.
    run 0 train --model vgpds --data cmu35 --inducing 30 --iters 100 --out "$work/v.model"
    for block in leg body; do
      run 0 reconstruct --model "$work/v.model" --data cmu35 --missing $block --iters 50 --out "$work/p.csv"
      plain=$(sed -n 's/^SC //p' <<<"$out")
      run 0 reconstruct --model "$work/v.model" --data cmu35 --missing $block --iters 50 --sequence-offset --out "$work/o.csv"
      fitted=$(sed -n 's/^SC //p' <<<"$out")
      contains "$out" "^sequence offset \(missing columns, largest first, degrees\): ang:"
      below "$fitted" "$(awk -v p="$plain" 'BEGIN{print 0.9 * p}')" "$block SC with the offset vs 0.9 x without ($plain)"
      cmp -s "$work/p.csv" "$work/o.csv" && fail "$block: the offset changed nothing"
    done
    run 0 reconstruct --model "$work/v.model" --data cmu35 --missing body --iters 5 --variant decoupled --sequence-offset --out "$work/d.csv"
    contains "$out" "^SC [0-9]+\.[0-9]+$"
    ;;
  training-offsets)
    # Each training trial's own offset (random effects): the same short VGPDS with and without.
    # With them the bound is higher (measured 204.1k vs 184.8k; b = 0 alone would add only the
    # prior's ~4.7k), ARD keeps the walking cycle's few dimensions, and with the test trial's
    # offset too the body error falls further (8.63 vs 10.85).
    run 0 train --model vgpds --data cmu35 --inducing 30 --iters 100 --out "$work/p.model"
    plainBound=$(sed -n 's/^bound *//p' <<<"$out")
    run 0 train --model vgpds --data cmu35 --inducing 30 --iters 100 --sequence-offsets --out "$work/o.model"
    offsetBound=$(sed -n 's/^bound *//p' <<<"$out")
    contains "$out" "^trial offsets +31 x 59, rms [0-9.]+ deg \(prior rms [0-9.]+ deg\)"
    contains "$out" "^model .* sequence-offsets$"
    grep -q "^sequence-offsets 1$" "$work/o.model" || fail "the model file does not record the offsets"
    grep -q "^matrix sequence-offsets 31 59$" "$work/o.model" || fail "the model file lacks the 31 x 59 offsets"
    below "$plainBound" "$(awk -v b="$offsetBound" 'BEGIN{print b - 10000}')" "plain bound vs the offsets model's less 10000 ($offsetBound)"
    run 0 reconstruct --model "$work/p.model" --data cmu35 --missing body --iters 50 --sequence-offset --out "$work/pb.csv"
    plainBody=$(sed -n 's/^SC //p' <<<"$out")
    run 0 reconstruct --model "$work/o.model" --data cmu35 --missing body --iters 50 --sequence-offset --out "$work/ob.csv"
    contains "$out" "^objective [0-9.]+ after [0-9]+ iterations"
    below "$(sed -n 's/^SC //p' <<<"$out")" "$(awk -v p="$plainBody" 'BEGIN{print 0.9 * p}')" "body SC with training offsets vs 0.9 x without ($plainBody)"
    run 0 reproduce cmu35 --methods nn,gplvm3 --quick --training-offsets --json "$work/r.json"
    contains "$out" "^GP rows trained with each training trial's own offset per column"
    grep -q '"trainingOffsets": true' "$work/r.json" || fail "json: trainingOffsets true"
    grep -q '"optimiser": "lbfgs"' "$work/r.json" || fail "json: optimiser lbfgs"
    run 0 reproduce cmu35 --methods nn --optimiser scg --json "$work/s.json"
    contains "$out" "^GP rows trained with scg \(--optimiser\) instead of L-BFGS"
    grep -q '"optimiser": "scg"' "$work/s.json" || fail "json: optimiser scg"
    ;;
  sample)
    run 0 train --model vgpds --data cmu35 --latent 3 --inducing 15 --iters 4 --out "$work/v.model"
    run 0 sample --model "$work/v.model" --data cmu35 --sequence 35_01 --frames 90 --seed 3 --out "$work/a.bvh"
    contains "$out" "^sampled +90 frames of 35_01"; contains "$out" "^wrote +"
    contains "$out" "^note +this model was trained on all 31 trials"
    grep -q "^Frames: 90$" "$work/a.bvh" || fail "the BVH does not hold 90 frames"
    contains "$out" "^Gait verdict +last 10 s vs the real walks' mean: "
    jerk() { grep -oE '^mean jerk \(m/s\^3\) +[0-9.]+' <<<"$out" | grep -oE '[0-9.]+$'; }
    smooth="$(jerk)" || fail "no jerk in: $out"
    # With the time kernel's white term every frame gets its own latent noise: jitter.
    run 0 sample --model "$work/v.model" --data cmu35 --sequence 35_01 --frames 90 --seed 3 --white-noise --out "$work/w.bvh"
    white="$(jerk)" || fail "no jerk in: $out"
    awk -v w="$white" -v s="$smooth" 'BEGIN { exit !(w > 3 * s) }' ||
      fail "jerk $white m/s^3 with --white-noise, $smooth without"
    contains "$out" "^Planted feet +the root followed a planted foot in [0-9]+ of 90 frames"
    run 0 sample --model "$work/v.model" --data cmu35 --sequence 35_01 --frames 90 --seed 3 --free-root --physics --out "$work/p.bvh"
    grep -q "^Planted feet" <<<"$out" && fail "--free-root still planted the feet"
    contains "$out" "^Physics +cleaned motion written to $work/p.bvh$"
    run 0 sample --model "$work/v.model" --data cmu35 --sequence 35_01 --frames 90 --seed 3 --out "$work/b.bvh"
    cmp -s "$work/a.bvh" "$work/b.bvh" || fail "the same seed gave a different file"
    run 0 sample --model "$work/v.model" --data cmu35 --sequence 35_01 --frames 90 --seed 4 --out "$work/c.bvh"
    cmp -s "$work/a.bvh" "$work/c.bvh" && fail "another seed gave the same file"
    run 0 sample --model "$work/v.model" --data cmu35 --sequence 35_02 --frames 30 --from start --out "$work/s.csv"
    [ "$(wc -l <"$work/s.csv")" -eq 31 ] || fail "sampled CSV: 1 + 30 lines"
    head -1 "$work/s.csv" | grep -q "^root.TX," || fail "sampled CSV header"
    run 2 sample --model "$work/v.model" --data cmu35 --sequence 35_29 --out "$work/x.bvh"; contains "$err" "test trial"
    run 2 sample --model "$work/v.model" --data cmu35 --sequence 35_99 --out "$work/x.bvh"; contains "$err" "no trial '35_99'"
    run 2 sample --model "$work/v.model" --data cmu35 --sequence 35_01 --frames 0 --out "$work/x.bvh"
    run 0 train --model bgplvm --data cmu35 --latent 3 --inducing 15 --iters 2 --out "$work/b.model"
    run 2 sample --model "$work/b.model" --data cmu35 --sequence 35_01 --out "$work/x.bvh"; contains "$err" "needs the dynamics"
    [ ! -e "$work/x.bvh" ] || fail "a refused sample left a file"
    # A walk model (the 22 training walks, a periodic time kernel started at their stride).
    run 0 train --model vgpds --data cmu35 --trials walks --latent 3 --inducing 15 --iters 4 --out "$work/w.model"
    contains "$out" "^model +cmu35 vgpds .* time rbf\+periodic\+bias\+white .* trials walks period 1\.5[0-9]*"
    run 0 sample --model "$work/w.model" --data cmu35 --sequence 35_02 --frames 60 --seed 3 --out "$work/w.bvh"
    grep -q "^Frames: 60$" "$work/w.bvh" || fail "the walk model's BVH does not hold 60 frames"
    grep -q "^note " <<<"$out" && fail "a walk model got the 31-trial note"
    run 2 sample --model "$work/w.model" --data cmu35 --sequence 35_17 --out "$work/x.bvh"; contains "$err" "not one of the walks"
    [ ! -e "$work/x.bvh" ] || fail "a refused sample left a file"
    ;;
  bad-options)
    run 2 train --model vgpds --data cmu35 --latent 0 --out "$work/x.model"; contains "$err" "--latent 0"
    run 2 train --model vgpds --data cmu35 --inducing 5000 --out "$work/x.model"; contains "$err" "exceed the 2613 training rows"
    run 2 train --model vgpds --data cmu35 --time-kernel cubic --out "$work/x.model"; contains "$err" "not one of"
    run 2 train --model vgpds --data cmu35 --optimiser newton --out "$work/x.model"; contains "$err" "newton"
    run 2 train --model bgplvm --data cmu35 --kernel wiggly --iters 1 --out "$work/x.model"; contains "$err" "wiggly"
    run 2 train --model vgpds --data cmu35 --period 1.6 --out "$work/x.model"; contains "$err" "periodic time kernel"
    run 2 train --model vgpds --data cmu35 --time-kernel periodic --period -1 --out "$work/x.model"; contains "$err" "positive number"
    run 2 train --model vgpds --data cmu35 --trials jogs --out "$work/x.model"; contains "$err" "jogs"
    run 2 train --model vgpds --data mnist --out "$work/x.model"
    [ ! -e "$work/x.model" ] || fail "a refused training left a model file"
    printf 'motionlab-gp-model 7\n' >"$work/new.model"
    run 1 reconstruct --model "$work/new.model" --data cmu35 --missing leg --out "$work/p.csv"; contains "$err" "newer"
    run 2 reconstruct --model "$work/new.model" --data cmu35 --missing arm --out "$work/p.csv"
    run 2 reconstruct --model "$work/new.model" --data cmu35 --missing leg --variant sideways --out "$work/p.csv"; contains "$err" "sideways"
    [ ! -e "$work/p.csv" ] || fail "a failed reconstruction left a file"
    run 2 reproduce cmu35 --methods nn,magic; contains "$err" "unknown method 'magic'"
    run 2 reproduce cmu35 --methods nn --optimiser newton; contains "$err" "newton"
    ;;
  reproduce-quick)
    run 0 reproduce cmu35 --methods nn,nn-scaled,gplvm3,bgplvm,vgpds-rbf --quick --json "$work/r.json" --predictions "$work/p"
    contains "$out" "QUICK RUN"; contains "$out" "^nn +13\.498 +4\.444 +20\.856 +2\.622"
    for m in nn nn-scaled gplvm3 bgplvm vgpds-rbf; do
      [ "$(wc -l <"$work/p/${m}_leg.csv")" -eq 63 ] || fail "$m leg predictions"
      [ -s "$work/p/${m}_body.csv" ] || fail "$m body predictions"
    done
    grep -q '"method": "vgpds-rbf"' "$work/r.json" || fail "json"
    # Even in the quick run (200 training iterations) the sparse GP-LVM beats nearest
    # neighbour on the leg block, and VGPDS beats both NN rows on every column but one: leg RA
    # against the survey's NN (nn-scaled), which it passes by under 2% (4.05 vs 4.11), too
    # thin a margin to assert across CPUs whose rounding takes the optimiser elsewhere.
    col() { awk -v m="$1" -v c="$2" '$1==m{print $c}' <<<"$out"; }
    below "$(col gplvm3 2)" "$(col nn 2)" "gplvm3 leg SC vs nn"
    for nn in nn nn-scaled; do
      below "$(col vgpds-rbf 2)" "$(col $nn 2)" "vgpds-rbf leg SC vs $nn"
      below "$(col vgpds-rbf 4)" "$(col $nn 4)" "vgpds-rbf body SC vs $nn"
      below "$(col vgpds-rbf 5)" "$(col $nn 5)" "vgpds-rbf body RA vs $nn"
    done
    below "$(col vgpds-rbf 3)" "$(col nn 3)" "vgpds-rbf leg RA vs nn"
    # The same GP-LVM row with the test trial's offset: the header says so, the JSON records
    # it, and the body error falls clearly (quick run: 16.88 -> 12.77).
    plainBody="$(col gplvm3 4)"
    grep -q '"sequenceOffset": false' "$work/r.json" || fail "json: sequenceOffset false"
    run 0 reproduce cmu35 --methods gplvm3,nn --quick --sequence-offset --json "$work/o.json"
    contains "$out" "^GP rows with the test trial's own offset per column fitted"
    contains "$out" "^nn +13\.498 +4\.444 +20\.856 +2\.622"
    grep -q '"sequenceOffset": true' "$work/o.json" || fail "json: sequenceOffset true"
    below "$(col gplvm3 4)" "$(awk -v p="$plainBody" 'BEGIN{print 0.9 * p}')" "gplvm3 body SC with the offset vs 0.9 x without ($plainBody)"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
