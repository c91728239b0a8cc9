#!/usr/bin/env bash
# Runs one libFuzzer target for a while on a fresh working corpus seeded from the given files
# and folders (which are only read), failing on any crash, sanitizer report, timeout or
# memory blow-up. Prints libFuzzer's final line (executions, coverage).
# Usage: run_fuzzer.sh TARGET SECONDS DICTIONARY SEED_FILE_OR_FOLDER...
# FUZZ_RUNS=N also stops it after N executions (the longer campaign, scripts/fuzz_campaign.sh).
set -uo pipefail
# Paths may be relative to where it is called from: the fuzzer runs in a scratch folder.
target="$(realpath "$1")"; seconds="$2"; dictionary="$(realpath "$3")"; shift 3
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
mkdir "$work/corpus" "$work/seeds" "$work/findings"
for seed in "$@"; do
  if [ -d "$seed" ]; then
    find "$seed" -maxdepth 1 -type f -exec cp {} "$work/seeds/" \;
  elif [ -f "$seed" ]; then
    cp "$seed" "$work/seeds/"
  fi
done
cd "$work" || exit 1
# -max_len covers the seeds (the hand-made files are small); -timeout: one input taking 10 s
# is a hang; -rss_limit_mb: a parser that allocates from a number in the file shows here.
runs=()
[ -n "${FUZZ_RUNS:-}" ] && runs=(-runs="$FUZZ_RUNS")
"$target" -max_total_time="$seconds" "${runs[@]}" -dict="$dictionary" -timeout=10 -rss_limit_mb=2048 \
  -malloc_limit_mb=1024 -max_len=16384 -print_final_stats=1 -artifact_prefix="$work/findings/" \
  corpus seeds >"$work/log" 2>&1
code=$?
grep -E "^(Done|stat::number_of_executed_units|stat::peak_rss_mb|#[0-9]+.*DONE)" "$work/log"
# libFuzzer also writes inputs that took over 10 s of wall time as slow-unit-* files, and stops
# on one that passes -timeout (timeout-*). On a loaded machine (a nice-19 fuzzer beside builds)
# a quick input can be descheduled that long, or ASan's allocator can spend it returning
# memory to the system (seen once: a 1-byte BVH after 8.5 million inputs), so each is run again
# alone: under 1 s it is reported and dropped, otherwise it is a finding. A run stopped by such
# a timeout passes with the executions it made (which the caller compares with its target).
for slow in "$work"/findings/slow-unit-* "$work"/findings/timeout-*; do
  [ -e "$slow" ] || continue
  started=$(date +%s%N)
  if timeout 10 "$target" "$slow" >/dev/null 2>&1 &&
     [ $(( ($(date +%s%N) - started) / 1000000 )) -lt 1000 ]; then
    echo "slow unit $(basename "$slow") ($(wc -c <"$slow") bytes) took $(( ($(date +%s%N) - started) / 1000000 )) ms alone: machine load, not a finding"
    rm -f "$slow"
    case "$(basename "$slow")" in timeout-*) grep -q "ERROR: libFuzzer: timeout" "$work/log" && code=0 ;; esac
  fi
done
if [ "$code" -ne 0 ] || [ -n "$(ls -A "$work/findings")" ]; then
  tail -60 "$work/log"
  for finding in "$work"/findings/*; do
    [ -e "$finding" ] && echo "finding: $(basename "$finding") ($(wc -c <"$finding") bytes, base64 below)" && base64 "$finding" | head -40
  done
  exit 1
fi
