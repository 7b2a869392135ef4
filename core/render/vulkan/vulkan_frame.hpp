#pragma once
// One projected, binned and rasterised view of the Vulkan backend: the device buffers that
// forward leaves for backward (the RenderState of VulkanRasterizer).
#include <memory>
#include <vector>

#include "core/render/rasterizer.hpp"
#include "core/render/vulkan/vulkan_buffer.hpp"

namespace prism3d::render::vulkan {

struct VulkanFrame final : RenderState {
  Camera camera;
  RenderOptions options;
  std::size_t n = 0;  // Gaussians
  uint32_t tiles_x = 0, tiles_y = 0;
  uint32_t n_isect = 0;            // (tile, Gaussian) pairs binned
  std::shared_ptr<Buffer> gauss;   // packed parameters (shared by the views of one batch)
  std::shared_ptr<Buffer> params;  // camera and options (common.glsl)
  std::shared_ptr<Buffer> splats, values, ranges, depth, t_final, n_contrib;
  std::vector<float> t_final_host;  // for the background gradient
};

}  // namespace prism3d::render::vulkan
