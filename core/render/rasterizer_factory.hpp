#pragma once
// Rasterizers by name: the one place that knows which backends exist. Adding one (a GPU
// backend) is a value of Backend, its name, and one row of kBackends in the .cpp.
#include <memory>

#include "core/common/enum_names.hpp"
#include "core/render/rasterizer.hpp"

namespace prism3d::render {

enum class Backend { kCpu };
PRISM3D_ENUM_NAMES(Backend, {Backend::kCpu, "cpu"})

// The CPU rasterizer's per-tile kernels (`bench raster --isa`); kAvx512 and kAuto fall back to
// AVX2 where the CPU lacks AVX-512.
enum class CpuIsa { kAuto, kAvx2, kAvx512 };
PRISM3D_ENUM_NAMES(CpuIsa, {CpuIsa::kAuto, "auto"}, {CpuIsa::kAvx2, "avx2"}, {CpuIsa::kAvx512, "avx512"})

struct RasterizerOptions {
  int threads = 0;                 // CPU threads; <= 0: all hardware threads
  CpuIsa cpu_isa = CpuIsa::kAuto;  // which kernels the CPU backend runs
};

std::unique_ptr<Rasterizer> make_rasterizer(Backend backend, const RasterizerOptions& options);
std::unique_ptr<Rasterizer> make_rasterizer(Backend backend, int threads);

}  // namespace prism3d::render
