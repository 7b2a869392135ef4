// The device choice rule (device_selection.hpp).
#include "core/render/vulkan/device_selection.hpp"

#include <algorithm>
#include <cctype>

#include "core/common/error.hpp"

namespace prism3d::render::vulkan {

std::string missing_features(const DeviceCandidate& d) {
  std::string out;
  auto add = [&](const char* what) { out += (out.empty() ? "" : ", ") + std::string(what); };
  const uint32_t major = d.api_version >> 22 & 0x7f, minor = d.api_version >> 12 & 0x3ff;
  if (major < 1 || (major == 1 && minor < 2)) add("Vulkan 1.2");
  if (!d.compute_queue) add("a compute queue");
  if (!d.buffer_device_address) add("bufferDeviceAddress");
  if (!d.float_atomic_add) add("shaderBufferFloat32AtomicAdd (VK_EXT_shader_atomic_float)");
  if (!d.subgroup_arithmetic) add("compute subgroup arithmetic");
  return out;
}

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string describe(const DeviceCandidate& d) { return "'" + d.name + "' (" + to_string(d.kind) + ")"; }

}  // namespace

std::size_t choose_device(std::span<const DeviceCandidate> devices, const std::string& selector) {
  if (devices.empty()) throw Error("vulkan: no Vulkan device found");
  auto usable = [&](std::size_t i) -> std::size_t {
    const std::string miss = missing_features(devices[i]);
    if (!miss.empty()) throw Error("vulkan: device " + describe(devices[i]) + " lacks " + miss);
    return i;
  };
  if (!selector.empty()) {
    if (std::all_of(selector.begin(), selector.end(),
                    [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
      const std::size_t i = std::stoul(selector);
      if (i >= devices.size())
        throw Error(std::string("vulkan: ") + kDeviceEnv + "=" + selector + " but there are " +
                    std::to_string(devices.size()) + " devices");
      return usable(i);
    }
    for (std::size_t i = 0; i < devices.size(); ++i)
      if (lower(devices[i].name).find(lower(selector)) != std::string::npos) return usable(i);
    throw Error(std::string("vulkan: no device name contains '") + selector + "' (" + kDeviceEnv + ")");
  }
  std::size_t best = devices.size();
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (!missing_features(devices[i]).empty()) continue;
    if (best == devices.size() || int(devices[i].kind) < int(devices[best].kind)) best = i;
  }
  if (best == devices.size()) usable(0);  // throws with the first device's shortcomings
  return best;
}

}  // namespace prism3d::render::vulkan
