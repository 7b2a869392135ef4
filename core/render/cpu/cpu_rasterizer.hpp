#pragma once
// The fast CPU tile rasterizer: float SoA-friendly projection, one global depth sort, tile
// binning with exact opacity-aware culling, AVX2/AVX-512 per-tile kernels chosen at run time,
// OpenMP threads. Results are deterministic and independent of the thread count.
// One instance serves one caller at a time (it keeps scratch buffers); use one per thread.
#include <memory>
#include <vector>

#include "core/render/rasterizer.hpp"
#include "core/render/rasterizer_factory.hpp"

namespace prism3d::render {

class CpuRasterizer final : public Rasterizer {
 public:
  // threads <= 0: all hardware threads. kAvx512 falls back to AVX2 where the CPU lacks it.
  explicit CpuRasterizer(int threads, CpuIsa isa = CpuIsa::kAuto);

  Render forward(const Gaussians& g, const Camera& cam, const RenderOptions& opt) override;
  std::vector<Render> forward_batch(const Gaussians& g, std::span<const Camera> cams,
                                    const RenderOptions& opt) override;
  void forward_batch_into(const Gaussians& g, std::span<const Camera> cams, const RenderOptions& opt,
                          std::vector<Render>& out) override;
  BackwardResult backward(const Gaussians& g, const Camera& cam, const RenderOptions& opt, const Render& fwd,
                          const RenderGradIn& grad_in, GaussianGrads& grads, ScreenStats* stats = nullptr) override;

  std::string kernels() const override { return avx512_ ? "avx512" : "avx2"; }

  int threads() const { return threads_; }
  bool uses_avx512() const { return avx512_; }

  struct FramePool;  // implementation detail (cpu_rasterizer.cpp)

 private:
  int threads_;
  bool avx512_;
  std::shared_ptr<FramePool> pool_;  // recycled per-view state (no page faults per call)
  std::vector<float> slots_;         // backward scratch
  std::vector<double> tile_bg_;
};

// Whether this CPU can run the AVX-512 kernels.
bool cpu_has_avx512();

}  // namespace prism3d::render
