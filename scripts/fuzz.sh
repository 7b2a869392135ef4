#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang, ASan+UBSan) into build-fuzz/, seeds their
# corpora with the project's own writers and runs each for SECONDS (default 120).
#   scripts/fuzz.sh [SECONDS] [TARGET...]      e.g. scripts/fuzz.sh 300 fuzz_ply fuzz_npy
# Env: FUZZ_BUILD (build dir, default build-fuzz), JOBS, FUZZ_ARGS (more libFuzzer flags, e.g.
# -runs=1000000 to stop a target at 10^6 executions before SECONDS). Crashes are written to
# FUZZ_BUILD/crashes/TARGET/; a summary line per target (executions, crashes) goes to stdout.
set -euo pipefail
cd "$(dirname "$0")/.."
SECS=${1:-120}
shift || true
B=${FUZZ_BUILD:-build-fuzz}
ALL=(fuzz_colmap_binary fuzz_colmap_text fuzz_ply fuzz_events_txt fuzz_events_h5 fuzz_npy fuzz_json
     fuzz_checkpoint fuzz_image fuzz_scene fuzz_tum fuzz_llff fuzz_exif fuzz_blur_paths)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")
if [ ! -f "$B/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPRISM3D_GUI=OFF \
    -DPRISM3D_TESTS=OFF -DPRISM3D_CUDA=OFF -DPRISM3D_FUZZ=ON
fi
cmake --build "$B" --target prism3d_fuzz -j"${JOBS:-$(nproc)}"
"$B/tests/fuzz/fuzz_seeds" "$B/corpus_seed" >/dev/null
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp}
status=0
for t in "${TARGETS[@]}"; do
  seed="$B/corpus_seed/${t#fuzz_}"
  corpus="$B/corpus/$t"
  crashes="$B/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  log="$B/logs/$t.log"
  mkdir -p "$B/logs"
  export PRISM3D_FUZZ_SCRATCH="/dev/shm/prism3d_fuzz_scratch_$$"
  [ -d /dev/shm ] || PRISM3D_FUZZ_SCRATCH="$B/scratch"
  set +e
  "$B/tests/fuzz/$t" "$corpus" "$seed" -max_total_time="$SECS" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$crashes/" ${FUZZ_ARGS:-} >"$log" 2>&1
  rc=$?
  set -e
  rm -rf "$PRISM3D_FUZZ_SCRATCH"
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  n_crash=$(find "$crashes" -type f | wc -l)
  echo "$t: rc=$rc executions=$execs crash_files=$n_crash log=$log"
  [ "$rc" -ne 0 ] && status=1
done
exit $status
