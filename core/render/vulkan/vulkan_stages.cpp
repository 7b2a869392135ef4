// Pipelines from the embedded SPIR-V and command recording (vulkan_stages.hpp).
#include "core/render/vulkan/vulkan_stages.hpp"

#include <span>
#include <string>

#include "core/common/error.hpp"
#include "core/render/vulkan/vulkan_shaders.hpp"  // generated at build time

namespace prism3d::render::vulkan {
namespace {

struct StageCode {
  Stage stage;
  const char* name;
  std::span<const uint32_t> words;
};

const StageCode kStageCode[kStageCount] = {
    {Stage::kProjectForward, "project_forward", spirv::kProjectForward},
    {Stage::kEmitKeys, "emit_keys", spirv::kEmitKeys},
    {Stage::kBitonicSort, "bitonic_sort", spirv::kBitonicSort},
    {Stage::kBitonicLocal, "bitonic_local", spirv::kBitonicLocal},
    {Stage::kTileRanges, "tile_ranges", spirv::kTileRanges},
    {Stage::kRasterForward, "raster_forward", spirv::kRasterForward},
    {Stage::kRasterBackward, "raster_backward", spirv::kRasterBackward},
    {Stage::kProjectBackward, "project_backward", spirv::kProjectBackward},
};

}  // namespace

Pipelines::Pipelines(std::shared_ptr<Device> dev) : dev_(std::move(dev)) {
  VkDevice d = dev_->device();
  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(StagePush)};
  auto li = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  li.pushConstantRangeCount = 1;
  li.pPushConstantRanges = &range;
  check(vkCreatePipelineLayout(d, &li, nullptr, &layout_), "vkCreatePipelineLayout");
  for (const StageCode& sc : kStageCode) {
    auto mi = vk_struct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
    mi.codeSize = sc.words.size() * sizeof(uint32_t);
    mi.pCode = sc.words.data();
    VkShaderModule module = VK_NULL_HANDLE;
    const std::string what = std::string("building the '") + sc.name + "' shader";
    check(vkCreateShaderModule(d, &mi, nullptr, &module), what.c_str());
    auto ci = vk_struct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
    ci.stage = vk_struct<VkPipelineShaderStageCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO);
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module;
    ci.stage.pName = "main";
    ci.layout = layout_;
    const VkResult r = vkCreateComputePipelines(d, VK_NULL_HANDLE, 1, &ci, nullptr, &pipelines_[int(sc.stage)]);
    vkDestroyShaderModule(d, module, nullptr);
    check(r, what.c_str());
  }
}

Pipelines::~Pipelines() {
  for (VkPipeline p : pipelines_)
    if (p) vkDestroyPipeline(dev_->device(), p, nullptr);
  if (layout_) vkDestroyPipelineLayout(dev_->device(), layout_, nullptr);
}

Recorder::Recorder(const Pipelines& p) : p_(p) {
  VkDevice d = p_.device().device();
  auto pi = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  pi.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pi.queueFamilyIndex = p_.device().queue_family();
  check(vkCreateCommandPool(d, &pi, nullptr, &pool_), "vkCreateCommandPool");
  auto ai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  ai.commandPool = pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  check(vkAllocateCommandBuffers(d, &ai, &cmd_), "vkAllocateCommandBuffers");
  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  check(vkCreateFence(d, &fi, nullptr, &fence_), "vkCreateFence");
}

Recorder::~Recorder() {
  VkDevice d = p_.device().device();
  if (recording_) vkEndCommandBuffer(cmd_);
  vkDestroyFence(d, fence_, nullptr);
  vkDestroyCommandPool(d, pool_, nullptr);
}

void Recorder::begin_if_needed() {
  if (recording_) return;
  check(vkResetCommandPool(p_.device().device(), pool_, 0), "vkResetCommandPool");
  auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd_, &bi), "vkBeginCommandBuffer");
  recording_ = true;
}

void Recorder::dispatch(Stage s, const StagePush& push, uint32_t gx, uint32_t gy) {
  begin_if_needed();
  if (gx == 0 || gy == 0) return;
  vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, p_.pipeline(s));
  vkCmdPushConstants(cmd_, p_.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(StagePush), &push);
  vkCmdDispatch(cmd_, gx, gy, 1);
}

void Recorder::dispatch_1d(Stage s, const StagePush& push, uint64_t count) {
  const uint64_t groups = (count + 255) / 256;
  const uint64_t row = std::min<uint64_t>(groups, p_.device().max_groups_x());
  if (groups == 0) return;
  dispatch(s, push, uint32_t(row), uint32_t((groups + row - 1) / row));
}

void Recorder::fill(const Buffer& b, uint32_t value, VkDeviceSize bytes) {
  begin_if_needed();
  vkCmdFillBuffer(cmd_, b.buffer, 0, bytes, value);
}

void Recorder::barrier() {
  begin_if_needed();
  auto mb = vk_struct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                     VK_ACCESS_TRANSFER_WRITE_BIT;
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  vkCmdPipelineBarrier(cmd_, stages, stages, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void Recorder::submit_and_wait() {
  begin_if_needed();
  auto mb = vk_struct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
  check(vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
  recording_ = false;
  VkDevice d = p_.device().device();
  check(vkResetFences(d, 1, &fence_), "vkResetFences");
  auto si = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  {
    std::lock_guard<std::mutex> lock(p_.device().queue_mutex());
    check(vkQueueSubmit(p_.device().queue(), 1, &si, fence_), "vkQueueSubmit");
  }
  check(vkWaitForFences(d, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

}  // namespace prism3d::render::vulkan
