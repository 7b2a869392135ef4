#!/usr/bin/env bash
# The Vulkan backend on a real GPU, in one go (the lavapipe tests in the default suite cover
# correctness without one): the Vulkan tests, required to run (no skip), on the chosen device,
# then `bench raster` at 512x384 and 1920x1080 with 100k and 1M Gaussians against the CPU.
# Needs a Vulkan driver for the GPU (e.g. the NVIDIA ICD); PRISM3D_VULKAN_DEVICE picks one
# device by index or name. Usage: scripts/vulkan_gpu_check.sh [BUILD_DIR]  (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPRISM3D_VULKAN=ON -DPRISM3D_GUI=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target prism3d test_core_render
command -v vulkaninfo >/dev/null && vulkaninfo --summary | grep -E "deviceName|deviceType|apiVersion" || true
PRISM3D_REQUIRE_VULKAN=1 "$build"/tests/test_core_render --gtest_filter='*Vulkan*:*RasterizerFactory*'
"$build"/app/prism3d bench raster --backend vulkan --sizes 512x384,1920x1080 --counts 100k,1m --runs 20
"$build"/app/prism3d bench raster --backend cpu --sizes 512x384,1920x1080 --counts 100k,1m --runs 5
