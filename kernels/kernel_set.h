// Chooses a backend at run time and creates every kernel on it (see docs/architecture.md).
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "kernels/backend.h"
#include "kernels/ncc.h"
#include "kernels/projections.h"
#include "base/status.h"

namespace gazeflow {

struct KernelSetOptions {
  Backend backend = Backend::kAuto;
  // Enable the Khronos validation layer; any message it prints fails the owning test.
  bool validation = false;
};

struct KernelSet {
  Backend backend = Backend::kCpu;  // the backend actually chosen (never kAuto)
  std::string device;               // human-readable device name
  std::string log;                  // one line: what was found and why this was picked
  std::unique_ptr<NccKernel> ncc;
  std::unique_ptr<ProjectionKernel> projections;
  // Keeps the Vulkan device alive while kernels use it (null on CPU).
  std::shared_ptr<void> device_handle;
  // Validation-layer messages so far (Vulkan with validation on; empty otherwise).
  std::function<int()> validation_messages;
};

// auto: a hardware Vulkan GPU if present, else CPU (lavapipe is slower than our CPU path).
// vulkan: any Vulkan device, lavapipe included; an error if there is none.
// cpu: the CPU fallback.
Status make_kernel_set(const KernelSetOptions& options, KernelSet* out);

}  // namespace gazeflow
