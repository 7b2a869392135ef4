#pragma once
// The compute stages (one GLSL file each in shaders/vulkan/, compiled at build time and
// embedded), their pipelines, and a recorder that records dispatches, fills and barriers into
// one command buffer and submits it.
#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <memory>

#include "core/render/vulkan/vulkan_buffer.hpp"
#include "core/render/vulkan/vulkan_device.hpp"

namespace prism3d::render::vulkan {

enum class Stage {
  kProjectForward,
  kEmitKeys,
  kBitonicSort,
  kBitonicLocal,
  kTileRanges,
  kRasterForward,
  kRasterBackward,
  kProjectBackward,
};
inline constexpr int kStageCount = 8;

// The push constants of every stage (common.glsl): 10 buffer addresses, then 8 uints.
struct StagePush {
  uint64_t ref[10] = {};
  uint32_t n = 0, width = 0, height = 0, sh_degree = 0, tiles_x = 0, tiles_y = 0, u0 = 0, u1 = 0;
};
static_assert(sizeof(StagePush) == 112, "StagePush must match the shaders' push block");

class Pipelines {
 public:
  explicit Pipelines(std::shared_ptr<Device> dev);  // throws Error naming a stage that fails
  ~Pipelines();
  Pipelines(const Pipelines&) = delete;
  Pipelines& operator=(const Pipelines&) = delete;

  VkPipeline pipeline(Stage s) const { return pipelines_[int(s)]; }
  VkPipelineLayout layout() const { return layout_; }
  Device& device() const { return *dev_; }

 private:
  std::shared_ptr<Device> dev_;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  std::array<VkPipeline, kStageCount> pipelines_{};
};

class Recorder {
 public:
  explicit Recorder(const Pipelines& p);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // A 1-D stage over `count` invocations (256 per group; rows of groups beyond the limit).
  void dispatch_1d(Stage s, const StagePush& push, uint64_t count);
  void dispatch(Stage s, const StagePush& push, uint32_t groups_x, uint32_t groups_y);
  void fill(const Buffer& b, uint32_t value, VkDeviceSize bytes = VK_WHOLE_SIZE);
  // Every earlier shader or transfer write is visible to every later shader or transfer.
  void barrier();
  // Submits, waits, and makes the results visible to the host; the recorder is ready for reuse.
  void submit_and_wait();

 private:
  void begin_if_needed();
  const Pipelines& p_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  bool recording_ = false;
};

}  // namespace prism3d::render::vulkan
