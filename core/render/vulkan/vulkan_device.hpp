#pragma once
// The Vulkan instance and the one logical device of the compute backend (headless: no surface,
// no window code). Creating it checks what the shaders need and throws Error with one line
// otherwise (no driver, no device, a device without float atomics, ...).
#include <vulkan/vulkan.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/render/vulkan/device_selection.hpp"

namespace prism3d::render::vulkan {

// A zeroed Vulkan structure with its type set.
template <class T>
T vk_struct(VkStructureType type) {
  T t{};
  t.sType = type;
  return t;
}

// Throws Error("vulkan: <what> failed (<VkResult>)") unless r is VK_SUCCESS.
void check(VkResult r, const char* what);

class Device {
 public:
  // A device chosen by choose_device() with `selector` (see device_selection.hpp).
  explicit Device(const std::string& selector);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  // The process-wide device (selector from PRISM3D_VULKAN_DEVICE), made on first use. A failure
  // is remembered: later calls throw the same Error without trying again.
  static std::shared_ptr<Device> shared();

  // Every device the loader reports, with what the backend checks (empty without a driver).
  static std::vector<DeviceCandidate> candidates();

  VkDevice device() const { return device_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return family_; }
  const std::string& name() const { return name_; }
  DeviceKind kind() const { return kind_; }
  const VkPhysicalDeviceMemoryProperties& memory() const { return memory_; }
  uint32_t max_groups_x() const { return max_groups_x_; }
  // Queue submission must be externally synchronised: every submit holds this.
  std::mutex& queue_mutex() { return queue_mutex_; }

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t family_ = 0;
  uint32_t max_groups_x_ = 65535;
  std::string name_;
  DeviceKind kind_ = DeviceKind::kOther;
  VkPhysicalDeviceMemoryProperties memory_{};
  std::mutex queue_mutex_;
};

}  // namespace prism3d::render::vulkan
