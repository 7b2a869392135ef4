#!/usr/bin/env bash
# Long-run memory soak: one `prism3d train` of ITERS iterations (default 30000) on a small scene,
# with a checkpoint (and log.csv) every 1000 iterations. Each time log.csv reaches a new multiple
# of 1000 the trainer's resident memory (VmRSS from /proc), its peak (VmHWM) and its open
# descriptors are sampled. Prints one CSV row per sample and, at the end, the RSS growth after
# the Gaussian count stopped changing. A benchmark, not a test: it reports, it does not judge.
#   scripts/soak.sh [ITERS] [SCENE]
# Without SCENE a 64x48 'object' scene (8 views, blur level 5) is synthesized first (needs an X
# display: run under xvfb-run). Env: SOAK_OUT (default build/soak), PRISM3D (default
# build/app/prism3d), SOAK_FLAGS (train flags, default below: gt-oracle poses, MCMC capped at
# 3000 Gaussians, 5 virtual views, one rasterizer thread).
set -euo pipefail
cd "$(dirname "$0")/.."
ITERS=${1:-30000}
SCENE=${2:-}
OUT=${SOAK_OUT:-build/soak}
P=${PRISM3D:-build/app/prism3d}
FLAGS=${SOAK_FLAGS:---init gt-oracle --downsample 1 --virtual-views 5 --cap-max 3000 --threads 1}
mkdir -p "$OUT"
if [ -z "$SCENE" ]; then
  rm -rf "$OUT/scene"
  "$P" synth --out "$OUT/scene" --preset object --size 64x48 --views 8 --levels 5 --test-views 2 --points 1000 \
    --quiet >/dev/null
  SCENE="$OUT/scene/object_L5"
fi
RUN="$OUT/run"
rm -rf "$RUN"
# shellcheck disable=SC2086
"$P" train "$SCENE" --out "$RUN" --iters "$ITERS" --checkpoint-every 1000 --quiet $FLAGS &
pid=$!
csv="$OUT/soak.csv"
echo "iteration,gaussians,rss_mb,peak_rss_mb,open_fds,seconds" | tee "$csv"
next=1000
kb() { awk -v k="$1" '$1 == k ":" { print $2 }' "/proc/$pid/status" 2>/dev/null || true; }
while kill -0 "$pid" 2>/dev/null; do
  last=$(tail -n 1 "$RUN/log.csv" 2>/dev/null || true)
  it=${last%%,*}
  if [[ "$it" =~ ^[0-9]+$ ]] && [ "$it" -ge "$next" ]; then
    rss=$(kb VmRSS)
    hwm=$(kb VmHWM)
    fds=$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)
    if [ -n "$rss" ]; then
      IFS=, read -r _ _ _ gs secs <<<"$last"
      awk -v i="$it" -v g="$gs" -v r="$rss" -v h="$hwm" -v f="$fds" -v s="$secs" \
        'BEGIN { printf "%d,%d,%.1f,%.1f,%d,%s\n", i, g, r / 1024, h / 1024, f, s }' | tee -a "$csv"
    fi
    next=$(((it / 1000 + 1) * 1000))
  fi
  sleep 0.1
done
wait "$pid"
# The first sample from which the Gaussian count no longer changes, and the RSS after it.
awk -F, 'NR > 1 { it[NR] = $1; g[NR] = $2; r[NR] = $3; n = NR }
  END {
    if (n < 2) { print "soak: fewer than 2 samples"; exit }
    s = n; while (s > 2 && g[s - 1] == g[n]) s--
    lo = r[s]; hi = r[s]; for (i = s; i <= n; i++) { if (r[i] < lo) lo = r[i]; if (r[i] > hi) hi = r[i] }
    printf "soak: %d Gaussians from iteration %d on; RSS there %.1f MB, at iteration %d %.1f MB " \
           "(%+.1f MB), range %.1f..%.1f MB over %d samples\n", g[n], it[s], r[s], it[n], r[n], r[n] - r[s], lo, hi, n - s + 1
  }' "$csv"
