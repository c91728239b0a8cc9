# Shared by the *_cases.sh scripts (sourced): needs $cli, $case and $work set by the caller.
fail() { echo "FAIL [$case]: $*"; exit 1; }
# run EXPECTED_CODE ARGS...: runs the CLI, keeps stdout/stderr in $out/$err
run() {
  local expected="$1"; shift
  "$cli" "$@" >"$work/out" 2>"$work/err"; local code=$?
  out="$(cat "$work/out")"; err="$(cat "$work/err")"
  [ "$code" -eq "$expected" ] || fail "'$*' exited $code, expected $expected; stderr: $err"
}
contains() { grep -qE -- "$2" <<<"$1" || fail "expected /$2/ in: $1"; }
# below A B WHAT: fails unless the number A is below B
below() { awk -v a="$1" -v b="$2" 'BEGIN{exit !(a < b)}' || fail "$3: $1 not below $2"; }
