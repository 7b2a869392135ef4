#!/usr/bin/env bash
# Newcomer command 2: installs the Debian packages, builds, and runs every test.
# VTK (scene synthesis) and the window smoke test need an X server: run under Xvfb when there
# is no display. Headless screenshot tests use EGL/OSMesa and need none.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
# VTK's X connection to Xvfb has failed at start-up under heavy load ("bad X server connection"),
# so X-based tests run one at a time after the rest, and a test gets one retry.
run() {
  ctest --test-dir build --output-on-failure -j"${JOBS:-$(nproc)}" --timeout 600 --repeat until-pass:2 -LE core/synth "$@" &&
  ctest --test-dir build --output-on-failure -j1 --timeout 600 --repeat until-pass:2 -L core/synth "$@"
}
if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then
  export -f run
  xvfb-run -a -s "-screen 0 1280x800x24" bash -c "$(declare -f run); run $*"
else
  run "$@"
fi
