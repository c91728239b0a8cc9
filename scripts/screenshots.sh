#!/usr/bin/env bash
# Renders the documentation screenshots from an existing build (builds nothing).
# Usage: scripts/screenshots.sh [build-dir]   (default: build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build="${1:-build}"
app="$build/app/gui/motionlab"
if [ ! -x "$app" ]; then
  echo "screenshots: $app not found; build the GUI first" >&2
  exit 1
fi
mkdir -p docs/screenshots
# A virtual X server: GLX through Mesa llvmpipe, no desktop needed.
QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1280x1024x24" \
  "$app" --screenshot docs/screenshots/main_window.png
echo "screenshots: wrote docs/screenshots/main_window.png"
