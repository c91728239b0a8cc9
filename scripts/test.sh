#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit, CLI end-to-end, GUI under xvfb),
# then the fuzz smoke run (scripts/fuzz_smoke.sh: each libFuzzer target for 30 s; skipped
# without clang; FUZZ_SECONDS=0 leaves it out).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
build="${BUILD_DIR:-$root/build}"
(cd "$build" && ctest --output-on-failure -j "$(nproc)")
if [ "${FUZZ_SECONDS:-30}" != "0" ]; then
  bash "$root/scripts/fuzz_smoke.sh"
fi
