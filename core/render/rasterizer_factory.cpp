// The backend table behind make_rasterizer.
#include "core/render/rasterizer_factory.hpp"

#include "core/render/cpu/cpu_rasterizer.hpp"

namespace prism3d::render {
namespace {

struct BackendRow {
  Backend backend;
  std::unique_ptr<Rasterizer> (*make)(const RasterizerOptions&);
};

const BackendRow kBackends[] = {
    {Backend::kCpu,
     [](const RasterizerOptions& o) -> std::unique_ptr<Rasterizer> {
       return std::make_unique<CpuRasterizer>(o.threads, o.cpu_isa);
     }},
};

}  // namespace

std::unique_ptr<Rasterizer> make_rasterizer(Backend backend, const RasterizerOptions& options) {
  for (const BackendRow& row : kBackends)
    if (row.backend == backend) return row.make(options);
  throw Error(std::string("rasterizer backend '") + to_string(backend) + "' is not built in");
}

std::unique_ptr<Rasterizer> make_rasterizer(Backend backend, int threads) {
  RasterizerOptions o;
  o.threads = threads;
  return make_rasterizer(backend, o);
}

}  // namespace prism3d::render
