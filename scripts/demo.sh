#!/usr/bin/env bash
# Newcomer command 1: installs the Debian packages, builds, and runs the embedded demo:
# synthesise a strongly shaken scene, initialise it with the builtin SfM from the blurry images,
# train PRISM3D on it, print the gains and the time of each stage, and write a run folder with
# metrics, deblurred images, compare.png, studio.png and flythrough.mp4 (and open the studio
# when a display is present).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
OUT=${1:-out/demo}
if [ -z "${DISPLAY:-}" ]; then
  # VTK (scene synthesis) renders only through X in Debian's build: use a virtual display.
  exec xvfb-run -a -s "-screen 0 1280x800x24" build/app/prism3d demo --out "$OUT" --headless
fi
exec build/app/prism3d demo --out "$OUT"
