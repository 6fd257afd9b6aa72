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
  // auto: where the probe's timings are cached ("" = default_probe_cache_path(), "off" =
  // measure every time, store nothing).
  std::string probe_cache;
  // auto: also probe a software Vulkan device (normally ruled out: lavapipe runs the
  // tracking batch ~65x slower than the CPU path, docs/backends.md). For tests.
  bool probe_software = false;
  int probe_runs = 5;  // timed runs per backend after a warm-up; the median counts

  static KernelSetOptions of(Backend b) {
    KernelSetOptions o;
    o.backend = b;
    return o;
  }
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
  // Set where a session is better served by kernels of its own than by sharing `ncc` and
  // `projections` (CPU: a shared batch gains nothing, its lock stalls threads); each call
  // makes a fresh pair on the same backend. Null for Vulkan, whose sessions share the
  // device and batch their dispatches.
  std::function<std::unique_ptr<NccKernel>()> make_session_ncc;
  std::function<std::unique_ptr<ProjectionKernel>()> make_session_projections;
};

// auto: a hardware Vulkan GPU if present and faster than the CPU path on the probe's tracking
// batch (kernels/backend_probe.h; measured once per machine and device, then cached), else
// CPU; `log` says which and why.
// vulkan: any Vulkan device, lavapipe included; an error if there is none.
// cpu: the CPU fallback.
Status make_kernel_set(const KernelSetOptions& options, KernelSet* out);

}  // namespace gazeflow
