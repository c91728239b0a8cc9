#!/usr/bin/env bash
# End-to-end cases for the video verbs of motionlab-cli (dataset info / export on a video
# source, reproduce video --quick, train / sample on a video). Usage: video_cases.sh CLI CASE
set -uo pipefail
cli="$1"; case="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
data="${MOTIONLAB_DATA_DIR:?}/video"

case "$case" in
  info-export)
    run 0 dataset info "$data/ocean-dyntex-seawave/seawave.avi"
    contains "$out" "^frames +250$"; contains "$out" "^size +352x288$"; contains "$out" "^codec +"
    run 0 dataset info "$data/missa-shearlab/derived_missamericaseq_128f_128x128_u8.gray"
    contains "$out" "^frames +128$"; contains "$out" "^size +128x128$"
    run 0 dataset info "video:$data/dog-davis"
    contains "$out" "^frames +60$"; contains "$out" "^size +854x480$"
    run 0 dataset export "video:$data/dog-davis" --size 64x36 --frames 1:3 --out "$work/dog.f32"
    [ "$(stat -c %s "$work/dog.f32")" -eq $((3 * 64 * 36 * 4)) ] || fail "raw float32 size"
    run 0 dataset export "video:$data/dog-davis" --size 64x36 --frames 1:3 --out "$work/f%02d.png"
    [ -s "$work/f02.png" ] && [ ! -e "$work/f03.png" ] || fail "PNG frames 0..2"
    run 0 dataset export "video:$work/f%02d.png" --out "$work/back.avi"
    run 0 dataset info "$work/back.avi"
    contains "$out" "^size +64x36$"
    ;;
  bad-input)
    printf 'not a video at all' >"$work/broken.avi"
    run 1 dataset info "$work/broken.avi"
    contains "$err" "broken.avi: cannot open as a video"
    head -c 1000 /dev/zero >"$work/clip_2f_16x16_.gray"
    run 1 dataset info "$work/clip_2f_16x16_.gray"
    contains "$err" "size mismatch: 1000 bytes"
    mkdir "$work/seq"; printf 'x' >"$work/seq/a.png"
    run 1 dataset export "video:$work/seq" --out "$work/seq.f32"
    contains "$err" "a.png: frame 1: unreadable image"
    [ ! -e "$work/seq.f32" ] || fail "a partial export was written"
    run 2 dataset export "video:$data/dog-davis" --size 64 --out "$work/x.f32"
    run 2 reproduce video --data waves
    contains "$err" "unknown video data set 'waves'"
    ;;
  reproduce-quick)
    run 0 reproduce video --quick --json "$work/t.json" --predictions "$work/p"
    for d in missa ocean dog; do contains "$out" "^== $d: "; done
    contains "$out" "^   vgpds +[0-9]+\.[0-9]+"
    contains "$out" "^   nn k=5 +[0-9]+\.[0-9]+"
    contains "$out" "peak resident memory"
    grep -q '"name": "ocean"' "$work/t.json" || fail "JSON lacks ocean"
    grep -q '"split_seed": 1' "$work/t.json" || fail "JSON lacks the ocean split seed"
    grep -q '"initial_jitter": 0.1' "$work/t.json" || fail "JSON lacks the initial jitter"
    # Missa quick: 57 test frames of 32 x 32, float32.
    [ "$(stat -c %s "$work/p/missa_vgpds_test.f32")" -eq $((57 * 32 * 32 * 4)) ] || fail "prediction size"
    [ -s "$work/p/dog_nn-k3_test.f32" ] || fail "no k-NN predictions"
    grep -q '"test_frames_0based": \[53,54,55,56,57,58,59\]' "$work/p/dog_split.json" || fail "dog split"
    ;;
  train-sample)
    # A VGPDS model on a small Missa crop, then a new video drawn from it.
    missa="$data/missa-shearlab/derived_missamericaseq_128f_128x128_u8.gray"
    run 0 train --model vgpds --data "video:$missa" --size 16x16 --frames 1:24 --latent 3 \
      --iters 20 --out "$work/m.gpm" --trace "$work/trace.csv"
    contains "$out" "^model +video 16x16 channels 1 "
    contains "$out" "^data +24 frames x 256 values \(Y Y\^T bound: yes\)"
    [ "$(wc -l <"$work/trace.csv")" -gt 5 ] || fail "bound trace"
    run 0 sample --model "$work/m.gpm" --frames 12 --out "$work/new.f32" --seed 3
    [ "$(stat -c %s "$work/new.f32")" -eq $((12 * 16 * 16 * 4)) ] || fail "sample size"
    contains "$out" "^range +[0-9.e+-]+ \.\. [0-9.e+-]+ grey levels"
    run 0 sample --model "$work/m.gpm" --frames 12 --out "$work/again.f32" --seed 3
    cmp -s "$work/new.f32" "$work/again.f32" || fail "the same seed gave different frames"
    run 0 sample --model "$work/m.gpm" --frames 8 --from start --out "$work/new.avi"
    run 0 dataset info "$work/new.avi"
    contains "$out" "^size +16x16$"; contains "$out" "^frames +8$"
    # A static model trains on video too, but has no dynamics to sample from.
    run 0 train --model bgplvm --data "video:$missa" --size 16x16 --frames 1:12 --latent 2 \
      --iters 5 --out "$work/b.gpm"
    run 2 sample --model "$work/b.gpm" --frames 4 --out "$work/b.f32"
    contains "$err" "is a bgplvm model: sampling a video needs the dynamics"
    run 2 sample --model "$work/m.gpm" --frames 4 --out "$work/x.bvh"
    contains "$err" "--out must end in .mp4, .avi or .f32"
    run 2 train --model vgpds --data "video:$missa" --size 16x16 --frames 1:12 --latent 12 \
      --out "$work/q.gpm"
    contains "$err" "--latent must be an integer in \[1, 11\]"
    run 1 train --model vgpds --data "video:$work/none.avi" --out "$work/q.gpm"
    contains "$err" "none.avi: no such file"
    [ ! -e "$work/q.gpm" ] || fail "a model was written after an error"
    ;;
  installed-layout)
    # Installed (cmake --install into a scratch prefix), the CLI finds its bundled data and
    # the video decoder helper beside itself (prefix/libexec/motionlab), not in the build tree:
    # the installed helper is wrapped to leave a mark when it runs.
    prefix="$work/prefix"
    "${MOTIONLAB_TEST_CMAKE:?}" --install "${MOTIONLAB_TEST_BUILD_DIR:?}" --prefix "$prefix" \
      >"$work/install.log" 2>&1 || fail "cmake --install: $(tail -3 "$work/install.log")"
    helper="$prefix/libexec/motionlab/motionlab-video-decode"
    [ -x "$helper" ] || fail "the helper is not installed at $helper"
    mv "$helper" "$helper.real"
    printf '#!/bin/sh\ntouch "%s"\nexec "%s" "$@"\n' "$work/helper-ran" "$helper.real" >"$helper"
    chmod +x "$helper"
    cli="$prefix/bin/motionlab-cli"
    (cd "$work" && unset MOTIONLAB_DATA_DIR && "$cli" dataset info \
      "$prefix/share/motionlab/data/video/ocean-dyntex-seawave/seawave.avi") >"$work/out" 2>"$work/err" ||
      fail "installed dataset info: $(cat "$work/err")"
    contains "$(cat "$work/out")" "^frames +250$"
    [ -e "$work/helper-ran" ] || fail "the installed CLI did not run the installed helper"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case]"
