#!/usr/bin/env bash
# Newcomer command 2: installs the Debian packages, builds, and runs every test.
# VTK (scene synthesis) and the window smoke test need an X server: run under Xvfb when there
# is no display. Headless screenshot tests use EGL/OSMesa and need none.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
# X-based tests (VTK scene synthesis) run one at a time after the rest, to keep the load on the
# X server low. No test is ever retried: a test that fails once is a bug. The one flaky external
# step, VTK's first connection to Xvfb under load, is retried inside the renderer
# (core/synth/x_display.cpp), and each run below reports how many such retries it needed.
x_retries() {
  echo "X connection retries in these tests: $(grep -c 'X connection retry' build/Testing/Temporary/LastTest.log || true)"
}
run() {
  ctest --test-dir build --output-on-failure -j"${JOBS:-$(nproc)}" --timeout 600 -LE core/synth "$@" && x_retries &&
  ctest --test-dir build --output-on-failure -j1 --timeout 600 -L core/synth "$@" && x_retries
}
if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then
  xvfb-run -a -s "-screen 0 1280x800x24" bash -c "$(declare -f x_retries run); run $*"
else
  run "$@"
fi
# PRISM3D_CI_SANITIZE=1 (set by .ci/run): also build a subset in build-asan/ with ASan + UBSan
# (PRISM3D_SANITIZE) and run it; any sanitizer report fails the run. Each entry is a test binary
# and its gtest filter: the parsers (test_core_io) and the maths (test_core_math); the CPU
# rasterizer against its reference, forward and gradients (test_core_render without the Vulkan
# tests: the GPU driver is not instrumented); the event code, EDI and the simulator
# (test_core_events); the trainer (test_core_train: short training runs with MCMC and ADC,
# resume, edits, checkpoints, losses and their gradients; without the 1,000-checkpoint soak and
# the end-to-end deblurring run, 20 to 50 s each under ASan); the SfM (test_core_sfm: one small
# synthetic reconstruction by the builtin SfM, and the stage tests without the builtin runs, COLMAP,
# and the focal-search, blur-path, lens and incremental tests that take 45 to 160 s each under
# ASan). The sanitized build is -O1 -g1 (CMakeLists.txt). PRISM3D_SANITIZE_TARGETS overrides the
# subset (space-separated test binaries, run whole).
if [ "${PRISM3D_CI_SANITIZE:-0}" = 1 ]; then
  if [ -n "${PRISM3D_SANITIZE_TARGETS:-}" ]; then
    runs=()
    for t in $PRISM3D_SANITIZE_TARGETS; do runs+=("$t *"); done
  else
    runs=("test_core_io *" "test_core_math *" "test_core_render -*Vulkan*:RasterizerFactory.*" "test_core_events *"
          "test_core_train -EndToEnd.*:CheckpointSoak.*"
          "test_core_sfm BuiltinSfm.SharpSequence*"
          "test_core_sfm -BuiltinSfm.*:ColmapRunner.*:LensDistortion.*:FocalStarts.*:BlurPathEstimation.*:Incremental.*")
  fi
  targets=()
  for r in "${runs[@]}"; do targets+=("${r%% *}"); done
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPRISM3D_SANITIZE=ON -DPRISM3D_GUI=OFF \
    -DPRISM3D_CUDA=OFF
  cmake --build build-asan --target $(printf '%s\n' "${targets[@]}" | sort -u) -j"${JOBS:-$(nproc)}"
  # LeakSanitizer stops the process's threads with ptrace; where the machine forbids that (some
  # containers) it aborts every run with "LeakSanitizer has encountered a fatal error". Probe once:
  # there, leak checking alone is turned off (and said so); ASan and UBSan still fail the run.
  leaks=1
  probe=$(ASAN_OPTIONS=detect_leaks=1 build-asan/tests/"${targets[0]}" --gtest_list_tests 2>&1 >/dev/null || true)
  if printf '%s' "$probe" | grep -q "LeakSanitizer has encountered a fatal error\|LeakSanitizer does not work under ptrace"; then
    echo "sanitize: LeakSanitizer cannot run on this machine (ptrace refused): leak checking off"
    leaks=0
  fi
  export ASAN_OPTIONS=detect_leaks=$leaks:abort_on_error=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  for r in "${runs[@]}"; do
    echo "sanitize: ${r%% *} --gtest_filter=${r#* }"
    build-asan/tests/"${r%% *}" --gtest_brief=1 --gtest_filter="${r#* }"
  done
fi
# PRISM3D_CI_SANITIZE=1, second part: ThreadSanitizer over the trainer <-> studio hand-off. A
# build-tsan/ (PRISM3D_SANITIZE=thread) of test_concurrency only: two threads drive one Trainer
# through its public API thousands of times (tests/concurrency). Any data race or lock-order
# report fails the run (TSan exits 66). OpenMP is kept to one thread: libgomp is not
# instrumented, so its own barriers would look like races. About 5 minutes on 2 cores (88 files).
if [ "${PRISM3D_CI_SANITIZE:-0}" = 1 ]; then
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPRISM3D_SANITIZE=thread -DPRISM3D_GUI=OFF \
    -DPRISM3D_CUDA=OFF
  cmake --build build-tsan --target test_concurrency -j"${JOBS:-$(nproc)}"
  echo "sanitize (thread): test_concurrency"
  OMP_NUM_THREADS=1 TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 build-tsan/tests/test_concurrency --gtest_brief=1
fi
