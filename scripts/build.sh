#!/usr/bin/env bash
# Configures and builds PRISM3D Studio into build/ (Release). Used by demo.sh and test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${PRISM3D_CMAKE_ARGS:-}
cmake --build build -j"$JOBS"
