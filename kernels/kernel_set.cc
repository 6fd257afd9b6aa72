// Run-time backend choice: auto prefers a hardware GPU, and falls back to the CPU path when
// the only Vulkan device is a software rasteriser (there our native CPU code is faster).
#include "kernels/kernel_set.h"

#include "kernels/vk/vk_kernels.h"

namespace gazeflow {
namespace {

void make_cpu(KernelSet* out, const std::string& why) {
  out->backend = Backend::kCpu;
  out->device = "cpu";
  out->ncc = make_ncc_kernel_cpu();
  out->projections = make_projection_kernel_cpu();
  out->device_handle.reset();
  out->validation_messages = nullptr;
  out->log = "backend cpu (" + why + ")";
}

}  // namespace

Status make_kernel_set(const KernelSetOptions& options, KernelSet* out) {
  if (options.backend == Backend::kCpu) {
    make_cpu(out, "requested");
    return Status::Ok();
  }
  std::vector<vk::DeviceInfo> devices;
  Status probe = vk::probe_devices(&devices);
  if (options.backend == Backend::kVulkan) {
    if (!probe.ok()) return Status::Error("--backend vulkan: " + probe.message());
    // Prefer hardware, but take lavapipe when it is all there is.
    int pick = 0;
    for (size_t i = 0; i < devices.size(); ++i)
      if (!devices[i].software) { pick = static_cast<int>(i); break; }
    Status s = vk::create_kernels(pick, options.validation, out);
    if (!s.ok()) return Status::Error("--backend vulkan: " + s.message());
    out->log = "backend vulkan on " + out->device + " (requested)";
    return Status::Ok();
  }
  // auto
  if (!probe.ok()) {
    make_cpu(out, "auto: " + probe.message());
    return Status::Ok();
  }
  for (size_t i = 0; i < devices.size(); ++i) {
    if (devices[i].software) continue;
    Status s = vk::create_kernels(static_cast<int>(i), options.validation, out);
    if (s.ok()) {
      out->log = "backend vulkan on " + out->device + " (auto: hardware GPU)";
      return Status::Ok();
    }
    make_cpu(out, "auto: " + devices[i].name + " failed: " + s.message());
    return Status::Ok();
  }
  make_cpu(out, "auto: only software Vulkan (" + devices.front().name + "), CPU path is faster");
  return Status::Ok();
}

}  // namespace gazeflow
