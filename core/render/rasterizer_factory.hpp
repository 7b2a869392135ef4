#pragma once
// Rasterizers by name: the one place that knows which backends exist. Adding one is a value of
// Backend, its name, and one row of kBackends in the .cpp. vulkan is present when the build found
// the Vulkan loader and glslc; auto is a real GPU through Vulkan when one is usable, else the CPU
// (a CPU Vulkan driver such as lavapipe is never chosen by auto: it is for tests).
#include <memory>

#include "core/common/enum_names.hpp"
#include "core/render/rasterizer.hpp"

namespace prism3d::render {

enum class Backend { kCpu, kVulkan, kAuto };
PRISM3D_ENUM_NAMES(Backend, {Backend::kCpu, "cpu"}, {Backend::kVulkan, "vulkan"}, {Backend::kAuto, "auto"})

// The CPU rasterizer's per-tile kernels (`bench raster --isa`); kAvx512 and kAuto fall back to
// AVX2 where the CPU lacks AVX-512.
enum class CpuIsa { kAuto, kAvx2, kAvx512 };
PRISM3D_ENUM_NAMES(CpuIsa, {CpuIsa::kAuto, "auto"}, {CpuIsa::kAvx2, "avx2"}, {CpuIsa::kAvx512, "avx512"})

struct RasterizerOptions {
  int threads = 0;                 // CPU threads; <= 0: all hardware threads
  CpuIsa cpu_isa = CpuIsa::kAuto;  // which kernels the CPU backend runs
};

// Throws Error (one line) when the backend is not built in or its device cannot be used.
std::unique_ptr<Rasterizer> make_rasterizer(Backend backend, const RasterizerOptions& options);
std::unique_ptr<Rasterizer> make_rasterizer(Backend backend, int threads);

// Whether a GPU (not a CPU implementation) is usable through the Vulkan backend; probed once.
bool gpu_backend_available();
// kAuto made concrete (kVulkan or kCpu); other values unchanged.
Backend resolve_backend(Backend backend);

}  // namespace prism3d::render
