#pragma once
// The Vulkan compute rasterizer: the CPU backend's conventions and compositing rule on any
// Vulkan 1.2 device with float atomics (docs/architecture.md#vulkan-backend). Per view:
// projection, tile binning (key = tile | depth, sorted on the device), tile ranges,
// rasterization; backward: rasterization backward with float atomics, projection backward with
// the pose gradient. The Gaussians are uploaded per forward (once per batch); the results come
// back to the host. One instance serves one caller at a time.
#include <memory>

#include "core/render/rasterizer.hpp"

namespace prism3d::render::vulkan {

class Device;
class BufferPool;
class Pipelines;
class Recorder;
struct Buffer;

class VulkanRasterizer final : public Rasterizer {
 public:
  // On the process-wide device (Device::shared()); throws Error with one line when there is none.
  VulkanRasterizer();
  ~VulkanRasterizer() override;

  Render forward(const Gaussians& g, const Camera& cam, const RenderOptions& opt) override;
  void forward_batch_into(const Gaussians& g, std::span<const Camera> cams, const RenderOptions& opt,
                          std::vector<Render>& out) override;
  std::vector<Render> forward_batch(const Gaussians& g, std::span<const Camera> cams,
                                    const RenderOptions& opt) override;
  BackwardResult backward(const Gaussians& g, const Camera& cam, const RenderOptions& opt, const Render& fwd,
                          const RenderGradIn& grad_in, GaussianGrads& grads, ScreenStats* stats = nullptr) override;

  std::string kernels() const override;

 private:
  std::shared_ptr<Buffer> upload(const Gaussians& g);
  struct ViewWork;
  void forward_views(const std::shared_ptr<Buffer>& gauss, std::size_t n, std::span<const Camera> cams,
                     const RenderOptions& opt, std::vector<Render>& out);

  std::shared_ptr<Device> dev_;
  std::unique_ptr<BufferPool> pool_;
  std::unique_ptr<Pipelines> pipelines_;
  std::unique_ptr<Recorder> rec_;
};

// Whether a Vulkan device other than a CPU implementation is usable (`--backend auto`).
bool gpu_available();

}  // namespace prism3d::render::vulkan
