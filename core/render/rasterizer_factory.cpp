// The backend table behind make_rasterizer.
#include "core/render/rasterizer_factory.hpp"

#include "core/render/cpu/cpu_rasterizer.hpp"
#ifdef PRISM3D_HAVE_VULKAN
#include "core/render/vulkan/vulkan_rasterizer.hpp"
#endif

namespace prism3d::render {
namespace {

std::unique_ptr<Rasterizer> make_cpu(const RasterizerOptions& o) {
  return std::make_unique<CpuRasterizer>(o.threads, o.cpu_isa);
}

#ifdef PRISM3D_HAVE_VULKAN
std::unique_ptr<Rasterizer> make_vulkan(const RasterizerOptions&) {
  return std::make_unique<vulkan::VulkanRasterizer>();
}
#endif

struct BackendRow {
  Backend backend;
  std::unique_ptr<Rasterizer> (*make)(const RasterizerOptions&);
};

const BackendRow kBackends[] = {
    {Backend::kCpu, make_cpu},
#ifdef PRISM3D_HAVE_VULKAN
    {Backend::kVulkan, make_vulkan},
#endif
};

}  // namespace

bool gpu_backend_available() {
#ifdef PRISM3D_HAVE_VULKAN
  static const bool available = vulkan::gpu_available();
  return available;
#else
  return false;
#endif
}

Backend resolve_backend(Backend backend) {
  if (backend != Backend::kAuto) return backend;
  return gpu_backend_available() ? Backend::kVulkan : Backend::kCpu;
}

std::unique_ptr<Rasterizer> make_rasterizer(Backend backend, const RasterizerOptions& options) {
  backend = resolve_backend(backend);
  for (const BackendRow& row : kBackends)
    if (row.backend == backend) return row.make(options);
  if (backend == Backend::kVulkan)
    throw Error("rasterizer backend 'vulkan' is not built in (configure with libvulkan-dev and glslc installed)");
  throw Error(std::string("rasterizer backend '") + to_string(backend) + "' is not built in");
}

std::unique_ptr<Rasterizer> make_rasterizer(Backend backend, int threads) {
  RasterizerOptions o;
  o.threads = threads;
  return make_rasterizer(backend, o);
}

}  // namespace prism3d::render
