#!/usr/bin/env bash
# Checks the desktop integration files with the freedesktop tools: the .desktop entry
# (desktop-file-validate), the AppStream metainfo (appstreamcli validate) and the MIME
# definitions (update-mime-database into a scratch folder, which must then define every type
# the .desktop entry opens). Exits 77 (skipped) when a tool is missing.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
for tool in desktop-file-validate appstreamcli update-mime-database; do
  command -v "$tool" >/dev/null || { echo "skipped: $tool is not installed"; exit 77; }
done
fail() { echo "FAIL: $*"; exit 1; }
out="$(desktop-file-validate "$here/org.motionlab.MotionLab.desktop" 2>&1)" || fail "desktop-file-validate: $out"
[ -z "$out" ] || fail "desktop-file-validate reports: $out"
appstreamcli validate --no-net --explain "$here/org.motionlab.MotionLab.metainfo.xml" ||
  fail "appstreamcli validate"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
mkdir -p "$work/mime/packages"
cp /usr/share/mime/packages/freedesktop.org.xml "$work/mime/packages/" 2>/dev/null
cp "$here/motionlab-mime.xml" "$work/mime/packages/motionlab.xml"
update-mime-database "$work/mime" >"$work/log" 2>&1 ||
  fail "update-mime-database rejects motionlab-mime.xml: $(cat "$work/log")"
# Every MIME type the .desktop file opens is defined by the package (or by shared-mime-info).
types="$(sed -n 's/^MimeType=//p' "$here/org.motionlab.MotionLab.desktop" | tr ';' ' ')"
for type in $types; do
  [ -f "$work/mime/${type}.xml" ] || fail "MIME type $type is not defined"
done
echo "ok: desktop entry, AppStream metainfo and MIME types ($types)"
