#pragma once
// Which Vulkan device the backend runs on, decided from plain facts about each device (no
// Vulkan types, so the rule is tested without a driver): a discrete GPU first, then an
// integrated one, a virtual one, anything else, and a CPU implementation (lavapipe) last.
// PRISM3D_VULKAN_DEVICE picks one by index or by a case-insensitive substring of its name.
#include <cstdint>
#include <span>
#include <string>

#include "core/common/enum_names.hpp"

namespace prism3d::render::vulkan {

enum class DeviceKind { kDiscrete, kIntegrated, kVirtual, kOther, kCpu };
PRISM3D_ENUM_NAMES(DeviceKind, {DeviceKind::kDiscrete, "discrete"}, {DeviceKind::kIntegrated, "integrated"},
                   {DeviceKind::kVirtual, "virtual"}, {DeviceKind::kOther, "other"}, {DeviceKind::kCpu, "cpu"})

struct DeviceCandidate {
  std::string name;
  DeviceKind kind = DeviceKind::kOther;
  uint32_t api_version = 0;            // VK_MAKE_API_VERSION layout
  bool compute_queue = false;          // a queue family with compute
  bool buffer_device_address = false;  // Vulkan 1.2 bufferDeviceAddress
  bool float_atomic_add = false;       // VK_EXT_shader_atomic_float shaderBufferFloat32AtomicAdd
  bool subgroup_arithmetic = false;    // compute-stage subgroups with basic, vote and arithmetic
};

// What the device lacks for the backend's shaders ("" when it has everything).
std::string missing_features(const DeviceCandidate& d);

// The environment variable that overrides the choice.
inline constexpr const char* kDeviceEnv = "PRISM3D_VULKAN_DEVICE";

// The index of the device to use. `selector` empty: the best usable device by kind; digits: that
// index; otherwise the first device whose name contains it. Throws Error (one line naming the
// device and what it lacks) when the chosen or every device is unusable.
std::size_t choose_device(std::span<const DeviceCandidate> devices, const std::string& selector);

}  // namespace prism3d::render::vulkan
