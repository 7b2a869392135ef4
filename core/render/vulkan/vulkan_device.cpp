// Instance creation, device enumeration and logical device creation (vulkan_device.hpp).
#include "core/render/vulkan/vulkan_device.hpp"

#include <cstdlib>
#include <cstring>

#include "core/common/error.hpp"

namespace prism3d::render::vulkan {

void check(VkResult r, const char* what) {
  if (r == VK_SUCCESS) return;
  const char* name = r == VK_ERROR_OUT_OF_DEVICE_MEMORY    ? "out of device memory"
                     : r == VK_ERROR_OUT_OF_HOST_MEMORY    ? "out of host memory"
                     : r == VK_ERROR_DEVICE_LOST           ? "device lost"
                     : r == VK_ERROR_INITIALIZATION_FAILED ? "initialization failed"
                     : r == VK_ERROR_INCOMPATIBLE_DRIVER   ? "incompatible driver"
                                                           : nullptr;
  throw Error(std::string("vulkan: ") + what + " failed (" + (name ? name : "VkResult " + std::to_string(int(r))) +
              ")");
}

namespace {

VkInstance create_instance() {
  auto app = vk_struct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = "prism3d";
  app.apiVersion = VK_API_VERSION_1_2;
  auto ci = vk_struct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  ci.pApplicationInfo = &app;
  VkInstance inst = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&ci, nullptr, &inst);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    throw Error("vulkan: no Vulkan driver found (install one, e.g. mesa-vulkan-drivers, or check VK_ICD_FILENAMES)");
  check(r, "vkCreateInstance");
  return inst;
}

bool has_extension(VkPhysicalDevice pd, const char* ext) {
  uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
  for (const auto& e : exts)
    if (std::strcmp(e.extensionName, ext) == 0) return true;
  return false;
}

DeviceKind kind_of(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return DeviceKind::kDiscrete;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return DeviceKind::kIntegrated;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return DeviceKind::kVirtual;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return DeviceKind::kCpu;
    default: return DeviceKind::kOther;
  }
}

int compute_family(VkPhysicalDevice pd) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
  std::vector<VkQueueFamilyProperties> fams(n);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, fams.data());
  for (uint32_t i = 0; i < n; ++i)
    if (fams[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return int(i);
  return -1;
}

DeviceCandidate describe(VkPhysicalDevice pd) {
  auto sub = vk_struct<VkPhysicalDeviceSubgroupProperties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES);
  auto props = vk_struct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
  props.pNext = &sub;
  vkGetPhysicalDeviceProperties2(pd, &props);
  DeviceCandidate d;
  d.name = props.properties.deviceName;
  d.kind = kind_of(props.properties.deviceType);
  d.api_version = props.properties.apiVersion;
  d.compute_queue = compute_family(pd) >= 0;
  const VkSubgroupFeatureFlags ops =
      VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_VOTE_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;
  d.subgroup_arithmetic = (sub.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) && (sub.supportedOperations & ops) == ops;
  if (VK_API_VERSION_MINOR(d.api_version) >= 2 || VK_API_VERSION_MAJOR(d.api_version) > 1) {
    auto af = vk_struct<VkPhysicalDeviceShaderAtomicFloatFeaturesEXT>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT);
    auto v12 = vk_struct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    const bool has_af = has_extension(pd, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    v12.pNext = has_af ? &af : nullptr;
    auto f = vk_struct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2);
    f.pNext = &v12;
    vkGetPhysicalDeviceFeatures2(pd, &f);
    d.buffer_device_address = v12.bufferDeviceAddress;
    d.float_atomic_add = has_af && af.shaderBufferFloat32AtomicAdd;
  }
  return d;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance inst) {
  uint32_t n = 0;
  check(vkEnumeratePhysicalDevices(inst, &n, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> pds(n);
  check(vkEnumeratePhysicalDevices(inst, &n, pds.data()), "vkEnumeratePhysicalDevices");
  pds.resize(n);
  return pds;
}

}  // namespace

std::vector<DeviceCandidate> Device::candidates() {
  std::vector<DeviceCandidate> out;
  VkInstance inst = VK_NULL_HANDLE;
  try {
    inst = create_instance();
    for (VkPhysicalDevice pd : physical_devices(inst)) out.push_back(describe(pd));
  } catch (const Error&) {
  }
  if (inst) vkDestroyInstance(inst, nullptr);
  return out;
}

Device::Device(const std::string& selector) {
  instance_ = create_instance();
  try {
    const std::vector<VkPhysicalDevice> pds = physical_devices(instance_);
    std::vector<DeviceCandidate> cands;
    for (VkPhysicalDevice pd : pds) cands.push_back(describe(pd));
    const std::size_t pick = choose_device(cands, selector);
    physical_ = pds[pick];
    name_ = cands[pick].name;
    kind_ = cands[pick].kind;
    family_ = uint32_t(compute_family(physical_));
    vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(physical_, &props);
    max_groups_x_ = props.limits.maxComputeWorkGroupCount[0];

    const float priority = 1.f;
    auto qi = vk_struct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
    qi.queueFamilyIndex = family_;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    auto af = vk_struct<VkPhysicalDeviceShaderAtomicFloatFeaturesEXT>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT);
    af.shaderBufferFloat32AtomicAdd = VK_TRUE;
    auto v12 = vk_struct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    v12.bufferDeviceAddress = VK_TRUE;
    v12.pNext = &af;
    auto f = vk_struct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2);
    f.pNext = &v12;
    const char* exts[] = {VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME};
    auto di = vk_struct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
    di.pNext = &f;
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.enabledExtensionCount = 1;
    di.ppEnabledExtensionNames = exts;
    check(vkCreateDevice(physical_, &di, nullptr, &device_), "vkCreateDevice");
    vkGetDeviceQueue(device_, family_, 0, &queue_);
  } catch (...) {
    vkDestroyInstance(instance_, nullptr);
    throw;
  }
}

Device::~Device() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    vkDestroyDevice(device_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

std::shared_ptr<Device> Device::shared() {
  static std::mutex mutex;
  static std::shared_ptr<Device> device;
  static std::string error;
  std::lock_guard<std::mutex> lock(mutex);
  if (device) return device;
  if (!error.empty()) throw Error(error);
  try {
    const char* sel = std::getenv(kDeviceEnv);
    device = std::make_shared<Device>(sel ? sel : "");
  } catch (const Error& e) {
    error = e.what();
    throw;
  }
  return device;
}

}  // namespace prism3d::render::vulkan
