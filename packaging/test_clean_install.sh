#!/usr/bin/env bash
# Installs MotionLab's .deb on a clean Debian 12 and runs it from the installed paths:
#   bash packaging/test_clean_install.sh MOTIONLAB.deb [CHROOT_FOLDER]
# Makes a minimal Debian 12 (debootstrap --variant=minbase bookworm) in CHROOT_FOLDER (default
# build-chroot in the project, reused when it is already there), installs the package with
# apt (which must resolve every runtime dependency from the package's Depends alone), then, inside
# the chroot, from a folder that is not the project and without MOTIONLAB_DATA_DIR:
#   - `motionlab-cli demo --skip-gp` (reads the bundled data from /usr/share/motionlab/data);
#   - `motionlab-cli dataset info` on the bundled AVI (decoded by the installed helper
#     /usr/libexec/motionlab/motionlab-video-decode);
#   - `motionlab --screenshot` under xvfb at 1366x768 (the window with CMU-35 open);
#   - the .desktop entry and the MIME types are installed where the desktop looks for them.
# Needs root (chroot, mounts) and network access to a Debian mirror. Not part of ctest (minutes,
# network); its last result is in docs/BENCHMARKS.md.
set -euo pipefail
deb="$(realpath "${1:?usage: test_clean_install.sh MOTIONLAB.deb [CHROOT_FOLDER]}")"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
chroot_dir="$(realpath -m "${2:-$root/build-chroot}")"
mirror="${DEBIAN_MIRROR:-http://deb.debian.org/debian}"
[ "$(id -u)" -eq 0 ] || { echo "test_clean_install: needs root (chroot, mount)"; exit 77; }
command -v debootstrap >/dev/null || { echo "test_clean_install: needs debootstrap"; exit 77; }
[ -f "$deb" ] || { echo "test_clean_install: $deb: no such package"; exit 1; }

if [ ! -x "$chroot_dir/usr/bin/apt-get" ]; then
  echo "== debootstrap bookworm into $chroot_dir"
  debootstrap --variant=minbase bookworm "$chroot_dir" "$mirror"
fi
mounted=()
cleanup() {
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[$i]}" || true; done
}
trap cleanup EXIT
for fs in proc sys dev; do
  mkdir -p "$chroot_dir/$fs"
  mount --bind "/$fs" "$chroot_dir/$fs"
  mounted+=("$chroot_dir/$fs")
done
cp /etc/resolv.conf "$chroot_dir/etc/resolv.conf"
cp "$deb" "$chroot_dir/tmp/motionlab.deb"
in_chroot() { chroot "$chroot_dir" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin \
  LANG=C.UTF-8 DEBIAN_FRONTEND=noninteractive "$@"; }

echo "== apt-get install ./motionlab.deb (dependencies from its Depends only)"
in_chroot apt-get update -qq
in_chroot apt-get install -y -qq --no-install-recommends /tmp/motionlab.deb
in_chroot dpkg -s motionlab | sed -n 's/^\(Version\|Installed-Size\|Depends\): /  \1: /p'

echo "== motionlab-cli demo --skip-gp (from /tmp/run, no MOTIONLAB_DATA_DIR)"
in_chroot sh -c 'rm -rf /tmp/run && mkdir -p /tmp/run && cd /tmp/run &&
  motionlab-cli demo --skip-gp --out /tmp/run/demo' | tail -12
in_chroot test -s /tmp/run/demo/generated_walk.bvh

echo "== motionlab-cli dataset info on the bundled AVI (the installed video decoder helper)"
in_chroot sh -c 'cd /tmp/run && motionlab-cli dataset info \
  /usr/share/motionlab/data/video/ocean-dyntex-seawave/seawave.avi' | grep -E '^frames +250$' ||
  { echo "FAIL: the installed CLI cannot read the bundled AVI"; exit 1; }

echo "== the desktop entry, the MIME types and the icon"
for file in /usr/share/applications/org.motionlab.MotionLab.desktop \
  /usr/share/mime/packages/motionlab.xml /usr/share/metainfo/org.motionlab.MotionLab.metainfo.xml; do
  in_chroot test -f "$file" || { echo "FAIL: $file not installed"; exit 1; }
done
in_chroot sh -c 'ls /usr/share/icons/hicolor/*/apps/org.motionlab.MotionLab.* >/dev/null' ||
  { echo "FAIL: no icon installed"; exit 1; }

echo "== motionlab --screenshot under xvfb at 1366x768"
in_chroot apt-get install -y -qq --no-install-recommends xvfb xauth >/dev/null
in_chroot sh -c 'cd /tmp/run && QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1366x768x24" \
  motionlab --screenshot /tmp/run/window.png'
in_chroot test -s /tmp/run/window.png
cp "$chroot_dir/tmp/run/window.png" "${SCREENSHOT_OUT:-$chroot_dir/window.png}"
echo "ok: installed on a clean Debian 12, demo and GUI screenshot from the installed paths" \
  "(screenshot: ${SCREENSHOT_OUT:-$chroot_dir/window.png})"
