// probe_devices / create_kernels: the Vulkan side of make_kernel_set().
#include "kernels/vk/vk_kernels.h"

#include "kernels/vk/device.h"
#include "kernels/vk/ncc_vk.h"
#include "kernels/vk/projections_vk.h"

namespace gazeflow::vk {

Status probe_devices(std::vector<DeviceInfo>* devices) {
  devices->clear();
  std::unique_ptr<Instance> instance;
  Status s = Instance::create(false, &instance);
  if (!s.ok()) return s;
  std::vector<VkPhysicalDevice> physical;
  s = instance->compute_devices(&physical);
  if (!s.ok()) return s;
  for (VkPhysicalDevice d : physical) devices->push_back(describe(d));
  return Status::Ok();
}

Status create_kernels(int index, bool validation, KernelSet* out) {
  std::shared_ptr<Device> device;
  Status s = Device::create(index, validation, &device);
  if (!s.ok()) return s;
  std::unique_ptr<NccKernelVk> ncc;
  s = NccKernelVk::create(device, &ncc);
  if (!s.ok()) return s;
  std::unique_ptr<ProjectionKernelVk> projections;
  s = ProjectionKernelVk::create(device, &projections);
  if (!s.ok()) return s;
  out->backend = Backend::kVulkan;
  out->device = device->info().name + (device->info().software ? " (software)" : "");
  out->log = "backend vulkan on " + out->device;
  out->ncc = std::move(ncc);
  out->projections = std::move(projections);
  out->device_handle = device;
  out->make_session_ncc = nullptr;  // sessions share the device's kernels and batch
  out->make_session_projections = nullptr;
  if (validation) {
    out->validation_messages = [device] { return device->validation_messages(); };
  } else {
    out->validation_messages = nullptr;
  }
  return Status::Ok();
}

}  // namespace gazeflow::vk
