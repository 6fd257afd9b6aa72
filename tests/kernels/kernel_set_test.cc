// Backend choice: names parse, cpu is always available, auto never picks lavapipe, and auto
// picks by the probe's measured timings (cached) where it probes a device.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <unistd.h>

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
  ASSERT_TRUE(make_kernel_set(KernelSetOptions::of(Backend::kCpu), &k).ok());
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
  KernelSetOptions o;
  o.probe_cache = "off";
  ASSERT_TRUE(make_kernel_set(o, &k).ok());
  if (have_vulkan && hardware) {
    // Either backend may win on a GPU machine; the log names both timings.
    EXPECT_NE(k.log.find("tracking batch"), std::string::npos) << k.log;
  } else {
    EXPECT_EQ(k.backend, Backend::kCpu) << k.log;
  }
  EXPECT_FALSE(k.log.empty());
}

// The probe measures once and then reads the cache. On lavapipe (probed only when asked)
// the CPU path must win and the kernels handed out must be the CPU ones; with a hardware
// GPU either may win. scripts/setup installs lavapipe, so a Vulkan device is always here.
TEST(KernelSet, AutoPicksByTheProbeAndCachesIt) {
  std::vector<vk::DeviceInfo> devices;
  ASSERT_TRUE(vk::probe_devices(&devices).ok()) << "no Vulkan device (lavapipe is installed by setup)";
  bool hardware = false;
  for (const auto& d : devices) hardware |= !d.software;
  const std::string cache = (std::filesystem::temp_directory_path() /
                             ("gazeflow-probe-" + std::to_string(::getpid()) + "/probe.tsv"))
                                .string();
  KernelSetOptions o;
  o.probe_software = true;
  o.probe_cache = cache;
  o.probe_runs = 1;  // lavapipe takes seconds per batch
  KernelSet first;
  ASSERT_TRUE(make_kernel_set(o, &first).ok());
  const bool cpu_won = first.log.find("CPU path faster") != std::string::npos;
  EXPECT_EQ(first.backend, cpu_won ? Backend::kCpu : Backend::kVulkan) << first.log;
  EXPECT_EQ(static_cast<bool>(first.make_session_ncc), cpu_won)
      << "CPU sessions get kernels of their own, Vulkan ones share";
  if (!hardware) {
    EXPECT_TRUE(cpu_won) << first.log;
    EXPECT_STREQ(first.ncc->name(), "cpu");
  }
  EXPECT_NE(first.log.find("measured, cached in " + cache), std::string::npos) << first.log;
  std::printf("%s\n", first.log.c_str());
  KernelSet second;
  ASSERT_TRUE(make_kernel_set(o, &second).ok());
  EXPECT_EQ(second.backend, first.backend) << second.log;
  EXPECT_NE(second.log.find("cached in " + cache), std::string::npos) << second.log;
  EXPECT_EQ(second.log.find("measured"), std::string::npos) << second.log;
  std::filesystem::remove_all(std::filesystem::path(cache).parent_path());
}

TEST(KernelSet, VulkanSetsShareTheirKernels) {
  KernelSet k;
  const Status s = make_kernel_set(KernelSetOptions::of(Backend::kVulkan), &k);
  ASSERT_TRUE(s.ok()) << s.message() << " (lavapipe is installed by setup)";
  EXPECT_FALSE(k.make_session_ncc) << "Vulkan sessions must share the device and batch";
  EXPECT_FALSE(k.make_session_projections);
}

}  // namespace
}  // namespace gazeflow
