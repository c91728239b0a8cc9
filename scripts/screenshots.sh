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
# A virtual X server of a common laptop's size (the window fills it, as it starts maximised
# on a small screen): GLX through Mesa llvmpipe, no desktop needed.
shoot() {
  QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1366x768x24" "$app" "$@"
}
# The browser's channel plot marks the shown frame (45 of 35_01) with a vertical line.
shoot --frame 45 --screenshot docs/screenshots/main_window.png
echo "screenshots: wrote docs/screenshots/main_window.png"
# The dashboard mid-run: a CRBM (PCD-1, the walks) on CMU-35 after 30 epochs (AIS every 10
# epochs), beside the grey, dashed curves of a 30-epoch CD-1 run trained just before it.
shoot --train crbm --compare-cd 30 --epochs 200 --screenshot-after 30 \
  --screenshot docs/screenshots/training_dashboard.png
echo "screenshots: wrote docs/screenshots/training_dashboard.png"
# The latent space after a short VGPDS fit (8 sequences, 40 iterations; seconds).
shoot --train vgpds --sequences 8 --iterations 40 \
  --screenshot docs/screenshots/latent_view.png
echo "screenshots: wrote docs/screenshots/latent_view.png"
# View > Split latent view: the same fit twice, coloured by sequence and by gait phase.
shoot --train vgpds --sequences 8 --iterations 40 --split-latent \
  --latent-colour "sequence,gait phase" --screenshot docs/screenshots/latent_split_view.png
echo "screenshots: wrote docs/screenshots/latent_split_view.png"
# The same laptop at 150% scaling (910 x 512 logical pixels): everything still on screen.
QT_SCALE_FACTOR=1.5 shoot --frame 45 --screenshot docs/screenshots/main_window_150.png
echo "screenshots: wrote docs/screenshots/main_window_150.png"
# The Video dock: Missa at 32 x 32 after a short VGPDS from the dashboard, a test frame shown
# (the window test's end-to-end case saves it), and a video sampled from that model.
QT_QPA_PLATFORM=xcb MOTIONLAB_VIDEO_SCREENSHOT="$root/docs/screenshots/video_dock.png" \
  MOTIONLAB_VIDEO_SAMPLE_SCREENSHOT="$root/docs/screenshots/video_sample.png" \
  xvfb-run -a -s "-screen 0 1366x768x24" "$build/tests/gui/test_video_window" endToEnd >/dev/null
echo "screenshots: wrote docs/screenshots/video_dock.png, docs/screenshots/video_sample.png"
