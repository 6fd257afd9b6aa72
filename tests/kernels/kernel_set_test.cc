// Backend choice: names parse, cpu is always available, auto never picks lavapipe.
#include <gtest/gtest.h>

#include "kernels/kernel_set.h"
#include "kernels/vk/vk_kernels.h"

namespace gazeflow {
namespace {

TEST(KernelSet, ParsesBackendNames) {
  EXPECT_EQ(parse_backend("auto"), Backend::kAuto);
  EXPECT_EQ(parse_backend("vulkan"), Backend::kVulkan);
  EXPECT_EQ(parse_backend("cpu"), Backend::kCpu);
  EXPECT_FALSE(parse_backend("cuda").has_value());
  EXPECT_EQ(backend_name(Backend::kVulkan), "vulkan");
}

TEST(KernelSet, CpuIsAlwaysAvailable) {
  KernelSet k;
  ASSERT_TRUE(make_kernel_set({Backend::kCpu, false}, &k).ok());
  EXPECT_EQ(k.backend, Backend::kCpu);
  EXPECT_STREQ(k.ncc->name(), "cpu");
  EXPECT_NE(k.log.find("cpu"), std::string::npos);
}

TEST(KernelSet, AutoTakesHardwareGpuOrElseCpu) {
  std::vector<vk::DeviceInfo> devices;
  const bool have_vulkan = vk::probe_devices(&devices).ok();
  bool hardware = false;
  for (const auto& d : devices) hardware |= !d.software;
  KernelSet k;
  ASSERT_TRUE(make_kernel_set({Backend::kAuto, false}, &k).ok());
  EXPECT_EQ(k.backend, have_vulkan && hardware ? Backend::kVulkan : Backend::kCpu) << k.log;
  EXPECT_FALSE(k.log.empty());
}

}  // namespace
}  // namespace gazeflow
