// Buffer allocation and the size-class pool (vulkan_buffer.hpp).
#include "core/render/vulkan/vulkan_buffer.hpp"

#include <bit>

#include "core/common/error.hpp"

namespace prism3d::render::vulkan {
namespace {

int memory_type(const VkPhysicalDeviceMemoryProperties& mp, uint32_t type_bits, VkMemoryPropertyFlags want) {
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
    if ((type_bits >> i & 1u) && (mp.memoryTypes[i].propertyFlags & want) == want) return int(i);
  return -1;
}

}  // namespace

Buffer::Buffer(Device& d, VkDeviceSize bytes) : dev(d), size(bytes) {
  auto bi = vk_struct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  bi.size = bytes;
  bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT |
             VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check(vkCreateBuffer(dev.device(), &bi, nullptr, &buffer), "vkCreateBuffer");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(dev.device(), buffer, &req);
  auto flags = vk_struct<VkMemoryAllocateFlagsInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO);
  flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
  auto ai = vk_struct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  ai.pNext = &flags;
  ai.allocationSize = req.size;
  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  VkResult r = VK_ERROR_OUT_OF_DEVICE_MEMORY;
  for (VkMemoryPropertyFlags want : {host | VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, host}) {
    const int type = memory_type(dev.memory(), req.memoryTypeBits, want);
    if (type < 0) continue;
    ai.memoryTypeIndex = uint32_t(type);
    r = vkAllocateMemory(dev.device(), &ai, nullptr, &memory);
    if (r == VK_SUCCESS) break;
  }
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(dev.device(), buffer, nullptr);
    throw Error("vulkan: out of device memory allocating " + std::to_string(bytes >> 20) + " MiB on '" + dev.name() +
                "'");
  }
  check(vkBindBufferMemory(dev.device(), buffer, memory, 0), "vkBindBufferMemory");
  check(vkMapMemory(dev.device(), memory, 0, VK_WHOLE_SIZE, 0, &mapped), "vkMapMemory");
  auto addr = vk_struct<VkBufferDeviceAddressInfo>(VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO);
  addr.buffer = buffer;
  address = vkGetBufferDeviceAddress(dev.device(), &addr);
}

Buffer::~Buffer() {
  if (buffer) vkDestroyBuffer(dev.device(), buffer, nullptr);
  if (memory) vkFreeMemory(dev.device(), memory, nullptr);
}

BufferPool::BufferPool(std::shared_ptr<Device> dev) : dev_(std::move(dev)), free_(std::make_shared<Free>()) {}

std::shared_ptr<Buffer> BufferPool::get(std::size_t bytes) {
  const VkDeviceSize size = std::bit_ceil(std::max<std::size_t>(bytes, 256));
  std::unique_ptr<Buffer> b;
  {
    std::lock_guard<std::mutex> lock(free_->mutex);
    auto it = free_->by_size.find(size);
    if (it != free_->by_size.end() && !it->second.empty()) {
      b = std::move(it->second.back());
      it->second.pop_back();
    }
  }
  if (!b) b = std::make_unique<Buffer>(*dev_, size);
  std::weak_ptr<Free> weak = free_;
  std::shared_ptr<Device> keep = dev_;  // the device outlives every buffer
  return std::shared_ptr<Buffer>(b.release(), [weak, keep](Buffer* p) {
    std::unique_ptr<Buffer> owned(p);
    if (auto f = weak.lock()) {
      std::lock_guard<std::mutex> lock(f->mutex);
      auto& list = f->by_size[owned->size];
      if (list.size() < 16) list.push_back(std::move(owned));
    }
  });
}

}  // namespace prism3d::render::vulkan
