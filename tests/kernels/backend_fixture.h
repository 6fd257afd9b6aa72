// Parameterised fixture: every kernel test body runs once per backend ("cpu", "vulkan").
// The Vulkan instance runs with the Khronos validation layer; any message fails the test.
#pragma once
#include <string>

#include <gtest/gtest.h>

#include "kernels/kernel_set.h"

namespace gazeflow {

class BackendTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    KernelSetOptions o;
    o.backend = GetParam() == "vulkan" ? Backend::kVulkan : Backend::kCpu;
    o.validation = GetParam() == "vulkan";
    Status s = make_kernel_set(o, &kernels_);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_EQ(backend_name(kernels_.backend), GetParam()) << kernels_.log;
  }
  void TearDown() override {
    if (kernels_.validation_messages) {
      EXPECT_EQ(kernels_.validation_messages(), 0) << "Vulkan validation layer reported messages";
    }
  }
  NccKernel& ncc() { return *kernels_.ncc; }
  ProjectionKernel& projections() { return *kernels_.projections; }

  KernelSet kernels_;
};

inline std::string backend_param_name(const ::testing::TestParamInfo<std::string>& i) {
  return i.param;
}

}  // namespace gazeflow
