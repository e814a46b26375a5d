#!/usr/bin/env bash
# A recording in the Rerun web viewer, in headless Chromium (software
# WebGL), screenshotted and checked for what a person must see: the maze's
# walls, the search and fast-run paths wide enough to see, the mouse.
# First the check itself is checked: on drawn panels (a hairline and a
# blank view fail) and on a real screenshot of the hairline view this
# project had before (tools/viewer/hairline.png), which must fail.
# Usage: tools/viewer/check.sh RUN.rrd OUT.png PYTHON RERUN
# (PYTHON: a venv's python; RERUN: the `rerun` of rerun-sdk==0.36.3.)
set -euo pipefail
cd "$(dirname "$0")/../.."
rrd=$1 out=$2 py=$3 rerun=$4
if ! command -v chromium > /dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium > /dev/null
fi
"$py" -m pip install --quiet websocket-client pillow
"$py" tools/viewer/screenshot.py --self-test
if "$py" tools/viewer/screenshot.py --check tools/viewer/hairline.png; then
  echo "the viewer check passed the old hairline view"
  exit 1
fi
echo "the viewer check refuses the old hairline view"
# The server in a process group of its own (the venv's `rerun` starts the
# real binary as a child): ended, all of it, by the group's id.
setsid "$rerun" --serve-web --bind 127.0.0.1 "$rrd" > "$out.server.log" 2>&1 &
server=$!
trap 'kill -- -"$server" 2> /dev/null || true' EXIT
sleep 3
"$py" tools/viewer/screenshot.py \
  "http://127.0.0.1:9090?url=rerun%2Bhttp%3A%2F%2Flocalhost%3A9876%2Fproxy" "$out"
