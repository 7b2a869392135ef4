// Device choice and the one-line errors of the Vulkan backend: the selection rule on described
// devices (discrete > integrated > CPU; by index or name; a device without float atomics), no
// driver at all (VK_ICD_FILENAMES pointing at nothing), and the factory without the backend.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/render/rasterizer_factory.hpp"
#ifdef PRISM3D_HAVE_VULKAN
#include "core/render/vulkan/device_selection.hpp"
#include "core/render/vulkan/vulkan_buffer.hpp"
#include "core/render/vulkan/vulkan_device.hpp"
#endif

namespace prism3d::render {
namespace {

#ifdef PRISM3D_HAVE_VULKAN
using vulkan::DeviceCandidate;
using vulkan::DeviceKind;

DeviceCandidate good(const char* name, DeviceKind kind) {
  DeviceCandidate d;
  d.name = name;
  d.kind = kind;
  d.api_version = VK_MAKE_API_VERSION(0, 1, 3, 0);
  d.compute_queue = d.buffer_device_address = d.float_atomic_add = d.subgroup_arithmetic = true;
  return d;
}

std::string error_of(const std::vector<DeviceCandidate>& devs, const std::string& sel) {
  try {
    vulkan::choose_device(devs, sel);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(VulkanDeviceSelection, PrefersDiscreteThenIntegratedThenCpu) {
  const std::vector<DeviceCandidate> devs = {good("llvmpipe (LLVM 15)", DeviceKind::kCpu),
                                             good("Intel UHD 770", DeviceKind::kIntegrated),
                                             good("NVIDIA H100", DeviceKind::kDiscrete)};
  EXPECT_EQ(vulkan::choose_device(devs, ""), 2u);
  EXPECT_EQ(vulkan::choose_device(std::vector<DeviceCandidate>(devs.begin(), devs.begin() + 2), ""), 1u);
  EXPECT_EQ(vulkan::choose_device(std::vector<DeviceCandidate>(devs.begin(), devs.begin() + 1), ""), 0u);
  EXPECT_EQ(vulkan::choose_device(devs, "0"), 0u);
  EXPECT_EQ(vulkan::choose_device(devs, "uhd"), 1u);
  EXPECT_EQ(vulkan::choose_device(devs, "LLVMPIPE"), 0u);
  EXPECT_NE(error_of(devs, "7").find("there are 3 devices"), std::string::npos);
  EXPECT_NE(error_of(devs, "radeon").find("no device name contains 'radeon'"), std::string::npos);
}

TEST(VulkanDeviceSelection, DeviceWithoutFloatAtomicsIsNamedInOneLine) {
  DeviceCandidate old = good("Old GPU", DeviceKind::kDiscrete);
  old.float_atomic_add = false;
  const std::vector<DeviceCandidate> devs = {old, good("llvmpipe", DeviceKind::kCpu)};
  EXPECT_EQ(vulkan::choose_device(devs, ""), 1u);  // the unusable GPU is passed over
  const std::string e = error_of({old}, "");
  EXPECT_NE(e.find("'Old GPU' (discrete) lacks shaderBufferFloat32AtomicAdd"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_NE(error_of(devs, "old").find("lacks shaderBufferFloat32AtomicAdd"), std::string::npos);
  DeviceCandidate v11 = good("Vulkan 1.1 GPU", DeviceKind::kIntegrated);
  v11.api_version = VK_MAKE_API_VERSION(0, 1, 1, 0);
  EXPECT_NE(error_of({v11}, "").find("lacks Vulkan 1.2"), std::string::npos);
  EXPECT_EQ(error_of({}, ""), "vulkan: no Vulkan device found");
}

// Sets an environment variable for one scope.
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_)
      setenv(name_.c_str(), old_.c_str(), 1);
    else
      unsetenv(name_.c_str());
  }
  std::string name_, old_;
  bool had_ = false;
};

TEST(VulkanDevice, NoDriverIsOneClearLine) {
  const ScopedEnv a("VK_ICD_FILENAMES", "/nonexistent/prism3d_no_icd.json");
  const ScopedEnv b("VK_DRIVER_FILES", "/nonexistent/prism3d_no_icd.json");
  std::string msg;
  try {
    vulkan::Device dev("");
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("vulkan: no Vulkan driver found"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  EXPECT_TRUE(vulkan::Device::candidates().empty());
}

TEST(VulkanDevice, ExhaustedDeviceMemoryIsOneClearLine) {
  std::shared_ptr<vulkan::Device> dev;
  try {
    dev = vulkan::Device::shared();
  } catch (const Error& e) {
    GTEST_SKIP() << "no Vulkan device here: " << e.what();
  }
  std::string msg;
  try {
    vulkan::Buffer b(*dev, VkDeviceSize(1) << 46);  // 64 TiB
  } catch (const Error& e) {
    msg = e.what();
  }
  const bool named = msg.find("out of device memory allocating 67108864 MiB") != std::string::npos ||
                     msg.find("vkCreateBuffer failed") != std::string::npos;
  EXPECT_TRUE(named) << msg;
  std::printf("  %s\n", msg.c_str());
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}
#endif

TEST(RasterizerFactory, AutoIsCpuOrARealGpu) {
  const Backend b = resolve_backend(Backend::kAuto);
  EXPECT_EQ(b, gpu_backend_available() ? Backend::kVulkan : Backend::kCpu);
#ifdef PRISM3D_HAVE_VULKAN
  bool real_gpu = false;
  for (const auto& d : vulkan::Device::candidates())
    real_gpu = real_gpu || (d.kind != DeviceKind::kCpu && vulkan::missing_features(d).empty());
  EXPECT_EQ(gpu_backend_available(), real_gpu);  // lavapipe alone never makes auto pick Vulkan
#else
  EXPECT_FALSE(gpu_backend_available());
  try {
    make_rasterizer(Backend::kVulkan, 1);
    ADD_FAILURE() << "vulkan made without the backend";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'vulkan' is not built in"), std::string::npos);
  }
#endif
}

}  // namespace
}  // namespace prism3d::render
