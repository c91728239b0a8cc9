#!/usr/bin/env bash
# Quick start: install what is missing, build, and run the main job on the bundled data:
# the GUI with CMU-35 open when a display is available, the headless CLI demo otherwise.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
build="${BUILD_DIR:-$root/build}"
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -x "$build/app/gui/motionlab" ]; then
  exec "$build/app/gui/motionlab"
fi
exec "$build/app/cli/motionlab-cli" demo
