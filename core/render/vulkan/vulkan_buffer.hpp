#pragma once
// Storage buffers of the compute backend: host-mapped (device-local where the device offers
// host-visible device memory, as lavapipe, integrated GPUs and resizable-BAR GPUs do), reached
// by the shaders through their device address. A pool recycles them by size class, so a frame
// per call allocates no device memory once warm.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "core/render/vulkan/vulkan_device.hpp"

namespace prism3d::render::vulkan {

struct Buffer {
  Buffer(Device& dev, VkDeviceSize bytes);
  ~Buffer();
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  template <class T>
  T* data() {
    return static_cast<T*>(mapped);
  }

  Device& dev;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;
  VkDeviceSize size = 0;
  VkDeviceAddress address = 0;
};

class BufferPool {
 public:
  explicit BufferPool(std::shared_ptr<Device> dev);
  // A buffer of at least `bytes` (contents undefined); it returns to the pool when released.
  std::shared_ptr<Buffer> get(std::size_t bytes);

 private:
  struct Free {
    std::mutex mutex;
    std::map<VkDeviceSize, std::vector<std::unique_ptr<Buffer>>> by_size;
  };
  std::shared_ptr<Device> dev_;
  std::shared_ptr<Free> free_;
};

}  // namespace prism3d::render::vulkan
