#!/usr/bin/env bash
# The desktop application's own command line: options that cannot work together, and a file
# to open that is not there, are refused with exit code 2 and a message naming the option or
# the file, before any window opens.
set -u
app="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# refused MESSAGE ARGS...: the app exits 2 and prints MESSAGE on stderr
refused() {
  local message="$1"; shift
  "$app" "$@" >"$work/out" 2>"$work/err"; local code=$?
  [ "$code" -eq 2 ] || fail "'$*' exited $code, expected 2; stderr: $(cat "$work/err")"
  grep -qF -- "$message" "$work/err" || fail "'$*': expected '$message' in: $(cat "$work/err")"
}
refused "unknown model 'svm'" --train svm
refused "unknown time kernel 'matern72'" --train vgpds --time-kernel matern72
refused "--time-kernel needs --train vgpds" --train gplvm --time-kernel matern32
refused "--time-kernel needs --train vgpds" --time-kernel rbf
refused "--sequence-offsets needs --train" --train crbm --sequence-offsets
refused "--compare-cd needs --train crbm" --train vgpds --compare-cd 5
# A file to open at start-up must exist, and there is one at a time.
refused "cannot open '$work/missing.bvh': no such file" "$work/missing.bvh"
touch "$work/a.bvh" "$work/b.bvh"
refused "one file at a time" "$work/a.bvh" "$work/b.bvh"
echo "command line: all refusals as expected"
